/**
 * BVH (Biovision Hierarchy) writer for generated motions.
 *
 * Conventions of the file written (BVH has no comments, so they are fixed here and in the README):
 *   - units: CENTIMETRES (Blender's BVH import: scale 0.01 gives metres),
 *   - axes: Y up, +Z forward (the way the body faces), +X the body's left,
 *   - hierarchy: the SMPL 24 joints, parents before children, offsets = the body's rest joints;
 *     the rest pose is the T-pose (all rotations zero),
 *   - root: OFFSET 0 0 0 and 6 channels, its position channels are the pelvis's absolute position
 *     (so readers that add the OFFSET and readers that do not agree),
 *   - every joint: "Zrotation Xrotation Yrotation" in degrees, i.e. the local matrix Rz Rx Ry
 *     (intrinsic Z, then X, then Y), angles unwrapped over time so curves have no 360-degree jumps,
 *   - Frame Time = 1 / fps (the manifest's fps, 20).
 */
import { NUM_JOINTS, motionToLocalTransforms } from './motionTracks';

export interface BvhSkeleton {
  /** joint names (manifest skeleton.joints) */
  readonly names: readonly string[];
  /** parent index per joint, -1 for the root; parents come before children */
  readonly parents: readonly number[];
  /** rest joint positions in metres, [24][3] (manifest skeleton.rest_joints_m or the body asset) */
  readonly restJointsM: readonly (readonly number[])[];
}

const CM_PER_M = 100;
const DEG = 180 / Math.PI;
const ROTATION_CHANNELS = 'Zrotation Xrotation Yrotation';

/**
 * One motion as BVH text. motion: [frames, 147] flat in the pose layout; fps: frames per second.
 */
export function writeBvh(motion: ArrayLike<number>, skeleton: BvhSkeleton, fps: number): string {
  checkSkeleton(skeleton);
  if (!(fps > 0) || !Number.isFinite(fps)) throw new Error(`fps must be positive, got ${fps}`);
  const rest = skeleton.restJointsM;
  const { frames, rotations, rootPositionsM } = motionToLocalTransforms(motion, rest[0] as number[]);
  const order = depthFirstOrder(skeleton.parents);

  const lines: string[] = ['HIERARCHY'];
  writeJoint(lines, skeleton, order[0] as number, 0);
  lines.push('MOTION', `Frames: ${frames}`, `Frame Time: ${(1 / fps).toFixed(6)}`);

  // Euler angles per joint for every frame, then unwrapped along time.
  const angles = new Float64Array(frames * NUM_JOINTS * 3);
  for (let t = 0; t < frames; t++) {
    for (let j = 0; j < NUM_JOINTS; j++) {
      matrixToEulerZXY(rotations, (t * NUM_JOINTS + j) * 9, angles, (t * NUM_JOINTS + j) * 3);
    }
  }
  unwrap(angles, frames, NUM_JOINTS * 3);

  for (let t = 0; t < frames; t++) {
    const row: string[] = [];
    for (let k = 0; k < 3; k++) row.push(fmt((rootPositionsM[t * 3 + k] as number) * CM_PER_M));
    for (const j of order) {
      const a = (t * NUM_JOINTS + j) * 3;
      row.push(fmt((angles[a] as number) * DEG), fmt((angles[a + 1] as number) * DEG), fmt((angles[a + 2] as number) * DEG));
    }
    lines.push(row.join(' '));
  }
  return lines.join('\n') + '\n';
}

/**
 * Intrinsic ZXY Euler angles (radians, written as [z, x, y]) of a row-major rotation matrix
 * R = Rz(z) Rx(x) Ry(y), the decomposition three.js's Euler uses for order 'ZXY'.
 */
export function matrixToEulerZXY(m: ArrayLike<number>, o: number, out: Float64Array, oo: number): void {
  const m00 = m[o] as number, m01 = m[o + 1] as number;
  const m10 = m[o + 3] as number, m11 = m[o + 4] as number;
  const m20 = m[o + 6] as number, m21 = m[o + 7] as number, m22 = m[o + 8] as number;
  const x = Math.asin(Math.min(1, Math.max(-1, m21)));
  let y: number, z: number;
  if (Math.abs(m21) < 0.9999999) {
    y = Math.atan2(-m20, m22);
    z = Math.atan2(-m01, m11);
  } else {
    y = 0;
    z = Math.atan2(m10, m00);
  }
  out[oo] = z;
  out[oo + 1] = x;
  out[oo + 2] = y;
}

