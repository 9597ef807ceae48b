/**
 * Action sequences: segments (action, style, frames, optional bank entry) joined by transitions,
 * planned as ONE decoder batch whose gamma and beta are per-frame schedules [B, T, D] and whose z
 * is one latent per sample, decoded in one run on one clock t = 0..T-1, so the recurrent decoder
 * carries its state across the seams.
 *
 * Each segment's (gamma, beta) row comes from the bank as a single clip's does (request.ts): the
 * given entry, or a random entry of (action, style) drawn from filmStream(seed, i), the segments
 * drawing one after another from the same stream (a one-segment sequence is the single clip).
 *
 * A transition of W frames is centred on the seam between segments k and k+1 at frame S: for
 * frames t in [S - W/2, S + W/2) the row is (1 - w) row_k + w row_{k+1},
 * w = ease((t - (S - W/2) + 0.5) / W). W is the requested length clipped to both neighbours'
 * lengths, so two transitions never overlap inside a segment.
 */
import type { FilmBank } from './bank';
import { GenerationError } from './errors';
import type { Manifest } from './manifest';
import { filmStream, latentFromSeed } from './prng';
import { SEGMENT_FRAMES, MAX_SEGMENTS, MAX_SEQUENCE_FRAMES, TRANSITION_FRAMES, EASINGS, DEFAULT_EASING, ease, layout, frameWeights, type SequenceSpec, type PlannedSegment, type SequenceRecord } from './sequenceSpec';
import { MAX_COUNT, entriesOf, resolveAction, resolveStyle, type DecoderBatch, type GenerateRequest, type SampleInfo } from './request';

function whole(v: unknown, lo: number, hi: number): boolean {
  return typeof v === 'number' && Number.isInteger(v) && v >= lo && v <= hi;
}

/** Checks a sequence request; throws a GenerationError naming the first bad segment or field. */
export function validateSequenceRequest(manifest: Manifest, req: GenerateRequest): SequenceSpec {
  const seq = req?.sequence;
  if (!seq || !Array.isArray(seq.segments) || seq.segments.length === 0) throw new GenerationError('bad-request', 'a sequence needs at least one segment');
  if (seq.segments.length > MAX_SEGMENTS) throw new GenerationError('bad-request', `a sequence has at most ${MAX_SEGMENTS} segments, got ${seq.segments.length}`);
  let total = 0;
  seq.segments.forEach((s, k) => {
    const action = resolveAction(manifest, s.action);
    const style = resolveStyle(manifest, s.style);
    if (!whole(s.frames, SEGMENT_FRAMES[0], SEGMENT_FRAMES[1])) {
      throw new GenerationError('bad-length', `segment ${k + 1} must last ${SEGMENT_FRAMES[0]}-${SEGMENT_FRAMES[1]} frames, got ${String(s.frames)}`);
    }
    total += s.frames;
    if (s.entry !== null && s.entry !== undefined) {
      if (!whole(s.entry, 0, manifest.film_bank.count - 1)) throw new GenerationError('bad-entry', `bank entry ${String(s.entry)} of segment ${k + 1} does not exist (the bank has ${manifest.film_bank.count})`);
    } else if (entriesOf(manifest, action, style).length === 0) {
      throw new GenerationError('no-entries', `the FiLM bank has no entry for segment ${k + 1} ("${String(s.action)}"${style === null ? '' : ` in style "${String(s.style)}"`})`);
    }
  });
  if (total > MAX_SEQUENCE_FRAMES) throw new GenerationError('bad-length', `a sequence lasts at most ${MAX_SEQUENCE_FRAMES} frames, got ${total}`);
  if (!whole(seq.transition, TRANSITION_FRAMES[0], TRANSITION_FRAMES[1])) {
    throw new GenerationError('bad-request', `the transition must be ${TRANSITION_FRAMES[0]}-${TRANSITION_FRAMES[1]} frames, got ${String(seq.transition)}`);
  }
  if (seq.easing !== undefined && !EASINGS.includes(seq.easing)) throw new GenerationError('bad-request', `easing must be one of ${EASINGS.join(', ')}`);
  if (!whole(req.count, 1, MAX_COUNT)) throw new GenerationError('bad-count', `count must be a whole number from 1 to ${MAX_COUNT}, got ${String(req.count)}`);
  if (!whole(req.seed, 0, 0xffffffff)) throw new GenerationError('bad-seed', `seed must be a whole number from 0 to 4294967295, got ${String(req.seed)}`);
  return seq;
}

