"""Build-time rig logic (anny -> SMPL), tested without anny on small synthetic inputs."""
import numpy as np

from umcvae.body.build import split_uv_seams
from umcvae.body.rig import (merge_weights, repose, shortest_arc, smpl_joint_of_bone, top_k_weights,
                             to_smpl_axes, tpose_rotations)
from umcvae.skeleton import SMPL_JOINTS, SMPL_PARENTS


def test_axes_and_shortest_arc():
    # anny faces -Y with Z up: its forward (0,-1,0) becomes +Z, up (0,0,1) becomes +Y, left stays +X
    assert np.allclose(to_smpl_axes(np.array([[0, -1, 0], [0, 0, 1], [1, 0, 0]])), [[0, 0, 1], [0, 1, 0], [1, 0, 0]])
    a, b = np.array([1.0, -1.0, 0.2]), np.array([1.0, 0.0, 0.0])
    r = shortest_arc(a, b)
    assert np.allclose(r @ (a / np.linalg.norm(a)), b) and np.allclose(r.T @ r, np.eye(3))
    assert np.allclose(r @ np.cross(a, b), np.cross(a, b))  # the common normal is the axis


def test_every_anny_bone_has_a_joint_and_every_joint_gets_bones(body):
    merge = body.info["weightMerge"]
    labels = [b for bones in merge.values() for b in bones]
    assert len(labels) == 104 and len(set(labels)) == 104
    assert all(merge[n] for n in SMPL_JOINTS)
    for joint, bones in merge.items():
        assert all(smpl_joint_of_bone(b) == joint for b in bones)
    assert smpl_joint_of_bone("eye.L") == "head" and smpl_joint_of_bone("finger3-2.R") == "right_hand"
    w = merge_weights(np.eye(104)[:3], labels)
    assert np.allclose(w.sum(1), 1)


def test_tpose_rotations_straighten_an_a_pose():
    joints = np.zeros((24, 3))
    J = {n: i for i, n in enumerate(SMPL_JOINTS)}
    for side, s in (("left", 1), ("right", -1)):  # arms 45 degrees down with a bent elbow, legs splayed
        joints[J[f"{side}_shoulder"]] = [0.2 * s, 1.4, 0]
        joints[J[f"{side}_elbow"]] = [0.4 * s, 1.2, 0.0]
        joints[J[f"{side}_wrist"]] = [0.55 * s, 1.0, 0.15]
        joints[J[f"{side}_hand"]] = [0.6 * s, 0.95, 0.18]
        joints[J[f"{side}_hip"]] = [0.1 * s, 0.9, 0]
        joints[J[f"{side}_knee"]] = [0.14 * s, 0.5, 0.02]
        joints[J[f"{side}_ankle"]] = [0.17 * s, 0.1, 0.0]
    g = tpose_rotations(joints)
    assert np.allclose(np.einsum("jab,jcb->jac", g, g), np.eye(3))
    _, new = repose(np.zeros((1, 3)), np.eye(24)[:1], joints, g)
    for side, s in (("left", 1), ("right", -1)):
        for a, b in (("shoulder", "elbow"), ("elbow", "wrist"), ("wrist", "hand")):
            d = new[J[f"{side}_{b}"]] - new[J[f"{side}_{a}"]]
            assert np.allclose(d / np.linalg.norm(d), [s, 0, 0])
        for a, b in (("hip", "knee"), ("knee", "ankle")):
            d = new[J[f"{side}_{b}"]] - new[J[f"{side}_{a}"]]
            assert np.allclose(d / np.linalg.norm(d), [0, -1, 0])
        assert np.allclose(g[J[f"{side}_ankle"]], np.eye(3))  # feet keep their orientation


def test_top_k_weights_renormalises_and_is_stable():
    w = np.array([[0.5, 0.2, 0.1, 0.1, 0.1] + [0] * 19, [0.25] * 4 + [0] * 20, [1.0] + [0] * 23])
    idx, top = top_k_weights(w, 4)
    assert np.allclose(top.sum(1), 1) and idx[0].tolist() == [0, 1, 2, 3]
    assert np.allclose(top[0], np.array([0.5, 0.2, 0.1, 0.1]) / 0.9)
    assert idx[2].tolist() == [0, 0, 0, 0] and top[2].tolist() == [1, 0, 0, 0]


def test_split_uv_seams_keeps_positions_first():
    faces = np.array([[0, 1, 2], [2, 1, 3]])
    uv_faces = np.array([[0, 1, 2], [5, 1, 3]])  # vertex 2 has two uvs: a seam
    source, uv, new_faces = split_uv_seams(faces, uv_faces)
    assert source.tolist() == [0, 1, 2, 3, 2] and uv.tolist() == [0, 1, 2, 3, 5]
    assert new_faces.tolist() == [[0, 1, 2], [4, 1, 3]]
    assert (source[new_faces] == faces).all() and (uv[new_faces] == uv_faces).all()
