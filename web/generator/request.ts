/**
 * What a caller asks the engine for, how it is checked, and how it becomes one batched decoder
 * call. Pure: no runtime, no worker, so Node tests cover it fully.
 *
 * Per sample i of a request (seed s):
 *   z_i    = latentFromSeed(s, i)                       (N(0, I), see prng.ts)
 *            or slerp(latentFromSeed(s, i), latentFromSeed(z.seedB, i), z.t)
 *            then + u d1 + v d2 on the latent pad (latentPad.ts; `pad.shared`: sample 0's z for every i)
 *   film_i = film.kind 'random': a uniformly drawn bank entry of (action, style) from filmStream(s, i)
 *            film.kind 'blend' : sum_k w_k (gamma, beta)_k / sum_k w_k, where each source k is a fixed
 *                                bank row or "a random entry of action X" drawn from filmStream(s, i)
 */
import { FilmBank, type WeightedEntry } from './bank';
import { GenerationError } from './errors';
import { displayName, type Manifest } from './manifest';
import { padDirections, padLatent, validatePad, type PadSpec } from './latentPad';
import { filmStream, latentFromSeed } from './prng';
import type { SequenceRecord, SequenceSpec } from './sequenceSpec';
import { slerp } from './slerp';

/** A FiLM source: one bank row, or a random entry of an action (and style) drawn per sample. */
export type FilmSource =
  | { readonly index: number }
  | { readonly action: number | string; readonly style?: number | string | null };

export type FilmSpec =
  | { readonly kind: 'random' }
  | { readonly kind: 'blend'; readonly entries: readonly (FilmSource & { readonly weight: number })[] };

export interface LatentSpec {
  /** Second seed; z is slerped from the latent of `seed` (t = 0) to that of `seedB` (t = 1). */
  readonly seedB: number;
  readonly t: number;
}

export interface GenerateRequest {
  /** Action id or name; used by film 'random' and for labels. */
  readonly action: number | string;
  /**
   * One action per sample (length = count), overriding `action` sample by sample: the review grid
   * decodes every action in one batch this way.
   */
  readonly actions?: readonly (number | string)[] | null;
  /** Style id or name; null / undefined = any style. */
  readonly style?: number | string | null;
  readonly length: number;
  readonly seed: number;
  readonly count: number;
  readonly film?: FilmSpec;
  readonly z?: LatentSpec | null;
  /** z moved on the latent pad (latentPad.ts), after the z blend */
  readonly pad?: PadSpec | null;
  /** An action sequence (schedule.ts): its segments set the actions and the length, and
   * `action`, `style`, `length`, `film`, `z` are not used. */
  readonly sequence?: SequenceSpec | null;
}

/** How one sample was made: enough to label it and to reproduce it. */
export interface SampleInfo {
  readonly action: number;
  readonly style: number | null;
  readonly seed: number;
  readonly sampleIndex: number;
  /** Bank rows blended for this sample with their normalised weights. */
  readonly film: readonly WeightedEntry[];
  /** the segments, their frames and the schedule, for a sample of a sequence */
  readonly sequence?: SequenceRecord;
  /** a real test-split clip shown in place of a generated sample (web/studio/realClips) */
  readonly real?: RealClipRecord;
}

/** Which real clip a sample is, and its licence: the dataset's, not the model's. */
export interface RealClipRecord {
  readonly name: string;
  readonly source_start: number;
  readonly frames: number;
  readonly split: string;
  readonly license: string;
  readonly credit: string;
}

/**
 * Inputs of one decoder call, decoded on one clock t = 0..length-1: z [B, latentDim]; gamma, beta
 * [B, latentDim] (one row per sample, repeated over the frames) or per-frame schedules [B, length, latentDim]; row-major.
 */
export interface DecoderBatch {
  readonly batch: number;
  readonly length: number;
  readonly z: Float32Array;
  readonly gamma: Float32Array;
  readonly beta: Float32Array;
  readonly samples: readonly SampleInfo[];
}

