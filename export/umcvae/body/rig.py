"""Anny's 104-bone A-pose rig -> SMPL's 24 joints in a T-pose (numpy, build time only).

Rules (also recorded in the glb's asset.extras):
  weights: every anny bone's weight column is added to one SMPL joint (ANNY_BONE_TO_SMPL);
  joints: each SMPL joint sits at the head of one anny bone (or the mean of several heads);
  axes: anny (x, y, z) -> SMPL (x, z, -y): Y up, +Z forward, +X the body's left;
  T-pose: arms re-aimed along +-X, legs straight down, by skinning the mesh with rotations
  that take the A-pose bone directions to the T-pose ones; the result is the new rest.
"""
import re

import numpy as np

from umcvae.skeleton import NUM_JOINTS, SMPL_JOINTS, SMPL_PARENTS

J = {n: i for i, n in enumerate(SMPL_JOINTS)}


def smpl_joint_of_bone(label):
    """SMPL joint name that receives the weights of anny bone `label` (e.g. 'lowerarm02.L')."""
    base, side = (label.split(".") + [""])[:2]
    s = {"L": "left_", "R": "right_"}.get(side, "")
    table = [
        (r"root|pelvis|spine05", "pelvis"),  # pelvis.L/R run root -> hip: buttocks move with the pelvis
        (r"upperleg0[12]", s + "hip"),
        (r"lowerleg0[12]", s + "knee"),
        (r"foot", s + "ankle"),
        (r"toe\d-\d", s + "foot"),
        (r"spine0[43]", "spine1"),
        (r"spine02", "spine2"),
        (r"spine01", "spine3"),
        (r"neck0[123]", "neck"),
        (r"head|eye", "head"),  # eyes follow the head (SMPL has no eye joints)
        (r"clavicle|shoulder01", s + "collar"),  # shoulder01 is MakeHuman's clavicle tip, parent of the arm
        (r"upperarm0[12]", s + "shoulder"),
        (r"lowerarm0[12]", s + "elbow"),
        (r"wrist|metacarpal\d|finger1-1", s + "wrist"),  # palm + thumb base are rigid with the wrist
        (r"finger\d-\d", s + "hand"),  # remaining finger bones: SMPL's hand joint bends the fingers
    ]
    for pattern, joint in table:
        if re.fullmatch(pattern, base):
            return joint
    raise KeyError(f"anny bone {label!r} has no SMPL joint")


# SMPL joint -> anny bone(s) whose head (mean of heads) places it
JOINT_HEADS = {
    "pelvis": ["root"], "spine1": ["spine04"], "spine2": ["spine02"], "spine3": ["spine01"],
    "neck": ["neck01"], "head": ["head"],
    **{f"{s}_{k}": [f"{b}.{c}"] for s, c in (("left", "L"), ("right", "R")) for k, b in (
        ("hip", "upperleg01"), ("knee", "lowerleg01"), ("ankle", "foot"), ("collar", "clavicle"),
        ("shoulder", "upperarm01"), ("elbow", "lowerarm01"), ("wrist", "wrist"))},
    # ball of the foot / knuckles: where the toes / fingers hinge as one
    **{f"{s}_foot": [f"toe{i}-1.{c}" for i in range(1, 6)] for s, c in (("left", "L"), ("right", "R"))},
    **{f"{s}_hand": [f"finger{i}-1.{c}" for i in range(2, 6)] for s, c in (("left", "L"), ("right", "R"))},
}


def to_smpl_axes(x):
    """anny (x, y, z) [..., 3] (Z up, facing -Y) -> SMPL (x, z, -y) (Y up, facing +Z)."""
    x = np.asarray(x)
    return np.stack((x[..., 0], x[..., 2], -x[..., 1]), axis=-1)


def merge_weights(weights, labels):
    """[V, B] anny weights -> [V, 24] SMPL weights (column sums)."""
    out = np.zeros((weights.shape[0], NUM_JOINTS))
    for b, label in enumerate(labels):
        out[:, J[smpl_joint_of_bone(label)]] += weights[:, b]
    return out


def place_joints(bone_heads, labels):
    """[B, 3] bone heads -> [24, 3] SMPL joints (JOINT_HEADS)."""
    index = {l: i for i, l in enumerate(labels)}
    return np.stack([bone_heads[[index[b] for b in JOINT_HEADS[n]]].mean(0) for n in SMPL_JOINTS])


