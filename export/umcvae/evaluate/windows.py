"""Fixed-length evaluation windows cut from real clips (one per clip, as in ACTOR's protocol)."""
import numpy as np

from umcvae.skeleton import TRANSLATION_SLICE


def real_windows(frames: np.ndarray, clip_start: np.ndarray, clip_length: np.ndarray,
                 clips: np.ndarray, length: int, rng: np.random.Generator) -> np.ndarray:
    """One window of `length` frames per clip index in `clips`, at the starts window_frames draws
    -> [N, length, 147]. Translation is re-expressed relative to the window's first frame in X/Z
    (the decoder's convention: X/Z start at 0), Y is kept (height above the rest pelvis height)."""
    out = frames[window_frames(clip_start, clip_length, clips, length, rng)].astype(np.float32)
    xz = [TRANSLATION_SLICE.start, TRANSLATION_SLICE.start + 2]
    out[:, :, xz] -= out[:, :1, xz].copy()
    return out


def window_frames(clip_start: np.ndarray, clip_length: np.ndarray, clips: np.ndarray, length: int,
                  rng: np.random.Generator) -> np.ndarray:
    """Frame indices [N, length] of one window per clip at a random start (one draw per clip, in
    order; the last frame repeated where a clip is short)."""
    out = np.empty((len(clips), length), dtype=np.int64)
    steps = np.arange(length)
    for k, c in enumerate(clips):
        start = int(rng.integers(0, max(1, int(clip_length[c]) - length + 1)))
        out[k] = clip_start[c] + np.minimum(start + steps, int(clip_length[c]) - 1)
    return out


def real_window_joints(joints: np.ndarray, frames: np.ndarray, clip_start: np.ndarray, clip_length: np.ndarray,
                       clips: np.ndarray, length: int, rng: np.random.Generator) -> np.ndarray:
    """Joint positions [N, length, 24, 3] of the windows real_windows cuts with the same rng state,
    from joints [F, 24, 3] of every frame (forward kinematics done once): forward kinematics is per
    frame and the root translation is added, so re-basing a window's X/Z translation (real_windows)
    moves all its joints by the same offset."""
    idx = window_frames(clip_start, clip_length, clips, length, rng)
    offset = np.zeros((len(clips), 1, 1, 3), dtype=np.float32)
    first = frames[idx[:, 0]][:, TRANSLATION_SLICE]
    offset[:, 0, 0, [0, 2]] = first[:, [0, 2]]
    return joints[idx] - offset
