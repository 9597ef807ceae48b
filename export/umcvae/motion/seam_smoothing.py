"""The seam smoothing of a sequence (a motion step, ours): around each seam of a sequence decoded in
one pass, the pose channels are blended with a Gaussian low-pass of themselves.

Decoded in one pass, the decoder moves from one segment's pose to the next's within the transition,
and the hands whip (docs/experiments.md "Where the seams' jerk comes from" measures it).
Here every channel of the motion (the 24 joints' 6D rotations and the root) is low-passed over time
by a Gaussian of `sigma` frames, and within `half` frames of a seam the output is
(1 - w) motion + w low-pass, w = (1 + cos(pi d / half)) / 2 at d frames from the seam frame (1 at
the seam, 0 at `half`; where two seams' windows overlap the larger w). Frames past the sequence's
ends are its end frames repeated. The 6D rotations stay rotations where they are read: every reader
orthonormalises the two columns (umcvae.body.rotation, web/body/rot6d.ts). A transition of 0 frames (a cut) is
smoothed like any other seam. The page does the same (web/motion/seamSmoothing.ts).
"""
from __future__ import annotations

import numpy as np

from umcvae.schedule import layout

# the settings the export writes (docs/experiments.md "Where the seams' jerk comes from" chose them)
SEAM_SMOOTHING = {"sigma": 2.0, "half": 12}
# the manifest's words for it
DETAIL = ("a sequence's motion, within half frames of each seam, blended with its Gaussian low-pass of sigma frames "
          "by a raised cosine, 1 at the seam frame (umcvae.motion.seam_smoothing, web/motion/seamSmoothing.ts); "
          "a clip is left as it is")


def gaussian_kernel(sigma: float) -> np.ndarray:
    """Normalised weights over -ceil(3 sigma) .. ceil(3 sigma)."""
    if not sigma > 0:
        raise ValueError(f"sigma must be > 0 frames, got {sigma}")
    r = int(np.ceil(3 * sigma))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    return k / k.sum()


def seam_weights(frames, total: int, half: int) -> np.ndarray:
    """[T]: the low-pass's weight per frame (raised cosine around each seam frame, the larger where
    two overlap)."""
    if half < 1:
        raise ValueError(f"half must be >= 1 frame, got {half}")
    w = np.zeros(total, dtype=np.float64)
    _, seams = layout(frames, 0)
    t = np.arange(total)
    for frame, _ in seams:
        d = np.abs(t - frame)
        w = np.maximum(w, np.where(d < half, 0.5 * (1 + np.cos(np.pi * d / half)), 0.0))
    return w


def smooth_seams(motion: np.ndarray, frames, sigma: float = SEAM_SMOOTHING["sigma"],
                 half: int = SEAM_SMOOTHING["half"]) -> np.ndarray:
    """motion [..., T, C] of a sequence of segments `frames` long -> the same, smoothed at the seams
    (float32)."""
    motion = np.asarray(motion)
    total = motion.shape[-2]
    if int(np.sum(frames)) != total:
        raise ValueError(f"the segments' {int(np.sum(frames))} frames do not match the motion's {total}")
    w = seam_weights(frames, total, half)
    out = motion.astype(np.float64, copy=True)
    if not w.any():
        return out.astype(np.float32)
    k = gaussian_kernel(sigma)
    r = len(k) // 2
    at = np.flatnonzero(w)  # only the frames near a seam change
    idx = np.clip(at[:, None] + np.arange(-r, r + 1)[None], 0, total - 1)  # [n, K]
    low = np.einsum("...tkc,k->...tc", out[..., idx, :], k)
    out[..., at, :] = (1 - w[at])[:, None] * out[..., at, :] + w[at][:, None] * low
    return out.astype(np.float32)


def step(motion: np.ndarray, joints, request, settings: dict, joints_fn):
    """The motion step (umcvae.motion.run): a sequence's seams smoothed; a clip as it is."""
    if request.segments is None or len(request.segments) < 2:
        return motion, joints
    return smooth_seams(motion, request.segments, settings["sigma"], settings["half"]), None
