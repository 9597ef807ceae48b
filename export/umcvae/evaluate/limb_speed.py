"""`python -m umcvae.evaluate.limb_speed [CHECKPOINT]`: how fast the decoded hands and feet move.

A wave differs from a raised hand by its oscillation, a walk from a glide by its steps, so the speed
of the wrists and ankles relative to the pelvis says whether the decoder produces them. For one
real training window per clip (as `umcvae.evaluate.compliance`: canonical start, the same seed) the
mean speed of each limb pair, in cm per frame at 20 fps, of the real window and of its decodings
with FiLM(x) and z = mu(x) (recon) or z ~ N(0, I) (prior). Prints one JSON line per action, then a
markdown table.
"""
from __future__ import annotations

import argparse
import json

import numpy as np
import torch

from umcvae.cli import command
from umcvae.cores import usable_cores
from umcvae.evaluate.compliance import decoded_training_windows
from umcvae.evaluate.data import load_real
from umcvae.evaluate.dynamics import LIMBS, limb_speed

PATHS = ("real", "recon", "prior")


def limb_speeds(checkpoint: str, real, joints_fn, names, length: int = 64, seed: int = 0) -> list[dict]:
    """-> [{action, windows, wrists: {real, recon, prior}, ankles: {...}}] (cm per frame, means over
    the action's windows)."""
    d = decoded_training_windows(checkpoint, real, length, seed)  # the windows compliance scores
    actions, motions = d["actions"], d["motions"]
    joints = {"real": joints_fn(d["windows"].numpy()), "recon": joints_fn(motions["recon"]),
              "prior": joints_fn(motions["prior"])}
    speed = {(limb, p): limb_speed(joints[p], js) for limb, js in LIMBS.items() for p in PATHS}
    rows = []
    for a in np.unique(actions):
        m = actions == a
        rows.append({"action": str(names[a]), "windows": int(m.sum()),
                     **{limb: {p: round(float(speed[(limb, p)][m].mean()), 3) for p in PATHS} for limb in LIMBS}})
    return rows


def markdown(rows: list[dict]) -> str:
    head = " | ".join(f"{limb}: {p}" for limb in LIMBS for p in PATHS)
    lines = [f"| action | {head} |", "| --- |" + " --- |" * (len(LIMBS) * len(PATHS))]
    for r in rows:
        cells = " | ".join(f"{r[limb][p]:.2f}" for limb in LIMBS for p in PATHS)
        lines.append(f"| {r['action']} | {cells} |")
    return "\n".join(lines)


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("checkpoint", nargs="?", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--length", type=int, default=64)
    args = p.parse_args(argv)
    torch.set_num_threads(usable_cores())
    from umcvae.motion_joints import JointsFromPoses
    real, names = load_real(args.data)
    rows = limb_speeds(args.checkpoint, real, JointsFromPoses(args.body), names, args.length)
    for r in rows:
        print(json.dumps(r))
    print(markdown(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
