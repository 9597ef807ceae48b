"""The root carried across the clock's blends: one motion, no slide back, no heading snap.

Where the decoder's clock blends from one time to another (a sequence's transition, a cyclic
action's restart: umcvae.decoder_clock), the decoder starts its root trajectory over: the root's
position, which it gives relative to frame 0, slides back towards the origin (a walk of 60 + 60
frames went 1.7 m back over one 12-frame transition, 4 m/s) and a turn's heading falls back
towards the start (80 -> 25 degrees). Per blend [lo, hi), on the motion so far: the part from lo
on is turned by the mean heading (yaw) of the 16 frames before the blend minus that of the 16 after
it (a turn's heading carries on; a walk's wobble averages out, where carrying the frame-to-frame
turns over accumulated 40 degrees of drift in 180 frames); then the root's path is rebuilt from its
steps (frame-to-frame moves): over the blend, where the decoder's own steps run back, the mean step
of the 16 frames before eases into the mean step of the 16 after; from the blend on, the decoder's
steps, turned. A path made of steps cannot jump: fitting lines to the positions on both sides and
shifting the rest (the rule before) moved a run 21-67 cm in one frame at the blend's edges and slid
it back up to 1 m between them (real runs' 99th percentile: 19 cm a frame). The heading's turn
ramps in over the blend's frames. Without blends the motion is unchanged; joint rotations and the
root's height stay as decoded. The page runs the same step
(web/generator/rootContinuation.ts).
"""
from __future__ import annotations

import numpy as np

from umcvae.skeleton import TRANSLATION_SLICE

FIT = 16  # frames on each side of a blend that its heading and path are fitted on


def blend_windows(clock: np.ndarray) -> list[tuple[int, int]]:
    """clock [T, 3] -> the runs [lo, hi) of frames whose weight w is above 0."""
    on = np.asarray(clock)[:, 2] > 0
    out, t = [], 0
    while t < len(on):
        if on[t]:
            lo = t
            while t < len(on) and on[t]:
                t += 1
            out.append((lo, t))
        else:
            t += 1
    return out


def _yaw(root6d: np.ndarray) -> np.ndarray:
    """[..., 6] (first two columns of the root's rotation) -> the heading of +Z about +Y."""
    a, b = root6d[..., 0:3], root6d[..., 3:6]
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    b = b - (a * b).sum(-1, keepdims=True) * a
    b = b / np.linalg.norm(b, axis=-1, keepdims=True)
    forward = np.cross(a, b)  # the third column: the image of +Z
    return np.arctan2(forward[..., 0], forward[..., 2])


def _turn(xz: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotates [..., 2] (x, z) vectors about +Y by angle (the heading's sense: +Z towards +X)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack((xz[..., 0] * c + xz[..., 1] * s, -xz[..., 0] * s + xz[..., 1] * c), axis=-1)


def continue_root(motion: np.ndarray, clock: np.ndarray | None) -> np.ndarray:
    """motion [N, T, 147] decoded on clock [T, 3] -> the same motion with its root carried across
    the clock's blends (a copy; unchanged without blends)."""
    motion = np.asarray(motion, dtype=np.float32)
    windows = [] if clock is None else blend_windows(clock)
    if not windows:
        return motion.copy()
    if len(clock) != motion.shape[1]:
        raise ValueError(f"the clock has {len(clock)} frames, the motion {motion.shape[1]}")
    frames = motion.shape[1]
    xz = [TRANSLATION_SLICE.start, TRANSLATION_SLICE.start + 2]
    out = motion.astype(np.float64)
    for lo, hi in windows:
        before = np.arange(max(0, lo - FIT), lo)
        after = np.arange(hi, min(frames, hi + FIT))
        if len(before) < 2 or len(after) < 2:
            continue
        ramp = np.zeros(frames)
        ramp[lo:hi] = (np.arange(lo, hi) - lo + 1) / (hi - lo + 1)
        ramp[hi:] = 1.0
        for n in range(len(out)):
            # the heading: turned by the mean heading before minus after, ramped in over the blend
            yaw = np.unwrap(_yaw(out[n, :, 0:6]))
            delta = ramp * (yaw[before].mean() - yaw[after].mean())
            for col in (0, 3):  # both stored columns of the root's rotation
                out[n, :, [col, col + 2]] = _turn(out[n, :, [col, col + 2]].T, delta).T
            # the path, as steps: each frame's step turned with its frame; over the blend the mean
            # step before it eases into the mean step after it; positions summed from lo - 1 on
            p = out[n, :, xz].T
            step = _turn(np.diff(p, axis=0), delta[1:])
            mean_before, mean_after = step[before[:-1]].mean(0), step[after[:-1]].mean(0)
            w = ((np.arange(lo - 1, hi) - lo + 2) / (hi - lo + 2))[:, None]
            step[lo - 1:hi] = (1 - w) * mean_before + w * mean_after
            p[lo:] = p[lo - 1] + np.cumsum(step[lo - 1:], axis=0)
            out[n, :, xz] = p.T
    return out.astype(np.float32)
