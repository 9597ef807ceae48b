/**
 * Seeded randomness that gives the same numbers in every browser and in Node.
 *
 * Algorithm (all arithmetic on unsigned 32-bit integers, `Math.imul` for products):
 * - SplitMix32 expands one 32-bit seed into the four state words of xoshiro128**:
 *     s += 0x9E3779B9; z = s; z = (z ^ z>>>16) * 0x85EBCA6B; z = (z ^ z>>>13) * 0xC2B2AE35; z ^= z>>>16
 * - xoshiro128** (Blackman and Vigna 2018) produces the uniform stream:
 *     result = rotl(s1 * 5, 7) * 9; t = s1 << 9; s2 ^= s0; s3 ^= s1; s1 ^= s2; s0 ^= s3;
 *     s2 ^= t; s3 = rotl(s3, 11)
 * - Uniforms in (0, 1): (u32 + 0.5) / 2^32 (never 0, so the logarithm below is finite).
 * - Standard normals by Box-Muller, both outputs used in order:
 *     r = sqrt(-2 ln u1); n0 = r cos(2 pi u2); n1 = r sin(2 pi u2)
 * Math.log / cos / sin / sqrt are IEEE-754 double operations; the engines we target agree on them
 * to the last bit in practice, and the latent is rounded to float32 afterwards, which absorbs
 * any last-ulp difference.
 */

const TWO_POW_32 = 4294967296;

/** One step of SplitMix32: returns [next state, output]. */
export function splitMix32(state: number): [number, number] {
  const s = (state + 0x9e3779b9) >>> 0;
  let z = s;
  z = Math.imul(z ^ (z >>> 16), 0x85ebca6b) >>> 0;
  z = Math.imul(z ^ (z >>> 13), 0xc2b2ae35) >>> 0;
  z = (z ^ (z >>> 16)) >>> 0;
  return [s, z];
}

/** Mixes several 32-bit integers into one seed (used to derive per-sample, per-purpose streams). */
export function mixSeeds(...parts: number[]): number {
  let state = 0x6a09e667;
  let out = 0;
  for (const p of parts) {
    [state, out] = splitMix32((state ^ (p >>> 0)) >>> 0);
    state = out;
  }
  return out >>> 0;
}

function rotl(x: number, k: number): number {
  return ((x << k) | (x >>> (32 - k))) >>> 0;
}

export class Xoshiro128 {
  private s0: number;
  private s1: number;
  private s2: number;
  private s3: number;
  private spareNormal: number | null = null;

  constructor(seed: number) {
    let st = seed >>> 0;
    let out: number;
    [st, out] = splitMix32(st);
    this.s0 = out;
    [st, out] = splitMix32(st);
    this.s1 = out;
    [st, out] = splitMix32(st);
    this.s2 = out;
    [st, out] = splitMix32(st);
    this.s3 = out;
    if ((this.s0 | this.s1 | this.s2 | this.s3) === 0) this.s0 = 1; // the all-zero state is a fixed point
  }

  /** Next unsigned 32-bit integer. */
  nextU32(): number {
    const result = Math.imul(rotl(Math.imul(this.s1, 5) >>> 0, 7), 9) >>> 0;
    const t = (this.s1 << 9) >>> 0;
    this.s2 = (this.s2 ^ this.s0) >>> 0;
    this.s3 = (this.s3 ^ this.s1) >>> 0;
    this.s1 = (this.s1 ^ this.s2) >>> 0;
    this.s0 = (this.s0 ^ this.s3) >>> 0;
    this.s2 = (this.s2 ^ t) >>> 0;
    this.s3 = rotl(this.s3, 11);
    return result;
  }

  /** Uniform in the open interval (0, 1). */
  nextUniform(): number {
    return (this.nextU32() + 0.5) / TWO_POW_32;
  }

  /** Uniform integer in [0, n), n >= 1 (multiply-shift; bias below 2^-32 * n, irrelevant here). */
  nextInt(n: number): number {
    return Math.floor((this.nextU32() / TWO_POW_32) * n);
  }

  /** Standard normal N(0, 1) by Box-Muller. */
  nextNormal(): number {
    if (this.spareNormal !== null) {
      const v = this.spareNormal;
      this.spareNormal = null;
      return v;
    }
    const u1 = this.nextUniform();
    const u2 = this.nextUniform();
    const r = Math.sqrt(-2 * Math.log(u1));
    this.spareNormal = r * Math.sin(2 * Math.PI * u2);
    return r * Math.cos(2 * Math.PI * u2);
  }
}

/** Purposes of the derived streams, so z and the bank-entry draw never share numbers. */
export const STREAM_LATENT = 1;
export const STREAM_FILM = 2;

/**
 * The latent z ~ N(0, I) of sample `sampleIndex` for `seed`: [dim] float32. Sample i of a seed is
 * the same whatever the number of samples asked for.
 */
export function latentFromSeed(seed: number, sampleIndex: number, dim: number): Float32Array {
  const rng = new Xoshiro128(mixSeeds(seed, sampleIndex, STREAM_LATENT));
  const z = new Float32Array(dim);
  for (let i = 0; i < dim; i++) z[i] = rng.nextNormal();
  return z;
}

/** The random stream used to draw bank entries for sample `sampleIndex` of `seed`. */
export function filmStream(seed: number, sampleIndex: number): Xoshiro128 {
  return new Xoshiro128(mixSeeds(seed, sampleIndex, STREAM_FILM));
}

/** A fresh random seed for the dice button (not reproducible by design). */
export function randomSeed(): number {
  const buf = new Uint32Array(1);
  globalThis.crypto.getRandomValues(buf);
  return (buf[0] ?? 0) % 1_000_000;
}
