"""A sequence's per-frame FiLM schedule: each segment's row held over its frames, blended into the
next one's over a transition centred on each seam (the same placement and easing as the page's
web/generator/schedule.ts). The decoder takes the schedule as its per-frame gamma and beta.
"""
from __future__ import annotations

import numpy as np

EASINGS = ("smooth", "linear")


def ease(u: np.ndarray, easing: str) -> np.ndarray:
    """0..1 -> 0..1: straight, or smoothstep 3u^2 - 2u^3."""
    x = np.clip(u, 0.0, 1.0)
    if easing == "linear":
        return x
    if easing == "smooth":
        return x * x * (3 - 2 * x)
    raise ValueError(f"easing must be one of {EASINGS}, got {easing!r}")


def layout(frames, transition: int) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Segment starts and the seams (frame, width): each transition clipped to both neighbours."""
    frames = [int(f) for f in frames]
    starts = np.concatenate(([0], np.cumsum(frames)[:-1])).astype(int)
    seams = [(int(starts[k]), max(0, min(int(transition), frames[k - 1], frames[k]))) for k in range(1, len(frames))]
    return starts, seams


def window(seam: tuple[int, int]) -> tuple[int, int]:
    """The transition's frames [lo, hi), centred on the seam."""
    frame, width = seam
    lo = frame - width // 2
    return lo, lo + width


def frame_weights(frames, transition: int, easing: str) -> tuple[np.ndarray, np.ndarray]:
    """Per frame: the segment whose row it takes and the weight of the next one (0 outside
    transitions): row(t) = (1 - w) row[from] + w row[from + 1]."""
    starts, seams = layout(frames, transition)
    total = int(np.sum(frames))
    src = np.zeros(total, dtype=np.int64)
    for k, (s, f) in enumerate(zip(starts, frames)):
        src[s:s + int(f)] = k
    w = np.zeros(total, dtype=np.float64)
    for k, seam in enumerate(seams):
        lo, hi = window(seam)
        if hi > lo:
            src[lo:hi] = k
            w[lo:hi] = ease((np.arange(lo, hi) - lo + 0.5) / (hi - lo), easing)
    return src, w


def schedule(rows: np.ndarray, frames, transition: int, easing: str) -> np.ndarray:
    """rows [S, C] (one FiLM row per segment) -> the per-frame schedule [T, C]."""
    src, w = frame_weights(frames, transition, easing)
    nxt = np.minimum(src + 1, len(rows) - 1)
    return ((1 - w)[:, None] * rows[src] + w[:, None] * rows[nxt]).astype(np.float32)
