/**
 * Segments decoded one by one, joined into one motion: the fallback for a decoder.onnx exported
 * before per-frame schedules existed (it takes one (gamma, beta) row per sample).
 *
 * Each segment's root trajectory is re-based to continue where the previous segment ended,
 * heading included: its root rotation and its X/Z path are turned about +Y by the heading change
 * and moved so its first step is the previous segment's last step. Over the first W frames of
 * each next segment its joint rotations are blended from the previous segment's last pose
 * (6D components mixed with the easing weight; the 6D -> rotation step renormalises them).
 *
 * Pose layout: joints x 6D rotation (columns), then root translation (3), Y up, +Z forward.
 */
import { ease, type Easing, type Seam } from './schedule';

/** Heading of a root 6D rotation (columns c1, c2): the yaw of its forward axis c3 = c1 x c2. */
export function headingOf(v: ArrayLike<number>, o: number): number {
  const [ax, ay, az, bx, by, bz] = [v[o], v[o + 1], v[o + 2], v[o + 3], v[o + 4], v[o + 5]] as number[] as [number, number, number, number, number, number];
  const fx = ay * bz - az * by;
  const fz = ax * by - ay * bx;
  return Math.atan2(fx, fz);
}

function turnY(v: Float32Array, o: number, c: number, s: number): void {
  const x = v[o] as number;
  const z = v[o + 2] as number;
  v[o] = c * x + s * z;
  v[o + 2] = -s * x + c * z;
}

/**
 * Joins per-segment motions (each [B, T_k, C], row-major) into [B, sum T_k, C]. `seams` gives
 * each join's transition width (schedule.layout).
 */
export function stitchSegments(parts: readonly Float32Array[], frames: readonly number[], batch: number, channels: number, seams: readonly Seam[], easing: Easing): Float32Array {
  const total = frames.reduce((a, b) => a + b, 0);
  const out = new Float32Array(batch * total * channels);
  const J = (channels - 3) / 6;
  const root = 6 * J;
  for (let b = 0; b < batch; b++) {
    let start = 0;
    frames.forEach((T, k) => {
      const src = parts[k] as Float32Array;
      const dst = b * total * channels + start * channels;
      out.set(src.subarray(b * T * channels, (b + 1) * T * channels), dst);
      if (k > 0) {
        const prev = dst - channels; // last frame of the previous segment, already re-based
        const prev2 = prev - channels;
        const turn = headingOf(out, prev) - headingOf(out, dst);
        const c = Math.cos(turn);
        const s = Math.sin(turn);
        const x0 = out[dst + root] as number;
        const z0 = out[dst + root + 2] as number;
        const back = start >= 2 ? prev2 : prev; // the previous segment's last step continues
        const stepX = (out[prev + root] as number) - (out[back + root] as number);
        const stepZ = (out[prev + root + 2] as number) - (out[back + root + 2] as number);
        const width = seams[k - 1]?.width ?? 0;
        for (let t = 0; t < T; t++) {
          const f = dst + t * channels;
          turnY(out, f, c, s); // root rotation columns c1, c2
          turnY(out, f + 3, c, s);
          const dx = (out[f + root] as number) - x0;
          const dz = (out[f + root + 2] as number) - z0;
          out[f + root] = (out[prev + root] as number) + stepX + c * dx + s * dz;
          out[f + root + 2] = (out[prev + root + 2] as number) + stepZ - s * dx + c * dz;
          if (t < width) {
            const w = ease((t + 0.5) / width, easing);
            for (let i = 0; i < root; i++) out[f + i] = (1 - w) * (out[prev + i] as number) + w * (out[f + i] as number);
            out[f + root + 1] = (1 - w) * (out[prev + root + 1] as number) + w * (out[f + root + 1] as number);
          }
        }
      }
      start += T;
    });
  }
  return out;
}
