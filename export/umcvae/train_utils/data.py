"""Loading the dataset file (docs/architecture.md) and the body for the vertex loss."""
from __future__ import annotations

import os

import numpy as np
import torch

from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS
from umcvae.train_utils.windows import Clips


def _read_dataset(path: str) -> dict:
    """The dataset as a dict of arrays, read and checked by umcvae.data.dataset.load_dataset
    (its errors name the file and the problem)."""
    from umcvae.data.dataset import load_dataset
    return dict(vars(load_dataset(path)))


def _mirror(frames: torch.Tensor) -> torch.Tensor:
    """Left/right mirror of [F, 147] frames (umcvae.data.mirror; labels are swapped by the caller)."""
    from umcvae.data.mirror import mirror_frames
    return torch.as_tensor(np.asarray(mirror_frames(frames.numpy()), dtype=np.float32))


def load_clips(path: str, split: str = "train", mirror: bool = False) -> Clips:
    """Clips of one split ("train", "test" or "all") with frames as a float32 tensor."""
    d = _read_dataset(path)
    frames = np.asarray(d["frames"], dtype=np.float32)
    if frames.ndim != 2 or frames.shape[1] != POSE_CHANNELS:
        raise ValueError(f"{path}: frames must be [F, {POSE_CHANNELS}], got {frames.shape}")
    codes = {"train": (0,), "test": (1,), "all": (0, 1)}
    if split not in codes:
        raise ValueError(f"split must be one of {sorted(codes)}, got {split!r}")
    keep = np.isin(np.asarray(d["split"]), codes[split])
    start = np.asarray(d["clip_start"], dtype=np.int64)[keep]
    length = np.asarray(d["clip_length"], dtype=np.int64)[keep]
    if (length < 1).any() or (start + length > len(frames)).any():
        raise ValueError(f"{path}: clip_start/clip_length point outside frames")
    ft = torch.from_numpy(frames)
    clips = Clips(frames=ft, start=start, length=length,
                  action=np.asarray(d["action"], dtype=np.int64)[keep],
                  style=np.asarray(d["style"], dtype=np.int64)[keep],
                  name=np.asarray(d["clip_name"]).astype(str)[keep],
                  action_names=[str(a) for a in d["action_names"]],
                  style_names=[str(s) for s in d["style_names"]])
    if mirror:
        if "mirror_action" not in d:
            raise ValueError(f"{path}: mirroring needs the dataset's mirror_action table")
        clips.mirror_action = np.asarray(d["mirror_action"], dtype=np.int64)
        clips.mirrored_frames = _mirror(ft).contiguous()
    return clips


def identity_pose(n: int = 1) -> torch.Tensor:
    """[n, 147]: every joint at identity (the T-pose), no translation."""
    pose = torch.zeros(n, POSE_CHANNELS)
    pose[:, : 6 * NUM_JOINTS] = torch.tensor([1.0, 0, 0, 0, 1.0, 0]).repeat(NUM_JOINTS)
    return pose


def farthest_point_subset(points: np.ndarray, count: int, seed: int = 0) -> np.ndarray:
    """Indices of `count` points spread over the set (greedy farthest-point sampling)."""
    count = min(count, len(points))
    rng = np.random.default_rng(seed)
    chosen = [int(rng.integers(len(points)))]
    dist = np.linalg.norm(points - points[chosen[0]], axis=1)
    for _ in range(count - 1):
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.linalg.norm(points - points[nxt], axis=1))
    return np.sort(np.asarray(chosen, dtype=np.int64))


class VertexLossBody(torch.nn.Module):
    """The body issue's differentiable skinning, on a fixed vertex subset.

    Why a subset: skinning all ~13k vertices of B*T = 2,048 frames twice (output and target) per
    step costs more than the rest of the step on 2 CPU cores; a few hundred vertices spread over
    the surface by farthest-point sampling see the same limb and root errors (the loss is an
    average over vertices), at a small fraction of the cost.
    """

    def __init__(self, body: torch.nn.Module, count: int, seed: int = 0):
        super().__init__()
        self.body = body
        with torch.no_grad():
            _, rest = body(identity_pose(1))
        self.register_buffer("subset", torch.from_numpy(farthest_point_subset(rest[0].numpy(), count, seed)))

    def forward(self, pose: torch.Tensor) -> torch.Tensor:
        """pose [B, T, 147] -> vertices [B, T, V', 3] in metres."""
        b, t, c = pose.shape
        _, verts = self.body(pose.reshape(b * t, c), vertex_subset=self.subset)
        return verts.reshape(b, t, -1, 3)


def load_body(path: str) -> torch.nn.Module:
    """The body issue's BodyModel (umcvae.body) built from the asset file."""
    if not os.path.exists(path):
        raise FileNotFoundError(f"body asset {path} not found: build it with `python -m umcvae.body.build`")
    from umcvae.body import BodyModel
    return BodyModel(path)
