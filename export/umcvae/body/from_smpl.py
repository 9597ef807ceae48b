"""python -m umcvae.body.from_smpl PATH [--out public/models/user/body.glb] [--betas 4]

Converts a user's own SMPL model file (npz with SMPL's standard keys) into the body asset format,
so researchers who hold an SMPL license can view motions on it. The output lands in the
git-ignored public/models/user/, which the page prefers over the default body when present.
SMPL's licence forbids redistribution: never commit the input or the output.

What carries over: v_template, f, weights (top 4 per vertex, renormalised), J_regressor (rest
joints and per-joint shape offsets), kintree_table (must be SMPL's 24-joint tree), the first
`--betas` shapedirs as shape targets. posedirs (pose correctives) are read but not used: the
asset format, three.js's SkinnedMesh and the torch module are all plain linear blend skinning.
SMPL already uses our axes (Y up, +Z forward, +X the body's left) and a T-pose rest with
world-aligned joint frames; only the soles are moved to y = 0.
"""
import argparse
import os

import numpy as np

from umcvae.body.asset import BodyAsset, write_body
from umcvae.body.rig import top_k_weights
from umcvae.cli import command
from umcvae.skeleton import NUM_JOINTS, SMPL_PARENTS

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
DEFAULT_OUT = os.path.join(REPO, "public", "models", "user", "body.glb")
REQUIRED_KEYS = ("v_template", "f", "weights", "J_regressor", "kintree_table", "shapedirs")


def _dense(a):
    """J_regressor may be stored as a scipy sparse matrix (pickled object array) or dense."""
    if a.dtype == object:
        a = a.item()
    return np.asarray(a.toarray() if hasattr(a, "toarray") else a, dtype=np.float64)


def smpl_to_asset(npz, num_betas=4):
    """Mapping with SMPL's npz keys -> BodyAsset (no UVs). ValueError names a missing or odd key."""
    missing = [k for k in REQUIRED_KEYS if k not in npz]
    if missing:
        raise ValueError(f"SMPL file lacks keys {missing} (needs {list(REQUIRED_KEYS)})")
    v = np.asarray(npz["v_template"], dtype=np.float64)
    faces = np.asarray(npz["f"], dtype=np.int64)
    weights = np.asarray(npz["weights"], dtype=np.float64)
    regressor = _dense(npz["J_regressor"])
    kintree = np.asarray(npz["kintree_table"]).astype(np.int64)
    shapedirs = np.asarray(npz["shapedirs"], dtype=np.float64)
    n = len(v)
    if weights.shape != (n, NUM_JOINTS):
        raise ValueError(f"SMPL weights have shape {weights.shape}, expected ({n}, {NUM_JOINTS})")
    if regressor.shape != (NUM_JOINTS, n):
        raise ValueError(f"SMPL J_regressor has shape {regressor.shape}, expected ({NUM_JOINTS}, {n})")
    if shapedirs.ndim != 3 or shapedirs.shape[:2] != (n, 3):
        raise ValueError(f"SMPL shapedirs have shape {shapedirs.shape}, expected ({n}, 3, B)")
    parents = tuple(int(p) if 0 <= p < NUM_JOINTS else -1 for p in kintree[0])  # root: 2**32-1 or -1
    if parents != SMPL_PARENTS:
        raise ValueError(f"SMPL kintree_table parents {list(parents)} differ from SMPL_PARENTS")
    num_betas = min(num_betas, shapedirs.shape[2])
    dirs = np.transpose(shapedirs[:, :, :num_betas], (2, 0, 1))  # [S, V, 3]
    joints = regressor @ v
    joint_dirs = np.einsum("jv,svc->sjc", regressor, dirs)
    skin_joints, skin_weights = top_k_weights(weights, 4)
    sole = np.array([0.0, v[:, 1].min(), 0.0])
    return BodyAsset(
        vertices=(v - sole).astype(np.float32), faces=faces, uvs=None,
        joints_rest=(joints - sole).astype(np.float32), parents=SMPL_PARENTS,
        skin_joints=skin_joints, skin_weights=skin_weights.astype(np.float32),
        shape_names=[f"beta{i}" for i in range(num_betas)], shape_vertex_dirs=dirs.astype(np.float32),
        shape_joint_dirs=joint_dirs.astype(np.float32),
        info={"copyright": "Converted from the user's own SMPL model file: SMPL licence terms apply, "
                           "do not redistribute.",
              "license": "SMPL model license (user-supplied, not redistributable)",
              "source": {"converter": "umcvae.body.from_smpl", "betas": num_betas,
                         "posedirs": "ignored (linear blend skinning only)"}},
    )


@command
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("path", help="SMPL model .npz (v_template, f, weights, J_regressor, kintree_table, shapedirs)")
    parser.add_argument("--out", default=DEFAULT_OUT)
    parser.add_argument("--betas", type=int, default=4, help="how many leading betas become shape targets (>= 2)")
    args = parser.parse_args(argv)
    if args.betas < 1:
        parser.error("--betas must be >= 1")
    with np.load(args.path, allow_pickle=True) as npz:  # J_regressor is often a pickled sparse matrix
        asset = smpl_to_asset(npz, args.betas)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    data = write_body(asset, args.out)
    print(f"wrote {args.out}: {len(data)} bytes, {asset.num_vertices} vertices, shapes {asset.shape_names}")


if __name__ == "__main__":
    raise SystemExit(main())