/** Shift each channel by multiples of 2 pi so consecutive frames differ by at most pi. */
function unwrap(a: Float64Array, frames: number, stride: number): void {
  const TWO_PI = 2 * Math.PI;
  for (let t = 1; t < frames; t++) {
    for (let c = 0; c < stride; c++) {
      const prev = a[(t - 1) * stride + c] as number;
      const cur = a[t * stride + c] as number;
      a[t * stride + c] = cur - TWO_PI * Math.round((cur - prev) / TWO_PI);
    }
  }
}

function writeJoint(lines: string[], sk: BvhSkeleton, j: number, depth: number): void {
  const pad = '\t'.repeat(depth);
  const p = sk.parents[j] as number;
  const name = sk.names[j] as string;
  lines.push(`${pad}${p < 0 ? 'ROOT' : 'JOINT'} ${name}`, `${pad}{`);
  const offset = p < 0 ? [0, 0, 0] : sub(sk.restJointsM[j] as number[], sk.restJointsM[p] as number[]);
  lines.push(`${pad}\tOFFSET ${offset.map((v) => fmt(v * CM_PER_M)).join(' ')}`);
  lines.push(p < 0 ? `${pad}\tCHANNELS 6 Xposition Yposition Zposition ${ROTATION_CHANNELS}` : `${pad}\tCHANNELS 3 ${ROTATION_CHANNELS}`);
  const children = childrenOf(sk.parents, j);
  for (const c of children) writeJoint(lines, sk, c, depth + 1);
  if (children.length === 0) {
    // Leaves (head, feet, hands) get an End Site half a bone further along their bone, so that
    // viewers draw a visible last segment.
    const end = p < 0 ? [0, 0.1, 0] : offset.map((v) => v * 0.5);
    lines.push(`${pad}\tEnd Site`, `${pad}\t{`, `${pad}\t\tOFFSET ${end.map((v) => fmt(v * CM_PER_M)).join(' ')}`, `${pad}\t}`);
  }
  lines.push(`${pad}}`);
}

/** Joint indices in the order the BVH hierarchy (and so every frame line) lists them. */
export function depthFirstOrder(parents: readonly number[]): number[] {
  const out: number[] = [];
  const visit = (j: number): void => {
    out.push(j);
    for (const c of childrenOf(parents, j)) visit(c);
  };
  for (let j = 0; j < parents.length; j++) if ((parents[j] as number) < 0) visit(j);
  return out;
}

function childrenOf(parents: readonly number[], j: number): number[] {
  const out: number[] = [];
  for (let c = 0; c < parents.length; c++) if (parents[c] === j) out.push(c);
  return out;
}

function checkSkeleton(sk: BvhSkeleton): void {
  if (sk.names.length !== NUM_JOINTS || sk.parents.length !== NUM_JOINTS || sk.restJointsM.length !== NUM_JOINTS) {
    throw new Error(`the skeleton must have ${NUM_JOINTS} joints (names, parents, rest joints)`);
  }
  if (sk.parents.filter((p) => p < 0).length !== 1) throw new Error('the skeleton must have exactly one root');
  sk.parents.forEach((p, j) => {
    if (p >= j) throw new Error(`joint ${j} has parent ${p}: parents must come before children`);
  });
  for (const n of sk.names) {
    // A name with white space or braces would break the BVH tokeniser of every reader.
    if (!/^[A-Za-z0-9_.:-]+$/.test(n)) throw new Error(`joint name ${JSON.stringify(n)} is not BVH-safe`);
  }
  for (const r of sk.restJointsM) if (r.length !== 3 || !r.every(Number.isFinite)) throw new Error('rest joints must be finite [x, y, z]');
}

function sub(a: readonly number[], b: readonly number[]): number[] {
  return [(a[0] as number) - (b[0] as number), (a[1] as number) - (b[1] as number), (a[2] as number) - (b[2] as number)];
}

function fmt(v: number): string {
  const s = v.toFixed(4);
  return s === '-0.0000' ? '0.0000' : s;
}