def shortest_arc(a, b):
    """Rotation matrix [3,3] taking direction a to direction b about their common normal."""
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis, c = np.cross(a, b), float(np.dot(a, b))
    s = np.linalg.norm(axis)
    if s < 1e-12:
        if c > 0:
            return np.eye(3)
        raise ValueError("opposite directions: rotation axis undefined")
    k = axis / s
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * kx + (1 - c) * kx @ kx


# T-pose chains: (joint, child whose direction is re-aimed, target direction in SMPL axes)
TPOSE_AIMS = [
    (f"{s}_{j}", f"{s}_{c}", np.array([sign, 0.0, 0.0]))
    for s, sign in (("left", 1.0), ("right", -1.0))
    for j, c in (("shoulder", "elbow"), ("elbow", "wrist"), ("wrist", "hand"))
] + [
    (f"{s}_{j}", f"{s}_{c}", np.array([0.0, -1.0, 0.0]))
    for s in ("left", "right") for j, c in (("hip", "knee"), ("knee", "ankle"))
]


def tpose_rotations(joints):
    """[24, 3] A-pose joints (SMPL axes) -> [24, 3, 3] GLOBAL rotations that make the T-pose.

    Down a chain each joint first inherits its parent's rotation, then the shortest arc that
    aims its bone at the target: the elbow straightens without twisting the forearm against
    the upper arm. The ankles and feet keep their rest orientation (identity) so the soles
    stay flat; torso, neck, head and collars are unchanged.
    """
    g = np.tile(np.eye(3), (NUM_JOINTS, 1, 1))
    aims = {J[j]: (J[c], t) for j, c, t in TPOSE_AIMS}
    for j in range(NUM_JOINTS):  # parents come first in SMPL order
        p = SMPL_PARENTS[j]
        if j in aims:
            c, target = aims[j]
            d = g[p] @ (joints[c] - joints[j])  # g[p] is identity above the chains
            g[j] = shortest_arc(d, target) @ g[p]
        elif SMPL_JOINTS[j].endswith("hand"):
            g[j] = g[p]
    return g


def repose(vertices, weights, joints, global_rot):
    """Skins rest vertices [V,3] with dense weights [V,24] by global rotations [24,3,3] about the
    joints [24,3] (forward kinematics from the root); returns (vertices [V,3], joints [24,3])."""
    new_joints = joints.copy()
    for j in range(1, NUM_JOINTS):
        p = SMPL_PARENTS[j]
        new_joints[j] = new_joints[p] + global_rot[p] @ (joints[j] - joints[p])
    # per joint: v -> R_j (v - J_j) + J'_j, blended by the weights
    moved = np.einsum("jab,vb->vja", global_rot, vertices) + (new_joints - np.einsum("jab,jb->ja", global_rot, joints))
    return np.einsum("vj,vja->va", weights, moved), new_joints


def top_k_weights(weights, k=4):
    """[V, 24] dense -> (indices [V,k] int64, weights [V,k] float64 renormalised to sum 1).

    Indices of equal weights are ordered by joint index (stable sort) so builds are reproducible.
    """
    order = np.argsort(-weights, axis=1, kind="stable")[:, :k]
    w = np.take_along_axis(weights, order, axis=1)
    total = w.sum(1, keepdims=True)
    if (total <= 0).any():
        raise ValueError(f"{int((total <= 0).sum())} vertices have no skin weight")
    w = w / total
    order = np.where(w > 0, order, 0)  # unused slots point at the pelvis with weight 0
    return order, w


def anny_to_smpl_tpose(rest):
    """anny rest dict (anny_source.anny_rest) -> dict(vertices [V,3], joints [24,3], weights [V,24])
    in SMPL axes, T-pose, soles at y = 0, pelvis at x = z = 0."""
    vertices = to_smpl_axes(rest["vertices"])
    joints = place_joints(to_smpl_axes(rest["bone_heads"]), rest["bone_labels"])
    weights = merge_weights(rest["weights"], rest["bone_labels"])
    g = tpose_rotations(joints)
    vertices, joints = repose(vertices, weights, joints, g)
    shift = np.array([joints[0, 0], vertices[:, 1].min(), joints[0, 2]])
    return {"vertices": vertices - shift, "joints": joints - shift, "weights": weights}
