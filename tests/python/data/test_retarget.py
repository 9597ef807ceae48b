"""Retargeting: rest corrections, identity at the T-pose, fidelity on real clips, canonical
form, resampling, 6D round trip, jumps."""
import numpy as np
import pytest
import torch

from umcvae.body.rotation import matrix_to_rot6d, rot6d_to_matrix
from umcvae.data.bvh import BVHMotion, read_bvh
from umcvae.data.joint_maps import BANDAI, SkeletonMap
from umcvae.data.retarget import (build_skeleton_retarget, frame_jumps, pack_frames,
                                  resample_linear, resample_rotations, retarget_clip,
                                  retarget_rotations, rotation_angle, unpack_frames)
from umcvae.data.target_body import DEFAULT_REST_JOINTS, TargetBody, load_target_body
from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS, SMPL_JOINTS
from scipy.spatial.transform import Rotation

WALK = "dataset-2_walk_normal_001.bvh"
TARGET = TargetBody(DEFAULT_REST_JOINTS.copy(), "test default")


def random_rotations(n, seed=0):
    return Rotation.random(n, random_state=seed).as_matrix()


def test_rot6d_round_trip_numpy_and_torch():
    r = random_rotations(500)
    six = pack_frames(r[:480].reshape(20, NUM_JOINTS, 3, 3), np.zeros((20, 3)))
    assert six.shape == (20, POSE_CHANNELS) and six.dtype == np.float32
    back, trans = unpack_frames(six)
    np.testing.assert_allclose(back, r[:480].reshape(20, 24, 3, 3), atol=1e-6)
    # Columns, first column first (skeleton.ROT6D): channel 0..2 = R[:, 0].
    np.testing.assert_allclose(six[0, 0:3], r[0][:, 0], atol=1e-7)
    np.testing.assert_allclose(six[0, 3:6], r[0][:, 1], atol=1e-7)
    t = torch.from_numpy(r)
    np.testing.assert_allclose(rot6d_to_matrix(matrix_to_rot6d(t)).numpy(), r, atol=1e-12)


def test_tpose_gives_identity(real_clips):
    """Pose the source in the T-pose the rest corrections describe: every SMPL joint ~ I."""
    m = read_bvh(real_clips[WALK])
    skel = build_skeleton_retarget(m, BANDAI, TARGET)
    # Wanted global orientation of each source joint = its rest frame A_s; solve locals.
    g_want = np.broadcast_to(np.eye(3), (len(m.names), 3, 3)).copy()
    for j in range(NUM_JOINTS):
        if skel.source_index[j] >= 0:
            g_want[skel.source_index[j]] = skel.rest_source[j]
    local = np.empty_like(g_want)
    for s, p in enumerate(m.parents):
        local[s] = g_want[s] if p < 0 else g_want[p].T @ g_want[s]
    tpose = BVHMotion(m.path, m.names, m.parents, m.offsets, m.end_sites, m.channels,
                      local[None], m.translations[:1], m.frame_time)
    out, _, _, pos = retarget_rotations(skel, tpose)
    np.testing.assert_allclose(out[0], np.broadcast_to(np.eye(3), (24, 3, 3)), atol=1e-9)
    # ... and in that pose the limbs point where the target's rest bones point.
    for a, b in (("UpperArm_L", "LowerArm_L"), ("UpperLeg_R", "LowerLeg_R")):
        d = pos[0, m.index(b)] - pos[0, m.index(a)]
        sa = SMPL_JOINTS[list(skel.source_index).index(m.index(a))]
        sb = SMPL_JOINTS[list(skel.source_index).index(m.index(b))]
        np.testing.assert_allclose(d / np.linalg.norm(d), TARGET.bone_direction(sa, sb),
                                   atol=1e-5)  # per-frame position channels vs OFFSET: 1e-5 cm


