/**
 * A sequence's shape, shared by the planner (schedule.ts), the requests (request.ts), the page's
 * sequence editor and the seam smoothing: the limits, the segments and seams, and per frame which
 * segment's FiLM row it takes and how far into the next (mirror of export/umcvae/schedule.py).
 */

export const SEGMENT_FRAMES: readonly [number, number] = [20, 200];
export const MAX_SEGMENTS = 12;
export const MAX_SEQUENCE_FRAMES = 1200;
export const TRANSITION_FRAMES: readonly [number, number] = [0, 30];
export const DEFAULT_TRANSITION = 12;

/**
 * How the schedule moves from one segment's row to the next: straight, or smoothstep (3u^2 - 2u^3).
 * Straight by default: the evaluation's sequences (python -m umcvae.evaluate.sequences, its table
 * in docs/sequences.md) compare the two on the same sequences.
 */
export const EASINGS = ['smooth', 'linear'] as const;
export type Easing = (typeof EASINGS)[number];
export const DEFAULT_EASING: Easing = 'linear';

export interface SequenceSegment {
  readonly action: number | string;
  readonly style?: number | string | null;
  readonly frames: number;
  /** a fixed bank row; null / undefined = a seeded random entry of (action, style) */
  readonly entry?: number | null;
}

export interface SequenceSpec {
  readonly segments: readonly SequenceSegment[];
  /** requested transition length in frames (TRANSITION_FRAMES) */
  readonly transition: number;
  readonly easing?: Easing;
}

/** One segment as planned: what it is, where it lies, and the bank row it used (per sample). */
export interface PlannedSegment {
  readonly action: number;
  readonly style: number | null;
  readonly start: number;
  readonly frames: number;
  /** the bank row of each sample */
  readonly entries: readonly number[];
}

/** One seam: the first frame of the next segment and the transition's actual width there. */
export interface Seam {
  readonly frame: number;
  readonly width: number;
}

/** What a sequence was made of: enough to label its frames, export it and reproduce it. */
export interface SequenceRecord {
  readonly segments: readonly PlannedSegment[];
  readonly seams: readonly Seam[];
  readonly transition: number;
  readonly easing: Easing;
  readonly frames: number;
}

export function ease(u: number, easing: Easing): number {
  const x = Math.min(1, Math.max(0, u));
  return easing === 'linear' ? x : x * x * (3 - 2 * x);
}

/** The first frame of a seam's transition window (it straddles the seam, the larger half after it). */
export function transitionStart(s: Seam): number {
  return s.frame - Math.floor(s.width / 2);
}

/** Segment starts and seams (with clipped transition widths) of a list of segment lengths. */
export function layout(frames: readonly number[], transition: number): { starts: number[]; seams: Seam[]; total: number } {
  const starts: number[] = [];
  let total = 0;
  for (const f of frames) {
    starts.push(total);
    total += f;
  }
  const seams: Seam[] = [];
  for (let k = 1; k < frames.length; k++) {
    seams.push({ frame: starts[k] as number, width: Math.max(0, Math.min(transition, frames[k - 1] as number, frames[k] as number)) });
  }
  return { starts, seams, total };
}

/**
 * Per frame t: the segment whose row it takes (`from`), the next one (`to`) and the weight of
 * `to` (0 outside transitions). Pure; shared by the planner, the tests and the evaluation.
 */
export function frameWeights(frames: readonly number[], transition: number, easing: Easing): { from: Int32Array; weight: Float32Array } {
  const { starts, seams, total } = layout(frames, transition);
  const from = new Int32Array(total);
  const weight = new Float32Array(total);
  frames.forEach((f, k) => from.fill(k, starts[k] as number, (starts[k] as number) + f));
  seams.forEach((s, i) => {
    if (s.width === 0) return;
    const lo = transitionStart(s);
    for (let t = lo; t < lo + s.width; t++) {
      from[t] = i;
      weight[t] = ease((t - lo + 0.5) / s.width, easing);
    }
  });
  return { from, weight };
}
