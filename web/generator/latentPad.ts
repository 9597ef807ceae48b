/**
 * The latent pad of the "see inside" view: z moved in a plane through the seed's latent,
 *   z = z(seed, i) + u d1 + v d2,
 * d1, d2 two orthonormal directions of R^latent_dim drawn from the seed (their own random stream,
 * Gram-Schmidt). Along any unit direction a z ~ N(0, I) has a N(0, 1) coordinate, so u and v are
 * in standard deviations and the pad spans +-PAD_EXTENT of them. Pure: Node tests cover it.
 */
import { GenerationError } from './errors';
import { mixSeeds, Xoshiro128 } from './prng';

/** The pad's half width, in standard deviations of z along each direction. */
export const PAD_EXTENT = 3;
/** The pad's stream purpose (prng.ts: 1 latent, 2 bank-entry draws). */
const STREAM_PAD = 3;

export interface PadSpec {
  /** offset along the first direction, in [-PAD_EXTENT, PAD_EXTENT] */
  readonly u: number;
  /** offset along the second direction */
  readonly v: number;
  /** every sample starts from sample 0's z (the same z under several actions) */
  readonly shared?: boolean;
}

/** The pad's two directions for `seed`: unit length, orthogonal, [dim] each. */
export function padDirections(seed: number, dim: number): [Float32Array, Float32Array] {
  const rng = new Xoshiro128(mixSeeds(seed, STREAM_PAD));
  const a = Float64Array.from({ length: dim }, () => rng.nextNormal());
  const b = Float64Array.from({ length: dim }, () => rng.nextNormal());
  const norm = (x: Float64Array) => Math.hypot(...x) || 1;
  const na = norm(a);
  for (let i = 0; i < dim; i++) a[i] = (a[i] as number) / na;
  let dot = 0;
  for (let i = 0; i < dim; i++) dot += (a[i] as number) * (b[i] as number);
  for (let i = 0; i < dim; i++) b[i] = (b[i] as number) - dot * (a[i] as number);
  const nb = dim > 1 ? norm(b) : Infinity;
  for (let i = 0; i < dim; i++) b[i] = (b[i] as number) / nb;
  return [Float32Array.from(a), Float32Array.from(b)];
}

/** z + u d1 + v d2 (a new array). */
export function padLatent(z: Float32Array, dirs: readonly [Float32Array, Float32Array], u: number, v: number): Float32Array {
  const out = new Float32Array(z.length);
  for (let i = 0; i < z.length; i++) out[i] = (z[i] as number) + u * (dirs[0][i] as number) + v * (dirs[1][i] as number);
  return out;
}

/** Where z lies on the pad around `centre`: its offset's coordinates along d1 and d2. */
export function padCoordinates(z: Float32Array, centre: Float32Array, dirs: readonly [Float32Array, Float32Array]): { u: number; v: number } {
  let u = 0;
  let v = 0;
  for (let i = 0; i < z.length; i++) {
    const d = (z[i] as number) - (centre[i] as number);
    u += d * (dirs[0][i] as number);
    v += d * (dirs[1][i] as number);
  }
  return { u, v };
}

/** Throws GenerationError('bad-request') naming the first bad field of a pad. */
export function validatePad(pad: PadSpec): void {
  for (const k of ['u', 'v'] as const) {
    const x = pad[k];
    if (typeof x !== 'number' || !(x >= -PAD_EXTENT && x <= PAD_EXTENT)) {
      throw new GenerationError('bad-request', `pad.${k} must be a number in [-${PAD_EXTENT}, ${PAD_EXTENT}], got ${String(x)}`);
    }
  }
}
