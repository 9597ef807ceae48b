"""A small synthetic dataset in the format of docs/architecture.md, for tests and CI smoke runs.

Each action swings a different set of joints at its own frequency and walks at its own speed,
so a model can tell the classes apart; clips have random lengths (some shorter than a window).
"""
from __future__ import annotations

import numpy as np

from umcvae.body.rotation import matrix_to_rot6d_np
from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS


def _rot_x(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    m = np.zeros(angle.shape + (3, 3))
    m[..., 0, 0] = 1
    m[..., 1, 1], m[..., 1, 2], m[..., 2, 1], m[..., 2, 2] = c, -s, s, c
    return m


def synthetic_clip(action: int, length: int, rng: np.random.Generator) -> np.ndarray:
    """[length, 147] float32."""
    t = np.arange(length) / 20.0
    mats = np.broadcast_to(np.eye(3), (length, NUM_JOINTS, 3, 3)).copy()
    joints = [(action * 3 + k) % (NUM_JOINTS - 1) + 1 for k in range(3)]
    freq = 0.5 + 0.4 * action
    phase = rng.uniform(0, 2 * np.pi)
    for k, j in enumerate(joints):
        mats[:, j] = _rot_x(0.6 * np.sin(2 * np.pi * freq * t + phase + k))
    frame = np.zeros((length, POSE_CHANNELS), dtype=np.float32)
    frame[:, : 6 * NUM_JOINTS] = matrix_to_rot6d_np(mats).reshape(length, -1)
    frame[:, -1] = 0.2 * action * t  # forward (+Z) speed per action
    frame[:, -2] = 0.02 * np.sin(2 * np.pi * freq * t)
    return frame


def make_synthetic_dataset(path: str, num_actions: int = 3, clips_per_action: int = 12,
                           seed: int = 0, min_length: int = 40, max_length: int = 120) -> dict:
    """Write an npz with the keys of docs/architecture.md; returns the arrays."""
    rng = np.random.default_rng(seed)
    frames, start, length, action, style, names, split = [], [], [], [], [], [], []
    pos = 0
    for a in range(num_actions):
        for c in range(clips_per_action):
            n = int(rng.integers(min_length, max_length + 1))
            frames.append(synthetic_clip(a, n, rng))
            start.append(pos)
            length.append(n)
            pos += n
            action.append(a)
            style.append(c % 2)
            names.append(f"synthetic_a{a}_{c:03d}.bvh")
            split.append(1 if c % 5 == 4 else 0)
    data = {
        "frames": np.concatenate(frames).astype(np.float32),
        "clip_start": np.asarray(start, dtype=np.int64), "clip_length": np.asarray(length, dtype=np.int64),
        "action": np.asarray(action, dtype=np.int64), "style": np.asarray(style, dtype=np.int64),
        "action_names": np.asarray([f"action{a}" for a in range(num_actions)]),
        "style_names": np.asarray(["normal", "active"]), "clip_name": np.asarray(names),
        "split": np.asarray(split, dtype=np.int8), "fps": np.asarray(20),
        "translation_scale": np.asarray(1.0), "mirror_action": np.arange(num_actions, dtype=np.int64),
    }
    np.savez_compressed(path, **data)
    return data
