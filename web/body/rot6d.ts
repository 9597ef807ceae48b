/**
 * 6D rotation representation (Zhou et al. 2019) <-> 3x3 matrices, mirroring
 * export/umcvae/body/rotation.py: the 6 numbers are the first two COLUMNS of the matrix, first
 * column first; decoding is Gram-Schmidt. Matrices are row-major Float64Array(9) slices.
 */

const EPS = 1e-8; // torch.nn.functional.normalize's eps in the Python twin

/** x[o..o+6) -> out[oo..oo+9) row-major rotation. Returns out. */
export function rot6dToMatrix(x: ArrayLike<number>, o: number, out: Float64Array, oo = 0): Float64Array {
  const ax = x[o] as number, ay = x[o + 1] as number, az = x[o + 2] as number;
  let bx = x[o + 3] as number, by = x[o + 4] as number, bz = x[o + 5] as number;
  const na = Math.max(Math.hypot(ax, ay, az), EPS);
  const c1x = ax / na, c1y = ay / na, c1z = az / na;
  const d = c1x * bx + c1y * by + c1z * bz;
  bx -= d * c1x;
  by -= d * c1y;
  bz -= d * c1z;
  const nb = Math.max(Math.hypot(bx, by, bz), EPS);
  const c2x = bx / nb, c2y = by / nb, c2z = bz / nb;
  const c3x = c1y * c2z - c1z * c2y, c3y = c1z * c2x - c1x * c2z, c3z = c1x * c2y - c1y * c2x;
  out[oo] = c1x; out[oo + 1] = c2x; out[oo + 2] = c3x;
  out[oo + 3] = c1y; out[oo + 4] = c2y; out[oo + 5] = c3y;
  out[oo + 6] = c1z; out[oo + 7] = c2z; out[oo + 8] = c3z;
  return out;
}

/** row-major m[o..o+9) -> out[oo..oo+6): first column, then second column. */
export function matrixToRot6d(m: ArrayLike<number>, o: number, out: Float64Array, oo = 0): Float64Array {
  for (let r = 0; r < 3; r++) {
    out[oo + r] = m[o + 3 * r] as number;
    out[oo + 3 + r] = m[o + 3 * r + 1] as number;
  }
  return out;
}

/** pose[offset .. offset + 6*joints) -> [joints*9] local rotation matrices. */
export function poseRotations(pose: ArrayLike<number>, joints: number, offset = 0,
  out = new Float64Array(joints * 9)): Float64Array {
  for (let j = 0; j < joints; j++) rot6dToMatrix(pose, offset + 6 * j, out, 9 * j);
  return out;
}
