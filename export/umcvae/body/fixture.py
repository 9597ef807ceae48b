"""python -m umcvae.body.fixture: golden skinning results for the TypeScript parity tests.

Writes tests/fixtures/body/skinning.json: a few random poses (random rotations of every joint,
up to ~70 degrees, plus a root translation) and shapes, the 24 joints they produce and the
vertices at a fixed sample of indices, skinned by umcvae.body.lbs in float64 from the committed
body.glb (whose sha256 is recorded so a stale fixture is detected).
"""
import argparse
import hashlib
import json
import os

import numpy as np
import torch

from umcvae.body.model import BodyModel
from umcvae.body.rotation import matrix_to_rot6d
from umcvae.cli import command
from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BODY = os.path.join(REPO, "public", "models", "body.glb")
OUT = os.path.join(REPO, "tests", "fixtures", "body", "skinning.json")
NUM_POSES, NUM_SAMPLED_VERTICES, SEED = 4, 256, 3


def random_rotations(rng, n, max_angle_rad):
    """[n,3,3] rotations about uniform random axes by uniform angles in [0, max_angle_rad]."""
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    angle = rng.uniform(0, max_angle_rad, size=(n, 1, 1))
    k = np.zeros((n, 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
    k = k - k.transpose(0, 2, 1)
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def make_fixture(body_path=BODY, seed=SEED):
    rng = np.random.default_rng(seed)
    model = BodyModel(body_path, dtype=torch.float64)
    rot = random_rotations(rng, NUM_POSES * NUM_JOINTS, 1.2).reshape(NUM_POSES, NUM_JOINTS, 3, 3)
    pose = np.zeros((NUM_POSES, POSE_CHANNELS))
    pose[:, :NUM_JOINTS * 6] = matrix_to_rot6d(torch.from_numpy(rot)).reshape(NUM_POSES, -1).numpy()
    # the raw 6D a network emits is not orthonormal: perturb it so Gram-Schmidt is exercised too
    pose[:, :NUM_JOINTS * 6] += rng.normal(scale=0.05, size=(NUM_POSES, NUM_JOINTS * 6))
    pose[:, NUM_JOINTS * 6:] = rng.uniform(-0.5, 0.5, size=(NUM_POSES, 3))
    shape = rng.uniform(-1, 1, size=(NUM_POSES, model.num_shapes))
    shape[0] = 0.0  # one default-shape case
    idx = np.sort(rng.choice(model.asset.num_vertices, NUM_SAMPLED_VERTICES, replace=False))
    with torch.no_grad():
        joints, vertices = model(torch.from_numpy(pose), torch.from_numpy(shape))
    with open(body_path, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    r = lambda a: np.round(np.asarray(a), 9).tolist()  # noqa: E731  (1e-9 m: far inside the 1e-5 test tolerance)
    return {
        "about": "umcvae.body.fixture: float64 skinning of public/models/body.glb; TS parity reference",
        "bodySha256": sha,
        "shapeNames": model.shape_names,
        "poses": r(pose), "shapes": r(shape), "vertexIndices": idx.tolist(),
        "joints": r(joints.numpy()), "vertices": r(vertices.numpy()[:, idx]),
    }


@command
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--body", default=BODY)
    parser.add_argument("--out", default=OUT)
    args = parser.parse_args(argv)
    fixture = make_fixture(args.body)
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(fixture, f, separators=(",", ":"))
        f.write("\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    raise SystemExit(main())
