"""Where the codes lie against the prior: the aggregate posterior of training windows vs N(0, I).

    python -m umcvae.evaluate.posterior CHECKPOINT... [--data data/bandai10.npz] [--stride 16]

Generation draws z from N(0, I); training encodes each window to N(mu, sigma^2). Per checkpoint this
encodes every training window (one every `stride` frames) and reports the KL per window, the mean
square of mu per dimension (the prior's is 0: it grows when the codes' centre moves away from 0),
and the codes' spread per dimension, var(mu) + E[sigma^2] (the prior's is 1). docs/experiments.md
("Any length") reads it beside the clip row's FID_tr.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np
import torch

from umcvae.bank import cut_windows, window_batches
from umcvae.cli import command
from umcvae.model import UMCVAE, model_from_checkpoint
from umcvae.train_utils.data import load_clips
from umcvae.train_utils.windows import Clips


@torch.no_grad()
def posterior_spread(model: UMCVAE, clips: Clips, stride: int = 16, batch: int = 256) -> dict:
    frames = model.cfg.window_frames
    clip_idx, starts = cut_windows(clips, frames, stride)
    mus, variances = [], []
    for motion, action in window_batches(clips, clip_idx, starts, frames, batch):
        mu, logvar = model.encode(motion, action)
        mus.append(mu.double().numpy())
        variances.append(logvar.double().exp().numpy())
    mu, var = np.concatenate(mus), np.concatenate(variances)
    spread = mu.var(0) + var.mean(0)
    kl = 0.5 * (mu ** 2 + var - np.log(var) - 1).sum(1)
    return {"windows": int(len(mu)), "kl_per_window": round(float(kl.mean()), 1),
            "mu_mean_square": round(float(np.mean(mu ** 2)), 3),
            "spread_median": round(float(np.median(spread)), 3),
            "spread_p10_p90": [round(float(np.percentile(spread, q)), 3) for q in (10, 90)]}


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoints", nargs="+")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--stride", type=int, default=16)
    args = p.parse_args(argv)
    torch.set_num_threads(1)
    clips = load_clips(args.data, "train")
    for path in args.checkpoints:
        model, _ = model_from_checkpoint(path)
        print(json.dumps({"checkpoint": path, **posterior_spread(model.eval(), clips, args.stride)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
