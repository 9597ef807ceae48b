"""python -m umcvae.body.build [--out public/models/body.glb]

Builds the shipped body from anny's default shape (needs export/requirements-body.txt; the
tests and everything downstream read the committed glb instead). Same inputs -> same bytes:
every array is rounded to a fixed grid before the float32 cast so last-bit noise in anny's
float64 arithmetic cannot change the file.
"""
import argparse
import hashlib
import os

import numpy as np

from umcvae.body.asset import BodyAsset, leg_length_m, pelvis_height_m, write_body
from umcvae.body.rig import JOINT_HEADS, anny_to_smpl_tpose, smpl_joint_of_bone, top_k_weights
from umcvae.cli import command
from umcvae.skeleton import SMPL_JOINTS, SMPL_PARENTS

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
DEFAULT_OUT = os.path.join(REPO, "public", "models", "body.glb")
# Shape blend shapes: name -> anny phenotype. Shape value s in [-1, 1] <-> phenotype 0.5 + 0.5 s.
SHAPES = {"height": "height", "weight": "weight"}
POSITION_DECIMALS = 6  # 1 um grid: coarser than float32's 0.06 um spacing at 1 m, so each value is stable
WEIGHT_DECIMALS = 6

LICENSE = "CC0-1.0"
COPYRIGHT = ("Body mesh, UVs, skin weights and shape targets: CC0 1.0, derived from the MakeHuman / MPFB2 "
             "base mesh and rig data shipped in the anny 0.6.2 package (NAVER; anny code Apache-2.0).")


def split_uv_seams(faces, uv_faces):
    """One glTF vertex per (position, uv) pair. Returns (source vertex [V'], uv index [V'], faces [F,3]).

    Vertex v keeps slot v with its smallest uv index; its other uv pairs are appended after all
    original vertices, in (vertex, uv) order, so [0, num_positions) are the unique positions."""
    n = int(faces.max()) + 1
    pairs = np.unique(np.stack((faces.reshape(-1), uv_faces.reshape(-1)), 1), axis=0)  # sorted (v, uv)
    first = np.ones(len(pairs), bool)
    first[1:] = pairs[1:, 0] != pairs[:-1, 0]
    if first.sum() != n:
        raise ValueError("some vertices are used by no face")
    slot = np.empty(len(pairs), np.int64)
    slot[first] = pairs[first, 0]
    slot[~first] = n + np.arange((~first).sum())
    source = np.empty(len(pairs), np.int64)
    uv_index = np.empty(len(pairs), np.int64)
    source[slot], uv_index[slot] = pairs[:, 0], pairs[:, 1]
    key = faces.reshape(-1) * (uv_faces.max() + 1) + uv_faces.reshape(-1)
    pair_key = pairs[:, 0] * (uv_faces.max() + 1) + pairs[:, 1]
    new_faces = slot[np.searchsorted(pair_key, key)].reshape(-1, 3)
    return source, uv_index, new_faces


def build_asset(model=None):
    """anny -> BodyAsset (default shape, T-pose) plus a dict of build statistics."""
    from umcvae.body.anny_source import ANNY_VERSION, anny_rest, load_anny_model
    model = model or load_anny_model()
    base_rest = anny_rest(model)
    base = anny_to_smpl_tpose(base_rest)
    shape_v, shape_j = [], []
    for name, phenotype in SHAPES.items():
        lo = anny_to_smpl_tpose(anny_rest(model, **{phenotype: 0.0}))
        hi = anny_to_smpl_tpose(anny_rest(model, **{phenotype: 1.0}))
        # secant over the whole range: s = +-1 reproduces anny's extremes (exactly for height,
        # which is linear in anny; weight has a kink at 0.5, so in between it is an average slope)
        shape_v.append((hi["vertices"] - lo["vertices"]) / 2)
        shape_j.append((hi["joints"] - lo["joints"]) / 2)

    source, uv_index, faces = split_uv_seams(base_rest["faces"], base_rest["uv_faces"])
    skin_joints, skin_weights = top_k_weights(base["weights"], 4)
    kept = np.take_along_axis(base["weights"], skin_joints, 1).sum(1) / base["weights"].sum(1)
    uvs = base_rest["uvs"][uv_index]

    q = lambda a, d=POSITION_DECIMALS: np.round(a, d).astype(np.float32)  # noqa: E731
    w = q(skin_weights[source], WEIGHT_DECIMALS)
    w[np.arange(len(w)), w.argmax(1)] += np.float32(1.0) - w.sum(1, dtype=np.float32)  # exact sum in float32
    merge = {}
    for label in base_rest["bone_labels"]:
        merge.setdefault(smpl_joint_of_bone(label), []).append(label)
    asset = BodyAsset(
        vertices=q(base["vertices"][source]), faces=faces, uvs=q(uvs), joints_rest=q(base["joints"]),
        parents=SMPL_PARENTS, skin_joints=skin_joints[source], skin_weights=w,
        shape_names=list(SHAPES), shape_vertex_dirs=q(np.stack(shape_v)[:, source]),
        shape_joint_dirs=q(np.stack(shape_j)), unique_vertex_count=len(base["vertices"]),
        info={
            "copyright": COPYRIGHT,
            "license": LICENSE,
            "credits": "MakeHuman / MPFB2 (CC0 data); anny by NAVER Corp. (Apache-2.0 code, "
                       "https://github.com/naver/anny); rigged to SMPL's 24-joint layout by umcvae.body.build.",
            "source": {"package": "anny", "version": ANNY_VERSION, "phenotype": "default (all 0.5)"},
            "shapeUnits": {n: f"1 = anny {p} 1.0, -1 = anny {p} 0.0, 0 = default 0.5" for n, p in SHAPES.items()},
            "jointPlacement": {n: JOINT_HEADS[n] for n in SMPL_JOINTS},
            "weightMerge": {n: merge.get(n, []) for n in SMPL_JOINTS},
            "restPose": "T-pose: arms along +-X, legs straight down, ankles/feet unrotated; eyes and "
                        "tongue kept, skinned to head",
        },
    )
    asset.info["restLegLength_m"] = round(leg_length_m(asset), 6)
    asset.info["restPelvisHeight_m"] = round(pelvis_height_m(asset), 6)
    stats = {"min_kept_weight": float(kept.min()), "height_m": float(asset.vertices[:, 1].max())}
    return asset, stats


@command
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=DEFAULT_OUT)
    args = parser.parse_args(argv)
    asset, stats = build_asset()
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    data = write_body(asset, args.out)
    print(f"wrote {args.out}: {len(data)} bytes, sha256 {hashlib.sha256(data).hexdigest()}")
    print(f"{asset.num_vertices} vertices ({asset.unique_vertex_count} unique positions), {len(asset.faces)} "
          f"triangles, shapes {asset.shape_names}; height {stats['height_m']:.3f} m, leg length "
          f"{asset.info['restLegLength_m']:.3f} m, pelvis height {asset.info['restPelvisHeight_m']:.3f} m, "
          f"top-4 keeps >= {stats['min_kept_weight']:.3f} of every vertex's weight")


if __name__ == "__main__":
    raise SystemExit(main())
