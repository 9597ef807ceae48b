#!/usr/bin/env bash
# The equal-budget rows of the metrics table: UM-CVAE and its three ablations, each trained with the
# same budget and one recipe (train.max_steps of each config: 1,500 steps of batch 32 on one thread,
# the first 900 a plain autoencoder; the shipped model's train block with the earlier schedule and KL
# weight pinned in bandai10_equal_budget.json; MINUTES=N adds a wall-clock cap), then released
# (float16 weights only) to export/checkpoints/ablations/ with a FiLM bank of one entry per training
# sequence (as the shipped one).
#   bash scripts/train-ablations.sh                 all four rows, one after the other
#   bash scripts/train-ablations.sh wo_in wo_lr     only these rows (run two lanes side by side)
set -euo pipefail
cd "$(dirname "$0")/.."
budget=(); [[ -n "${MINUTES:-}" ]] && budget=(--minutes "$MINUTES")
py=.venv/bin/python
out=export/checkpoints/ablations
mkdir -p "$out"
all=(umcvae_equal_budget:bandai10_equal_budget wo_in:wo_in wo_film:wo_film wo_lr:wo_lr)
for pair in "${all[@]}"; do
  name=${pair%%:*}; config=${pair##*:}
  if [[ $# -gt 0 && " $* " != *" $name "* ]]; then continue; fi
  if [[ -f "$out/$name.pt" ]]; then
    echo "$name: released already, not retrained (its bank is rebuilt)"
  else
    resume=""; [[ -f "runs/$name/checkpoint.pt" ]] && resume="--resume"
    $py -m umcvae.train --config "export/configs/$config.json" --name "$name" "${budget[@]}" $resume
    $py -m umcvae.train --release "runs/$name" --out "$out/$name.pt"
  fi
  if [[ $name != wo_film ]]; then  # ACTOR's action bias needs no bank; the others: as the shipped one
    $py -m umcvae.bank --checkpoint "$out/$name.pt" --out "$out/${name}_bank.npz" --entry sequence --per-group 0
  fi
done
