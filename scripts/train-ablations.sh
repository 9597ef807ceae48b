#!/usr/bin/env bash
# The equal-budget rows of the metrics table: UM-CVAE as in the paper, UM-CVAE with the shipped
# model's switches, and the three ablations of the latter, each trained with the same budget and one
# recipe (shipped_equal_budget.json: the shipped train block scaled to 1,500 steps of batch 32 on one
# thread, the first 670 a plain autoencoder; MINUTES=N adds a wall-clock cap), then released (float16
# weights only) to runs/NAME/release.pt, given a FiLM bank of one entry per training sequence (as the
# shipped one), and kept in export/checkpoints/ablations/ (OUT=folder to keep them elsewhere) as the
# decoder-only release: the decoder reads the committed bank, so the encoders stay in runs/.
#   bash scripts/train-ablations.sh                      all five rows, one after the other
#   bash scripts/train-ablations.sh wo_in wo_lr          only these rows (run two lanes side by side)
set -euo pipefail
cd "$(dirname "$0")/.."
budget=(); [[ -n "${MINUTES:-}" ]] && budget=(--minutes "$MINUTES")
py=.venv/bin/python
out=${OUT:-export/checkpoints/ablations}
mkdir -p "$out"
all=(umcvae_equal_budget:bandai10_equal_budget shipped_equal_budget:shipped_equal_budget wo_in:wo_in wo_film:wo_film wo_lr:wo_lr)
for pair in "${all[@]}"; do
  name=${pair%%:*}; config=${pair##*:}
  if [[ $# -gt 0 && " $* " != *" $name "* ]]; then continue; fi
  if [[ -f "$out/$name.pt" ]]; then
    echo "$name: released already, not retrained"
    continue
  fi
  resume=""; [[ -f "runs/$name/checkpoint.pt" ]] && resume="--resume"
  $py -m umcvae.train --config "export/configs/$config.json" --name "$name" "${budget[@]}" $resume
  $py -m umcvae.train --release "runs/$name" --out "runs/$name/release.pt"
  if [[ $name != wo_film ]]; then  # ACTOR's action bias needs no bank; the others: as the shipped one
    $py -m umcvae.bank --checkpoint "runs/$name/release.pt" --out "$out/${name}_bank.npz" --entry sequence --per-group 0
  fi
  # the row keeps what it decodes with: its decoder (and the bias ablation's bias), not the encoders
  $py -m umcvae.train --release "runs/$name/release.pt" --out "$out/$name.pt" --decoder-only
done
