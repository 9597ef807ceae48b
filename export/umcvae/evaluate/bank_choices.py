"""`python -m umcvae.evaluate.bank_choices [CHECKPOINT] [--reps 3]`: which FiLM bank to ship.

The same checkpoint is evaluated (one row of the metrics protocol, fewer repetitions) with banks
built four ways from the same FiLM parameters of every training window (stride 16):
  window-fps       at most 28 windows per (action, style), farthest-point sampled (shipped before)
  window-kmeans    at most 28 windows per (action, style), k-means medoids
  window-all       every window
  sequence         one entry per training clip, the mean of its windows (paper 3.1; shipped now)
Prints one JSON line per bank.
"""
from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np
import torch

from umcvae.bank import cut_windows, film_parameters, keep_per_group, sequence_means
from umcvae.cli import command
from umcvae.cores import usable_cores
from umcvae.evaluate.data import load_real
from umcvae.evaluate.generators import TorchGenerator
from umcvae.evaluate.protocol import evaluate_row
from umcvae.evaluate.recognizer import load_recognizer
from umcvae.train_utils.config import repo_path
from umcvae.train_utils.data import load_clips

CHOICES = ("window-fps", "window-kmeans", "window-all", "sequence")


def bank_rows(choice: str, film: np.ndarray, action: np.ndarray, style: np.ndarray, clip_idx: np.ndarray,
              per_group: int = 28) -> tuple[np.ndarray, np.ndarray]:
    """Window FiLM rows [W, 2D] with their labels -> (bank film [N, 2D], bank action [N])."""
    if choice == "window-all":
        return film, action
    if choice == "sequence":
        means, _ = sequence_means(film, clip_idx)
        _, first = np.unique(clip_idx, return_index=True)  # the clips in sequence_means' order
        return means, action[first]
    keep = keep_per_group(film, action, style, per_group, choice.split("-")[1])
    return film[keep], action[keep]


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoint", nargs="?", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--reps", type=int, default=3)
    p.add_argument("--choices", nargs="*", default=list(CHOICES), choices=CHOICES)
    args = p.parse_args(argv)
    torch.set_num_threads(usable_cores())
    from umcvae.motion_joints import JointsFromPoses
    gen = TorchGenerator(args.checkpoint, bank_later=True)
    clips = load_clips(repo_path(gen.ckpt["config"]["train"]["dataset"]), "train")
    clip_idx, starts = cut_windows(clips, gen.model.cfg.window_frames, 16)
    film = film_parameters(gen.model, clips, clip_idx, starts)
    real, _ = load_real(args.data)
    recognizer, _ = load_recognizer(args.recognizer)
    joints_fn = JointsFromPoses(args.body)
    for choice in args.choices:
        gen.film, gen.bank_action = bank_rows(choice, film, clips.action[clip_idx], clips.style[clip_idx], clip_idx)
        t = time.time()
        row = evaluate_row(gen, real, recognizer, joints_fn, args.reps, gen.model.cfg.window_frames)
        print(json.dumps({"checkpoint": os.path.basename(args.checkpoint), "bank": choice, "entries": len(gen.film),
                          "seconds": round(time.time() - t, 1),
                          **{k: round(v["mean"], 4) for k, v in row.items()}}), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
