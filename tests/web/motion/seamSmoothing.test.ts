/**
 * web/motion/seamSmoothing.ts: the low-pass blended in around the seams only, and the same
 * numbers as export/umcvae/motion/seam_smoothing.py on the committed golden (sequence.smoothed.f32,
 * the decoded motion of sequence.json smoothed with the shipped settings).
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { decodeFloat32LE } from '../../../web/generator/float16';
import { gaussianKernel, seamWeights, smoothSeams } from '../../../web/motion/seamSmoothing';

const fixtures = process.env.UMCVAE_PARITY_DIR ?? 'tests/fixtures/parity';
const SETTINGS = { sigma: 2, half: 12 };

function jerkPeak(data: Float32Array, T: number, C: number, c: number): number {
  let peak = 0;
  for (let t = 3; t < T; t++) {
    const v = (i: number) => data[i * C + c] as number;
    peak = Math.max(peak, Math.abs(v(t) - 3 * v(t - 1) + 3 * v(t - 2) - v(t - 3)));
  }
  return peak;
}

describe('seam smoothing', () => {
  it('has a normalised kernel three sigma wide and refuses sigma 0', () => {
    const k = gaussianKernel(2);
    expect(k.length).toBe(13);
    expect(k.reduce((a, x) => a + x, 0)).toBeCloseTo(1, 12);
    expect(() => gaussianKernel(0)).toThrow(/sigma/);
  });

  it('weights 1 at each seam, 0 from half a window on, the larger where two overlap', () => {
    const w = seamWeights([30, 30, 30], 12);
    expect(w[30]).toBe(1);
    expect(w[60]).toBe(1);
    expect(Array.from(w.slice(0, 19)).every((x) => x === 0)).toBe(true);
    expect(Array.from(w.slice(42, 49)).every((x) => x === 0)).toBe(true);
    expect(w[20]!).toBeGreaterThan(0);
    expect(w[29]!).toBeCloseTo(w[31]!, 12);
    expect(seamWeights([20, 10, 20], 12)[25]).toBeCloseTo(0.5 * (1 + Math.cos((Math.PI * 5) / 12)), 12);
    expect(() => seamWeights([20, 20], 0)).toThrow(/half/);
  });

  it('leaves the frames away from the seams alone and takes the jerk out of a jump', () => {
    const T = 100, C = 2;
    const data = new Float32Array(T * C);
    for (let t = 0; t < T; t++) for (let c = 0; c < C; c++) data[t * C + c] = (t >= 50 ? 1 : 0) + 0.001 * Math.sin(t * (c + 1));
    const before = data.slice();
    smoothSeams({ dims: [1, T, C], data }, [50, 50], SETTINGS);
    for (let i = 0; i < 39 * C; i++) expect(data[i]).toBe(before[i]);
    for (let i = 62 * C; i < T * C; i++) expect(data[i]).toBe(before[i]);
    expect(jerkPeak(data, T, C, 0)).toBeLessThan(0.2 * jerkPeak(before, T, C, 0));
    expect(() => smoothSeams({ dims: [1, T, C], data }, [50, 40], SETTINGS)).toThrow(/do not match/);
  });

  it.skipIf(!existsSync(join(fixtures, 'sequence.json')))('gives umcvae.motion.seam_smoothing\'s numbers on the golden (max diff <= 1e-5)', () => {
    const c = JSON.parse(readFileSync(join(fixtures, 'sequence.json'), 'utf8')) as { B: number; T: number; frames: number[]; motion: string; smoothed: string; seam_smoothing: { sigma: number; half: number } };
    const n = c.B * c.T * 147;
    const read = (f: string) => decodeFloat32LE(new Uint8Array(readFileSync(join(fixtures, f))), n);
    const motion = read(c.motion);
    const want = read(c.smoothed);
    smoothSeams({ dims: [c.B, c.T, 147], data: motion }, c.frames, c.seam_smoothing);
    let max = 0, moved = 0;
    const raw = read(c.motion);
    for (let i = 0; i < n; i++) {
      max = Math.max(max, Math.abs(motion[i]! - want[i]!));
      moved = Math.max(moved, Math.abs(raw[i]! - want[i]!));
    }
    expect(max).toBeLessThanOrEqual(1e-5);
    expect(moved).toBeGreaterThan(1e-3);
  });
});
