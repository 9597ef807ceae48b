"""The FiLM bank (paper 3.1): FiLM parameters precomputed offline from the training sequences.

    python -m umcvae.bank --checkpoint export/checkpoints/umcvae_bandai10.pt --out runs/bandai10/film_bank.npz

The action-aware encoder reads labelled training windows (label + motion, cut and canonicalised
as in training, every `--stride` frames of every train clip) and the FiLM generator turns each
into (gamma, beta). An entry is one window (`--entry window`) or one training sequence
(`--entry sequence`, paper 3.1: the mean (gamma, beta) of the clip's windows; the FiLM generator
pools over time, so this is the clip's pooled code). Per (action, style) at most `--per-group`
entries are kept (0: all), chosen by farthest-point sampling on (gamma, beta) from the group's
medoid (`--select fps`: the group's spread) or as k-means medoids (`--select kmeans`: its modes).
At generation a bank entry of the requested action is drawn at random (paper 3.1) or several are
blended (paper 4.4).

npz keys: film [N, 2*D] float32 (gamma then beta), action [N] int64, style [N] int64,
clip [N] str, window_start [N] int64 (-1: a sequence entry, the whole clip), action_names [A] str, style_names [S] str.
For the "w/o FiLM" ablation the bank holds one row per action: gamma = 1, beta = b_action.
"""
from __future__ import annotations

import argparse
import io
import json
import os
import sys
import zipfile

import numpy as np
import torch

from umcvae.cli import command
from umcvae.cores import usable_cores
from umcvae.errors import InputError, first_line
from umcvae.io_utils import atomic_write_bytes
from umcvae.model import UMCVAE, model_from_checkpoint
from umcvae.train_utils.config import repo_path
from umcvae.train_utils.data import load_clips
from umcvae.train_utils.windows import Clips, canonicalize

BANK_KEYS = ("film", "action", "style", "clip", "window_start", "action_names", "style_names")


def window_starts(length: int, frames: int, stride: int) -> np.ndarray:
    """Start frames of the windows cut from a clip: every `stride` frames, the last one flush
    with the clip's end; one window at 0 for clips shorter than `frames`."""
    last = max(0, length - frames)
    starts = np.arange(0, last + 1, stride)
    if starts[-1] != last:
        starts = np.append(starts, last)
    return starts.astype(np.int64)


def cut_windows(clips: Clips, frames: int, stride: int) -> tuple[np.ndarray, np.ndarray]:
    """-> (clip index [W], window start [W]) over all clips."""
    idx, start = [], []
    for c in range(len(clips)):
        s = window_starts(int(clips.length[c]), frames, stride)
        idx.append(np.full(len(s), c))
        start.append(s)
    return np.concatenate(idx).astype(np.int64), np.concatenate(start)


def window_batches(clips: Clips, clip_idx: np.ndarray, starts: np.ndarray, frames: int, batch: int = 256):
    """The windows (clip, start) in batches of canonical motion [b, frames, 147] and their actions [b];
    a window past its clip's end repeats the last frame."""
    for i in range(0, len(clip_idx), batch):
        ci, st = clip_idx[i:i + batch], starts[i:i + batch]
        t = np.minimum(st[:, None] + np.arange(frames)[None, :], clips.length[ci][:, None] - 1)
        yield canonicalize(clips.frames[torch.from_numpy(clips.start[ci][:, None] + t)]), torch.from_numpy(clips.action[ci])


@torch.no_grad()
def film_parameters(model: UMCVAE, clips: Clips, clip_idx: np.ndarray, starts: np.ndarray,
                    batch: int = 256) -> np.ndarray:
    """AAWE + FiLM generator on each window -> [W, 2*D] float32 (gamma then beta)."""
    out = []
    for motion, action in window_batches(clips, clip_idx, starts, model.cfg.window_frames, batch):
        gamma, beta = model.modulation(motion, action)
        out.append(torch.cat((gamma, beta), dim=1).numpy())
    return np.concatenate(out).astype(np.float32)


def farthest_point_order(x: np.ndarray, count: int) -> np.ndarray:
    """Indices of `count` rows of x [n, d]: the medoid first, then each next row the farthest
    from those chosen (deterministic)."""
    x = x.astype(np.float64)
    count = min(count, len(x))
    first = int(np.argmin(np.linalg.norm(x - x.mean(0), axis=1)))
    chosen = [first]
    dist = np.linalg.norm(x - x[first], axis=1)
    for _ in range(count - 1):
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.linalg.norm(x - x[nxt], axis=1))
    return np.asarray(chosen, dtype=np.int64)


def kmeans_medoids(x: np.ndarray, count: int, iterations: int = 25) -> np.ndarray:
    """Indices of `count` rows of x [n, d]: for each cluster of a k-means (started from the
    farthest-point rows, deterministic), the row nearest its centre. Typical members of the
    group's modes, where farthest-point sampling picks its extremes first."""
    x = x.astype(np.float64)
    count = min(count, len(x))
    centres = x[farthest_point_order(x, count)]
    for _ in range(iterations):
        assign = np.argmin(((x[:, None, :] - centres[None]) ** 2).sum(-1), axis=1)
        moved = np.array([x[assign == k].mean(0) if np.any(assign == k) else centres[k] for k in range(count)])
        if np.allclose(moved, centres):
            break
        centres = moved
    d = ((x[:, None, :] - centres[None]) ** 2).sum(-1)  # [n, k]
    chosen = []
    for k in np.argsort(d.min(0)):  # each centre's nearest row, no row twice
        order = np.argsort(d[:, k])
        chosen.append(next(int(i) for i in order if int(i) not in chosen))
    return np.asarray(chosen, dtype=np.int64)


SELECTIONS = {"fps": farthest_point_order, "kmeans": kmeans_medoids}
ENTRIES = ("window", "sequence")


