/**
 * Spherical linear interpolation between two latents a, b (same length), t in [0, 1].
 * Interpolates the direction on the great circle and the norm linearly, so a blend of two
 * N(0, I) draws keeps a typical norm (a straight lerp would shrink it towards the origin,
 * where the decoder has rarely been).
 */
export function slerp(a: Float32Array, b: Float32Array, t: number): Float32Array {
  if (a.length !== b.length) throw new RangeError(`slerp: lengths differ (${a.length} vs ${b.length})`);
  const out = new Float32Array(a.length);
  let dot = 0;
  let na = 0;
  let nb = 0;
  for (let i = 0; i < a.length; i++) {
    const x = a[i] as number;
    const y = b[i] as number;
    dot += x * y;
    na += x * x;
    nb += y * y;
  }
  na = Math.sqrt(na);
  nb = Math.sqrt(nb);
  if (na === 0 || nb === 0) {
    for (let i = 0; i < a.length; i++) out[i] = (1 - t) * (a[i] as number) + t * (b[i] as number);
    return out;
  }
  const cos = Math.min(1, Math.max(-1, dot / (na * nb)));
  const omega = Math.acos(cos);
  const sin = Math.sin(omega);
  let wa: number;
  let wb: number;
  if (sin < 1e-6) {
    wa = 1 - t; // nearly parallel: lerp of directions is exact enough
    wb = t;
  } else {
    wa = Math.sin((1 - t) * omega) / sin;
    wb = Math.sin(t * omega) / sin;
  }
  const norm = (1 - t) * na + t * nb;
  for (let i = 0; i < a.length; i++) {
    out[i] = norm * (wa * ((a[i] as number) / na) + wb * ((b[i] as number) / nb));
  }
  return out;
}
