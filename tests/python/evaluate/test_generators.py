"""umcvae.evaluate.generators.PageMotion: the protocol's joints of the page's motion are its forward
kinematics (the motion steps' own joints, so FK runs once); the foot lock follows the page's toggle."""
import os

import numpy as np

from umcvae.evaluate.generators import PageMotion
from umcvae.motion import MOTION_STEPS
from umcvae.motion_joints import JointsFromPoses
from umcvae.train_utils.data import identity_pose

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


class Sliding:
    """Rest poses whose root slides forward 5 cm a frame at the rest height: both feet planted and skating."""

    def generate(self, actions, length, rng):
        m = np.tile(identity_pose(1).numpy()[None], (len(actions), length, 1))
        m[..., 146] = 0.05 * np.arange(length)
        m[..., 144] = rng.normal(0, 0.01, (len(actions), 1))
        return m


def test_foot_locked_joints_are_the_forward_kinematics_of_its_motion():
    joints_fn = JointsFromPoses(os.path.join(ROOT, "public", "models", "body.glb"))
    locked = PageMotion(Sliding(), joints_fn, MOTION_STEPS, 20.0)
    motion, joints = locked.generate_joints(np.zeros(2, np.int64), 20, np.random.default_rng(0))
    assert np.abs(joints - joints_fn(motion)).max() < 1e-4
    assert np.allclose(locked.generate(np.zeros(2, np.int64), 20, np.random.default_rng(0)), motion)
    # the lock did act: the root no longer slides the whole way
    assert motion[0, -1, 146] - motion[0, 0, 146] < 0.05 * 19 - 0.1


def test_with_the_toggle_off_the_motion_is_the_decoders():
    joints_fn = JointsFromPoses(os.path.join(ROOT, "public", "models", "body.glb"))
    free = PageMotion(Sliding(), joints_fn, MOTION_STEPS, 20.0, foot_lock=False)
    motion, joints = free.generate_joints(np.zeros(2, np.int64), 20, np.random.default_rng(0))
    assert np.allclose(motion, Sliding().generate(np.zeros(2, np.int64), 20, np.random.default_rng(0)))
    assert np.abs(joints - joints_fn(motion)).max() < 1e-4