/** Largest batch one request may ask for (the page shows at most the review grid's size). */
export const MAX_COUNT = 32;

function resolveLabelled(
  value: number | string,
  list: readonly { id: number; name: string; label?: string }[],
  code: 'unknown-action' | 'unknown-style',
  what: string,
): number {
  if (typeof value === 'number') {
    if (Number.isInteger(value) && value >= 0 && value < list.length) return value;
  } else if (typeof value === 'string') {
    const hit = list.find((a) => a.name === value || a.label === value);
    if (hit) return hit.id;
  }
  const known = list.map((a) => a.name).join(', ');
  throw new GenerationError(code, `unknown ${what} "${String(value)}"; the model knows: ${known || '(none)'}`);
}

export function resolveAction(manifest: Manifest, action: number | string): number {
  return resolveLabelled(action, manifest.actions, 'unknown-action', 'action');
}

export function resolveStyle(manifest: Manifest, style: number | string | null | undefined): number | null {
  if (style === null || style === undefined || style === '') return null;
  return resolveLabelled(style, manifest.styles, 'unknown-style', 'style');
}

function isUint32(v: unknown): v is number {
  return typeof v === 'number' && Number.isInteger(v) && v >= 0 && v <= 0xffffffff;
}

/** Checks the scalar fields; throws a GenerationError naming the first bad one. */
export function validateRequest(manifest: Manifest, req: GenerateRequest): void {
  if (typeof req !== 'object' || req === null) throw new GenerationError('bad-request', 'the request must be an object');
  resolveAction(manifest, req.action);
  resolveStyle(manifest, req.style);
  if (req.actions !== undefined && req.actions !== null) {
    if (!Array.isArray(req.actions) || req.actions.length !== req.count) {
      throw new GenerationError('bad-request', `actions must list one action per sample (${String(req.count)})`);
    }
    for (const a of req.actions) requireEntries(manifest, resolveAction(manifest, a), resolveStyle(manifest, req.style));
  }
  const [lo, hi] = manifest.decoder.length_range;
  if (typeof req.length !== 'number' || !Number.isInteger(req.length) || req.length < lo || req.length > hi) {
    throw new GenerationError('bad-length', `length must be a whole number of frames from ${lo} to ${hi}, got ${String(req.length)}`);
  }
  if (typeof req.count !== 'number' || !Number.isInteger(req.count) || req.count < 1 || req.count > MAX_COUNT) {
    throw new GenerationError('bad-count', `count must be a whole number from 1 to ${MAX_COUNT}, got ${String(req.count)}`);
  }
  if (!isUint32(req.seed)) throw new GenerationError('bad-seed', `seed must be a whole number from 0 to 4294967295, got ${String(req.seed)}`);
  if (req.z) {
    if (!isUint32(req.z.seedB)) throw new GenerationError('bad-seed', `z.seedB must be a whole number from 0 to 4294967295, got ${String(req.z.seedB)}`);
    if (typeof req.z.t !== 'number' || !(req.z.t >= 0 && req.z.t <= 1)) {
      throw new GenerationError('bad-request', `z.t must be a number in [0, 1], got ${String(req.z.t)}`);
    }
  }
  if (req.pad) validatePad(req.pad);
  const film = req.film ?? { kind: 'random' };
  if (film.kind === 'blend') {
    if (!Array.isArray(film.entries) || film.entries.length === 0) {
      throw new GenerationError('bad-weights', 'a blend needs at least one bank entry');
    }
    let total = 0;
    for (const e of film.entries) {
      if (typeof e.weight !== 'number' || Number.isNaN(e.weight) || !Number.isFinite(e.weight) || e.weight < 0) {
        throw new GenerationError('bad-weights', `blend weights must be finite and >= 0, got ${String(e.weight)}`);
      }
      total += e.weight;
      if ('index' in e) {
        if (!Number.isInteger(e.index) || e.index < 0 || e.index >= manifest.film_bank.count) {
          throw new GenerationError('bad-entry', `bank entry ${String(e.index)} does not exist (the bank has ${manifest.film_bank.count})`);
        }
      } else {
        const a = resolveAction(manifest, e.action);
        const s = resolveStyle(manifest, e.style);
        requireEntries(manifest, a, s);
      }
    }
    if (!(total > 0)) throw new GenerationError('bad-weights', 'blend weights must add up to more than zero');
  } else if (film.kind === 'random') {
    requireEntries(manifest, resolveAction(manifest, req.action), resolveStyle(manifest, req.style));
  } else {
    throw new GenerationError('bad-request', `film.kind must be "random" or "blend", got "${String((film as { kind: unknown }).kind)}"`);
  }
}

