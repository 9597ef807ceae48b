/**
 * The torch parity goldens (tests/fixtures/parity/, written by the Python export's parity
 * command) and the check of every clip case against the page's decoder: shared by parity.test.ts
 * (one thread) and parityThreads.test.ts (two threads; the runtime's thread count is fixed per
 * process, so each count is its own test file). max |web - torch| <= 1e-4 at every count.
 */
import { expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import type * as Ort from 'onnxruntime-web';
import { Decoder } from '../../../web/generator/decoder';
import { decodeFloat32LE } from '../../../web/generator/float16';
import { validateManifest, type Manifest } from '../../../web/generator/manifest';

export const TOLERANCE = 1e-4;
export const fixtures = process.env.UMCVAE_PARITY_DIR ?? 'tests/fixtures/parity';
const dir = process.env.UMCVAE_MODELS_DIR ?? 'public/models';
const model = join(dir, 'decoder.onnx');
const index = join(fixtures, 'index.json');
export const present = existsSync(index) && existsSync(model) && existsSync(join(dir, 'manifest.json'));
if (!present) console.log(`parity tests skipped: ${existsSync(index) ? model : index} does not exist yet`);

export interface Case {
  name: string;
  B: number;
  T: number;
  z: string;
  gamma: string;
  beta: string;
  motion: string;
}

export function f32(file: string, count: number): Float32Array {
  const bytes = readFileSync(join(fixtures, file));
  if (bytes.byteLength !== count * 4) throw new Error(`${file}: ${bytes.byteLength} bytes, expected ${count * 4}`);
  return decodeFloat32LE(new Uint8Array(bytes), count);
}

export function maxDiff(got: Float32Array, want: Float32Array): number {
  expect(got.length).toBe(want.length);
  let max = 0;
  for (let i = 0; i < got.length; i++) max = Math.max(max, Math.abs(got[i]! - want[i]!));
  return max;
}

export interface Goldens {
  readonly cases: Case[];
  readonly manifest: Manifest | null;
  readonly decoder: Decoder | null;
}

/** The goldens and a decoder on `threads` threads (ort.env is set before the runtime starts). */
export async function loadGoldens(ort: typeof Ort, threads: number): Promise<Goldens> {
  ort.env.wasm.numThreads = threads;
  if (!present) return { cases: [], manifest: null, decoder: null };
  const manifest = validateManifest(JSON.parse(readFileSync(join(dir, 'manifest.json'), 'utf8')));
  const decoder = await Decoder.create(ort, new Uint8Array(readFileSync(model)), manifest);
  return { cases: JSON.parse(readFileSync(index, 'utf8')) as Case[], manifest, decoder };
}

/** One test per clip case: the decoder's motion against the torch golden's. */
export function clipParityTests(g: Goldens, threads: number): void {
  const d = g.manifest?.decoder.latent_dim ?? 0;
  it(`the runtime started ${threads} thread${threads === 1 ? '' : 's'} (no fallback to one)`, async () => {
    const ort = await import('onnxruntime-web');
    expect(ort.env.wasm.numThreads).toBe(threads);
  });
  for (const c of g.cases) {
    it(`${c.name}: B=${c.B} T=${c.T}, ${threads} thread${threads === 1 ? '' : 's'}: max abs diff <= ${TOLERANCE}`, async () => {
      const batch = { batch: c.B, length: c.T, z: f32(c.z, c.B * d), gamma: f32(c.gamma, c.B * d), beta: f32(c.beta, c.B * d), samples: [] };
      const motion = await g.decoder!.run(batch);
      expect(motion.dims).toEqual([c.B, c.T, 147]);
      const max = maxDiff(motion.data, f32(c.motion, c.B * c.T * 147));
      console.log(`parity ${c.name} (${threads} thread${threads === 1 ? '' : 's'}): max abs diff ${max.toExponential(2)}`);
      expect(max).toBeLessThanOrEqual(TOLERANCE);
    });
  }
}
