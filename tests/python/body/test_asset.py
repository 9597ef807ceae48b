"""The committed body.glb: contract of docs/architecture.md, integrity, and refusal of bad files."""
import dataclasses
import hashlib
import json
import struct

import numpy as np
import pytest

from umcvae.body.asset import (check_parents_tree, leg_length_m, parse_body, pelvis_height_m, to_glb_bytes,
                               validate)
from umcvae.body.glb import read_glb
from umcvae.skeleton import SMPL_JOINTS, SMPL_PARENTS

J = {n: i for i, n in enumerate(SMPL_JOINTS)}


def test_size_and_recorded_hash(body_bytes):
    assert len(body_bytes) <= 1.5 * 1024 * 1024
    gltf, binary = read_glb(body_bytes)
    assert hashlib.sha256(binary).hexdigest() == gltf["asset"]["extras"]["binSha256"]
    assert "CC0" in gltf["asset"]["copyright"] and gltf["asset"]["extras"]["license"] == "CC0-1.0"


def test_write_is_the_inverse_of_parse(body, body_bytes):
    assert to_glb_bytes(body) == body_bytes  # same arrays -> same bytes (deterministic writer)


def test_contract_skeleton_and_rest_pose(body):
    assert body.joint_names == SMPL_JOINTS and body.parents == SMPL_PARENTS
    assert body.num_vertices > 10000 and len(body.faces) > 20000 and body.uvs is not None
    assert abs(body.vertices[:, 1].min()) < 1e-6  # soles at y = 0
    assert 1.5 < body.vertices[:, 1].max() < 1.8  # metres, Y up
    j = body.joints_rest
    assert j[J["left_shoulder"], 0] > 0.1 and j[J["right_shoulder"], 0] < -0.1  # +X = body's left
    assert j[J["left_foot"], 2] > j[J["left_ankle"], 2] + 0.05  # toes point +Z
    for side, sign in (("left", 1), ("right", -1)):  # T-pose: arms along +-X, legs straight down
        arm = j[J[f"{side}_wrist"]] - j[J[f"{side}_shoulder"]]
        assert sign * arm[0] > 0.4 and abs(arm[1]) < 1e-4 and abs(arm[2]) < 1e-4
        leg = j[J[f"{side}_ankle"]] - j[J[f"{side}_hip"]]
        assert leg[1] < -0.7 and abs(leg[0]) < 1e-4 and abs(leg[2]) < 1e-4


def test_skin_weights_and_influences(body):
    w = body.skin_weights
    assert np.allclose(w.sum(1), 1.0, atol=1e-6) and (w >= 0).all()
    assert (w.max(1) > 0).all()  # no unweighted vertex
    # every joint drives some vertices, and hands / feet are carried by their own joints
    used = np.zeros(24)
    np.add.at(used, body.skin_joints.reshape(-1), w.reshape(-1))
    assert (used > 5).all()


def test_shape_targets(body):
    assert body.shape_names == ["height", "weight"]
    height = body.shape_vertex_dirs[0]
    assert height[:, 1].max() > 0.05  # +1 height raises the head by several cm
    assert abs(body.shape_joint_dirs[0, J["head"], 1]) > 0.05
    assert np.abs(body.shape_vertex_dirs[1]).max() > 0.01


def test_leg_length(body):
    legs = leg_length_m(body)
    assert 0.7 < legs < 1.0
    assert abs(legs - pelvis_height_m(body)) < 0.05  # straight T-pose legs: about the hip height


def patched(body_bytes, edit):
    """Re-serialises the glb after `edit(gltf_json)`, keeping the binary chunk."""
    gltf, binary = read_glb(body_bytes)
    edit(gltf)
    text = json.dumps(gltf).encode()
    text += b" " * ((-len(text)) % 4)
    total = 28 + len(text) + len(binary)
    return (struct.pack("<III", 0x46546C67, 2, total) + struct.pack("<II", len(text), 0x4E4F534A) + text
            + struct.pack("<II", len(binary), 0x004E4942) + binary)


def test_truncated_file_is_refused(body_bytes):
    with pytest.raises(ValueError, match="truncated"):
        parse_body(body_bytes[: len(body_bytes) // 2])
    with pytest.raises(ValueError, match="truncated"):
        parse_body(body_bytes[:10])
    with pytest.raises(ValueError, match="not a glb"):
        parse_body(b"x" * 64)


def test_wrong_array_length_is_refused(body_bytes):
    def edit(g):
        uv = g["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"]
        g["accessors"][uv]["count"] -= 1
    with pytest.raises(ValueError, match=r"TEXCOORD_0 has 14897 entries, expected 14898 \(one per vertex\)"):
        parse_body(patched(body_bytes, edit))


def test_weights_not_summing_to_one_are_refused(body):
    bad = dataclasses.replace(body, skin_weights=body.skin_weights.copy())
    bad.skin_weights[7] *= 0.5
    with pytest.raises(ValueError, match="skin weights of vertex 7 sum to 0.5"):
        validate(bad)
    with pytest.raises(ValueError, match="skin weights of vertex 7"):
        to_glb_bytes(bad)


def test_parents_not_a_tree_are_refused(body_bytes):
    def two_parents(g):
        g["nodes"][1 + J["spine1"]]["children"].append(1 + J["left_knee"])  # knee under hip and spine1
    with pytest.raises(ValueError, match="not a tree"):
        parse_body(patched(body_bytes, two_parents))

    def cycle(g):  # pelvis made a child of the head: no root left
        g["nodes"][1 + J["head"]]["children"] = [1]
        g["scenes"][0]["nodes"] = [0]
    with pytest.raises(ValueError, match="not a tree"):
        parse_body(patched(body_bytes, cycle))
    with pytest.raises(ValueError, match="not a tree"):
        check_parents_tree([-1, 0, 3, 2])
    with pytest.raises(ValueError, match="2 roots"):
        check_parents_tree([-1, 0, -1])


def test_bind_pose_must_be_the_rest_pose(body_bytes):
    def edit(g):
        g["nodes"][1 + J["left_elbow"]]["translation"][0] += 0.01  # joint moved, bind matrices not
    with pytest.raises(ValueError, match="inverse bind matrices"):
        parse_body(patched(body_bytes, edit))


def test_morph_targets_need_names_and_joint_offsets(body_bytes):
    def edit(g):
        g["meshes"][0]["extras"]["jointOffsets"].pop()
    with pytest.raises(ValueError, match="2 morph targets but 2 targetNames and 1 jointOffsets"):
        parse_body(patched(body_bytes, edit))
