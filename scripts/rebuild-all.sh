#!/usr/bin/env bash
# Rebuilds every artifact of the project from the raw motion capture, in order (about 6 hours on
# a 2-core CPU; each step can also be run alone, see the README).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/venv.sh
py=.venv/bin/python
step() { echo; echo "== $* =="; "$@"; }
step $py -m umcvae.data.prepare                                   # data/bandai10.npz, data/bandai18.npz
if $py -c "import anny" 2>/dev/null; then                          # the body needs anny (build-time only)
  step $py -m umcvae.body.build
else
  echo "anny not installed: keeping the committed public/models/body.glb (pip install -r export/requirements-body.txt to rebuild it)"
fi
step $py -m umcvae.train --config export/configs/bandai10.json    # the shipped model, one run from scratch (95 min) -> export/checkpoints/umcvae_bandai10.pt
step $py -m umcvae.bank --checkpoint export/checkpoints/umcvae_bandai10.pt --out export/checkpoints/film_bank_bandai10.npz --entry sequence --per-group 0
step $py -m umcvae.export
step $py -m umcvae.parity
step $py -m umcvae.evaluate.train_recognizer
step bash scripts/train-ablations.sh                              # the equal-budget rows
step $py -m umcvae.evaluate --workers 2                          # metrics.json, the results' tables, docs/*.png
step $py -m umcvae.export                                        # embeds the metrics in the manifest
for action in $($py -c "import json; print(' '.join(a['name'] for a in json.load(open('public/models/manifest.json'))['actions']))"); do
  step $py -m umcvae.sample --action "$action" --n 4 --out "docs/samples/$action.png"
done
step $py -m umcvae.sample --sequence walk:60,wave-right-hand:60,run:40 --n 2 --out docs/samples/sequence.png
step $py -m umcvae.evaluate.sequences --readme docs/results.md     # docs/sequences.md and the results table
step $py -m umcvae.evaluate.long_clips --json docs/long_clips.json --figure docs/long_clips.png --readme docs/results.md  # 300-frame clips, window by window
step $py -m umcvae.bench
step bash scripts/rebuild-bandai18.sh                             # the second model, bandai18
