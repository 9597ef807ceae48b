/**
 * From the generator's pose layout to per-joint local transforms, the common input of every export.
 *
 * Pose layout (docs/architecture.md, export/umcvae/skeleton.py): a frame is 147 floats, 24 local
 * joint rotations as 6D (the first two COLUMNS of the matrix, first column first), then the root
 * translation in metres (Y up, +Z forward, +X the body's left; X/Z relative to frame 0, Y relative
 * to the rest pelvis height). The rest is the T-pose with world-aligned joint frames, so the
 * pelvis's world position is rest_pelvis + translation.
 */
import { rot6dToMatrix } from '../body/rot6d';
import { NUM_JOINTS, POSE_CHANNELS } from '../body/skeleton';

export { NUM_JOINTS, POSE_CHANNELS };

export interface LocalTransforms {
  readonly frames: number;
  /** [frames, 24, 3, 3] row-major local rotation matrices (parent <- joint) */
  readonly rotations: Float64Array;
  /** [frames, 3] world position of the pelvis in metres */
  readonly rootPositionsM: Float64Array;
}

/**
 * motion: [frames, 147] flat (C order); restPelvisM: the rest pelvis position in metres.
 * Throws when the length is not a whole number of frames.
 */
export function motionToLocalTransforms(motion: ArrayLike<number>, restPelvisM: readonly number[]): LocalTransforms {
  if (motion.length === 0 || motion.length % POSE_CHANNELS !== 0) {
    throw new Error(`motion has ${motion.length} values, not a multiple of ${POSE_CHANNELS}`);
  }
  for (let i = 0; i < motion.length; i++) {
    if (!Number.isFinite(motion[i] as number)) throw new Error(`motion value ${i} is not a finite number`);
  }
  const frames = motion.length / POSE_CHANNELS;
  const rotations = new Float64Array(frames * NUM_JOINTS * 9);
  const rootPositionsM = new Float64Array(frames * 3);
  const m = new Float64Array(9);
  for (let t = 0; t < frames; t++) {
    const base = t * POSE_CHANNELS;
    for (let j = 0; j < NUM_JOINTS; j++) {
      rot6dToMatrix(motion, base + 6 * j, m, 0);
      rotations.set(m, (t * NUM_JOINTS + j) * 9);
    }
    for (let k = 0; k < 3; k++) {
      rootPositionsM[t * 3 + k] = (restPelvisM[k] ?? 0) + (motion[base + NUM_JOINTS * 6 + k] as number);
    }
  }
  return { frames, rotations, rootPositionsM };
}

/** Row-major 3x3 rotation matrix at m[o..o+9) to a unit quaternion (x, y, z, w) written at q[qo..qo+4). */
export function matrixToQuaternion(m: ArrayLike<number>, o: number, q: Float32Array | Float64Array, qo: number): void {
  const m00 = m[o] as number, m01 = m[o + 1] as number, m02 = m[o + 2] as number;
  const m10 = m[o + 3] as number, m11 = m[o + 4] as number, m12 = m[o + 5] as number;
  const m20 = m[o + 6] as number, m21 = m[o + 7] as number, m22 = m[o + 8] as number;
  const trace = m00 + m11 + m22;
  let x: number, y: number, z: number, w: number;
  if (trace > 0) {
    const s = 0.5 / Math.sqrt(trace + 1);
    w = 0.25 / s;
    x = (m21 - m12) * s;
    y = (m02 - m20) * s;
    z = (m10 - m01) * s;
  } else if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    w = (m21 - m12) / s;
    x = 0.25 * s;
    y = (m01 + m10) / s;
    z = (m02 + m20) / s;
  } else if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    w = (m02 - m20) / s;
    x = (m01 + m10) / s;
    y = 0.25 * s;
    z = (m12 + m21) / s;
  } else {
    const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
    w = (m10 - m01) / s;
    x = (m02 + m20) / s;
    y = (m12 + m21) / s;
    z = 0.25 * s;
  }
  const n = Math.hypot(x, y, z, w) || 1;
  q[qo] = x / n;
  q[qo + 1] = y / n;
  q[qo + 2] = z / n;
  q[qo + 3] = w / n;
}

