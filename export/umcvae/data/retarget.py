"""Retarget a source skeleton's motion (a parsed BVH) to SMPL-24 local rotations.

Method (keeps every rotation the source recorded, twist included):
  1. Rest correction. For each mapped source joint s, A_s = its global orientation in a T-pose of
     the SOURCE skeleton built from the joint map (umcvae.data.joint_maps): the bone is aimed at
     the target's T-pose direction and a second axis fixes the twist. In that T-pose every SMPL
     joint frame must be world-aligned, so the correction from source frame to SMPL frame is A_s^T.
  2. Global orientation of SMPL joint j driven by source joint s:  G_j = M @ G_src_s @ A_s^T
     (M = source world axes -> SMPL axes; identity for Bandai). When the source stands in its
     T-pose, G_j = I: the identity is the T-pose, SMPL's convention.
  3. SMPL joints without a source joint (rule "parent": spine3, left_hand, right_hand) take their
     parent's global orientation, i.e. an identity local rotation.
  4. Local rotations: L_j = G_parent(j)^T @ G_j.
Then each clip is put in canonical form (root XZ at the origin, heading +Z in frame 0, a rotation
about Y), resampled (slerp) to the target fps, and its root translation converted to metres and
scaled by target leg length / source leg length, where leg length = hip-knee + knee-ankle
(the segments whose swing makes the stride; ankle heights are rig conventions, not stride).

Why this reproduces the source: a fidelity skeleton with the SMPL tree, the source's bone
lengths and rest offsets o_j = A_s(parent) @ t_s (t_s = the source OFFSET) gives
G_parent @ o_j = M @ G_src_parent @ t_s, which is exactly the source's forward kinematics.
measure_fidelity checks it numerically after the float32 6D round trip.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from umcvae.body.rotation import matrix_to_rot6d_np, rot6d_to_matrix_np
from umcvae.data.bvh import BVHMotion, forward_kinematics
from umcvae.data.joint_maps import SkeletonMap
from umcvae.data.target_body import TargetBody
from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS, SMPL_JOINTS, SMPL_PARENTS

_AXES = {"+X": (1, 0, 0), "-X": (-1, 0, 0), "+Y": (0, 1, 0), "-Y": (0, -1, 0),
         "+Z": (0, 0, 1), "-Z": (0, 0, -1)}


def _frame(aim: np.ndarray, up: np.ndarray) -> np.ndarray:
    """Orthonormal frame [aim, up', aim x up'] as columns (up orthogonalised against aim)."""
    a = aim / np.linalg.norm(aim)
    u = up - np.dot(up, a) * a
    n = np.linalg.norm(u)
    if n < 1e-6:
        raise ValueError(f"up axis {up} is parallel to aim {aim}")
    u = u / n
    return np.stack([a, u, np.cross(a, u)], axis=1)


@dataclass
class SkeletonRetarget:
    """Everything about one source skeleton that does not depend on the frames.

    source_index [24] int: source joint driving each SMPL joint (-1 = rule "parent")
    anchor_index [24] int: source joint whose orientation each SMPL joint uses (its own or,
                 for unmapped joints, the nearest mapped SMPL ancestor's)
    rest_source  [24, 3, 3] A_s for each SMPL joint's anchor (identity-free T-pose orientation)
    rest_offsets [24, 3] fidelity skeleton: rest offset of each SMPL joint from its SMPL parent,
                 world-aligned, SOURCE units (zero for unmapped joints)
    source_leg   source leg length (source units), mean of hip-knee + knee-ankle over both legs
    """

    smap: SkeletonMap
    target: TargetBody
    names: list
    source_index: np.ndarray
    anchor_index: np.ndarray
    rest_source: np.ndarray
    rest_offsets: np.ndarray
    source_leg: float

    @property
    def translation_scale(self) -> float:
        """Target leg length / source leg length (both in metres)."""
        return self.target.leg_length() / (self.source_leg * self.smap.metres)

    @property
    def mapped(self) -> np.ndarray:
        """[24] bool: SMPL joints with a source joint (the ones fidelity is measured on)."""
        return self.source_index >= 0


def build_skeleton_retarget(motion: BVHMotion, smap: SkeletonMap, target: TargetBody):
    """Rest corrections and fidelity skeleton for the skeleton of `motion` (see module doc)."""
    src = np.full(NUM_JOINTS, -1, np.int64)
    rest = np.zeros((NUM_JOINTS, 3, 3))
    for j, (smpl, sname, aim_l, aim_w, up_l, up_w) in enumerate(smap.rows):
        if sname is None:
            continue
        s = motion.index(sname)
        src[j] = s
        if aim_l in _AXES:
            aim_local = np.asarray(_AXES[aim_l], np.float64)
        else:
            child = motion.index(aim_l)
            if motion.parents[child] != s:
                raise ValueError(f"{smap.name}: {aim_l} is not a child of {sname}")
            aim_local = motion.offsets[child]
        if isinstance(aim_w, str):
            if not aim_w.startswith("smpl:"):
                raise ValueError(f"{smap.name}: bad aim target {aim_w!r} for {smpl}")
            aim_world = target.bone_direction(smpl, aim_w[5:])
        else:
            aim_world = np.asarray(aim_w, np.float64)
        up_local = np.asarray(_AXES[up_l], np.float64)
        up_world = np.asarray(up_w, np.float64)
        # A maps the source-local frame (aim, up) onto the T-pose world frame (aim, up).
        rest[j] = _frame(aim_world, up_world) @ _frame(aim_local, up_local).T

    anchor = src.copy()
    for j, p in enumerate(SMPL_PARENTS):
        if anchor[j] < 0:
            if p < 0:
                raise ValueError(f"{smap.name}: the pelvis must be mapped")
            anchor[j] = anchor[p]
            rest[j] = rest[p]

    offsets = np.zeros((NUM_JOINTS, 3))
    for j, p in enumerate(SMPL_PARENTS):
        if p < 0 or src[j] < 0:
            continue
        s, a = src[j], anchor[p]
        if motion.parents[s] != a:
            raise ValueError(f"{smap.name}: source joint {motion.names[s]} is not a child of "
                             f"{motion.names[a]}, which drives SMPL {SMPL_JOINTS[p]}")
        offsets[j] = rest[p] @ motion.offsets[s]

    legs = []
    for hip, knee, ankle in smap.legs:
        legs.append(np.linalg.norm(motion.offsets[motion.index(knee)])
                    + np.linalg.norm(motion.offsets[motion.index(ankle)]))
    return SkeletonRetarget(smap, target, list(motion.names), src, anchor, rest, offsets,
                            float(np.mean(legs)))


def retarget_rotations(skel: SkeletonRetarget, motion: BVHMotion):
    """Per-frame SMPL rotations and root position, source units, source world (SMPL axes).

    Returns (local [T, 24, 3, 3], global [T, 24, 3, 3], root [T, 3], source_pos [T, Js, 3]);
    source_pos are the source joints' world positions (SMPL axes) for fidelity checks.
    """
    if list(motion.names) != skel.names:
        raise ValueError(f"{motion.path}: skeleton differs from the one the retarget was built for")
    g_src, p_src = motion.global_transforms()
    M = skel.smap.axes
    g = M @ g_src[:, skel.anchor_index] @ np.swapaxes(skel.rest_source, -1, -2)
    local = np.empty_like(g)
    local[:, 0] = g[:, 0]
    parents = np.asarray(SMPL_PARENTS[1:])
    local[:, 1:] = np.swapaxes(g[:, parents], -1, -2) @ g[:, 1:]
    pos = p_src @ M.T
    root = pos[:, motion.index(skel.smap.root)]
    return local, g, root, pos


def fidelity_positions(skel: SkeletonRetarget, local: np.ndarray, root: np.ndarray) -> np.ndarray:
    """FK of SMPL local rotations [T, 24, 3, 3] on the fidelity skeleton -> [T, 24, 3]."""
    trans = np.broadcast_to(skel.rest_offsets, (local.shape[0], NUM_JOINTS, 3)).copy()
    trans[:, 0] = root
    return forward_kinematics(SMPL_PARENTS, local, trans)[1]


def rotation_angle(r: np.ndarray) -> np.ndarray:
    """Angle in degrees of rotation matrices [..., 3, 3]."""
    c = (np.trace(r, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def frame_jumps(rot: np.ndarray) -> np.ndarray:
    """[T, J, 3, 3] -> [T-1, J] degrees turned by each joint between consecutive frames."""
    return rotation_angle(np.swapaxes(rot[:-1], -1, -2) @ rot[1:])


def resample_rotations(rot: np.ndarray, src_fps: float, dst_fps: float) -> np.ndarray:
    """Slerp [T, J, 3, 3] from src_fps to dst_fps (frames at k / dst_fps within the clip)."""
    idx0, frac = _resample_index(rot.shape[0], src_fps, dst_fps)
    if rot.shape[0] == 1:
        return rot[idx0]
    r0, r1 = rot[idx0], rot[idx0 + 1]
    rel = Rotation.from_matrix((np.swapaxes(r0, -1, -2) @ r1).reshape(-1, 3, 3)).as_rotvec()
    rel = rel.reshape(r0.shape[:-2] + (3,)) * frac[:, None, None]
    step = Rotation.from_rotvec(rel.reshape(-1, 3)).as_matrix().reshape(r0.shape)
    return r0 @ step


def resample_linear(x: np.ndarray, src_fps: float, dst_fps: float) -> np.ndarray:
    """Linear resampling of [T, ...] values, same frame times as resample_rotations."""
    idx0, frac = _resample_index(x.shape[0], src_fps, dst_fps)
    if x.shape[0] == 1:
        return x[idx0]
    f = frac.reshape((-1,) + (1,) * (x.ndim - 1))
    return x[idx0] * (1.0 - f) + x[idx0 + 1] * f


def _resample_index(n: int, src_fps: float, dst_fps: float):
    """Source index and fraction of each output frame k / dst_fps, k = 0.. within the clip."""
    duration = (n - 1) / src_fps
    count = int(np.floor(duration * dst_fps + 1e-6)) + 1
    x = np.arange(count) * (src_fps / dst_fps)
    if n == 1:
        return np.zeros(count, np.int64), np.zeros(count)
    idx0 = np.minimum(np.floor(x + 1e-9).astype(np.int64), n - 2)
    return idx0, x - idx0


def heading_rotation(root_rot: np.ndarray) -> np.ndarray:
    """Rotation about Y that turns the pelvis' forward axis (its Z column) towards +Z."""
    fwd = root_rot[:, 2]
    yaw = np.arctan2(fwd[0], fwd[2])
    c, s = np.cos(-yaw), np.sin(-yaw)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def canonicalize(local: np.ndarray, root: np.ndarray):
    """Root XZ at the origin and heading +Z in frame 0. Returns (local, root, R_y, origin)
    with root' = R_y @ (root - origin); only the pelvis rotation changes."""
    ry = heading_rotation(local[0, 0])
    origin = np.array([root[0, 0], 0.0, root[0, 2]])
    local = local.copy()
    local[:, 0] = ry @ local[:, 0]
    return local, (root - origin) @ ry.T, ry, origin


def pack_frames(local: np.ndarray, trans_m: np.ndarray) -> np.ndarray:
    """[T, 24, 3, 3] + [T, 3] metres -> [T, 147] float32 (skeleton.py layout)."""
    T = local.shape[0]
    out = np.empty((T, POSE_CHANNELS), np.float32)
    out[:, :NUM_JOINTS * 6] = matrix_to_rot6d_np(local).reshape(T, -1)
    out[:, NUM_JOINTS * 6:] = trans_m
    return out


def unpack_frames(frames: np.ndarray):
    """[T, 147] -> (local [T, 24, 3, 3] float64, translation [T, 3] metres)."""
    frames = np.asarray(frames, np.float64)
    rot = rot6d_to_matrix_np(frames[:, :NUM_JOINTS * 6].reshape(-1, NUM_JOINTS, 6))
    return rot, frames[:, NUM_JOINTS * 6:]


@dataclass
class ClipResult:
    """One retargeted clip.

    frames       [T', 147] float32 at dst_fps, canonical, metres
    error_cm     [T, 24] fidelity error per source frame (NaN for unmapped joints), centimetres
    jump_out     [T-1, 24] degrees each SMPL joint turned between source frames (retargeted)
    jump_src     [T-1, 24] the same for the source joint (relative to its source parent)
    jump_out_dst [T'-1, 24] jumps of the stored frames (at dst_fps)
    """

    frames: np.ndarray
    error_cm: np.ndarray
    jump_out: np.ndarray
    jump_src: np.ndarray
    jump_out_dst: np.ndarray


def retarget_clip(skel: SkeletonRetarget, motion: BVHMotion, dst_fps: float) -> ClipResult:
    """Retarget, canonicalise, check fidelity, resample: see the module docstring."""
    local, _g, root, pos = retarget_rotations(skel, motion)
    local, root_c, ry, origin = canonicalize(local, root)
    # Fidelity after the float32 6D round trip, in canonical space (source units).
    dec, _ = unpack_frames(pack_frames(local, np.zeros((local.shape[0], 3))))
    fk = fidelity_positions(skel, dec, root_c)
    want = (pos - origin) @ ry.T
    err = np.full(fk.shape[:2], np.nan)
    m = skel.mapped
    err[:, m] = np.linalg.norm(fk[:, m] - want[:, skel.source_index[m]], axis=-1)
    err_cm = err * skel.smap.metres * 100.0

    src_parent = motion.parents[skel.anchor_index]
    jump_src = np.zeros((max(motion.num_frames - 1, 0), NUM_JOINTS))
    if motion.num_frames > 1:
        g_src = motion.global_transforms()[0]
        rel = np.swapaxes(g_src[:, np.maximum(src_parent, 0)], -1, -2) @ g_src[:, skel.anchor_index]
        rel[:, 0] = g_src[:, skel.anchor_index[0]]  # the pelvis rotation is a global one
        jump_src = frame_jumps(rel)
        jump_src[:, ~m] = 0.0  # unmapped joints have no rotation of their own
    jump_out = frame_jumps(local) if motion.num_frames > 1 else jump_src

    src_fps = motion.fps
    local_r = resample_rotations(local, src_fps, dst_fps)
    root_r = resample_linear(root_c, src_fps, dst_fps)
    scale = skel.translation_scale
    trans = root_r * (skel.smap.metres * scale)
    # Y: height above the source's standing root height, scaled; the target body adds its
    # own rest pelvis height. Not "scaled height minus target pelvis height": the rigs place
    # their ankles differently (Bandai 11.8 cm, the body 7 cm), which would lift or sink feet.
    trans[:, 1] = (root_r[:, 1] - skel.smap.rest_root_height) * skel.smap.metres * scale
    frames = pack_frames(local_r, trans)
    jump_dst = frame_jumps(local_r) if local_r.shape[0] > 1 else np.zeros((0, NUM_JOINTS))
    return ClipResult(frames, err_cm, jump_out, jump_src, jump_dst)
