/**
 * Parity: the page's decoder (web/generator/decoder.ts on onnxruntime-web in Node) against the
 * torch goldens of tests/fixtures/parity/ (index.json = [{name, B, T, z, gamma, beta, motion}],
 * gamma and beta one [B, D] row per sample, raw little-endian float32 files, written by the Python
 * export's parity command), every clip on one clock t = 0..T-1; and the page's sequence decode
 * (web/generator/sequenceDecode.ts: one run of the per-frame schedule, then the seam smoothing step)
 * against sequence.json's three-segment golden. max |web - torch| <= 1e-4. The same clip cases
 * on two threads: parityThreads.test.ts.
 */
import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as ort from 'onnxruntime-web';
import type { FilmBank } from '../../../web/generator/bank';
import type { DecoderBatch } from '../../../web/generator/request';
import { decodeSequence } from '../../../web/generator/sequenceDecode';
import { run, stepSettings } from '../../../web/motion/run';
import { clipParityTests, f32, fixtures, loadGoldens, maxDiff, present } from './parityGoldens';

interface SequenceCase {
  frames: number[];
  transition: number;
  easing: 'linear' | 'smooth';
  B: number;
  T: number;
  seam_smoothing: { sigma: number; half: number };
  z: string;
  /** [B, segments, 2D]: each segment's gamma then beta */
  rows: string;
  motion: string;
  smoothed: string;
}

describe.skipIf(!present)('parity with torch', async () => {
  const goldens = await loadGoldens(ort, 1);
  const { cases, manifest, decoder } = goldens;
  const d = manifest?.decoder.latent_dim ?? 0;

  it('has clip cases of the lengths the page offers, each with one row per sample', () => {
    expect(cases.map((c) => c.T)).toEqual(expect.arrayContaining([40, 60, 120]));
    for (const c of cases) expect(Object.keys(c)).not.toContain('clock');
  });

  clipParityTests(goldens, 1);

  it('a three-segment sequence (sequence.json) through the page\'s decodeSequence: one run, then the seam smoothing step', async () => {
    const c = JSON.parse(readFileSync(join(fixtures, 'sequence.json'), 'utf8')) as SequenceCase;
    const smoothing = stepSettings(manifest!.motion_steps, 'seam_smoothing')!;
    expect(smoothing).toMatchObject(c.seam_smoothing);
    const S = c.frames.length;
    const rows = f32(c.rows, c.B * S * 2 * d);
    const z = f32(c.z, c.B * d);
    // bank entry b * S + k is sample b's row of segment k
    const bank = { film: (e: number) => ({ gamma: rows.subarray(e * 2 * d, e * 2 * d + d), beta: rows.subarray(e * 2 * d + d, (e + 1) * 2 * d) }) } as unknown as FilmBank;
    const C = manifest!.pose.channels;
    const want = { motion: f32(c.motion, c.B * c.T * C), smoothed: f32(c.smoothed, c.B * c.T * C) };
    for (let b = 0; b < c.B; b++) {
      const runs: DecoderBatch[] = [];
      // the golden's z in place of the seed's latent, sample by sample (each segment's row is a fixed entry)
      const golden = { run: (batch: DecoderBatch) => (runs.push(batch), decoder!.run({ ...batch, z: z.subarray(b * d, (b + 1) * d) })) };
      const segments = c.frames.map((frames, k) => ({ action: manifest!.actions[0]!.name, frames, entry: b * S + k }));
      const req = { action: segments[0]!.action, length: c.T, seed: 1, count: 1, sequence: { segments, transition: c.transition, easing: c.easing } };
      const one = (v: Float32Array) => v.subarray(b * c.T * C, (b + 1) * c.T * C);
      const plain = await decodeSequence(golden, manifest!, bank, req);
      expect(runs.map((r) => r.length)).toEqual([c.T]); // one decoder run
      const smoothed = { motion: { dims: plain.motion.dims, data: plain.motion.data.slice() } };
      run(smoothed.motion, { segments: c.frames, footLock: false }, [smoothing], { skeleton: { joints: [], parents: [], restJoints: [], rot6d: 'columns' }, fps: manifest!.fps });
      const max = [maxDiff(plain.motion.data, one(want.motion)), maxDiff(smoothed.motion.data, one(want.smoothed))];
      console.log(`parity sequence sample ${b}: max abs diff ${max.map((x) => x.toExponential(2)).join(' (one pass), ')} (seams smoothed)`);
      expect(Math.max(...max)).toBeLessThanOrEqual(1e-4);
      // the smoothing changed the seams: the comparison after it is not the one before
      expect(maxDiff(smoothed.motion.data, one(want.motion))).toBeGreaterThan(1e-3);
    }
  });
});
