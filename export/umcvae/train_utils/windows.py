"""Training windows: random crops of clips, padded, optionally mirrored, canonicalised.

Paper: fixed 64-frame crops. A clip shorter than the window is padded with its last frame; the
padding is marked False in the batch's `valid` mask (the losses ignore it).

A batch is a pure function of (seed, epoch, rank, batch index), so a resumed run draws exactly
the batches it would have drawn (the sampler position is just (epoch, batch index)).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch.utils.data import DistributedSampler

from umcvae.body.rotation import matrix_to_rot6d, rot6d_to_matrix
from umcvae.skeleton import TRANSLATION_SLICE


@dataclass
class Clips:
    """The clips training reads: frames [F, 147] float32 and per-clip start, length, labels."""

    frames: torch.Tensor
    start: np.ndarray
    length: np.ndarray
    action: np.ndarray
    style: np.ndarray
    name: np.ndarray
    action_names: list
    style_names: list
    mirror_action: np.ndarray | None = None
    mirrored_frames: torch.Tensor | None = None  # same layout as frames, left/right mirrored

    def __len__(self) -> int:
        return len(self.start)


def canonicalize(windows: torch.Tensor) -> torch.Tensor:
    """[B, T, 147] -> same, re-based so each window starts like a clip does (docs/architecture.md):
    root X/Z at 0 and heading towards +Z in the first frame. Y (height) is left alone.

    Windows cut from the middle of a clip otherwise start anywhere on the floor facing anywhere,
    which the decoder (z ~ N(0, I), no position input) could only learn as noise.
    """
    b, t, _ = windows.shape
    root = rot6d_to_matrix(windows[..., 0:6])  # [B, T, 3, 3] root rotation in world axes
    forward = root[:, 0, :, 2]  # image of +Z at the first frame
    yaw = torch.atan2(forward[:, 0], forward[:, 2])
    c, s = torch.cos(-yaw), torch.sin(-yaw)
    ry = torch.zeros(b, 3, 3, dtype=windows.dtype)
    ry[:, 0, 0], ry[:, 0, 2], ry[:, 1, 1], ry[:, 2, 0], ry[:, 2, 2] = c, s, 1.0, -s, c
    root = ry[:, None] @ root
    trans = windows[..., TRANSLATION_SLICE].clone()
    trans[..., [0, 2]] -= trans[:, :1, [0, 2]]
    trans = (ry[:, None] @ trans.unsqueeze(-1)).squeeze(-1)
    out = windows.clone()
    out[..., 0:6] = matrix_to_rot6d(root)
    out[..., TRANSLATION_SLICE] = trans
    return out


class WindowBatches:
    """Batches of random windows from a set of clips, per epoch a DistributedSampler permutation.

    batch(epoch, index) -> (motion [B, W, 147], action [B], clip [B], valid [B, W] bool); deterministic.
    W = window_frames + continuation_frames: the window, then the frames of its clip that follow it
    (padding past the clip's end), the window's start drawn as without them.
    repeats [A] (per action, default 1): each clip of action a is in the permutation repeats[a] times.
    overhang (train.window_overhang): a window may start up to this many frames before its clip's
    first frame and end up to as many after its last (the frames outside the clip are padding,
    valid False), so that a clip's first and last frames fall anywhere in the first and last
    overhang + 1 frames of the window, not at its first and last frame far more often than elsewhere;
    a window keeps window_frames - overhang frames of a clip as long as that, at least one of a shorter.
    """

    def __init__(self, clips: Clips, window_frames: int, batch_size: int, seed: int,
                 mirror: bool = False, canonical: bool = True, num_replicas: int = 1, rank: int = 0,
                 fixed_windows: int = 0, repeats: np.ndarray | None = None, continuation_frames: int = 0,
                 overhang: int = 0):
        self.clips, self.window_frames, self.batch_size = clips, window_frames, batch_size
        self.continuation_frames = continuation_frames  # frames of the clip after each window, appended
        if not 0 <= overhang < window_frames:
            raise ValueError(f"a window's overhang must be 0..{window_frames - 1} frames (a window keeps a frame of its clip), got {overhang}")
        self.overhang = overhang
        self.seed, self.rank, self.canonical = seed, rank, canonical
        self.mirror = mirror and clips.mirrored_frames is not None
        per_clip = np.ones(len(clips), np.int64) if repeats is None else np.asarray(repeats, np.int64)[clips.action]
        self.pool = np.repeat(np.arange(len(clips)), per_clip)  # permutation position -> clip
        self.sampler = DistributedSampler(range(len(self.pool)), num_replicas=num_replicas, rank=rank,
                                          shuffle=True, seed=seed, drop_last=True)
        self.fixed = None
        self._order_epoch, self._order = None, None
        if fixed_windows:  # overfitting tests: the same few windows every step
            rng = np.random.default_rng((seed, 999))
            idx = rng.choice(len(clips), size=fixed_windows, replace=len(clips) < fixed_windows)
            self.fixed = self._windows(idx, rng)
        if len(self.sampler) < batch_size and self.fixed is None:
            raise ValueError(f"{len(self.sampler)} clips per process, fewer than batch_size={batch_size}")

    @property
    def batches_per_epoch(self) -> int:
        return 1 if self.fixed is not None else len(self.sampler) // self.batch_size

    def _windows(self, idx: np.ndarray, rng: np.random.Generator):
        c = self.clips
        length = c.length[idx]
        frames = self.window_frames
        # a window starts where it fits in the clip (at 0 in shorter clips), or up to `overhang`
        # frames before its first frame and after its last, keeping at least one of its frames
        h = self.overhang
        last = np.minimum(np.maximum(length - frames, 0) + h, length - 1)  # the latest start
        offset = (rng.random(len(idx)) * (last + h + 1)).astype(np.int64) - h
        t = offset[:, None] + np.arange(frames + self.continuation_frames)[None, :]
        valid = torch.from_numpy((t >= 0) & (t < length[:, None]))
        t = np.clip(t, 0, length[:, None] - 1)  # outside the clip: its first or last frame, as padding
        rows = torch.from_numpy(c.start[idx][:, None] + t)
        action = c.action[idx].copy()
        motion = c.frames[rows]
        if self.mirror:
            flip = rng.random(len(idx)) < 0.5
            if flip.any():
                motion[torch.from_numpy(flip)] = c.mirrored_frames[rows[torch.from_numpy(flip)]]
                action[flip] = c.mirror_action[action[flip]]
        if self.canonical:
            motion = canonicalize(motion)
        return motion, torch.from_numpy(action).long(), torch.from_numpy(idx), valid

    def batch(self, epoch: int, index: int):
        if self.fixed is not None:
            return self.fixed
        if self._order_epoch != epoch:
            self.sampler.set_epoch(epoch)
            self._order_epoch, self._order = epoch, list(iter(self.sampler))
        idx = self.pool[np.asarray(self._order[index * self.batch_size:(index + 1) * self.batch_size], dtype=np.int64)]
        rng = np.random.default_rng((self.seed, epoch, self.rank, index))
        return self._windows(idx, rng)
