"""The root's path frame by frame: one-frame steps and slides back, of real clips and of generated ones.

    python -m umcvae.evaluate.root_steps [--dataset data/bandai10.npz] [--out tests/fixtures/real_root_steps.json]

A lurch is a one-frame move of the root far beyond what people do: per action, the real clips' 99th
percentile of the horizontal one-frame step is the yardstick (a generated clip's largest step must
stay within 1.5x of it, or within `FLOOR_M` where that is more: the standing actions' real roots
move under 1 cm a frame, and a standing body's sway of 1-2 cm in a frame is not the jump this is
for). A slide back is the root moving against the body's heading: over
`SPAN` frames, the horizontal move along the heading at the span's first frame below -`BACK_M`
(real walks and runs never do it). The browser tests read the file this writes
(tests/e2e/motion.e2e.mjs checks the page's downloads against it).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from umcvae.cli import command
from umcvae.skeleton import TRANSLATION_SLICE

SPAN = 4  # frames a slide back is measured over
BACK_M = 0.02  # metres against the heading over SPAN frames that count as a slide back
LURCH_FACTOR = 1.5  # a clip's largest step may be this many times the real 99th percentile
FLOOR_M = 0.025  # ... or this many metres, where that is more


def steps(poses: np.ndarray) -> np.ndarray:
    """[N, T, 147] -> [N, T - 1]: the root's horizontal move from each frame to the next (metres)."""
    xz = np.asarray(poses)[..., [TRANSLATION_SLICE.start, TRANSLATION_SLICE.start + 2]]
    return np.linalg.norm(np.diff(xz, axis=-2), axis=-1)


def heading_moves(poses: np.ndarray, span: int = SPAN) -> np.ndarray:
    """[N, T, 147] -> [N, T - span]: the root's horizontal move over `span` frames along the body's
    heading (the image of +Z under the root rotation, flattened) at the first frame."""
    p = np.asarray(poses, dtype=np.float64)
    a, b = p[..., 0:3], p[..., 3:6]
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b - (a * b).sum(-1, keepdims=True) * a
    forward = np.cross(a, b / np.linalg.norm(b, axis=-1, keepdims=True))[..., [0, 2]]
    forward /= np.maximum(np.linalg.norm(forward, axis=-1, keepdims=True), 1e-9)
    xz = p[..., [TRANSLATION_SLICE.start, TRANSLATION_SLICE.start + 2]]
    move = xz[..., span:, :] - xz[..., :-span, :]
    return (move * forward[..., :-span, :]).sum(-1)


def real_root_steps(dataset: str) -> dict:
    """Per action of the dataset (every clip): the one-frame steps' median and 99th percentile and
    the least move along the heading over SPAN frames (cm)."""
    from umcvae.evaluate.data import load_real
    real, names = load_real(dataset)
    out = {}
    for a, name in enumerate(names):
        clips = np.flatnonzero(real.action == a)
        s = np.concatenate([steps(real.frames[real.clip_start[c]:real.clip_start[c] + real.clip_length[c]]) for c in clips])
        back = min(float(heading_moves(real.frames[real.clip_start[c]:real.clip_start[c] + real.clip_length[c]]).min())
                   for c in clips if real.clip_length[c] > SPAN)
        out[name] = {"clips": int(len(clips)), "step_median_cm": round(float(np.median(s)) * 100, 2),
                     "step_p99_cm": round(float(np.percentile(s, 99)) * 100, 2), "least_heading_move_cm": round(back * 100, 2)}
    return out


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--dataset", default="data/bandai10.npz")
    p.add_argument("--out", default="tests/fixtures/real_root_steps.json")
    args = p.parse_args(argv)
    result = {"dataset": os.path.basename(args.dataset), "span_frames": SPAN, "slide_back_cm": BACK_M * 100,
              "lurch_factor": LURCH_FACTOR, "lurch_floor_cm": FLOOR_M * 100, "actions": real_root_steps(args.dataset)}
    from umcvae.io_utils import atomic_write_json
    atomic_write_json(args.out, result)
    print(json.dumps(result["actions"], indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
