/**
 * Parity: onnxruntime-web in Node against the torch goldens of tests/fixtures/parity/
 * (index.json = [{name, B, T, z, gamma, beta, motion, clock?}], raw little-endian float32 files,
 * written by the Python export's parity command; a case without a clock decodes t = 0..T-1).
 * max |web - torch| <= 1e-4.
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as ort from 'onnxruntime-web';
import { clipClock } from '../../../web/generator/clock';
import { repeatOverFrames } from '../../../web/generator/decoder';
import { decodeFloat32LE } from '../../../web/generator/float16';

const fixtures = process.env.UMCVAE_PARITY_DIR ?? 'tests/fixtures/parity';
const dir = process.env.UMCVAE_MODELS_DIR ?? 'public/models';
const model = join(dir, 'decoder.onnx');
const index = join(fixtures, 'index.json');
const present = existsSync(index) && existsSync(model);
// A decoder exported with per-frame schedules takes gamma, beta [B, T, D]: the goldens' one row per
// sample is repeated over the frames, as the page does (web/generator/decoder.ts).
const schedules = existsSync(join(dir, 'manifest.json')) &&
  (JSON.parse(readFileSync(join(dir, 'manifest.json'), 'utf8')) as { decoder: { inputs: { gamma: { shape: unknown[] } } } })
    .decoder.inputs.gamma.shape.length === 3;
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

function f32(file: string, count: number): Float32Array {
  const bytes = readFileSync(join(fixtures, file));
  if (bytes.byteLength !== count * 4) throw new Error(`${file}: ${bytes.byteLength} bytes, expected ${count * 4}`);
  return decodeFloat32LE(new Uint8Array(bytes), count);
}

function film(rows: Float32Array, c: Case, d: number): ort.Tensor {
  return schedules
    ? new ort.Tensor('float32', repeatOverFrames(rows, c.B, c.T, d), [c.B, c.T, d])
    : new ort.Tensor('float32', rows, [c.B, d]);
}

ort.env.wasm.numThreads = 1;

describe.skipIf(!present)('parity with torch', async () => {
  const cases = present ? (JSON.parse(readFileSync(index, 'utf8')) as Case[]) : [];
  const session = present ? await ort.InferenceSession.create(new Uint8Array(readFileSync(model)), { executionProviders: ['wasm'] }) : null;
  const out = session?.outputNames[0] ?? 'motion';

  it('has cases, one of them with a clock that restarts (a sequence)', () => {
    expect(cases.length).toBeGreaterThan(0);
    expect(cases.some((c) => c.clock)).toBe(true);
  });

  for (const c of cases) {
    it(`${c.name}: B=${c.B} T=${c.T} max abs diff <= 1e-4`, async () => {
      const d = readFileSync(join(fixtures, c.z)).byteLength / 4 / c.B;
      const feeds = {
        z: new ort.Tensor('float32', f32(c.z, c.B * d), [c.B, d]),
        gamma: film(f32(c.gamma, c.B * d), c, d),
        beta: film(f32(c.beta, c.B * d), c, d),
        clock: new ort.Tensor('float32', c.clock ? f32(c.clock, c.T * 3) : clipClock(c.T), [c.T, 3]),
      };
      const res = (await session!.run(feeds))[out]!;
      expect(res.dims[0]).toBe(c.B);
      expect(res.dims[1]).toBe(c.T);
      const got = res.data as Float32Array;
      const want = f32(c.motion, got.length);
      let max = 0;
      for (let i = 0; i < got.length; i++) max = Math.max(max, Math.abs(got[i]! - want[i]!));
      console.log(`parity ${c.name}: max abs diff ${max.toExponential(2)}`);
      expect(max).toBeLessThanOrEqual(1e-4);
    });
  }
});
