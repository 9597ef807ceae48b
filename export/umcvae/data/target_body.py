"""Rest joints of the target body: read from public/models/body.glb, else a documented default.

The retargeting needs three things from the body the motion will drive: the rest directions of
its limb bones (so a source T-pose lands on identity rotations), its leg length (to scale root
translation) and its rest pelvis height (translation Y is stored relative to it).

body.glb contract (docs/architecture.md): 24 joint nodes named as SMPL_JOINTS, hierarchy =
SMPL_PARENTS, rest = T-pose, nodes carry translations only, metres, soles at y = 0. Only the glTF
JSON chunk is read (node names, children, translations), so this works without the body code.
"""
from __future__ import annotations

import json
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from umcvae.skeleton import SMPL_JOINTS, SMPL_PARENTS

# repo root = three levels above export/umcvae/data/
DEFAULT_BODY_PATH = Path(__file__).resolve().parents[3] / "public" / "models" / "body.glb"

# Default when no body asset exists: SMPL's neutral template joints (rounded, from memory of
# the J_regressor output on the template; good to about a centimetre), shifted so that the
# soles are at y = 0 (template sole height taken as -1.16 m). Metres, Y up, +Z forward, +X left.
_SMPL_NEUTRAL_TEMPLATE = np.array([
    [-0.002, -0.223, 0.028], [0.070, -0.314, 0.024], [-0.068, -0.315, 0.022],
    [-0.003, -0.104, 0.004], [0.103, -0.670, 0.011], [-0.106, -0.676, 0.014],
    [0.006, 0.026, 0.030], [0.089, -1.084, -0.029], [-0.092, -1.081, -0.033],
    [0.002, 0.078, 0.033], [0.114, -1.147, 0.088], [-0.114, -1.142, 0.092],
    [-0.001, 0.286, -0.012], [0.080, 0.188, 0.020], [-0.074, 0.188, 0.016],
    [0.004, 0.355, 0.046], [0.173, 0.224, 0.000], [-0.171, 0.223, -0.009],
    [0.435, 0.207, -0.020], [-0.427, 0.210, -0.035], [0.683, 0.220, -0.023],
    [-0.682, 0.221, -0.038], [0.762, 0.213, -0.037], [-0.761, 0.215, -0.045],
])
DEFAULT_REST_JOINTS = _SMPL_NEUTRAL_TEMPLATE - np.array([0.0, -1.16, 0.0])


@dataclass(frozen=True)
class TargetBody:
    """rest_joints [24, 3] world rest positions (metres, soles at y = 0); source: where from."""

    rest_joints: np.ndarray
    source: str

    def leg_length(self) -> float:
        """Mean over both legs of hip-knee + knee-ankle rest bone lengths (metres)."""
        j = self.rest_joints
        idx = SMPL_JOINTS.index
        total = 0.0
        for side in ("left", "right"):
            hip, knee, ankle = (j[idx(f"{side}_{n}")] for n in ("hip", "knee", "ankle"))
            total += np.linalg.norm(knee - hip) + np.linalg.norm(ankle - knee)
        return total / 2.0

    @property
    def pelvis_height(self) -> float:
        """Rest pelvis height above the soles (metres)."""
        return float(self.rest_joints[0, 1])

    def bone_direction(self, a: str, b: str) -> np.ndarray:
        """Unit rest direction from SMPL joint a to SMPL joint b."""
        d = self.rest_joints[SMPL_JOINTS.index(b)] - self.rest_joints[SMPL_JOINTS.index(a)]
        return d / np.linalg.norm(d)


def read_glb_rest_joints(path) -> np.ndarray:
    """[24, 3] world rest joint positions from a body.glb's node translations (JSON chunk only)."""
    data = Path(path).read_bytes()
    magic, _version, _length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF":
        raise ValueError(f"{path}: not a binary glTF file")
    chunk_len, chunk_type = struct.unpack_from("<II", data, 12)
    if chunk_type != 0x4E4F534A:  # 'JSON'
        raise ValueError(f"{path}: first glTF chunk is not JSON")
    gltf = json.loads(data[20:20 + chunk_len].decode("utf-8"))
    nodes = gltf.get("nodes", [])
    by_name = {n.get("name"): k for k, n in enumerate(nodes)}
    missing = [n for n in SMPL_JOINTS if n not in by_name]
    if missing:
        raise ValueError(f"{path}: joint nodes missing: {missing}")
    local = np.array([nodes[by_name[n]].get("translation", [0.0, 0.0, 0.0]) for n in SMPL_JOINTS])
    world = np.zeros((24, 3))
    for j, p in enumerate(SMPL_PARENTS):
        world[j] = local[j] + (world[p] if p >= 0 else 0.0)
    # The pelvis node may sit under a scene/armature node with its own translation.
    parent_of = {c: k for k, n in enumerate(nodes) for c in n.get("children", [])}
    k = parent_of.get(by_name["pelvis"])
    while k is not None:
        world += np.asarray(nodes[k].get("translation", [0.0, 0.0, 0.0]))
        k = parent_of.get(k)
    return world


def load_target_body(path=DEFAULT_BODY_PATH) -> TargetBody:
    """The body asset's rest joints if the file exists, else DEFAULT_REST_JOINTS."""
    path = Path(path)
    if path.is_file():
        return TargetBody(read_glb_rest_joints(path), str(path))
    return TargetBody(DEFAULT_REST_JOINTS.copy(), "default (approximate SMPL neutral rest joints)")
