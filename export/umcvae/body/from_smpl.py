"""python -m umcvae.body.from_smpl PATH [--out public/models/user/body.glb] [--betas 4]

Converts a user's own SMPL model file (npz with SMPL's standard keys, or SMPL's .pkl, read without
running anything it holds: umcvae.body.smpl_file) into the body asset format,
so researchers who hold an SMPL license can view motions on it. The output lands in the
git-ignored public/models/user/, which the page prefers over the default body when present.
SMPL's licence forbids redistribution: never commit the input or the output.

What carries over: v_template, f, weights (top 4 per vertex, renormalised), J_regressor (rest
joints and per-joint shape offsets), kintree_table (must be SMPL's 24-joint tree), the first
`--betas` shapedirs as shape targets. posedirs (pose correctives) are not read: the
asset format, three.js's SkinnedMesh and the torch module are all plain linear blend skinning.
SMPL already uses our axes (Y up, +Z forward, +X the body's left) and a T-pose rest with
world-aligned joint frames; only the soles are moved to y = 0.
"""
import argparse
import os

import numpy as np

from umcvae.body.asset import BodyAsset, write_body
from umcvae.body.rig import top_k_weights
from umcvae.body.smpl_file import read_smpl
from umcvae.cli import command
from umcvae.errors import InputError
from umcvae.skeleton import NUM_JOINTS, SMPL_PARENTS

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
DEFAULT_OUT = os.path.join(REPO, "public", "models", "user", "body.glb")
REQUIRED_KEYS = ("v_template", "f", "weights", "J_regressor", "kintree_table", "shapedirs")


def smpl_to_asset(npz, num_betas=4):
    """Mapping with SMPL's npz keys -> BodyAsset (no UVs). ValueError names a missing or odd key."""
    missing = [k for k in REQUIRED_KEYS if k not in npz]
    if missing:
        raise ValueError(f"SMPL file lacks keys {missing} (needs {list(REQUIRED_KEYS)})")
    v = np.asarray(npz["v_template"], dtype=np.float64)
    faces = np.asarray(npz["f"], dtype=np.int64)
    weights = np.asarray(npz["weights"], dtype=np.float64)
    regressor = np.asarray(npz["J_regressor"], dtype=np.float64)
    kintree = np.asarray(npz["kintree_table"]).astype(np.int64)
    shapedirs = np.asarray(npz["shapedirs"], dtype=np.float64)
    n = len(v)
    if v.ndim != 2 or v.shape[1] != 3:
        raise ValueError(f"SMPL v_template has shape {v.shape}, expected (V, 3)")
    if faces.ndim != 2 or faces.shape[1] != 3 or (faces.size and (faces.min() < 0 or faces.max() >= n)):
        raise ValueError(f"SMPL f has shape {faces.shape} or indices outside 0..{n - 1}, expected (F, 3) vertex indices")
    if kintree.ndim != 2 or kintree.shape != (2, NUM_JOINTS):
        raise ValueError(f"SMPL kintree_table has shape {kintree.shape}, expected (2, {NUM_JOINTS})")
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
    parser.add_argument("path", help="SMPL model .npz of plain arrays (v_template, f, weights, J_regressor, "
                                     "kintree_table, shapedirs) or SMPL's .pkl")
    parser.add_argument("--out", default=DEFAULT_OUT, help="the .glb file to write")
    parser.add_argument("--betas", type=int, default=4, help="how many leading betas become shape targets (>= 2)")
    args = parser.parse_args(argv)
    if args.betas < 2:
        raise ValueError(f"--betas: {args.betas}, expected a whole number >= 2")
    if os.path.isdir(args.out):
        raise InputError(args.out, "is a folder, expected the path of the .glb file to write (--out DIR/body.glb)")
    arrays = read_smpl(args.path, REQUIRED_KEYS)
    try:
        asset = smpl_to_asset(arrays, args.betas)
    except ValueError as e:
        raise InputError(args.path, str(e)) from None
    data = write_body(asset, args.out)
    print(f"wrote {args.out}: {len(data)} bytes, {asset.num_vertices} vertices, shapes {asset.shape_names}")


if __name__ == "__main__":
    raise SystemExit(main())
