/**
 * The root carried across the clock's blends (mirror of export/umcvae/root_continuation.py): where
 * the decoder's clock blends from one time to another (a sequence's transition, a cyclic action's
 * restart: clock.ts), the decoder starts its root trajectory over, so its position slides back
 * towards the origin and a turn's heading falls back. Per blend [lo, hi): the heading after it is
 * turned by the mean heading of the 16 frames before minus that of the 16 after (ramped in over the
 * blend); then the root's path is rebuilt from its frame-to-frame steps, turned with their frames:
 * over the blend the mean step of the 16 frames before eases into the mean step of the 16 after,
 * from the blend on the decoder's own steps. A path of steps cannot jump (fitted lines and a
 * shifted path moved a run 21-67 cm in one frame). Joint rotations and the root's height stay as
 * decoded.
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
      if (lo - b0 < 2 || a1 - hi < 2) continue;
      ramp.fill(0);
      for (let t = lo; t < frames; t++) ramp[t] = t < hi ? (t - lo + 1) / (hi - lo + 1) : 1;
      // the heading: mean heading before minus after (unwrapped)
      for (let t = 0; t < frames; t++) {
        const y = yawOf(m, t * channels);
        yaw[t] = t === 0 ? y : (yaw[t - 1] as number) + Math.atan2(Math.sin(y - (yaw[t - 1] as number)), Math.cos(y - (yaw[t - 1] as number)));
      }
      let before = 0;
      let after = 0;
      for (let t = b0; t < lo; t++) before += (yaw[t] as number) / (lo - b0);
      for (let t = hi; t < a1; t++) after += (yaw[t] as number) / (a1 - hi);
      for (let t = 0; t < frames; t++) {
        const delta = (ramp[t] as number) * (before - after);
        if (delta === 0) continue;
        const o = t * channels;
        for (const col of [0, 3]) {
          const [cx, cz] = turn(m[o + col] as number, m[o + col + 2] as number, delta);
          m[o + col] = cx;
          m[o + col + 2] = cz;
        }
      }
      // the path, as steps: each frame's step turned with its frame; over the blend the mean step
      // before it eases into the mean step after it; positions summed from lo - 1 on
      const sx = new Float64Array(frames - 1);
      const sz = new Float64Array(frames - 1);
      for (let t = 0; t < frames - 1; t++) {
        const o = t * channels + tr;
        [sx[t], sz[t]] = turn((m[o + channels] as number) - (m[o] as number), (m[o + channels + 2] as number) - (m[o + 2] as number), (ramp[t + 1] as number) * (before - after));
      }
      const mean = (v: Float64Array, a: number, b: number) => { let acc = 0; for (let t = a; t < b; t++) acc += v[t] as number; return acc / (b - a); };
      const [bx, bz] = [mean(sx, b0, lo - 1), mean(sz, b0, lo - 1)];
      const [ax, az] = [mean(sx, hi, a1 - 1), mean(sz, hi, a1 - 1)];
      for (let t = lo - 1; t < hi; t++) {
        const w = (t - lo + 2) / (hi - lo + 2);
        sx[t] = (1 - w) * bx + w * ax;
        sz[t] = (1 - w) * bz + w * az;
      }
      for (let t = lo; t < frames; t++) {
        const o = t * channels + tr;
        m[o] = (m[o - channels] as number) + (sx[t - 1] as number);
        m[o + 2] = (m[o - channels + 2] as number) + (sz[t - 1] as number);
      }
    }
    for (let i = 0; i < frames * channels; i++) data[base + i] = m[i] as number;
  }
}
