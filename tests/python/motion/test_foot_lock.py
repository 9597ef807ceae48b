"""umcvae.motion.foot_lock: the root follows the planted foot; nothing else of the motion changes."""
import numpy as np
import pytest

from umcvae.evaluate.dynamics import skating_ratio
from umcvae.motion.foot_lock import FEET, FOOT_LOCK, apply_offsets, foot_lock_offsets, lock_feet
from umcvae.skeleton import POSE_CHANNELS, SMPL_JOINTS, TRANSLATION_SLICE


def gliding_walk(frames=40, speed=0.06, fps=20.0):
    """[1, T, 24, 3]: the body slides forward at `speed` m per frame; the left foot is on the ground
    (2 cm) for the first half, the right foot for the second, the other foot 20 cm up."""
    t = np.arange(frames)
    joints = np.zeros((1, frames, len(SMPL_JOINTS), 3))
    joints[0, :, :, 2] = (t * speed)[:, None]
    joints[0, :, :, 1] = 0.9
    left, right = FEET
    half = frames // 2
    joints[0, :, left, 1] = np.where(t < half, 0.02, 0.2)
    joints[0, :, right, 1] = np.where(t < half, 0.2, 0.02)
    return joints


def shifted(joints, offsets):
    out = joints.copy()
    out[..., 0] += offsets[..., None, 0]
    out[..., 2] += offsets[..., None, 1]
    return out


def test_a_planted_foot_stays_put_and_the_skating_goes():
    joints = gliding_walk()
    assert skating_ratio(joints)[0] > 0.9  # 1.2 m/s on the ground: skating in every frame pair
    offsets = foot_lock_offsets(joints, smooth=1)
    locked = shifted(joints, offsets)
    left, right = FEET
    assert np.abs(np.diff(locked[0, :20, left, [0, 2]], axis=-1)).max() < 1e-9
    assert np.abs(np.diff(locked[0, 20:, right, [0, 2]], axis=-1)).max() < 1e-9
    assert skating_ratio(locked)[0] < 0.05  # the frame pair where the feet change over
    assert np.all(offsets[0, 0] == 0)


def test_the_smoothed_correction_is_a_centred_moving_average_of_the_exact_one():
    joints = gliding_walk()
    joints[0, 25:, FEET[1], 1] = 0.3  # the right foot lifts at frame 25: the correction stops
    exact = np.diff(foot_lock_offsets(joints, smooth=1), axis=1)[0, :, 1]
    smooth = np.diff(foot_lock_offsets(joints, smooth=3), axis=1)[0, :, 1]
    padded = np.concatenate([exact[:1], exact, exact[-1:]])
    np.testing.assert_allclose(smooth, (padded[:-2] + padded[1:-1] + padded[2:]) / 3, atol=1e-12)
    assert smooth[23] == pytest.approx(-0.06 * 2 / 3) and smooth[24] == pytest.approx(-0.06 / 3)
    locked = shifted(gliding_walk(), foot_lock_offsets(gliding_walk()))  # the default: 3 frames
    assert skating_ratio(locked)[0] < 0.1


def test_a_foot_in_the_air_leaves_the_root_alone():
    joints = gliding_walk()
    joints[..., 1] += 0.5  # both feet high: no contact anywhere
    assert np.all(foot_lock_offsets(joints) == 0)
    fast = foot_lock_offsets(gliding_walk(), speed=1.0)  # 1.2 m/s is above the limit: not planted
    assert np.all(fast == 0)


def test_the_slower_of_two_planted_feet_is_pinned():
    joints = gliding_walk()
    left, right = FEET
    joints[0, :, [left, right], 1] = 0.01
    joints[0, :, left, 2] += np.arange(40) * 0.03  # the left foot slides twice as fast
    offsets = foot_lock_offsets(joints, smooth=1)
    locked = shifted(joints, offsets)
    assert np.abs(np.diff(locked[0, :, right, 2])).max() < 1e-9


def test_lock_feet_moves_only_the_root_translation_x_and_z():
    rng = np.random.default_rng(0)
    motion = rng.standard_normal((1, 40, POSE_CHANNELS)).astype(np.float32)
    joints = gliding_walk()
    out, locked_joints = lock_feet(motion, joints)
    changed = np.flatnonzero(np.abs(out - motion).max(axis=(0, 1)) > 0)
    x, y, z = range(TRANSLATION_SLICE.start, TRANSLATION_SLICE.stop)
    assert set(changed) <= {x, z} and z in changed  # it glides along Z
    offsets = foot_lock_offsets(joints, smooth=FOOT_LOCK["smooth_frames"])
    np.testing.assert_allclose(out[..., z] - motion[..., z], offsets[..., 1], atol=1e-6)
    np.testing.assert_allclose(locked_joints, shifted(joints, offsets), atol=1e-6)
    np.testing.assert_allclose(apply_offsets(motion, np.zeros((1, 40, 2))), motion)


def test_the_manifest_settings_and_bad_shapes():
    assert FOOT_LOCK["height_m"] == 0.05 and FOOT_LOCK["joints"] == ["left_foot", "right_foot"]
    assert [SMPL_JOINTS[j] for j in FEET] == FOOT_LOCK["joints"]
    with pytest.raises(ValueError, match=r"joints \[N, T, 24, 3\]"):
        foot_lock_offsets(np.zeros((2, 10, 22, 3)))


def test_the_committed_golden_is_what_the_lock_gives_now():
    """tests/fixtures/parity/*.foot_lock_root.f32 (Vitest checks web/motion/footLock.ts against them)."""
    import json
    import os
    repo = os.path.join(os.path.dirname(__file__), "..", "..", "..")
    index = os.path.join(repo, "tests", "fixtures", "parity", "index.json")
    body = os.path.join(repo, "public", "models", "body.glb")
    if not (os.path.exists(index) and os.path.exists(body)):
        pytest.skip("no parity fixtures or body")
    from umcvae.motion_joints import JointsFromPoses
    joints_fn = JointsFromPoses(body)
    for e in json.load(open(index)):
        folder = os.path.dirname(index)
        motion = np.fromfile(os.path.join(folder, e["motion"]), dtype="<f4").reshape(e["B"], e["T"], POSE_CHANNELS)
        golden = np.fromfile(os.path.join(folder, e["foot_lock_root"]), dtype="<f4").reshape(e["B"], e["T"], 3)
        locked, _ = lock_feet(motion, joints_fn(motion))
        np.testing.assert_allclose(locked[..., TRANSLATION_SLICE], golden, atol=1e-5, err_msg=e["name"])
