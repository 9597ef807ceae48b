/**
 * Foot lock: the root follows the planted foot, a motion step after the decoder (mirror of
 * export/umcvae/motion/foot_lock.py, which the evaluation runs on the same settings from the
 * manifest's motion_steps; web/motion/run.ts applies it, unless the page's toggle is off).
 *
 * In each frame pair where a foot joint is below the height in both frames (and slower than the
 * speed limit, if any), the root's horizontal step becomes the one that keeps the slower such
 * foot where it was; that correction is averaged over a few frames so that the switch from one
 * foot to the other does not jerk the root. Rotations, the root's height and heading stay as
 * decoded: the whole body moves by a per-frame horizontal offset.
 */
import { forwardKinematics } from '../body/kinematics';
import { poseRotations } from '../body/rot6d';
import { arr, bounded, fail, str } from '../generator/manifestFields';
import type { MotionBody, MotionStepModule } from './step';

export interface FootLockSettings {
  readonly name: 'foot_lock';
  /** the foot joints tested for contact, by name */
  readonly joints: readonly string[];
  /** a joint below this height (m) in both frames of a pair is on the ground */
  readonly height_m: number;
  /** ... if it moves slower than this (m/s); null: at any speed */
  readonly max_speed_ms: number | null;
  /** the root's correction is averaged over this many frames (odd; 1: exact) */
  readonly smooth_frames: number;
}

/** Ranges of the settings: beyond them a value is a damaged or hostile manifest. */
export const LIMITS = { heightM: [0.001, 1], speedMs: [0.01, 100], smoothFrames: [1, 61] } as const;

/** The manifest's settings of the step (`field` names it in the card), checked against the skeleton's joints. */
export function footLockSettings(s: Record<string, unknown>, field: string, skeletonJoints: readonly unknown[]): FootLockSettings {
  const feet = arr(s.joints, `${field}.joints`);
  if (feet.length === 0) fail(`${field}.joints`, 'must name at least one joint');
  feet.forEach((j, i) => {
    if (!skeletonJoints.includes(str(j, `${field}.joints[${i}]`))) fail(`${field}.joints[${i}]`, `"${String(j)}" is not a skeleton joint`);
  });
  bounded(s.height_m, `${field}.height_m`, ...LIMITS.heightM);
  if (s.max_speed_ms !== null && (typeof s.max_speed_ms !== 'number' || !(s.max_speed_ms > 0))) {
    fail(`${field}.max_speed_ms`, 'must be a positive number or null');
  }
  if (s.max_speed_ms !== null) bounded(s.max_speed_ms, `${field}.max_speed_ms`, ...LIMITS.speedMs);
  if (bounded(s.smooth_frames, `${field}.smooth_frames`, ...LIMITS.smoothFrames, true) % 2 !== 1) {
    fail(`${field}.smooth_frames`, `must be odd, got ${String(s.smooth_frames)}`);
  }
  return s as unknown as FootLockSettings;
}

export type FootLockSkeleton = MotionBody['skeleton'];

/** [T*J*3] joint positions of one sample's frames (root translation added). */
function jointPositions(data: Float32Array, offset: number, frames: number, channels: number, sk: FootLockSkeleton): Float64Array {
  const J = sk.parents.length;
  const out = new Float64Array(frames * J * 3);
  const rot = new Float64Array(J * 9);
  for (let t = 0; t < frames; t++) {
    const o = offset + t * channels;
    poseRotations(data, J, o, rot);
    if (sk.rot6d === 'rows') { // the same numbers read as the first two rows: the transpose
      for (let j = 0; j < J; j++) {
        for (const [a, b] of [[1, 3], [2, 6], [5, 7]] as const) {
          const v = rot[9 * j + a] as number;
          rot[9 * j + a] = rot[9 * j + b] as number;
          rot[9 * j + b] = v;
        }
      }
    }
    const { joints } = forwardKinematics(rot, sk.restJoints, sk.parents);
    for (let j = 0; j < J; j++) {
      for (let k = 0; k < 3; k++) out[(t * J + j) * 3 + k] = (joints[3 * j + k] as number) + (data[o + 6 * J + k] as number);
    }
  }
  return out;
}

