"""Fixed-length evaluation windows cut from real clips (one per clip, as in ACTOR's protocol)."""
import numpy as np

from umcvae.skeleton import TRANSLATION_SLICE


def cut_window(clip: np.ndarray, start: int, length: int) -> np.ndarray:
    """clip [F, 147] -> [length, 147] from `start`; short clips repeat their last frame.

    Translation is re-expressed relative to the window's first frame in X/Z (the decoder's
    convention: X/Z start at 0), Y is kept (height above the rest pelvis height).
    """
    window = clip[start:start + length]
    if len(window) < length:
        window = np.concatenate([window, np.repeat(window[-1:], length - len(window), axis=0)])
    window = window.copy()
    t = window[:, TRANSLATION_SLICE]
    t[:, [0, 2]] -= t[0, [0, 2]]
    window[:, TRANSLATION_SLICE] = t
    return window


def real_windows(frames: np.ndarray, clip_start: np.ndarray, clip_length: np.ndarray,
                 clips: np.ndarray, length: int, rng: np.random.Generator) -> np.ndarray:
    """One window of `length` frames per clip index in `clips`, at a random start -> [N, length, 147]."""
    out = np.empty((len(clips), length, frames.shape[1]), dtype=np.float32)
    for k, c in enumerate(clips):
        clip = frames[clip_start[c]:clip_start[c] + clip_length[c]]
        start = int(rng.integers(0, max(1, len(clip) - length + 1)))
        out[k] = cut_window(clip, start, length)
    return out


def window_frames(clip_start: np.ndarray, clip_length: np.ndarray, clips: np.ndarray, length: int,
                  rng: np.random.Generator) -> np.ndarray:
    """Frame indices [N, length] of the windows real_windows cuts with the same rng state (the same
    draws, the last frame repeated where a clip is short)."""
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
    frame and the root translation is added, so re-basing a window's X/Z translation (cut_window)
    moves all its joints by the same offset."""
    idx = window_frames(clip_start, clip_length, clips, length, rng)
    offset = np.zeros((len(clips), 1, 1, 3), dtype=np.float32)
    first = frames[idx[:, 0]][:, TRANSLATION_SLICE]
    offset[:, 0, 0, [0, 2]] = first[:, [0, 2]]
    return joints[idx] - offset
