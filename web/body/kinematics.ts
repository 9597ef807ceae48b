/**
 * Forward kinematics over a parent list (mirror of forward_kinematics in export/umcvae/body/lbs.py).
 * Rest = T-pose with world-aligned joint frames: joint j's local rotation is relative to its
 * parent and the rest bone is the plain offset jointsRest[j] - jointsRest[parent].
 */

export interface Pose {
  /** [J*9] row-major global rotations */
  readonly globalRotations: Float64Array;
  /** [J*3] joint positions in metres (root at its rest position: add the translation after) */
  readonly joints: Float64Array;
}

/**
 * localRotations [J*9] row-major; jointsRest [J*3]; parents[j] < j, -1 for the root.
 */
export function forwardKinematics(localRotations: ArrayLike<number>, jointsRest: ArrayLike<number>,
  parents: readonly number[]): Pose {
  const n = parents.length;
  const g = new Float64Array(n * 9);
  const p3 = new Float64Array(n * 3);
  for (let j = 0; j < n; j++) {
    const p = parents[j] as number;
    if (p < 0) {
      for (let k = 0; k < 9; k++) g[9 * j + k] = localRotations[9 * j + k] as number;
      for (let k = 0; k < 3; k++) p3[3 * j + k] = jointsRest[3 * j + k] as number;
      continue;
    }
    if (p >= j) throw new Error(`joint ${j} has parent ${p}: parents must precede their children`);
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++) {
        let s = 0;
        for (let k = 0; k < 3; k++) s += (g[9 * p + 3 * r + k] as number) * (localRotations[9 * j + 3 * k + c] as number);
        g[9 * j + 3 * r + c] = s;
      }
    }
    const ox = (jointsRest[3 * j] as number) - (jointsRest[3 * p] as number);
    const oy = (jointsRest[3 * j + 1] as number) - (jointsRest[3 * p + 1] as number);
    const oz = (jointsRest[3 * j + 2] as number) - (jointsRest[3 * p + 2] as number);
    for (let r = 0; r < 3; r++) {
      p3[3 * j + r] = (p3[3 * p + r] as number) + (g[9 * p + 3 * r] as number) * ox
        + (g[9 * p + 3 * r + 1] as number) * oy + (g[9 * p + 3 * r + 2] as number) * oz;
    }
  }
  return { globalRotations: g, joints: p3 };
}
