"""`python -m umcvae.evaluate.hand_speed [CHECKPOINT]`: how fast the decoded hands move, per action.

A wave differs from a raised hand by its oscillation, so the speed of the wrists says whether the
decoder produces one. For one real training window per clip (as `umcvae.evaluate.compliance`:
canonical start, the same seed) the wrists' mean speed relative to the pelvis, in cm per frame at
20 fps, of the real window and of its decodings with FiLM(x) and z = mu(x) (recon) or z ~ N(0, I)
(prior). Prints one JSON line per action, then a markdown table.
"""
from __future__ import annotations

import argparse
import json
import os

import numpy as np
import torch

from umcvae.evaluate.compliance import decode_paths, swap_partners
from umcvae.evaluate.data import load_real
from umcvae.evaluate.windows import real_windows
from umcvae.model import model_from_checkpoint
from umcvae.skeleton import SMPL_JOINTS
from umcvae.train_utils.windows import canonicalize

WRISTS = (SMPL_JOINTS.index("left_wrist"), SMPL_JOINTS.index("right_wrist"))


def wrist_speed(joints: np.ndarray) -> np.ndarray:
    """joints [N, T, 24, 3] in m -> [N]: mean |frame-to-frame step| of both wrists relative to the
    pelvis (joint 0), in cm per frame."""
    if joints.ndim != 4 or joints.shape[2] != len(SMPL_JOINTS) or joints.shape[1] < 2:
        raise ValueError(f"expected joints [N, T >= 2, {len(SMPL_JOINTS)}, 3], got {joints.shape}")
    rel = joints[:, :, list(WRISTS)] - joints[:, :, :1]
    return np.linalg.norm(np.diff(rel, axis=1), axis=-1).mean((1, 2)) * 100


def hand_speeds(checkpoint: str, real, joints_fn, names, length: int = 64, seed: int = 0) -> list[dict]:
    """-> [{action, windows, real, recon, prior}] (cm per frame, means over the action's windows)."""
    model, _ = model_from_checkpoint(checkpoint)
    rng = np.random.default_rng(seed)
    clips = real.train
    windows = canonicalize(torch.from_numpy(real_windows(real.frames, real.clip_start, real.clip_length,
                                                         clips, length, rng)))
    actions = real.action[clips]
    partner = swap_partners(actions, rng)  # drawn as in compliance, so the windows and z draws match
    motions = decode_paths(model, windows, torch.from_numpy(actions), torch.from_numpy(partner),
                           torch.Generator().manual_seed(seed))
    speed = {"real": wrist_speed(joints_fn(windows.numpy()))}
    for path in ("recon", "prior"):
        speed[path] = wrist_speed(joints_fn(motions[path]))
    rows = []
    for a in np.unique(actions):
        m = actions == a
        rows.append({"action": str(names[a]), "windows": int(m.sum()),
                     **{k: round(float(v[m].mean()), 3) for k, v in speed.items()}})
    return rows


def markdown(rows: list[dict]) -> str:
    lines = ["| action | real | recon | prior | prior / real |", "| --- | --- | --- | --- | --- |"]
    lines += [f"| {r['action']} | {r['real']:.2f} | {r['recon']:.2f} | {r['prior']:.2f} | {r['prior'] / r['real']:.2f} |"
              for r in rows]
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoint", nargs="?", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--length", type=int, default=64)
    args = p.parse_args(argv)
    torch.set_num_threads(os.cpu_count() or 1)
    from umcvae.motion_joints import JointsFromPoses
    real, names = load_real(args.data)
    rows = hand_speeds(args.checkpoint, real, JointsFromPoses(args.body), names, args.length)
    for r in rows:
        print(json.dumps(r))
    print(markdown(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
