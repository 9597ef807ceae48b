"""Pure skinning functions: forward kinematics by hand, 6D, identity = rest, shapes, gradients."""
import math

import numpy as np
import pytest
import torch

from umcvae.body.lbs import (blend_shapes, dense_skin_weights, forward_kinematics, linear_blend_skinning,
                             skin_poses147)
from umcvae.body.rotation import matrix_to_rot6d, rot6d_to_matrix
from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS, SMPL_PARENTS


def rot_z(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return torch.tensor([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], dtype=torch.float64)


def test_forward_kinematics_chain_by_hand():
    # three joints on a line along +X, 1 m apart: rotating the root and the middle joint by 90
    # degrees about Z each puts joint 1 at (0,1,0) and joint 2 at (-1,1,0)
    rest = torch.tensor([[[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]], dtype=torch.float64)
    rot = torch.stack([rot_z(90), rot_z(90), torch.eye(3, dtype=torch.float64)])[None]
    g, j = forward_kinematics(rot, rest, (-1, 0, 1))
    assert torch.allclose(j[0], torch.tensor([[0.0, 0, 0], [0, 1, 0], [-1, 1, 0]], dtype=torch.float64), atol=1e-12)
    assert torch.allclose(g[0, 2], rot_z(180), atol=1e-12)


def test_forward_kinematics_branches_use_their_own_parent():
    rest = torch.tensor([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]], dtype=torch.float64)
    rot = torch.stack([torch.eye(3, dtype=torch.float64), rot_z(90), rot_z(45)])[None]
    _, j = forward_kinematics(rot, rest, (-1, 0, 0))
    assert torch.allclose(j[0], rest[0], atol=1e-12)  # children of an unrotated root stay put


def test_rot6d_round_trip_and_gram_schmidt():
    g = torch.Generator().manual_seed(0)
    m = torch.linalg.qr(torch.randn(10, 3, 3, generator=g, dtype=torch.float64))[0]
    m = m * torch.linalg.det(m)[:, None, None].sign()  # proper rotations
    assert torch.allclose(rot6d_to_matrix(matrix_to_rot6d(m)), m, atol=1e-12)
    noisy = rot6d_to_matrix(matrix_to_rot6d(m) * 3 + 0.1 * torch.randn(10, 6, generator=g, dtype=torch.float64))
    eye = torch.eye(3, dtype=torch.float64).expand(10, 3, 3)
    assert torch.allclose(noisy.transpose(1, 2) @ noisy, eye, atol=1e-12)
    assert torch.allclose(torch.linalg.det(noisy), torch.ones(10, dtype=torch.float64), atol=1e-12)
    # first column of the decoded matrix keeps the first 3 numbers' direction (columns convention)
    x = torch.tensor([0.0, 2.0, 0.0, 1.0, 0.0, 0.0], dtype=torch.float64)
    assert torch.allclose(rot6d_to_matrix(x)[:, 0], torch.tensor([0.0, 1.0, 0.0], dtype=torch.float64))


def test_skinning_two_joint_rod_by_hand():
    rest = torch.tensor([[[0.0, 0, 0], [1, 0, 0]]], dtype=torch.float64)
    verts = torch.tensor([[[2.0, 0, 0], [0.5, 0, 0]]], dtype=torch.float64)
    w = dense_skin_weights(torch.tensor([[1, 0], [0, 1]]), torch.tensor([[1.0, 0.0], [0.5, 0.5]],
                                                                         dtype=torch.float64), 2)
    rot = torch.stack([torch.eye(3, dtype=torch.float64), rot_z(90)])[None]
    g, j = forward_kinematics(rot, rest, (-1, 0))
    out = linear_blend_skinning(verts, w, g, j, rest)
    # vertex 0 rides joint 1: (1,0,0) + Rz90 (1,0,0) = (1,1,0); vertex 1 is half on the root
    # (stays at (0.5,0,0)) and half on joint 1 ((1,0,0) + Rz90 (-0.5,0,0) = (1,-0.5,0))
    assert torch.allclose(out[0], torch.tensor([[1.0, 1, 0], [0.75, -0.25, 0]], dtype=torch.float64), atol=1e-12)


def identity_poses(n):
    pose = torch.zeros(n, POSE_CHANNELS, dtype=torch.float64)
    pose[:, :NUM_JOINTS * 6] = matrix_to_rot6d(torch.eye(3, dtype=torch.float64)).repeat(NUM_JOINTS)
    return pose


def test_identity_pose_is_rest_and_translation_moves_everything(body):
    from umcvae.body.model import BodyModel
    model = BodyModel(body, dtype=torch.float64)
    pose = identity_poses(2)
    pose[1, 144:] = torch.tensor([0.1, -0.2, 0.3], dtype=torch.float64)
    joints, verts = model(pose)
    assert torch.allclose(verts[0], model.template, atol=1e-9)
    assert torch.allclose(joints[0], model.joints_rest, atol=1e-9)
    assert torch.allclose(verts[1] - verts[0], torch.tensor([0.1, -0.2, 0.3], dtype=torch.float64).expand_as(verts[0]))


def test_shape_blend_moves_rest_by_dirs(body):
    from umcvae.body.model import BodyModel
    model = BodyModel(body, dtype=torch.float64)
    shape = torch.tensor([[1.0, 0.0], [0.0, -0.5]], dtype=torch.float64)
    joints, verts = model(identity_poses(2), shape)
    assert torch.allclose(verts[0], model.template + model.shape_vertex_dirs[0], atol=1e-9)
    assert torch.allclose(joints[1], model.joints_rest - 0.5 * model.shape_joint_dirs[1], atol=1e-9)
    assert torch.allclose(blend_shapes(shape, model.template, model.shape_vertex_dirs), verts, atol=1e-9)
    # taller is taller
    assert verts[0, :, 1].max() > model.template[:, 1].max() + 0.05


def test_vertex_subset_matches_full_skinning_and_has_gradients(body):
    from umcvae.body.model import BodyModel
    model = BodyModel(body)
    subset = model.vertex_subset()
    assert len(subset) == math.ceil(body.unique_vertex_count / 8)
    g = torch.Generator().manual_seed(1)
    pose = (identity_poses(3) + 0.3 * torch.randn(3, POSE_CHANNELS, generator=g, dtype=torch.float64)).float()
    pose.requires_grad_(True)
    _, full = model(pose)
    joints, part = model(pose, vertex_subset=subset)
    assert torch.allclose(part, full[:, subset], atol=1e-6)
    (part.square().sum() + joints.sum()).backward()
    assert torch.isfinite(pose.grad).all() and pose.grad[:, :144].abs().sum() > 0


def test_skin_poses147_batch_is_independent(body):
    from umcvae.body.model import BodyModel
    model = BodyModel(body, dtype=torch.float64)
    g = torch.Generator().manual_seed(2)
    pose = identity_poses(4) + 0.2 * torch.randn(4, POSE_CHANNELS, generator=g, dtype=torch.float64)
    j_all, v_all = skin_poses147(pose, model.template, model.joints_rest, model.weights, SMPL_PARENTS)
    j_one, v_one = skin_poses147(pose[2:3], model.template, model.joints_rest, model.weights, SMPL_PARENTS)
    assert torch.allclose(v_all[2:3], v_one) and torch.allclose(j_all[2:3], j_one)


def test_model_rejects_bad_shapes(body):
    from umcvae.body.model import BodyModel
    model = BodyModel(body)
    with pytest.raises(ValueError, match=r"\[N,147\]"):
        model(torch.zeros(2, 146))
    with pytest.raises(ValueError, match=r"shape must be"):
        model(torch.zeros(2, 147), torch.zeros(2, 5))


def test_knee_bend_keeps_the_foot_on_the_shin(body):
    """A 90-degree knee bend carries the ankle and every foot vertex with the shin."""
    from umcvae.body.model import BodyModel
    from umcvae.skeleton import SMPL_JOINTS
    model = BodyModel(body, dtype=torch.float64)
    pose = identity_poses(1)
    knee = SMPL_JOINTS.index("left_knee")
    c, s = 0.0, 1.0  # +90 degrees about X: the shin swings from -Y to -Z (backwards)
    rx = torch.tensor([[1.0, 0, 0], [0, c, -s], [0, s, c]], dtype=torch.float64)
    pose[0, knee * 6:knee * 6 + 6] = matrix_to_rot6d(rx)
    joints, verts = model(pose)
    j0 = model.joints_rest
    ankle = SMPL_JOINTS.index("left_ankle")
    shin = j0[ankle] - j0[knee]
    expect = j0[knee] + rx @ shin
    assert torch.allclose(joints[0, ankle], expect, atol=1e-9)
    foot = (model.weights[:, ankle] + model.weights[:, SMPL_JOINTS.index("left_foot")]) > 0.99
    moved = verts[0, foot] - j0[knee]
    assert (moved[:, 2] < -0.3).all()  # all foot vertices swung back with the shin
    assert np.isclose(float(joints[0, ankle, 1]), float(j0[knee, 1]), atol=1e-6)
