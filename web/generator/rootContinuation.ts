/**
 * The root carried across the clock's blends (mirror of export/umcvae/root_continuation.py): where
 * the decoder's clock blends from one time to another (a sequence's transition, a cyclic action's
 * restart: clock.ts), the decoder starts its root trajectory over, so its position slides back
 * towards the origin and a turn's heading falls back. Per blend [lo, hi): the heading after it is
 * turned by the mean heading of the 16 frames before minus that of the 16 after, about the root at
 * lo - 1; then the path after it is moved so that the line fitted through the 16 positions after
 * continues the line through the 16 before (carried over the blend at the mean of both slopes);
 * both corrections ramp in over the blend. Joint rotations and the root's height stay as decoded.
 */

const FIT = 16;

/** The runs [lo, hi) of frames whose clock weight is above 0. */
export function blendWindows(clock: Float32Array): [number, number][] {
  const frames = clock.length / 3;
  const out: [number, number][] = [];
  for (let t = 0; t < frames; t++) {
    if (!((clock[3 * t + 2] as number) > 0)) continue;
    const lo = t;
    while (t < frames && (clock[3 * t + 2] as number) > 0) t++;
    out.push([lo, t]);
  }
  return out;
}

/** Heading of +Z about +Y from a root rotation's two stored columns a, b (6D, columns layout). */
function yawOf(d: Float32Array | Float64Array, o: number): number {
  let [ax, ay, az] = [d[o] as number, d[o + 1] as number, d[o + 2] as number];
  const na = Math.hypot(ax, ay, az);
  ax /= na; ay /= na; az /= na;
  let [bx, by, bz] = [d[o + 3] as number, d[o + 4] as number, d[o + 5] as number];
  const dot = ax * bx + ay * by + az * bz;
  bx -= dot * ax; by -= dot * ay; bz -= dot * az;
  const nb = Math.hypot(bx, by, bz);
  bx /= nb; by /= nb; bz /= nb;
  const fx = ay * bz - az * by; // a x b: the third column, the image of +Z
  const fz = ax * by - ay * bx;
  return Math.atan2(fx, fz);
}

/** (x, z) turned about +Y by angle, in the heading's sense (+Z towards +X). */
function turn(x: number, z: number, angle: number): [number, number] {
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  return [x * c + z * s, -x * s + z * c];
}

/** Least-squares line through (t, v[t]) for t in [a, b): its value at `at` and its slope. */
function fit(v: (t: number) => number, a: number, b: number, at: number): [number, number] {
  const n = b - a;
  let tm = 0;
  let vm = 0;
  for (let t = a; t < b; t++) { tm += t / n; vm += v(t) / n; }
  if (n === 1) return [vm, 0];
  let num = 0;
  let den = 0;
  for (let t = a; t < b; t++) { num += (t - tm) * (v(t) - vm); den += (t - tm) * (t - tm); }
  const slope = num / den;
  return [vm + slope * (at - tm), slope];
}

/**
 * Applies the step to every sample of data [count, T, C] in place (6D rotations in the columns
 * layout, joint-major, then the root translation at 6 * jointCount); nothing without blends.
 */
export function continueRoot(data: Float32Array, dims: readonly [number, number, number], clock: Float32Array, jointCount: number): void {
  const [count, frames, channels] = dims;
  if (clock.length !== frames * 3) throw new Error(`the clock has ${clock.length / 3} frames, the motion ${frames}`);
  const windows = blendWindows(clock);
  if (windows.length === 0) return;
  const tr = 6 * jointCount;
  const m = new Float64Array(frames * channels);
  const yaw = new Float64Array(frames);
  const ramp = new Float64Array(frames);
  for (let n = 0; n < count; n++) {
    const base = n * frames * channels;
    for (let i = 0; i < frames * channels; i++) m[i] = data[base + i] as number;
    for (const [lo, hi] of windows) {
      const b0 = Math.max(0, lo - FIT);
      const a1 = Math.min(frames, hi + FIT);
      if (b0 === lo || a1 === hi) continue;
      ramp.fill(0);
      for (let t = lo; t < frames; t++) ramp[t] = t < hi ? (t - lo + 1) / (hi - lo + 1) : 1;
      const gap = hi - lo + 1;
      // the heading: mean heading before minus after (unwrapped)
      for (let t = 0; t < frames; t++) {
        const y = yawOf(m, t * channels);
        yaw[t] = t === 0 ? y : (yaw[t - 1] as number) + Math.atan2(Math.sin(y - (yaw[t - 1] as number)), Math.cos(y - (yaw[t - 1] as number)));
      }
      let before = 0;
      let after = 0;
      for (let t = b0; t < lo; t++) before += (yaw[t] as number) / (lo - b0);
      for (let t = hi; t < a1; t++) after += (yaw[t] as number) / (a1 - hi);
      const px = m[(lo - 1) * channels + tr] as number;
      const pz = m[(lo - 1) * channels + tr + 2] as number;
      for (let t = 0; t < frames; t++) {
        const delta = (ramp[t] as number) * (before - after);
        if (delta === 0) continue;
        const o = t * channels;
        const [x, z] = turn((m[o + tr] as number) - px, (m[o + tr + 2] as number) - pz, delta);
        m[o + tr] = px + x;
        m[o + tr + 2] = pz + z;
        for (const col of [0, 3]) {
          const [cx, cz] = turn(m[o + col] as number, m[o + col + 2] as number, delta);
          m[o + col] = cx;
          m[o + col + 2] = cz;
        }
      }
      // the position: the line after continues the line before
      for (const k of [0, 2]) {
        const v = (t: number) => m[t * channels + tr + k] as number;
        const [lb, rb] = fit(v, b0, lo, lo - 1);
        const [la, ra] = fit(v, hi, a1, hi);
        const shift = lb + (gap * (rb + ra)) / 2 - la;
        for (let t = lo; t < frames; t++) m[t * channels + tr + k] = v(t) + (ramp[t] as number) * shift;
      }
    }
    for (let i = 0; i < frames * channels; i++) data[base + i] = m[i] as number;
  }
}
