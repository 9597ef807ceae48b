#!/usr/bin/env bash
# The second shipped model, bandai18 (public/models/bandai18/, docs/results_bandai18.md), from
# data/bandai18.npz (python -m umcvae.data.prepare): train (95 min on one thread of a 2-core CPU),
# bank, export, its own recognizer (evaluation and the page's verdict), evaluate, export again
# (embeds the metrics), the per-action table, its real clips for the page. About two hours.
set -euo pipefail
cd "$(dirname "$0")/.."
py=.venv/bin/python
ck=export/checkpoints/umcvae_bandai18.pt bank=export/checkpoints/film_bank_bandai18.npz
rec=export/checkpoints/recognizer_bandai18.pt out=public/models/bandai18
step() { echo; echo "== $* =="; "$@"; }
step $py -m umcvae.train --config export/configs/bandai18.json
step $py -m umcvae.bank --checkpoint $ck --out $bank --entry sequence --per-group 0
step $py -m umcvae.export --checkpoint $ck --bank $bank --out $out
step $py -m umcvae.evaluate.train_recognizer --data data/bandai18.npz --out $rec
step $py -m umcvae.evaluate --data data/bandai18.npz --models $out --recognizer $rec --checkpoint $ck \
  --compliance $ck --ablations none --no-figures --readme docs/results_bandai18.md --workers 2
step $py -m umcvae.export --checkpoint $ck --bank $bank --out $out
step $py -m umcvae.evaluate.export_recognizer --recognizer $rec --data data/bandai18.npz --out $out/recognizer
step $py -m umcvae.evaluate.per_action --metrics $out/metrics.json --readme docs/results_bandai18.md
step $py -m umcvae.data.real_clips --data data/bandai18.npz --out $out/real_clips