/**
 * The X/Z offset of every frame ([T*2], 0 at frame 0) that pins the slower planted foot,
 * from joint positions [T*J*3]; the same numbers as umcvae.motion.foot_lock.foot_lock_offsets.
 */
export function footLockOffsets(positions: Float64Array, frames: number, jointCount: number, feet: readonly number[],
  settings: Pick<FootLockSettings, 'height_m' | 'max_speed_ms' | 'smooth_frames'>, fps: number): Float64Array {
  const pairs = Math.max(frames - 1, 0);
  const correction = new Float64Array(pairs * 2);
  const limit = settings.max_speed_ms ?? Infinity;
  for (let t = 0; t < pairs; t++) {
    let best = Infinity;
    let dx = 0;
    let dz = 0;
    for (const f of feet) {
      const a = (t * jointCount + f) * 3;
      const b = ((t + 1) * jointCount + f) * 3;
      if (!((positions[a + 1] as number) < settings.height_m && (positions[b + 1] as number) < settings.height_m)) continue;
      const sx = (positions[b] as number) - (positions[a] as number);
      const sz = (positions[b + 2] as number) - (positions[a + 2] as number);
      const moved = Math.hypot(sx, sz);
      if (!(moved * fps < limit) || !(moved < best)) continue;
      best = moved;
      dx = sx;
      dz = sz;
    }
    if (best < Infinity) {
      correction[2 * t] = -dx;
      correction[2 * t + 1] = -dz;
    }
  }
  const half = Math.floor(settings.smooth_frames / 2);
  const offsets = new Float64Array(frames * 2);
  let ox = 0;
  let oz = 0;
  for (let t = 0; t < pairs; t++) {
    let sx = 0;
    let sz = 0;
    for (let k = t - half; k <= t + half; k++) {
      const c = Math.min(Math.max(k, 0), pairs - 1); // edges repeated
      sx += correction[2 * c] as number;
      sz += correction[2 * c + 1] as number;
    }
    ox += sx / (2 * half + 1);
    oz += sz / (2 * half + 1);
    offsets[2 * (t + 1)] = ox;
    offsets[2 * (t + 1) + 1] = oz;
  }
  return offsets;
}

/**
 * Applies the lock to every sample of data [count, T, C] in place (root translation X and Z);
 * returns the largest offset in metres (for the status line and tests).
 */
export function lockFeet(data: Float32Array, dims: readonly [number, number, number], sk: FootLockSkeleton,
  settings: Omit<FootLockSettings, 'name'>, fps: number): number {
  const [count, frames, channels] = dims;
  const J = sk.parents.length;
  const feet = settings.joints.map((name) => {
    const i = sk.joints.indexOf(name);
    if (i < 0) throw new Error(`foot lock: no joint "${name}" in the skeleton`);
    return i;
  });
  let largest = 0;
  for (let n = 0; n < count; n++) {
    const base = n * frames * channels;
    const offsets = footLockOffsets(jointPositions(data, base, frames, channels, sk), frames, J, feet, settings, fps);
    for (let t = 0; t < frames; t++) {
      const o = base + t * channels + 6 * J;
      data[o] = (data[o] as number) + (offsets[2 * t] as number);
      data[o + 2] = (data[o + 2] as number) + (offsets[2 * t + 1] as number);
      largest = Math.max(largest, Math.hypot(offsets[2 * t] as number, offsets[2 * t + 1] as number));
    }
  }
  return largest;
}

/** The motion step: the root follows the planted foot while the page's toggle is on. */
export const footLock: MotionStepModule<FootLockSettings> = {
  name: 'foot_lock',
  settings: footLockSettings,
  apply(motion, request, settings, body) {
    if (!request.footLock) return false;
    lockFeet(motion.data, motion.dims, body.skeleton, settings, body.fps);
    return true;
  },
};
