/**
 * The committed decoder under onnxruntime-web in Node (wasm, 1 thread), driven by the engine's
 * own planning code: shapes, determinism, batching, and that T follows `length`.
 * Set UMCVAE_MODELS_DIR to test another export folder.
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as ort from 'onnxruntime-web';
import { FilmBank } from '../../../web/generator/bank';
import { Decoder, repeatOverFrames } from '../../../web/generator/decoder';
import { GenerationError } from '../../../web/generator/errors';
import { validateManifest } from '../../../web/generator/manifest';
import { planBatch } from '../../../web/generator/request';
import { sha256Hex } from '../../../web/generator/download';

const dir = process.env.UMCVAE_MODELS_DIR ?? 'public/models';
const present = existsSync(join(dir, 'manifest.json')) && existsSync(join(dir, 'decoder.onnx'));
if (!present) console.log(`decoder tests skipped: ${dir}/decoder.onnx (or manifest.json) does not exist yet`);

ort.env.wasm.numThreads = 1;

describe.skipIf(!present)('decoder (onnxruntime-web in Node)', async () => {
  const manifest = present ? validateManifest(JSON.parse(readFileSync(join(dir, 'manifest.json'), 'utf8'))) : (null as never);
  const read = (f: string) => new Uint8Array(readFileSync(join(dir, f)));

  it('files match the manifest hashes', async () => {
    for (const f of [manifest.decoder.file, manifest.film_bank.file]) {
      const bytes = read(f);
      expect(bytes.byteLength, f).toBe(manifest.files[f]!.bytes);
      expect(await sha256Hex(bytes), f).toBe(manifest.files[f]!.sha256);
    }
  });

  it('decodes a batch: shapes, finite values, determinism, batch independence', async () => {
    const bank = FilmBank.fromBytes(read(manifest.film_bank.file), manifest);
    const decoder = await Decoder.create(ort, read(manifest.decoder.file), manifest);
    const C = manifest.pose.channels;
    const req = { action: 0, length: 60, seed: 3, count: 3 };
    const a = await decoder.run(planBatch(manifest, bank, req));
    expect(a.dims).toEqual([3, 60, C]);
    expect(a.data.every(Number.isFinite)).toBe(true);
    const b = await decoder.run(planBatch(manifest, bank, req));
    expect(b.data).toEqual(a.data);
    // Sample 0 alone equals sample 0 of the batch (batching does not change results beyond float noise).
    const one = await decoder.run(planBatch(manifest, bank, { ...req, count: 1 }));
    let maxDiff = 0;
    for (let i = 0; i < one.data.length; i++) maxDiff = Math.max(maxDiff, Math.abs(one.data[i]! - a.data[i]!));
    expect(maxDiff).toBeLessThan(1e-4);
    // Different samples differ.
    expect(a.data.subarray(0, 60 * C)).not.toEqual(a.data.subarray(60 * C, 120 * C));
    // T follows the length input across the whole range the page uses.
    const [lo, hi] = manifest.decoder.length_range;
    for (const T of [Math.max(lo, 40), Math.min(hi, 120)]) {
      const m = await decoder.run(planBatch(manifest, bank, { ...req, count: 1, length: T }));
      expect(m.dims).toEqual([1, T, C]);
    }
    // a per-frame schedule [B, T, D] of the clip's rows is the clip
    const plan = planBatch(manifest, bank, req);
    const d = manifest.decoder.latent_dim;
    const schedules = await decoder.run({ ...plan, gamma: repeatOverFrames(plan.gamma, 3, 60, d), beta: repeatOverFrames(plan.beta, 3, 60, d) });
    expect(schedules.data).toEqual(a.data);
    // FiLM of neither shape is refused before the runtime sees it
    await expect(decoder.run({ ...plan, gamma: plan.gamma.subarray(d) })).rejects.toMatchObject({
      code: 'bad-request', message: `gamma has ${2 * d} values: one row per sample [3, ${d}] or one per frame [3, 60, ${d}] gives ${3 * d} or ${3 * 60 * d}`,
    });
    await decoder.release();
  });

  it('refuses at load a decoder that does not fit the manifest and the bank, naming the mismatch', async () => {
    const bytes = read(manifest.decoder.file);
    const latent = { ...manifest, decoder: { ...manifest.decoder, latent_dim: 128 } };
    await expect(Decoder.create(ort, bytes, latent)).rejects.toMatchObject({
      code: 'model-mismatch',
      message: `${manifest.decoder.file} does not fit manifest.json: it takes z of 256 channels, the manifest's latent_dim and the FiLM bank (dim 512 = 2 x 256) give 128`,
    });
    const output = { ...manifest, decoder: { ...manifest.decoder, output: { ...manifest.decoder.output, name: 'poses' } } };
    await expect(Decoder.create(ort, bytes, output)).rejects.toMatchObject({
      code: 'model-mismatch', message: expect.stringMatching(/does not fit manifest\.json: it has no output "poses" \(its outputs are \[motion\]\)$/),
    });
    const { z, ...others } = manifest.decoder.inputs;
    const renamed = { ...manifest, decoder: { ...manifest.decoder, inputs: { ...others, latent: z! } } };
    await expect(Decoder.create(ort, bytes, renamed)).rejects.toMatchObject({
      code: 'model-mismatch', message: expect.stringMatching(/its inputs are \[z, gamma, beta\], the manifest's \[gamma, beta, latent\] \(missing latent\) \(not in the manifest: z\)$/),
    });
  });

  it('rejects a model onnxruntime cannot open with a typed error naming the file (not a checksum error)', async () => {
    const bytes = read(manifest.decoder.file).slice(0, 1000);
    await expect(Decoder.create(ort, bytes, manifest)).rejects.toBeInstanceOf(GenerationError);
    await expect(Decoder.create(ort, bytes, manifest)).rejects.toMatchObject({
      code: 'file-unreadable',
      message: expect.stringMatching(new RegExp(`^${manifest.decoder.file} could not be opened by onnxruntime: `)),
    });
  });
});
