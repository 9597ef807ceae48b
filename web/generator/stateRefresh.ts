/**
 * The state refresh of a sequence: over each transition the decoder's GRU state is pulled toward
 * the state a clip of the next segment starts from, so that a later segment is not decoded from
 * the state the earlier ones left (which the decoder, trained on 64-frame windows, holds for about
 * one segment: docs/sequences.md). The transition's frames are decoded one at a time, each piece
 * starting from (1 - f) h + f start_state(z'_next) with f = 1 - (1 - fraction)^(1/n) for an
 * n-frame transition, the frames between transitions in one piece each from the state the piece
 * before left. Mirrors export/umcvae/state_refresh.py (the same plan, the same pulls).
 */
import type { FilmBank } from './bank';
import { modulateInto, type MotionTensor, type PieceStart } from './decoder';
import type { Manifest } from './manifest';
import type { DecoderBatch } from './request';
import { continueRoot } from './rootContinuation';
import { layout, transitionStart, type SequenceRecord } from './schedule';

/** One run of the decoder: frames [start, end), its GRUs pulled toward segment `target`'s start state by `pull`. */
export interface Piece {
  readonly start: number;
  readonly end: number;
  readonly target: number;
  readonly pull: number;
}

export interface PieceDecoder {
  readonly stateShape: readonly [number, number];
  runPiece(batch: DecoderBatch, start?: PieceStart): Promise<{ motion: MotionTensor; state: Float32Array }>;
}

/** The pull per frame that leaves (1 - fraction) of the state after `frames` frames. */
export function perFramePull(frames: number, fraction: number): number {
  if (!(fraction >= 0 && fraction <= 1)) throw new RangeError(`the refresh fraction must be in [0, 1], got ${fraction}`);
  if (frames <= 0 || fraction === 0) return 0;
  return 1 - Math.pow(1 - fraction, 1 / frames);
}

/**
 * Segment lengths -> the pieces covering the sequence in order: each transition's frames one by
 * one (pulled toward the next segment), the frames between in one piece (pull 0); the first
 * piece's pull is 1, a clip's start from segment 0.
 */
export function refreshPlan(frames: readonly number[], transition: number, fraction: number): Piece[] {
  const { starts, seams, total } = layout(frames, transition);
  const target = new Int32Array(total);
  frames.forEach((f, k) => target.fill(k, starts[k] as number, (starts[k] as number) + f));
  const pull = new Float64Array(total);
  seams.forEach((s, k) => {
    const lo = transitionStart(s);
    pull.fill(perFramePull(s.width, fraction), lo, lo + s.width);
    target.fill(k + 1, lo, lo + s.width);
  });
  const pieces: Piece[] = [];
  for (let t = 0; t < total; t++) {
    const last = pieces[pieces.length - 1];
    if (pull[t] === 0 && last && last.pull === 0 && last.end === t) pieces[pieces.length - 1] = { ...last, end: t + 1 };
    else pieces.push({ start: t, end: t + 1, target: target[t] as number, pull: pull[t] as number });
  }
  if (pieces.length > 0) pieces[0] = { ...(pieces[0] as Piece), target: 0, pull: 1 };
  return pieces;
}

/** Frames [a, b) of each sample of a [B, T, D] array, as [B, b - a, D]. */
function frameSlice(x: Float32Array, batch: number, frames: number, d: number, a: number, b: number): Float32Array {
  const out = new Float32Array(batch * (b - a) * d);
  for (let i = 0; i < batch; i++) out.set(x.subarray((i * frames + a) * d, (i * frames + b) * d), i * (b - a) * d);
  return out;
}

/**
 * A planned sequence (schedule.ts planSequence) decoded piece by piece with the state refresh,
 * the root then carried across the whole clock's blends as one run's would be.
 */
export async function decodeRefreshed(
  decoder: PieceDecoder,
  manifest: Manifest,
  bank: FilmBank,
  plan: DecoderBatch & { readonly sequence: SequenceRecord },
  fraction: number,
): Promise<MotionTensor> {
  const d = manifest.decoder.latent_dim;
  const B = plan.batch;
  const T = plan.length;
  const C = manifest.pose.channels;
  const [layers, hidden] = decoder.stateShape;
  const clock = plan.clock;
  if (!clock) throw new RangeError('a planned sequence has a clock');
  const record = plan.sequence;
  const out = new Float32Array(B * T * C);
  let state: Float32Array = new Float32Array(layers * B * hidden);
  for (const p of refreshPlan(record.segments.map((s) => s.frames), record.transition, fraction)) {
    const n = p.end - p.start;
    const stateZ = new Float32Array(B * d);
    const entries = record.segments[p.target]?.entries ?? [];
    for (let i = 0; i < B; i++) {
      const f = bank.film(entries[i] as number);
      modulateInto(stateZ, i * d, f.gamma, 0, f.beta, 0, plan.z, i * d, d);
    }
    const piece: DecoderBatch = {
      batch: B, length: n, z: plan.z, samples: plan.samples,
      gamma: frameSlice(plan.gamma, B, T, d, p.start, p.end),
      beta: frameSlice(plan.beta, B, T, d, p.start, p.end),
      clock: clock.subarray(3 * p.start, 3 * p.end),
    };
    const r = await decoder.runPiece(piece, { state, stateZ, pull: p.pull });
    state = r.state;
    for (let i = 0; i < B; i++) out.set(r.motion.data.subarray(i * n * C, (i + 1) * n * C), (i * T + p.start) * C);
  }
  const motion: MotionTensor = { dims: [B, T, C], data: out };
  if (manifest.pose.rot6d === 'columns') continueRoot(motion.data, motion.dims, clock, manifest.skeleton.joints.length);
  return motion;
}
