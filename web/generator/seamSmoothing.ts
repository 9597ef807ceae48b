/**
 * The seam smoothing of a sequence decoded in one pass (mirror of export/umcvae/seam_smoothing.py):
 * within `half` frames of each seam every pose channel is blended with a Gaussian low-pass of itself
 * (sigma frames), the low-pass's weight a raised cosine, 1 at the seam frame and 0 at `half` (the
 * larger where two seams' windows overlap); frames past the ends repeat the end frames. Without it
 * the hands whip through the transition: the seams' Peak Jerk was 2.4x the segments' own
 * (docs/experiments.md "Where the seams' jerk comes from").
 */
import type { MotionTensor } from './decoder';
import { layout } from './schedule';

export interface SeamSmoothing {
  readonly sigma: number;
  readonly half: number;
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
