"""Foot lock: the root follows the planted foot (a motion step after the decoder).

The decoder's legs step, but nothing ties the root's travel to the foot on the ground, so the stance
foot slides (docs/experiments.md, "Skating feet and still hands"). This step moves the root
horizontally, frame by frame, so that a planted foot stays where it was: in each frame pair where a
foot joint is below `height` in both frames and moves slower than `speed` (horizontally, m/s), the
root's horizontal step becomes the one that keeps the slower such foot in place; otherwise the
decoder's own step is kept. Joint rotations, the root's height and heading are untouched, so the
limbs move as decoded and the change is a per-frame horizontal offset of the whole body. The page
runs the same step (web/motion/footLock.ts).
"""
from __future__ import annotations

import numpy as np

from umcvae.skeleton import SMPL_JOINTS, TRANSLATION_SLICE

FEET = (SMPL_JOINTS.index("left_foot"), SMPL_JOINTS.index("right_foot"))
FPS = 20.0
# What the export writes into the manifest and the page applies: a foot below the skating measure's
# 5 cm counts as planted while it moves slower than 2 m/s (without a limit a run's low swing foot,
# skimming forward in the flight phase, counts as planted and pulls the body back every stride;
# python -m umcvae.evaluate.root_steps measures slides back); the root's correction is averaged over
# 3 frames (exact pinning jerks the root when the lock switches feet).
FOOT_LOCK = {"joints": ["left_foot", "right_foot"], "height_m": 0.05, "max_speed_ms": 2.0, "smooth_frames": 3}
# the manifest's words for it
DETAIL = ("the root moves horizontally so that a planted foot stays put: in each frame pair where a listed joint is "
          "below height_m in both frames (and slower than max_speed_ms, null: any speed), the root's step is the one "
          "that keeps the slower such foot in place, that correction averaged over smooth_frames frames "
          "(umcvae.motion.foot_lock, web/motion/footLock.ts); the page's toggle turns it off")


def foot_lock_offsets(joints: np.ndarray, height: float = 0.05, speed: float = np.inf,
                      fps: float = FPS, smooth: int = 3, feet=FEET) -> np.ndarray:
    """joints [N, T, 24, 3] (metres, Y up) -> offsets [N, T, 2]: the X/Z shift of each frame
    (0 at frame 0) that pins the slower planted foot of each frame pair, its per-frame steps
    averaged over `smooth` frames (odd; 1: exact); `feet`: the joints tested for contact."""
    joints = np.asarray(joints, dtype=np.float64)
    if joints.ndim != 4 or joints.shape[2] != len(SMPL_JOINTS) or joints.shape[3] != 3:
        raise ValueError(f"expected joints [N, T, {len(SMPL_JOINTS)}, 3], got {joints.shape}")
    feet = joints[:, :, list(feet)]  # [N, T, feet, 3]
    step = np.diff(feet[..., [0, 2]], axis=1)  # [N, T-1, 2 feet, 2]
    low = feet[..., 1] < height
    planted = low[:, :-1] & low[:, 1:] & (np.linalg.norm(step, axis=-1) * fps < speed)  # [N, T-1, 2]
    moved = np.where(planted, np.linalg.norm(step, axis=-1), np.inf)
    pick = np.argmin(moved, axis=-1)  # the slower planted foot
    pinned = np.take_along_axis(step, pick[..., None, None], axis=2)[:, :, 0]  # [N, T-1, 2]
    correction = np.where(planted.any(-1)[..., None], -pinned, 0.0)
    if smooth > 1 and correction.shape[1] > 0:
        # a centred moving average (edges repeated): a hard switch between the feet jerks the root
        half = smooth // 2
        padded = np.concatenate([correction[:, :1].repeat(half, 1), correction, correction[:, -1:].repeat(half, 1)], 1)
        sums = np.cumsum(np.concatenate([np.zeros_like(padded[:, :1]), padded], 1), axis=1)
        correction = (sums[:, 2 * half + 1:] - sums[:, :-2 * half - 1]) / (2 * half + 1)
    offsets = np.zeros(joints.shape[:2] + (2,))
    offsets[:, 1:] = np.cumsum(correction, axis=1)
    return offsets


def lock_feet(motion: np.ndarray, joints: np.ndarray, height: float = FOOT_LOCK["height_m"],
              max_speed: float | None = FOOT_LOCK["max_speed_ms"], smooth: int = FOOT_LOCK["smooth_frames"],
              fps: float = FPS, feet=FEET) -> tuple[np.ndarray, np.ndarray]:
    """motion [N, T, 147] and its joints [N, T, 24, 3] -> both with the feet locked."""
    offsets = foot_lock_offsets(joints, height, np.inf if max_speed is None else max_speed, fps, smooth, feet)
    locked = np.array(joints, dtype=np.float32, copy=True)
    locked[..., 0] += offsets[:, :, None, 0]
    locked[..., 2] += offsets[:, :, None, 1]
    return apply_offsets(motion, offsets), locked


def apply_offsets(motion: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """motion [N, T, 147] with each frame's root translation moved by offsets [N, T, 2] (X, Z)."""
    out = np.array(motion, dtype=np.float32, copy=True)
    trans = out[..., TRANSLATION_SLICE]
    trans[..., 0] += offsets[..., 0]
    trans[..., 2] += offsets[..., 1]
    out[..., TRANSLATION_SLICE] = trans
    return out


def step(motion: np.ndarray, joints, request, settings: dict, joints_fn):
    """The motion step (umcvae.motion.run): the root follows the planted foot, unless the request
    turns the lock off."""
    if not request.foot_lock:
        return motion, joints
    if joints is None:
        joints = joints_fn(motion)
    feet = tuple(SMPL_JOINTS.index(name) for name in settings["joints"])
    return lock_feet(motion, joints, settings["height_m"], settings["max_speed_ms"], settings["smooth_frames"],
                     request.fps, feet)