/** The bank rows of every segment for every sample ([sample][segment]), drawn as documented above. */
export function segmentEntries(manifest: Manifest, req: GenerateRequest, seq: SequenceSpec): number[][] {
  const out: number[][] = [];
  for (let i = 0; i < req.count; i++) {
    const rng = filmStream(req.seed, i);
    out.push(
      seq.segments.map((s) => {
        if (s.entry !== null && s.entry !== undefined) return s.entry;
        const rows = entriesOf(manifest, resolveAction(manifest, s.action), resolveStyle(manifest, s.style));
        return rows[rng.nextInt(rows.length)] as number;
      }),
    );
  }
  return out;
}

/** The record of a planned sequence: its segments, seams and schedule. */
export function sequenceRecord(manifest: Manifest, seq: SequenceSpec, entries: readonly (readonly number[])[]): SequenceRecord {
  const frames = seq.segments.map((s) => s.frames);
  const { starts, seams, total } = layout(frames, seq.transition);
  const segments = seq.segments.map((s, k) => ({
    action: resolveAction(manifest, s.action),
    style: resolveStyle(manifest, s.style),
    start: starts[k] as number,
    frames: s.frames,
    entries: entries.map((row) => row[k] as number),
  }));
  return { segments, seams, transition: seq.transition, easing: seq.easing ?? DEFAULT_EASING, frames: total };
}

/** The sequence as one batch: per-frame gamma, beta [B * T * D], one z per sample. */
export function planSequence(manifest: Manifest, bank: FilmBank, req: GenerateRequest): DecoderBatch & { readonly sequence: SequenceRecord } {
  const seq = validateSequenceRequest(manifest, req);
  const d = manifest.decoder.latent_dim;
  const B = req.count;
  const entries = segmentEntries(manifest, req, seq);
  const record = sequenceRecord(manifest, seq, entries);
  const T = record.frames;
  const { from, weight } = frameWeights(seq.segments.map((s) => s.frames), seq.transition, record.easing);
  const z = new Float32Array(B * d);
  const gamma = new Float32Array(B * T * d);
  const beta = new Float32Array(B * T * d);
  const samples: SampleInfo[] = [];
  for (let i = 0; i < B; i++) {
    z.set(latentFromSeed(req.seed, i, d), i * d);
    const films = (entries[i] as number[]).map((e) => bank.film(e));
    for (let t = 0; t < T; t++) {
      const a = films[from[t] as number] as { gamma: Float32Array; beta: Float32Array };
      const o = (i * T + t) * d;
      const w = weight[t] as number;
      if (w === 0) {
        gamma.set(a.gamma, o);
        beta.set(a.beta, o);
        continue;
      }
      const b = films[(from[t] as number) + 1] as { gamma: Float32Array; beta: Float32Array };
      for (let j = 0; j < d; j++) {
        gamma[o + j] = (1 - w) * (a.gamma[j] as number) + w * (b.gamma[j] as number);
        beta[o + j] = (1 - w) * (a.beta[j] as number) + w * (b.beta[j] as number);
      }
    }
    const first = record.segments[0] as PlannedSegment;
    samples.push({ action: first.action, style: first.style, seed: req.seed, sampleIndex: i, film: [{ index: first.entries[i] as number, weight: 1 }], sequence: record });
  }
  return { batch: B, length: T, z, gamma, beta, samples, sequence: record };
}
