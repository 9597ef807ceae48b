"""The SMPL 24-joint skeleton and the pose layout shared by every part of the project.

Pose layout of one frame (147 channels, ACTOR's convention):
  channels [6*j : 6*j+6] for joint j in 0..23: the joint's LOCAL rotation (relative to its
  parent, rest = T-pose with world-aligned joint frames, so identity everywhere is the T-pose)
  in the 6D representation of Zhou et al. 2019: the FIRST TWO COLUMNS of the 3x3 matrix,
  first column first: (R00, R10, R20, R01, R11, R21).
  channels [144:147]: root (pelvis) translation in metres, axes Y up, +Z forward, +X the body's
  left. X and Z are relative to the first frame (0 at frame 0); Y is the pelvis height minus
  the body's rest pelvis height (0 = standing as tall as in the rest pose).
"""

SMPL_JOINTS = (
    "pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2",
    "left_ankle", "right_ankle", "spine3", "left_foot", "right_foot", "neck", "left_collar",
    "right_collar", "head", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_wrist", "right_wrist", "left_hand", "right_hand",
)
SMPL_PARENTS = (-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21)
NUM_JOINTS = 24
ROT6D = "columns"  # which two vectors of the matrix the 6 numbers hold (see module docstring)
POSE_CHANNELS = NUM_JOINTS * 6 + 3  # 147
TRANSLATION_SLICE = slice(NUM_JOINTS * 6, NUM_JOINTS * 6 + 3)
DEFAULT_FPS = 20

# Left/right partner of every joint (itself for the centre line), for mirroring.
SMPL_MIRROR = tuple(
    SMPL_JOINTS.index(n.replace("left_", "#").replace("right_", "left_").replace("#", "right_"))
    for n in SMPL_JOINTS
)
