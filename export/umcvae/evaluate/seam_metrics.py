"""How smooth an action sequence is at its seams (umcvae.evaluate.sequences).

- rotation ratio: the largest per-frame joint-rotation change (geodesic angle between frames t-1
  and t, any joint) at the seams (the frames of each transition window and the seam frame) over
  the 99th percentile of the same changes inside the segments (3 frames or more from a window);
  1 means a seam moves like the segments do.
- jerk (FlowMDM): the third finite difference of joint positions times fps^3, its largest joint
  per frame (m/s^3); over a 1-second window centred on each seam, Peak Jerk is its maximum and
  Area Under the Jerk the sum of |jerk - reference| / fps, the reference being real clips' mean
  jerk; both computed on real 1-second windows too.
- where the peak is: the share of seams whose Peak Jerk is at a wrist or a hand (SMPL joints 20-23).
- inside Peak Jerk: the same peak over the 1-second windows clear of the seams, the motion's own.
- transition distance (TEACH): the mean joint displacement between the last frame of a segment
  and the first of the next, pelvis-relative (cm), next to the same step's mean inside segments.
"""
from __future__ import annotations

import numpy as np

from umcvae.schedule import layout, window

FPS = 20.0
HAND_JOINTS = (20, 21, 22, 23)  # SMPL's wrists and hands (umcvae.skeleton.SMPL_JOINTS)
JERK_WINDOW = 20  # frames: 1 s at 20 fps, centred on the seam
INSIDE_MARGIN = 3


def rotation_change(rot: np.ndarray) -> np.ndarray:
    """rotations [T, J, 3, 3] -> [T - 1, J]: geodesic angle between consecutive frames (rad)."""
    rel = np.einsum("tjba,tjbc->tjac", rot[:-1], rot[1:])  # R_{t-1}^T R_t
    cos = (np.trace(rel, axis1=-2, axis2=-1) - 1) / 2
    return np.arccos(np.clip(cos, -1.0, 1.0))


def seam_frames(frames, transition: int) -> tuple[np.ndarray, np.ndarray]:
    """Boolean masks over the T - 1 frame changes (change i is frame i -> i + 1): at the seams,
    and inside the segments."""
    total = int(np.sum(frames))
    _, seams = layout(frames, transition)
    at = np.zeros(total - 1, dtype=bool)
    near = np.zeros(total - 1, dtype=bool)
    for seam in seams:
        lo, hi = window(seam)
        lo, hi = min(lo, seam[0]), max(hi, seam[0] + 1)
        at[max(0, lo - 1):hi] = True  # the changes into and inside the window
        near[max(0, lo - 1 - INSIDE_MARGIN):hi + INSIDE_MARGIN] = True
    return at, ~near


def rotation_ratio(rot: np.ndarray, frames, transition: int) -> float:
    change = rotation_change(rot)
    at, inside = seam_frames(frames, transition)
    return float(change[at].max() / max(np.percentile(change[inside], 99), 1e-9))


def joint_jerk(joints: np.ndarray, fps: float = FPS) -> np.ndarray:
    """joints [..., T, J, 3] -> [..., T - 3, J]: each joint's jerk magnitude per frame (m/s^3).
    Entry i spans frames i..i+3 (centred at i + 1.5)."""
    return np.linalg.norm(np.diff(joints, n=3, axis=-3) * fps ** 3, axis=-1)


def jerk(joints: np.ndarray, fps: float = FPS) -> np.ndarray:
    """joints [..., T, J, 3] -> [..., T - 3]: the largest joint's jerk magnitude per frame (m/s^3)."""
    return joint_jerk(joints, fps).max(axis=-1)


def seam_window_starts(frames) -> list[int]:
    """Per seam: the first jerk entry of its 1-second window (entries centred in [seam - 10, seam + 10))."""
    _, seams = layout(frames, 0)
    return [max(0, frame - JERK_WINDOW // 2 - 1) for frame, _ in seams]


def seam_jerk(joints: np.ndarray, frames, reference: float, fps: float = FPS) -> list[tuple[float, float]]:
    """(Peak Jerk, Area Under the Jerk) over the 1-second window of each seam."""
    j = jerk(joints, fps)
    out = []
    for a in seam_window_starts(frames):
        b = min(len(j), a + JERK_WINDOW)
        out.append((float(j[a:b].max()), float(np.abs(j[a:b] - reference).sum() / fps)))
    return out


def seam_peak_joints(joints: np.ndarray, frames, fps: float = FPS) -> list[int]:
    """Per seam: the joint whose jerk is the Peak Jerk of its 1-second window."""
    per_joint = joint_jerk(joints, fps)  # [T - 3, J]
    return [int(per_joint[a:a + JERK_WINDOW].max(axis=0).argmax()) for a in seam_window_starts(frames)]


def inside_peak_jerk(joints: np.ndarray, frames, fps: float = FPS) -> list[float]:
    """Peak Jerk of the 1-second windows clear of every seam's window (stepped by half a window):
    the motion's own jerk, to read the seams' against."""
    j = jerk(joints, fps)
    near = np.zeros(len(j), dtype=bool)
    for a in seam_window_starts(frames):
        near[a:a + JERK_WINDOW] = True
    return [float(j[a:a + JERK_WINDOW].max()) for a in range(0, len(j) - JERK_WINDOW + 1, JERK_WINDOW // 2)
            if not near[a:a + JERK_WINDOW].any()]


def window_jerk(joints: np.ndarray, reference: float, fps: float = FPS) -> tuple[np.ndarray, np.ndarray]:
    """Real windows [N, JERK_WINDOW + 3, J, 3] -> (Peak Jerk [N], Area Under the Jerk [N])."""
    j = jerk(joints, fps)
    return j.max(axis=1), np.abs(j - reference).sum(axis=1) / fps


def transition_distance(joints: np.ndarray, frames) -> tuple[list[float], float]:
    """(per seam: mean pelvis-relative joint displacement from frame S - 1 to S, cm; the same
    step's mean over every other frame)."""
    rel = joints - joints[:, :1]
    step = np.linalg.norm(np.diff(rel, axis=0), axis=-1).mean(axis=-1) * 100  # [T - 1]
    _, seams = layout(frames, 0)
    idx = [frame - 1 for frame, _ in seams]
    others = np.delete(step, idx)
    return [float(step[i]) for i in idx], float(others.mean())
