"""Bring-your-own-SMPL conversion on a synthetic file with SMPL's key layout and array shapes."""
import numpy as np
import pytest
import torch

from umcvae.body.asset import load_body
from umcvae.body.from_smpl import main, smpl_to_asset
from umcvae.body.model import BodyModel
from umcvae.body.rotation import matrix_to_rot6d
from umcvae.skeleton import SMPL_PARENTS

V, F, NUM_BETAS = 6890, 13776, 10


def synthetic_smpl(seed=0):
    """Random body with SMPL's npz layout: vertices scattered around 24 joints, each vertex skinned
    to its own joint and its parent. Not a human shape, only SMPL's keys, dtypes and shapes."""
    rng = np.random.default_rng(seed)
    joints = rng.uniform(-0.5, 0.5, size=(24, 3)) + np.array([0.0, -0.3, 0.0])
    owner = np.arange(V) % 24
    v = joints[owner] + rng.normal(scale=0.03, size=(V, 3))
    weights = np.zeros((V, 24))
    weights[np.arange(V), owner] = 0.7
    parent = np.array([max(p, 0) for p in SMPL_PARENTS])[owner]
    weights[np.arange(V), parent] += 0.3
    regressor = np.zeros((24, V))
    regressor[owner, np.arange(V)] = 1.0
    regressor /= regressor.sum(1, keepdims=True)
    kintree = np.array([[2**32 - 1] + list(SMPL_PARENTS[1:]), list(range(24))], dtype=np.uint32)
    return {
        "v_template": v, "f": rng.integers(0, V, size=(F, 3)).astype(np.uint32), "weights": weights,
        "J_regressor": regressor, "kintree_table": kintree,
        "shapedirs": rng.normal(scale=0.01, size=(V, 3, NUM_BETAS)),
        "posedirs": np.zeros((V, 3, 207)),
    }


def test_cli_writes_a_loadable_asset(tmp_path):
    src = tmp_path / "SMPL_FAKE.npz"
    np.savez(src, **synthetic_smpl())
    out = tmp_path / "user" / "body.glb"
    main([str(src), "--out", str(out), "--betas", "3"])
    asset = load_body(out)
    smpl = synthetic_smpl()
    sole = smpl["v_template"][:, 1].min()
    assert asset.num_vertices == V and asset.faces.shape == (F, 3) and asset.uvs is None
    assert asset.shape_names == ["beta0", "beta1", "beta2"]
    expect_j = smpl["J_regressor"] @ smpl["v_template"] - [0, sole, 0]
    assert np.allclose(asset.joints_rest, expect_j, atol=1e-6)
    assert np.allclose(asset.shape_joint_dirs[1], smpl["J_regressor"] @ smpl["shapedirs"][:, :, 1], atol=1e-6)
    assert abs(asset.vertices[:, 1].min()) < 1e-6


def test_posed_synthetic_matches_plain_smpl_lbs():
    """Our skinning of the converted asset equals SMPL's formula (two influences, kept exactly)."""
    smpl = synthetic_smpl(1)
    asset = smpl_to_asset(smpl, num_betas=2)
    model = BodyModel(asset, dtype=torch.float64)
    rng = np.random.default_rng(2)
    rot = np.linalg.qr(rng.normal(size=(24, 3, 3)))[0]
    rot *= np.sign(np.linalg.det(rot))[:, None, None]
    pose = np.zeros((1, 147))
    pose[0, :144] = matrix_to_rot6d(torch.from_numpy(rot)).reshape(-1).numpy()
    beta = np.array([[0.5, -1.0]])
    joints, verts = model(torch.from_numpy(pose), torch.from_numpy(beta))
    # reference: SMPL with betas, no pose correctives, soles shifted as the converter does
    sole = np.array([0, smpl["v_template"][:, 1].min(), 0])
    v_shaped = smpl["v_template"] + smpl["shapedirs"][:, :, :2] @ beta[0] - sole
    j = smpl["J_regressor"] @ v_shaped
    g, t = [None] * 24, [None] * 24
    for k, p in enumerate(SMPL_PARENTS):
        g[k] = rot[k] if p < 0 else g[p] @ rot[k]
        t[k] = j[k] if p < 0 else t[p] + g[p] @ (j[k] - j[p])
    a = np.stack([np.hstack([g[k], (t[k] - g[k] @ j[k])[:, None]]) for k in range(24)])
    blended = np.einsum("vj,jab->vab", smpl["weights"], a)
    ref = np.einsum("vab,vb->va", blended[:, :, :3], v_shaped) + blended[:, :, 3]
    assert np.allclose(joints[0].numpy(), np.stack(t), atol=1e-5)
    assert np.allclose(verts[0].numpy(), ref, atol=1e-5)


def test_wrong_tree_or_missing_keys_are_refused():
    smpl = synthetic_smpl()
    bad = dict(smpl, kintree_table=np.array([[2**32 - 1, 0, 0, 1] + list(SMPL_PARENTS[4:]), list(range(24))]))
    with pytest.raises(ValueError, match="differ from SMPL_PARENTS"):
        smpl_to_asset(bad)
    with pytest.raises(ValueError, match="lacks keys"):
        smpl_to_asset({k: v for k, v in smpl.items() if k != "J_regressor"})
    with pytest.raises(ValueError, match="weights have shape"):
        smpl_to_asset(dict(smpl, weights=smpl["weights"][:, :23]))
