/**
 * From the decoder's output to what the "see inside" view draws: a few joints' rotation angles
 * over time (the curves under the decoder) and each frame's joint positions (the small
 * multiples' stick figures). Pure: Node tests cover it.
 */
import { forwardKinematics } from '../body/kinematics';
import { poseRotations, rot6dToMatrix } from '../body/rot6d';

/** Joints whose angles read well in class (knees, an elbow, a shoulder), by name; others fill in. */
const PREFERRED = ['left_knee', 'right_knee', 'right_elbow', 'left_shoulder'];

/** Up to `n` joint indices: the preferred ones the skeleton has, then the first non-root joints. */
export function curveJoints(names: readonly string[], n = 4): number[] {
  const out = PREFERRED.map((p) => names.indexOf(p)).filter((i) => i > 0);
  for (let i = 1; i < names.length && out.length < n; i++) if (!out.includes(i)) out.push(i);
  return out.slice(0, n);
}

/**
 * Joint j's rotation angle from the rest pose (degrees) in every frame of sample b of a
 * [B, T, C] motion: acos((trace R - 1) / 2) of its local rotation.
 */
export function jointAngles(data: Float32Array, dims: readonly [number, number, number], b: number, joint: number): Float32Array {
  const [, T, C] = dims;
  const m = new Float64Array(9);
  const out = new Float32Array(T);
  for (let t = 0; t < T; t++) {
    rot6dToMatrix(data, (b * T + t) * C + 6 * joint, m);
    const c = Math.min(1, Math.max(-1, ((m[0] as number) + (m[4] as number) + (m[8] as number) - 1) / 2));
    out[t] = (Math.acos(c) * 180) / Math.PI;
  }
  return out;
}

/**
 * Joint positions [T * J * 3] of sample b, each frame's root held over the origin on the ground
 * plane (the figure stays in its cell; its height is kept).
 */
export function inPlaceJoints(data: Float32Array, dims: readonly [number, number, number], b: number, restJoints: ArrayLike<number>, parents: readonly number[]): Float32Array {
  const [, T, C] = dims;
  const J = parents.length;
  const out = new Float32Array(T * J * 3);
  const rot = new Float64Array(J * 9);
  for (let t = 0; t < T; t++) {
    const o = (b * T + t) * C;
    const pose = forwardKinematics(poseRotations(data, J, o, rot), restJoints, parents);
    const rootY = data[o + C - 2] as number;
    for (let j = 0; j < J; j++) {
      out[(t * J + j) * 3] = (pose.joints[3 * j] as number) - (pose.joints[0] as number);
      out[(t * J + j) * 3 + 1] = (pose.joints[3 * j + 1] as number) + rootY;
      out[(t * J + j) * 3 + 2] = (pose.joints[3 * j + 2] as number) - (pose.joints[2] as number);
    }
  }
  return out;
}
