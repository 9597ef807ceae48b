"""evaluate.windows: joints cut from forward kinematics of every frame equal forward kinematics of
the cut windows, with the same random draws."""
import os

import numpy as np

from umcvae.evaluate.windows import real_window_joints, real_windows, window_frames
from umcvae.motion_joints import JointsFromPoses
from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS, TRANSLATION_SLICE

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def random_clips(rng, lengths=(30, 90, 12, 64)):
    """Random rotations (6D from random matrices) and a wandering root, for clips of these lengths."""
    from umcvae.body.rotation import matrix_to_rot6d_np
    total = sum(lengths)
    q, _ = np.linalg.qr(rng.standard_normal((total * NUM_JOINTS, 3, 3)))
    frames = np.zeros((total, POSE_CHANNELS), dtype=np.float32)
    frames[:, :NUM_JOINTS * 6] = matrix_to_rot6d_np(q.astype(np.float32)).reshape(total, -1)
    frames[:, TRANSLATION_SLICE] = np.cumsum(rng.normal(0, 0.05, (total, 3)), axis=0)
    return frames, np.cumsum((0, *lengths[:-1])), np.array(lengths)


def test_window_joints_equal_forward_kinematics_of_the_cut_windows():
    rng = np.random.default_rng(3)
    frames, start, length = random_clips(rng)
    joints_fn = JointsFromPoses(os.path.join(ROOT, "public", "models", "body.glb"))
    every = joints_fn(frames[None])[0]
    clips = np.array([0, 1, 2, 3, 1, 2])  # clip 2 is shorter than the window: its last frame repeats
    want = joints_fn(real_windows(frames, start, length, clips, 40, np.random.default_rng(7)))
    got = real_window_joints(every, frames, start, length, clips, 40, np.random.default_rng(7))
    assert got.shape == (6, 40, NUM_JOINTS, 3)
    np.testing.assert_allclose(got, want, atol=2e-5)
    # and the indices are the same draws real_windows makes
    idx = window_frames(start, length, clips, 40, np.random.default_rng(7))
    assert (idx[2] == np.minimum(start[2] + np.arange(40), start[2] + 11)).all()
    assert (idx[:, 1:] >= idx[:, :1]).all() and (idx < start[clips, None] + length[clips, None]).all()