def test_knee_bends_about_x(real_clips):
    """Twist is right: walking knees flex about +X (SMPL), forward, not sideways."""
    m = read_bvh(real_clips[WALK])
    out, _, _, _ = retarget_rotations(build_skeleton_retarget(m, BANDAI, TARGET), m)
    for name in ("left_knee", "right_knee"):
        rv = Rotation.from_matrix(out[:, SMPL_JOINTS.index(name)]).as_rotvec()
        big = np.linalg.norm(rv, axis=1) > np.radians(30)
        assert big.sum() > 20
        axis = rv[big] / np.linalg.norm(rv[big], axis=1, keepdims=True)
        assert np.mean(axis[:, 0]) > 0.95, f"{name} axis {axis.mean(0)}"


@pytest.mark.parametrize("name", [
    "dataset-2_walk_normal_001.bvh", "dataset-2_wave-right-hand_normal_001.bvh",
    "dataset-2_run_active_001.bvh", "dataset-2_walk-turn-left_elderly_001.bvh",
    "dataset-2_raise-up-left-hand_feminine_001.bvh"])
def test_fidelity_and_canonical_form(real_clips, name):
    m = read_bvh(real_clips[name])
    skel = build_skeleton_retarget(m, BANDAI, load_target_body())
    r = retarget_clip(skel, m, 20)
    err = r.error_cm[:, skel.mapped]
    assert err.mean() <= 1.5 and err.max() <= 5.0
    assert np.isnan(r.error_cm[:, ~skel.mapped]).all()
    assert skel.mapped.sum() == 21  # all but spine3 and the two hands
    # No rotation jump above 30 degrees unless the source has it too.
    assert not np.any((r.jump_out > 30) & (r.jump_src <= 30))
    # Canonical: frame 0 at the XZ origin, pelvis facing +Z.
    rot, trans = unpack_frames(r.frames)
    np.testing.assert_allclose(trans[0, [0, 2]], 0.0, atol=1e-6)
    fwd = rot[0, 0][:, 2]
    assert fwd[0] == pytest.approx(0.0, abs=1e-5) and fwd[2] > 0.5
    # 20 fps: (T-1)/30 seconds -> floor(that * 20) + 1 frames.
    assert len(r.frames) == int(np.floor((m.num_frames - 1) / 30 * 20 + 1e-6)) + 1
    # Standing pelvis height close to the body's rest pelvis height (translation Y ~ 0).
    assert abs(trans[0, 1]) < 0.2


def test_walk_moves_forward(real_clips):
    m = read_bvh(real_clips[WALK])
    r = retarget_clip(build_skeleton_retarget(m, BANDAI, TARGET), m, 20)
    _, trans = unpack_frames(r.frames)
    assert trans[-1, 2] > 3.0 and abs(trans[-1, 0]) < 0.3 * trans[-1, 2]
    # Walking pelvis stays within a few cm of the standing (rest) height: Y ~ 0.
    assert abs(np.median(trans[:, 1])) < 0.05


def test_translation_scale():
    body = TargetBody(DEFAULT_REST_JOINTS * 0.5, "half")
    assert body.leg_length() == pytest.approx(TARGET.leg_length() / 2)


def test_resampling():
    # A steady 90 deg/s turn about Y sampled at 30 fps, resampled to 20 fps: still 90 deg/s.
    t30 = np.arange(31) / 30
    rot = Rotation.from_rotvec(np.outer(np.radians(90) * t30, [0, 1, 0])).as_matrix()[:, None]
    out = resample_rotations(rot, 30, 20)
    assert out.shape == (21, 1, 3, 3)
    want = Rotation.from_rotvec(np.outer(np.radians(90) * np.arange(21) / 20, [0, 1, 0])).as_matrix()
    np.testing.assert_allclose(out[:, 0], want, atol=1e-9)
    x = resample_linear(t30[:, None], 30, 20)
    np.testing.assert_allclose(x[:, 0], np.arange(21) / 20, atol=1e-12)
    np.testing.assert_allclose(frame_jumps(out)[:, 0], 4.5, atol=1e-6)
    assert rotation_angle(np.eye(3)) == pytest.approx(0.0)


def test_table_must_list_smpl_joints():
    with pytest.raises(ValueError):
        SkeletonMap("bad", BANDAI.rows[::-1], "Hips", BANDAI.legs, 0.01, 92.3)
