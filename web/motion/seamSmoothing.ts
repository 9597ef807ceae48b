/**
 * The seam smoothing of a sequence decoded in one pass, a motion step after the decoder (mirror of
 * export/umcvae/motion/seam_smoothing.py; web/motion/run.ts applies it to sequences, a clip has no seam):
 * within `half` frames of each seam every pose channel is blended with a Gaussian low-pass of itself
 * (sigma frames), the low-pass's weight a raised cosine, 1 at the seam frame and 0 at `half` (the
 * larger where two seams' windows overlap); frames past the ends repeat the end frames. Without it
 * the hands whip through the transition (docs/experiments.md "Where the seams' jerk comes from"
 * measures it).
 */
import type { MotionTensor } from '../generator/decoder';
import { bounded, fail } from '../generator/manifestFields';
import { layout } from '../generator/sequenceSpec';
import type { MotionStepModule } from './step';

export interface SeamSmoothing {
  readonly sigma: number;
  readonly half: number;
}

export interface SeamSmoothingSettings extends SeamSmoothing {
  readonly name: 'seam_smoothing';
}

/** Ranges of the settings (frames): beyond them a value is a damaged or hostile manifest. */
export const LIMITS = { sigma: [0.1, 10], half: [1, 60] } as const;

/** The manifest's settings of the step (`field` names it in the card). */
export function seamSmoothingSettings(s: Record<string, unknown>, field: string): SeamSmoothingSettings {
  if (typeof s.sigma !== 'number' || !(s.sigma > 0 && s.sigma <= 10)) fail(`${field}.sigma`, 'must be a number of frames in (0, 10]');
  bounded(s.sigma, `${field}.sigma`, ...LIMITS.sigma);
  bounded(s.half, `${field}.half`, ...LIMITS.half, true);
  return s as unknown as SeamSmoothingSettings;
}

export function gaussianKernel(sigma: number): Float64Array {
  if (!(sigma > 0)) throw new RangeError(`the seam smoothing's sigma must be > 0 frames, got ${sigma}`);
  const r = Math.ceil(3 * sigma);
  const k = new Float64Array(2 * r + 1);
  let sum = 0;
  for (let i = -r; i <= r; i++) sum += k[i + r] = Math.exp(-0.5 * (i / sigma) ** 2);
  for (let i = 0; i < k.length; i++) k[i] = (k[i] as number) / sum;
  return k;
}

/** Per frame: the low-pass's weight (raised cosine around each seam frame). */
export function seamWeights(frames: readonly number[], half: number): Float64Array {
  if (!(Number.isInteger(half) && half >= 1)) throw new RangeError(`the seam smoothing's half width must be a whole number >= 1, got ${half}`);
  const { seams, total } = layout(frames, 0);
  const w = new Float64Array(total);
  for (const s of seams) {
    for (let t = Math.max(0, s.frame - half + 1); t < Math.min(total, s.frame + half); t++) {
      const v = 0.5 * (1 + Math.cos((Math.PI * Math.abs(t - s.frame)) / half));
      if (v > (w[t] as number)) w[t] = v;
    }
  }
  return w;
}

/** Smooths motion [B, T, C] in place at the seams of segments `frames` long. */
export function smoothSeams(motion: MotionTensor, frames: readonly number[], p: SeamSmoothing): void {
  const [B, T, C] = motion.dims;
  const total = frames.reduce((a, f) => a + f, 0);
  if (total !== T) throw new RangeError(`the segments' ${total} frames do not match the motion's ${T}`);
  const w = seamWeights(frames, p.half);
  const k = gaussianKernel(p.sigma);
  const r = (k.length - 1) / 2;
  const data = motion.data;
  const src = new Float64Array(T * C);
  for (let b = 0; b < B; b++) {
    const o = b * T * C;
    for (let i = 0; i < T * C; i++) src[i] = data[o + i] as number;
    for (let t = 0; t < T; t++) {
      const wt = w[t] as number;
      if (wt === 0) continue;
      for (let c = 0; c < C; c++) {
        let low = 0;
        for (let j = -r; j <= r; j++) low += (k[j + r] as number) * (src[Math.min(T - 1, Math.max(0, t + j)) * C + c] as number);
        data[o + t * C + c] = (1 - wt) * (src[t * C + c] as number) + wt * low;
      }
    }
  }
}

/** The motion step: a sequence's seams smoothed; a clip has none. */
export const seamSmoothing: MotionStepModule<SeamSmoothingSettings> = {
  name: 'seam_smoothing',
  settings: (s, field) => seamSmoothingSettings(s, field),
  apply(motion, request, settings) {
    if (!request.segments || request.segments.length < 2) return false;
    smoothSeams(motion, request.segments, settings);
    return true;
  },
};
