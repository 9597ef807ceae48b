"""Load a dataset file written by umcvae.data.prepare (format: docs/architecture.md)."""
from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from umcvae.skeleton import POSE_CHANNELS

SPLITS = {"train": 0, "test": 1}
KEYS = ("frames", "clip_start", "clip_length", "action", "style", "action_names", "style_names",
        "clip_name", "split", "fps", "translation_scale", "mirror_action")


class DatasetError(ValueError):
    """A dataset file is missing, unreadable or inconsistent; the message says which and how."""


@dataclass
class MotionDataset:
    """All clips of one dataset file. F frames in all, C clips, A actions, S styles.

    frames [F, 147] float32 (skeleton.py layout); clip_start, clip_length [C] int64;
    action, style [C] int64; action_names [A], style_names [S], clip_name [C] str;
    split [C] int8 (0 train, 1 test); fps; translation_scale; mirror_action [A] int64.
    """

    path: str
    frames: np.ndarray
    clip_start: np.ndarray
    clip_length: np.ndarray
    action: np.ndarray
    style: np.ndarray
    action_names: list
    style_names: list
    clip_name: list
    split: np.ndarray
    fps: float
    translation_scale: float
    mirror_action: np.ndarray

    @property
    def num_clips(self) -> int:
        return len(self.clip_start)

    @property
    def num_actions(self) -> int:
        return len(self.action_names)

    @property
    def num_styles(self) -> int:
        return len(self.style_names)

    def clips(self, split: str | int | None = None) -> np.ndarray:
        """Clip indices of 'train', 'test' (or 0 / 1), or all clips for None / 'all'."""
        if split is None or split == "all":
            return np.arange(self.num_clips)
        code = SPLITS[split] if isinstance(split, str) else int(split)
        return np.flatnonzero(self.split == code)

    def clip(self, i: int) -> np.ndarray:
        """[T_i, 147] frames of clip i (a view into `frames`)."""
        s = int(self.clip_start[i])
        return self.frames[s:s + int(self.clip_length[i])]

    def iter_clips(self, split: str | int | None = None):
        """Yield (index, frames [T, 147], action, style) for the clips of a split."""
        for i in self.clips(split):
            yield int(i), self.clip(i), int(self.action[i]), int(self.style[i])


def load_dataset(path) -> MotionDataset:
    """Read and check a dataset .npz; raises DatasetError with the path and the problem."""
    path = Path(path)
    if not path.is_file():
        raise DatasetError(f"{path}: no such dataset file; build it with "
                           f"`python -m umcvae.data.prepare` (see docs/architecture.md)")
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in KEYS if k not in z.files]
            if missing:
                raise DatasetError(f"{path}: not a umcvae dataset file, missing keys {missing}")
            a = {k: z[k] for k in KEYS}
    except DatasetError:
        raise
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as e:
        raise DatasetError(f"{path}: cannot read as a numpy .npz file ({e})") from None

    def bad(msg):
        raise DatasetError(f"{path}: {msg}")

    f = a["frames"]
    if f.ndim != 2 or f.shape[1] != POSE_CHANNELS:
        bad(f"frames must be [F, {POSE_CHANNELS}], found {list(f.shape)}")
    if not np.all(np.isfinite(f)):
        bad("frames contain NaN or inf")
    C = len(a["clip_start"])
    for k in ("clip_length", "action", "style", "clip_name", "split"):
        if a[k].shape != (C,):
            bad(f"{k} must have shape [{C}] like clip_start, found {list(a[k].shape)}")
    start, length = a["clip_start"].astype(np.int64), a["clip_length"].astype(np.int64)
    if np.any(length < 1) or np.any(start < 0) or np.any(start + length > len(f)):
        bad("clip_start/clip_length point outside frames")
    A, S = len(a["action_names"]), len(a["style_names"])
    if np.any((a["action"] < 0) | (a["action"] >= A)):
        bad(f"action indices outside 0..{A - 1}")
    if np.any((a["style"] < 0) | (a["style"] >= S)):
        bad(f"style indices outside 0..{S - 1}")
    if not np.all(np.isin(a["split"], (0, 1))):
        bad("split must hold only 0 (train) and 1 (test)")
    if a["mirror_action"].shape != (A,) or np.any((a["mirror_action"] < 0) | (a["mirror_action"] >= A)):
        bad(f"mirror_action must be [{A}] action indices")
    return MotionDataset(
        path=str(path), frames=f.astype(np.float32, copy=False), clip_start=start,
        clip_length=length, action=a["action"].astype(np.int64), style=a["style"].astype(np.int64),
        action_names=[str(x) for x in a["action_names"]],
        style_names=[str(x) for x in a["style_names"]],
        clip_name=[str(x) for x in a["clip_name"]], split=a["split"].astype(np.int8),
        fps=float(a["fps"]), translation_scale=float(a["translation_scale"]),
        mirror_action=a["mirror_action"].astype(np.int64))