def sequence_means(film: np.ndarray, clip_idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Window rows -> one row per clip (in clip order): the mean of its windows' (gamma, beta).
    -> (film [C, 2D], clip index [C])."""
    clips_in = np.unique(clip_idx)
    sums = np.zeros((len(clips_in), film.shape[1]), dtype=np.float64)
    row = np.searchsorted(clips_in, clip_idx)
    np.add.at(sums, row, film.astype(np.float64))
    return (sums / np.bincount(row)[:, None]).astype(np.float32), clips_in


def keep_per_group(film: np.ndarray, actions: np.ndarray, styles: np.ndarray, per_group: int,
                   select: str = "fps") -> np.ndarray:
    """Row indices kept: per (action, style), in sorted order, all rows when there are at most
    per_group (or per_group == 0), else per_group of them chosen by SELECTIONS[select]."""
    keep = []
    for a in np.unique(actions):
        for s in np.unique(styles):
            members = np.flatnonzero((actions == a) & (styles == s))
            if len(members):
                keep.append(members if per_group == 0 or len(members) <= per_group
                            else members[SELECTIONS[select](film[members], per_group)])
    return np.concatenate(keep)


def build_bank(model: UMCVAE, clips: Clips, per_group: int = 48, stride: int = 16, select: str = "fps",
               entry: str = "window") -> dict:
    if not model.cfg.uses_aawe:  # "w/o FiLM": the modulation does not depend on motion
        a = torch.arange(model.cfg.num_actions)
        gamma, beta = model.modulation(None, a)
        film = torch.cat((gamma, beta), 1).detach().numpy().astype(np.float32)
        n = len(a)
        return {"film": film, "action": a.numpy().astype(np.int64), "style": np.full(n, -1, np.int64),
                "clip": np.asarray([""] * n), "window_start": np.zeros(n, np.int64),
                "action_names": np.asarray(clips.action_names), "style_names": np.asarray(clips.style_names)}
    if entry not in ENTRIES:
        raise ValueError(f"entry must be one of {ENTRIES}, got {entry!r}")
    clip_idx, starts = cut_windows(clips, model.cfg.window_frames, stride)
    film = film_parameters(model, clips, clip_idx, starts)
    if entry == "sequence":
        film, clip_idx = sequence_means(film, clip_idx)
        starts = np.full(len(clip_idx), -1, np.int64)
    actions, styles = clips.action[clip_idx], clips.style[clip_idx]
    keep = keep_per_group(film, actions, styles, per_group, select)
    return {"film": film[keep], "action": actions[keep].astype(np.int64), "style": styles[keep].astype(np.int64),
            "clip": clips.name[clip_idx[keep]].astype(str), "window_start": starts[keep].astype(np.int64),
            "action_names": np.asarray(clips.action_names), "style_names": np.asarray(clips.style_names)}


def save_bank(bank: dict, path: str) -> None:
    buf = io.BytesIO()
    np.savez_compressed(buf, **{k: bank[k] for k in BANK_KEYS})
    atomic_write_bytes(path, buf.getvalue())


def load_bank(path: str) -> dict:
    try:
        with np.load(path, allow_pickle=False) as f:
            bank = {k: f[k] for k in f.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:
        raise InputError(path, f"cannot be read as a FiLM bank .npz file ({first_line(e)}); rebuild it "
                         f"with `python -m umcvae.bank`") from None
    missing = [k for k in BANK_KEYS if k not in bank]
    if missing:
        raise ValueError(f"{path}: FiLM bank lacks {missing}; rebuild it with `python -m umcvae.bank`")
    return bank


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--out", default="runs/bandai10/film_bank.npz")
    p.add_argument("--dataset", help="dataset file (default: the checkpoint's training set)")
    p.add_argument("--per-group", type=int, default=48, help="max entries per (action, style); 0: all")
    p.add_argument("--entry", choices=ENTRIES, default="window",
                   help="what an entry is: one window, or one training sequence (its windows' mean, paper 3.1)")
    p.add_argument("--stride", type=int, default=16, help="frames between windows of a clip")
    p.add_argument("--select", choices=sorted(SELECTIONS), default="fps",
                   help="which entries of a group: fps (farthest-point: its spread) or kmeans (medoids of its modes)")
    p.add_argument("--copy-to", help="also write the bank here (e.g. export/checkpoints/film_bank_bandai10.npz)")
    args = p.parse_args(argv)
    if args.per_group < 0 or args.stride < 1:
        p.error("--per-group must be >= 0 (0: all) and --stride >= 1")
    if not os.path.exists(args.checkpoint):
        print(f"error: {args.checkpoint}: no such file, expected a UM-CVAE checkpoint (train with `python -m umcvae.train`)", file=sys.stderr)
        return 2
    torch.set_num_threads(usable_cores())
    model, ckpt = model_from_checkpoint(args.checkpoint)
    dataset = args.dataset or ckpt["config"]["train"]["dataset"]
    clips = load_clips(repo_path(dataset), "train")
    if len(clips.action_names) != model.cfg.num_actions:
        print(f"error: {dataset}: has {len(clips.action_names)} actions, expected the model's {model.cfg.num_actions}", file=sys.stderr)
        return 2
    bank = build_bank(model, clips, args.per_group, args.stride, args.select, args.entry)
    for path in filter(None, (args.out, args.copy_to)):
        save_bank(bank, path)
    counts = np.bincount(bank["action"], minlength=model.cfg.num_actions)
    print(json.dumps({"entries": int(len(bank["film"])), "dim": int(bank["film"].shape[1]),
                      "per_action": dict(zip(map(str, bank["action_names"]), counts.tolist())),
                      "float16_bytes": int(bank["film"].size * 2), "out": args.out}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