/** Bank rows of (action, style); style null = any. */
export function entriesOf(manifest: Manifest, action: number, style: number | null): number[] {
  const out: number[] = [];
  manifest.film_bank.entries.forEach((e, i) => {
    if (e.action === action && (style === null || e.style === style)) out.push(i);
  });
  return out;
}

function requireEntries(manifest: Manifest, action: number, style: number | null): number[] {
  const rows = entriesOf(manifest, action, style);
  if (rows.length === 0) {
    const a = displayName(manifest.actions[action] ?? { id: action, name: String(action) });
    const s = style === null ? '' : ` in style "${displayName(manifest.styles[style] ?? { id: style, name: String(style) })}"`;
    throw new GenerationError('no-entries', `the FiLM bank has no entry for "${a}"${s}; pick another style`);
  }
  return rows;
}

/** The latent z of sample i of a request (the formula above), [dim] float32; `dirs`: the pad's, when computed already. */
export function sampleLatent(req: GenerateRequest, i: number, dim: number, dirs = req.pad ? padDirections(req.seed, dim) : null): Float32Array {
  const zIndex = req.pad?.shared ? 0 : i;
  let z = latentFromSeed(req.seed, zIndex, dim);
  if (req.z) z = slerp(z, latentFromSeed(req.z.seedB, zIndex, dim), req.z.t);
  return req.pad && dirs ? padLatent(z, dirs, req.pad.u, req.pad.v) : z;
}

/** Validates the request and builds the decoder inputs for all its samples (one batch). */
export function planBatch(manifest: Manifest, bank: FilmBank, req: GenerateRequest): DecoderBatch {
  validateRequest(manifest, req);
  const style = resolveStyle(manifest, req.style);
  const actionOf = (i: number) => resolveAction(manifest, req.actions?.[i] ?? req.action);
  const d = manifest.decoder.latent_dim;
  const B = req.count;
  const z = new Float32Array(B * d);
  const gamma = new Float32Array(B * d);
  const beta = new Float32Array(B * d);
  const samples: SampleInfo[] = [];
  const film = req.film ?? { kind: 'random' as const };
  const dirs = req.pad ? padDirections(req.seed, d) : null;

  for (let i = 0; i < B; i++) {
    const action = actionOf(i);
    z.set(sampleLatent(req, i, d, dirs), i * d);

    const rng = filmStream(req.seed, i);
    let weighted: WeightedEntry[];
    if (film.kind === 'random') {
      const rows = requireEntries(manifest, action, style);
      weighted = [{ index: rows[rng.nextInt(rows.length)] as number, weight: 1 }];
    } else {
      weighted = film.entries.map((e) => {
        if ('index' in e) return { index: e.index, weight: e.weight };
        const rows = requireEntries(manifest, resolveAction(manifest, e.action), resolveStyle(manifest, e.style));
        return { index: rows[rng.nextInt(rows.length)] as number, weight: e.weight };
      });
      const total = weighted.reduce((s, w) => s + w.weight, 0);
      weighted = weighted.map((w) => ({ index: w.index, weight: w.weight / total }));
    }
    const f = bank.blend(weighted);
    gamma.set(f.gamma, i * d);
    beta.set(f.beta, i * d);
    samples.push({ action, style, seed: req.seed, sampleIndex: i, film: weighted });
  }
  return { batch: B, length: req.length, z, gamma, beta, samples };
}
