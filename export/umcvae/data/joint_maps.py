"""Source skeleton -> SMPL-24 joint maps, one table per source skeleton.

A table row says, for one SMPL joint, which source joint drives it and how that source joint's
frame sits in the source skeleton's T-pose (the rest correction, see umcvae.data.retarget):

  (smpl_joint, source_joint, aim_local, aim_world, up_local, up_world)

  aim_local  the source joint's bone, in its own frame: the name of a source child joint (the
             direction of that child's OFFSET) or an axis string such as "+X" / "-X" (for joints
             ending in a zero-length End Site).
  aim_world  where that bone points in the T-pose (SMPL world axes: Y up, +Z forward, +X left):
             "smpl:<joint>" = the target body's rest bone from this SMPL joint to <joint>, or an
             explicit (x, y, z) direction.
  up_local / up_world  a second source-local axis and the world direction it should face in the
             T-pose; it fixes the twist about the bone (orthogonalised against the aim).

source_joint None = the SMPL joint has no source joint; its rule is in UNMAPPED_RULES.
To add a skeleton (e.g. CMU's 31 joints), add a SkeletonMap with its own rows.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from umcvae.skeleton import SMPL_JOINTS

# What an SMPL joint without a source joint does: "parent" = no rotation of its own (identity
# local rotation, the global orientation of its parent). Documented per use below.
UNMAPPED_RULES = ("parent",)


@dataclass(frozen=True)
class SkeletonMap:
    """How to read one source skeleton as SMPL-24.

    name          short name of the skeleton
    rows          one row per SMPL joint (format in the module docstring), in SMPL_JOINTS order
    root          source joint whose world position is the SMPL pelvis translation
    legs          (hip, knee, ankle) source joints of each leg; leg length = hip-knee + knee-ankle
    metres        source length unit in metres (Bandai: centimetres -> 0.01)
    rest_root_height  height of the root above the floor when the source stands in its rest
                  pose (source units): stored translation Y = scale * (root y - this), so 0 means
                  "standing as tall as at rest" on any body, whatever its ankle height
    to_smpl_axes  3x3 matrix taking source world axes to SMPL's (Y up, +Z forward, +X left)
    """

    name: str
    rows: tuple
    root: str
    legs: tuple
    metres: float
    rest_root_height: float
    to_smpl_axes: tuple = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

    def __post_init__(self):
        names = tuple(r[0] for r in self.rows)
        if names != SMPL_JOINTS:
            raise ValueError(f"{self.name}: rows must list SMPL_JOINTS in order, got {names}")

    def source_of(self, smpl_joint: str) -> str | None:
        return self.rows[SMPL_JOINTS.index(smpl_joint)][1]

    @property
    def axes(self) -> np.ndarray:
        return np.asarray(self.to_smpl_axes, dtype=np.float64)


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return tuple(v / np.linalg.norm(v))


# Bandai Namco Research Motiondataset (both parts): 22 joints, every bone along its parent's
# local X (+X on the left side and the centre line, -X on the right side), centimetres, Y up,
# the body facing +Z with its left at +X.
#
# Local frames of the rig, read from standing frames of dataset-2: centre line (Spine, Chest,
# Neck, Head) X up, Y forward; Hips X up, Z forward, -Y to the body's left; left arm X along the
# bone, Z forward; right arm mirrored (X along -bone, Z backward); legs X along the bone (left)
# or -bone (right), Y to the body's left (+X world) on both sides: the knee hinge is local Y.
#
# Aims: limbs (collar, arm, leg, foot) point along the target body's own rest bones, so a
# source T-pose becomes the identity on that body. The centre line and the toes do NOT: their
# joint placement differs between rigs (SMPL's head joint sits 40 degrees in front of its neck
# joint, Bandai's 8), so their rest is the actors' mean neutral standing posture measured on the
# first frames of dataset-2's "normal" clips: spine 3.4, chest 6, neck 8.4, head-bone 12
# degrees forward of vertical; toes 24 degrees below horizontal. The pelvis is set by its hip
# axis (-Y local = body's left) and up (X local), not by where Spine sits.
_SPINE = _unit((0.0, 0.998, 0.060))
_CHEST = _unit((0.0, 0.995, 0.105))
_NECK = _unit((0.0, 0.990, 0.145))
_HEAD = _unit((0.0, 0.978, 0.205))
_TOES = _unit((0.0, -0.40, 0.92))

BANDAI = SkeletonMap(
    name="bandai",
    rows=(
        ("pelvis", "Hips", "-Y", (1.0, 0.0, 0.0), "+X", (0.0, 1.0, 0.0)),
        ("left_hip", "UpperLeg_L", "LowerLeg_L", "smpl:left_knee", "+Y", (1.0, 0.0, 0.0)),
        ("right_hip", "UpperLeg_R", "LowerLeg_R", "smpl:right_knee", "+Y", (1.0, 0.0, 0.0)),
        ("spine1", "Spine", "Chest", _SPINE, "+Y", (0.0, 0.0, 1.0)),
        ("left_knee", "LowerLeg_L", "Foot_L", "smpl:left_ankle", "+Y", (1.0, 0.0, 0.0)),
        ("right_knee", "LowerLeg_R", "Foot_R", "smpl:right_ankle", "+Y", (1.0, 0.0, 0.0)),
        # SMPL's spine2 sits about where Bandai's Chest does (25 cm above the pelvis), so the
        # Chest drives spine2 and spine3 gets no rotation of its own (rule "parent").
        ("spine2", "Chest", "Neck", _CHEST, "+Y", (0.0, 0.0, 1.0)),
        ("left_ankle", "Foot_L", "Toes_L", "smpl:left_foot", "+Y", (1.0, 0.0, 0.0)),
        ("right_ankle", "Foot_R", "Toes_R", "smpl:right_foot", "+Y", (1.0, 0.0, 0.0)),
        ("spine3", None, None, None, None, None),
        ("left_foot", "Toes_L", "+X", _TOES, "+Y", (1.0, 0.0, 0.0)),
        ("right_foot", "Toes_R", "-X", _TOES, "+Y", (1.0, 0.0, 0.0)),
        ("neck", "Neck", "Head", _NECK, "+Y", (0.0, 0.0, 1.0)),
        ("left_collar", "Shoulder_L", "UpperArm_L", "smpl:left_shoulder", "+Z", (0.0, 0.0, 1.0)),
        ("right_collar", "Shoulder_R", "UpperArm_R", "smpl:right_shoulder", "+Z", (0.0, 0.0, -1.0)),
        ("head", "Head", "+X", _HEAD, "+Y", (0.0, 0.0, 1.0)),
        ("left_shoulder", "UpperArm_L", "LowerArm_L", "smpl:left_elbow", "+Z", (0.0, 0.0, 1.0)),
        ("right_shoulder", "UpperArm_R", "LowerArm_R", "smpl:right_elbow", "+Z", (0.0, 0.0, -1.0)),
        ("left_elbow", "LowerArm_L", "Hand_L", "smpl:left_wrist", "+Z", (0.0, 0.0, 1.0)),
        ("right_elbow", "LowerArm_R", "Hand_R", "smpl:right_wrist", "+Z", (0.0, 0.0, -1.0)),
        ("left_wrist", "Hand_L", "+X", "smpl:left_hand", "+Z", (0.0, 0.0, 1.0)),
        ("right_wrist", "Hand_R", "-X", "smpl:right_hand", "+Z", (0.0, 0.0, -1.0)),
        # Bandai has no finger joints: the SMPL hand joints keep the wrist's orientation.
        ("left_hand", None, None, None, None, None),
        ("right_hand", None, None, None, None, None),
    ),
    root="Hips",
    legs=(("UpperLeg_L", "LowerLeg_L", "Foot_L"), ("UpperLeg_R", "LowerLeg_R", "Foot_R")),
    metres=0.01,
    # Median Hips height in the first frames of dataset-2's "normal" clips (actors standing):
    # 92.3 cm (10th-90th percentile 88.5-92.9). The floor is y = 0.
    rest_root_height=92.3,
)

SKELETON_MAPS = {"bandai": BANDAI}
