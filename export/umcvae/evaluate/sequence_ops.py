"""The cross-fade baseline of action sequences (TEACH's way: each segment decoded alone, rotations
slerped over the transition, the root continued), on the schedule's layout (umcvae.schedule).

Pose layout (umcvae.skeleton): 24 x 6D joint rotations (first two columns of each matrix), then
the root translation; Y up, +Z forward.
"""
from __future__ import annotations

import numpy as np

from umcvae.schedule import frame_weights, layout, window
from umcvae.skeleton import NUM_JOINTS, TRANSLATION_SLICE


def segment_spans(frames, transition: int) -> list[tuple[int, int]]:
    """The frames [a, b) each segment is decoded for in the baseline: its own frames plus the part
    of each neighbouring transition window on the other side of the seam (at least one frame past
    its end, so the next segment can be anchored there)."""
    starts, seams = layout(frames, transition)
    spans = []
    for k, (s, f) in enumerate(zip(starts, frames)):
        a = window(seams[k - 1])[0] if k > 0 else 0
        b = max(window(seams[k])[1], s + int(f) + 1) if k < len(seams) else s + int(f)
        spans.append((int(min(a, s)), int(b)))
    return spans


def rot6d_to_matrix(x: np.ndarray) -> np.ndarray:
    """[..., 6] (columns) -> [..., 3, 3] by Gram-Schmidt."""
    a1, a2 = x[..., :3], x[..., 3:]
    b1 = a1 / np.maximum(np.linalg.norm(a1, axis=-1, keepdims=True), 1e-9)
    b2 = a2 - (b1 * a2).sum(-1, keepdims=True) * b1
    b2 /= np.maximum(np.linalg.norm(b2, axis=-1, keepdims=True), 1e-9)
    return np.stack((b1, b2, np.cross(b1, b2)), axis=-1)


def pose_rotations(pose: np.ndarray) -> np.ndarray:
    """[T, 147] -> local joint rotations [T, 24, 3, 3]."""
    return rot6d_to_matrix(pose[:, :NUM_JOINTS * 6].reshape(len(pose), NUM_JOINTS, 6))


def to_pose(rot: np.ndarray, trans: np.ndarray) -> np.ndarray:
    """rotations [T, 24, 3, 3], translation [T, 3] -> [T, 147]."""
    six = np.concatenate((rot[..., :, 0], rot[..., :, 1]), axis=-1).reshape(len(rot), -1)
    return np.concatenate((six, trans), axis=1).astype(np.float32)


def heading(rot_root: np.ndarray) -> np.ndarray:
    """Yaw of the root's forward axis (the third column), [...]."""
    f = rot_root[..., :, 2]
    return np.arctan2(f[..., 0], f[..., 2])


def yaw_matrix(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def slerp_matrices(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Rotation matrices [..., 3, 3] a -> b at weights w [...] along the shortest arc."""
    from scipy.spatial.transform import Rotation
    shape = a.shape[:-2]
    qa = Rotation.from_matrix(a.reshape(-1, 3, 3)).as_quat()
    qb = Rotation.from_matrix(b.reshape(-1, 3, 3)).as_quat()
    w = np.broadcast_to(w, shape).reshape(-1, 1)
    dot = (qa * qb).sum(-1, keepdims=True)
    qb = np.where(dot < 0, -qb, qb)
    omega = np.arccos(np.clip(np.abs(dot), 0.0, 1.0))
    so = np.sin(omega)
    small = so < 1e-6
    ka = np.where(small, 1 - w, np.sin((1 - w) * omega) / np.where(small, 1, so))
    kb = np.where(small, w, np.sin(w * omega) / np.where(small, 1, so))
    q = ka * qa + kb * qb
    return Rotation.from_quat(q / np.linalg.norm(q, axis=-1, keepdims=True)).as_matrix().reshape(*shape, 3, 3)


def crossfade(parts: list[np.ndarray], frames, transition: int, easing: str) -> np.ndarray:
    """The baseline: parts[k] [b_k - a_k, 147] decoded alone for segment_spans(...)[k] -> one
    motion [T, 147]. Each part's root is re-based to continue the motion so far at the start of
    its transition window (position and heading; the height is kept); over the window the joint
    rotations are slerped and the root positions mixed with the easing weight."""
    spans = segment_spans(frames, transition)
    _, seams = layout(frames, transition)
    total = int(np.sum(frames))
    rot = np.zeros((total, NUM_JOINTS, 3, 3))
    trans = np.zeros((total, 3))
    placed = []  # per part: (rotations, translation) in the sequence's frame, over its span
    for k, (part, (a, b)) in enumerate(zip(parts, spans)):
        r, p = pose_rotations(part), part[:, TRANSLATION_SLICE].astype(np.float64)
        if k > 0:
            anchor = window(seams[k - 1])[0]
            pr, pp, pa = placed[k - 1]
            turn = yaw_matrix(float(heading(pr[anchor - pa, 0]) - heading(r[anchor - a, 0])))
            r = r.copy()
            r[:, 0] = turn @ r[:, 0]
            xz = (p - p[anchor - a]) @ turn.T
            p = np.column_stack((pp[anchor - pa, 0] + xz[:, 0], p[:, 1], pp[anchor - pa, 2] + xz[:, 2]))
        placed.append((r, p, a))
    src, w = frame_weights(frames, transition, easing)
    for t in range(total):
        k = int(src[t])
        r, p, a = placed[k]
        if w[t] == 0:
            rot[t], trans[t] = r[t - a], p[t - a]
            continue
        r2, p2, a2 = placed[k + 1]
        rot[t] = slerp_matrices(r[t - a], r2[t - a2], np.full(NUM_JOINTS, w[t]))
        trans[t] = (1 - w[t]) * p[t - a] + w[t] * p2[t - a2]
    return to_pose(rot, trans)
