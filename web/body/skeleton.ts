/**
 * SMPL's 24-joint skeleton: names, parents and the pose layout (mirror of export/umcvae/skeleton.py).
 * The only model facts the body module hard-codes; everything else comes from the body asset.
 */

export const SMPL_JOINTS = [
  'pelvis', 'left_hip', 'right_hip', 'spine1', 'left_knee', 'right_knee', 'spine2',
  'left_ankle', 'right_ankle', 'spine3', 'left_foot', 'right_foot', 'neck', 'left_collar',
  'right_collar', 'head', 'left_shoulder', 'right_shoulder', 'left_elbow', 'right_elbow',
  'left_wrist', 'right_wrist', 'left_hand', 'right_hand',
] as const;

/** parent joint of each joint, -1 for the pelvis; parents precede their children */
export const SMPL_PARENTS: readonly number[] = [
  -1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19, 20, 21,
];

export const NUM_JOINTS = 24;
/** 24 local rotations as 6D (first two matrix COLUMNS), then the root translation in metres */
export const POSE_CHANNELS = NUM_JOINTS * 6 + 3;
export const TRANSLATION_OFFSET = NUM_JOINTS * 6;
