/**
 * Parity: the page's decoder (web/generator/decoder.ts on onnxruntime-web in Node) against the
 * torch goldens of tests/fixtures/parity/ (index.json = [{name, B, T, z, gamma, beta, motion,
 * clock?}], raw little-endian float32 files, written by the Python export's parity command; a case
 * without a clock decodes t = 0..T-1), and the state refresh (web/generator/stateRefresh.ts) against
 * sequence.json's three-segment golden. max |web - torch| <= 1e-4.
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as ort from 'onnxruntime-web';
import type { FilmBank } from '../../../web/generator/bank';
import { Decoder } from '../../../web/generator/decoder';
import { decodeFloat32LE } from '../../../web/generator/float16';
import { validateManifest } from '../../../web/generator/manifest';
import { frameWeights, segmentClock, type SequenceRecord } from '../../../web/generator/schedule';
import { decodeRefreshed } from '../../../web/generator/stateRefresh';

const fixtures = process.env.UMCVAE_PARITY_DIR ?? 'tests/fixtures/parity';
const dir = process.env.UMCVAE_MODELS_DIR ?? 'public/models';
const model = join(dir, 'decoder.onnx');
const index = join(fixtures, 'index.json');
const present = existsSync(index) && existsSync(model) && existsSync(join(dir, 'manifest.json'));
if (!present) console.log(`parity tests skipped: ${existsSync(index) ? model : index} does not exist yet`);

interface Case {
  name: string;
  B: number;
  T: number;
  z: string;
  gamma: string;
  beta: string;
  motion: string;
  clock?: string;
}

interface SequenceCase {
  frames: number[];
  transition: number;
  easing: 'linear' | 'smooth';
  B: number;
  T: number;
  fraction: number;
  z: string;
  rows: string;
  clock: string;
  motion: string;
}

function f32(file: string, count: number): Float32Array {
  const bytes = readFileSync(join(fixtures, file));
  if (bytes.byteLength !== count * 4) throw new Error(`${file}: ${bytes.byteLength} bytes, expected ${count * 4}`);
  return decodeFloat32LE(new Uint8Array(bytes), count);
}

function maxDiff(got: Float32Array, want: Float32Array): number {
  expect(got.length).toBe(want.length);
  let max = 0;
  for (let i = 0; i < got.length; i++) max = Math.max(max, Math.abs(got[i]! - want[i]!));
  return max;
}

/** The golden's segments as a planned sequence: rows -> per-frame schedules (schedule.ts's weights), entries k. */
function sequencePlan(c: SequenceCase, d: number) {
  const rows = f32(c.rows, c.B * c.frames.length * 2 * d);
  const { from, weight } = frameWeights(c.frames, c.transition, c.easing);
  const gamma = new Float32Array(c.B * c.T * d);
  const beta = new Float32Array(c.B * c.T * d);
  const row = (b: number, k: number) => rows.subarray((b * c.frames.length + k) * 2 * d, (b * c.frames.length + k + 1) * 2 * d);
  for (let b = 0; b < c.B; b++) {
    for (let t = 0; t < c.T; t++) {
      const w = weight[t]!;
      const r0 = row(b, from[t]!);
      const r1 = row(b, Math.min(from[t]! + 1, c.frames.length - 1));
      for (let j = 0; j < d; j++) {
        gamma[(b * c.T + t) * d + j] = (1 - w) * r0[j]! + w * r1[j]!;
        beta[(b * c.T + t) * d + j] = (1 - w) * r0[d + j]! + w * r1[d + j]!;
      }
    }
  }
  // bank entry b * S + k is sample b's row of segment k
  const bank = { film: (e: number) => ({ gamma: rows.subarray(e * 2 * d, e * 2 * d + d), beta: rows.subarray(e * 2 * d + d, (e + 1) * 2 * d) }) };
  let start = 0;
  const sequence: SequenceRecord = {
    segments: c.frames.map((f, k) => {
      const s = { action: 0, style: null, start, frames: f, entries: Array.from({ length: c.B }, (_, b) => b * c.frames.length + k) };
      start += f;
      return s;
    }),
    seams: [], transition: c.transition, easing: c.easing, frames: c.T,
  };
  const clock = segmentClock(c.frames, c.transition, c.easing);
  expect(maxDiff(clock, f32(c.clock, c.T * 3))).toBe(0);
  return { plan: { batch: c.B, length: c.T, z: f32(c.z, c.B * d), gamma, beta, clock, samples: [], sequence }, bank: bank as unknown as FilmBank };
}

ort.env.wasm.numThreads = 1;

describe.skipIf(!present)('parity with torch', async () => {
  const cases = present ? (JSON.parse(readFileSync(index, 'utf8')) as Case[]) : [];
  const manifest = present ? validateManifest(JSON.parse(readFileSync(join(dir, 'manifest.json'), 'utf8'))) : null;
  const decoder = present ? await Decoder.create(ort, new Uint8Array(readFileSync(model)), manifest!) : null;
  const d = manifest?.decoder.latent_dim ?? 0;

  it('has cases, one of them with a clock that restarts (a sequence)', () => {
    expect(cases.length).toBeGreaterThan(0);
    expect(cases.some((c) => c.clock)).toBe(true);
  });

  for (const c of cases) {
    it(`${c.name}: B=${c.B} T=${c.T} max abs diff <= 1e-4`, async () => {
      const batch = {
        batch: c.B, length: c.T, z: f32(c.z, c.B * d), gamma: f32(c.gamma, c.B * d), beta: f32(c.beta, c.B * d),
        samples: [], ...(c.clock ? { clock: f32(c.clock, c.T * 3) } : {}),
      };
      const { motion } = await decoder!.runPiece(batch); // a clip's start state, no root continuation
      expect(motion.dims).toEqual([c.B, c.T, 147]);
      const max = maxDiff(motion.data, f32(c.motion, c.B * c.T * 147));
      console.log(`parity ${c.name}: max abs diff ${max.toExponential(2)}`);
      expect(max).toBeLessThanOrEqual(1e-4);
    });
  }

  it('the state refresh of a three-segment sequence (sequence.json) matches umcvae.state_refresh', async () => {
    const c = JSON.parse(readFileSync(join(fixtures, 'sequence.json'), 'utf8')) as SequenceCase;
    expect(c.fraction).toBe(manifest!.state_refresh?.fraction);
    const { plan, bank } = sequencePlan(c, d);
    const motion = await decodeRefreshed(decoder!, manifest!, bank, plan, c.fraction);
    const want = f32(c.motion, c.B * c.T * 147);
    const max = maxDiff(motion.data, want);
    console.log(`parity sequence (state refresh): max abs diff ${max.toExponential(2)}`);
    expect(max).toBeLessThanOrEqual(1e-4);
    // and it is not the one pass: the refresh changes the frames after the first transition
    const onePass = await decoder!.run(plan);
    expect(maxDiff(onePass.data, want)).toBeGreaterThan(1e-3);
  });
});
