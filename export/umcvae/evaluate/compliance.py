"""`python -m umcvae.evaluate.compliance CHECKPOINT`: where does the decoder take the action from?

Label compliance of a trained model, decomposed. For one real training window per clip (encoded
as in training: canonical start), the recognizer classifies the decoder's output for

    recon       z = mu(x), FiLM(x)                  the autoencoder path (training)
    prior       z ~ N(0, I), FiLM(x)                the inference path (paper 3.1, a bank entry = FiLM(x))
    zero        z = 0, FiLM(x)                      FiLM alone
    swap        z = mu(y), FiLM(x), y of another action

and reports the accuracy against x's action (and, for swap, against y's). A decoder that reads
the action from FiLM scores high on prior, zero and swap-vs-x; one that reads it from z scores
high on recon and swap-vs-y only (measured on an early checkpoint: 93% recon, ~51% prior).
"""
from __future__ import annotations

import argparse
import json
import os

import numpy as np
import torch

from umcvae.cli import command
from umcvae.cores import usable_cores
from umcvae.evaluate.data import load_real
from umcvae.evaluate.protocol import features_of
from umcvae.evaluate.recognizer import load_recognizer
from umcvae.evaluate.windows import real_windows
from umcvae.model import length_tensor, model_from_checkpoint
from umcvae.train_utils.windows import canonicalize


def swap_partners(actions: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """For each index i, an index j with actions[j] != actions[i] (uniform over those)."""
    out = np.empty(len(actions), dtype=np.int64)
    for i, a in enumerate(actions):
        others = np.flatnonzero(actions != a)
        if len(others) == 0:
            raise ValueError("the swap test needs at least two actions")
        out[i] = rng.choice(others)
    return out


@torch.no_grad()
def decode_paths(model, windows: torch.Tensor, actions: torch.Tensor, partner: torch.Tensor,
                 generator: torch.Generator, batch: int = 128) -> dict:
    """windows [N, T, 147] -> {path: motions [N, T, 147]} for recon, prior, zero and swap."""
    out = {k: [] for k in ("recon", "prior", "zero", "swap")}
    t = length_tensor(windows.shape[1])
    mu_all = torch.cat([model.encode(windows[i:i + batch], actions[i:i + batch])[0]
                        for i in range(0, len(windows), batch)])
    for i in range(0, len(windows), batch):
        x, a = windows[i:i + batch], actions[i:i + batch]
        gamma, beta = model.modulation(x, a)
        mu = mu_all[i:i + batch]
        z = {"recon": mu, "prior": torch.randn(mu.shape, generator=generator), "zero": torch.zeros_like(mu),
             "swap": mu_all[partner[i:i + batch]]}
        for k, zk in z.items():
            out[k].append(model.decoder(zk, gamma, beta, t))
    return {k: torch.cat(v).numpy() for k, v in out.items()}


def decoded_training_windows(checkpoint: str, real, length: int = 64, seed: int = 0) -> dict:
    """One canonical real training window per clip and its four decodings (decode_paths), the same
    windows and draws for every caller with the same seed.
    -> {ckpt, windows [N, T, 147] tensor, actions [N], partner [N], motions {path: [N, T, 147]}}."""
    model, ckpt = model_from_checkpoint(checkpoint)
    rng = np.random.default_rng(seed)
    windows = canonicalize(torch.from_numpy(real_windows(real.frames, real.clip_start, real.clip_length,
                                                         real.train, length, rng)))
    actions = real.action[real.train]
    partner = swap_partners(actions, rng)
    motions = decode_paths(model, windows, torch.from_numpy(actions), torch.from_numpy(partner),
                           torch.Generator().manual_seed(seed))
    return {"ckpt": ckpt, "windows": windows, "actions": actions, "partner": partner, "motions": motions}


def compliance(checkpoint: str, real, recognizer, joints_fn, length: int = 64, seed: int = 0) -> dict:
    """The four accuracies of one checkpoint, on the data, recognizer and FK the caller has loaded."""
    d = decoded_training_windows(checkpoint, real, length, seed)
    ckpt, actions, partner, motions = d["ckpt"], d["actions"], d["partner"], d["motions"]
    result = {"checkpoint": os.path.basename(checkpoint), "steps": ckpt.get("steps"), "windows": len(actions)}
    for path, m in motions.items():
        logits, _ = features_of(m, recognizer, joints_fn)
        pred = logits.argmax(1)
        result[f"acc_{path}"] = round(float((pred == actions).mean()), 4)
        if path == "swap":
            result["acc_swap_vs_z_source"] = round(float((pred == actions[partner]).mean()), 4)
    return result


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoint", nargs="?", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--length", type=int, default=64)
    args = p.parse_args(argv)
    torch.set_num_threads(usable_cores())
    from umcvae.motion_joints import JointsFromPoses
    real, _ = load_real(args.data)
    recognizer, _ = load_recognizer(args.recognizer)
    print(json.dumps(compliance(args.checkpoint, real, recognizer, JointsFromPoses(args.body), args.length)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
