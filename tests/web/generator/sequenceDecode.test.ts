/**
 * A sequence through the committed decoder under onnxruntime-web in Node: the frame count, finite
 * values, a root that does not jump at the seams, a one-segment sequence is the single clip; and,
 * with a stand-in decoder, that a sequence is one decoder run of its per-frame schedule. Set
 * UMCVAE_MODELS_DIR to test another export folder.
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as ort from 'onnxruntime-web';
import { FilmBank } from '../../../web/generator/bank';
import { Decoder, type MotionTensor } from '../../../web/generator/decoder';
import { validateManifest } from '../../../web/generator/manifest';
import { planBatch, type DecoderBatch } from '../../../web/generator/request';
import { planSequence } from '../../../web/generator/schedule';
import { decodeSequence } from '../../../web/generator/sequenceDecode';
import { LATENT, makeBank, makeManifest } from './helpers';

const dir = process.env.UMCVAE_MODELS_DIR ?? 'public/models';
const present = existsSync(join(dir, 'manifest.json')) && existsSync(join(dir, 'decoder.onnx'));
ort.env.wasm.numThreads = 1;

describe.skipIf(!present)('sequence decoding (onnxruntime-web in Node)', async () => {
  const manifest = present ? validateManifest(JSON.parse(readFileSync(join(dir, 'manifest.json'), 'utf8'))) : (null as never);
  const read = (f: string) => new Uint8Array(readFileSync(join(dir, f)));
  const bank = present ? FilmBank.fromBytes(read(manifest.film_bank.file), manifest) : (null as never);
  const decoder = present ? await Decoder.create(ort, read(manifest.decoder.file), manifest) : (null as never);
  const C = manifest?.pose.channels ?? 0;

  it('decodes walk:60, wave-right-hand:60, run:40 into 160 frames whose root moves continuously', async () => {
    const segments = [{ action: 'walk', frames: 60 }, { action: 'wave-right-hand', frames: 60 }, { action: 'run', frames: 40 }];
    const r = await decodeSequence(decoder, manifest, bank, { action: 'walk', length: 160, seed: 7, count: 1, sequence: { segments, transition: 12 } });
    expect(r.motion.dims).toEqual([1, 160, C]);
    const root = C - 3;
    const step = (t: number) => Math.hypot(r.motion.data[t * C + root]! - r.motion.data[(t - 1) * C + root]!, r.motion.data[t * C + root + 2]! - r.motion.data[(t - 1) * C + root + 2]!);
    let inside = 0;
    for (let t = 1; t < 160; t++) if (t !== 60 && t !== 120) inside = Math.max(inside, step(t));
    expect(Math.max(step(60), step(120))).toBeLessThanOrEqual(1.5 * inside + 1e-3);
  });

  it('a one-segment sequence is the single clip within 1e-5', async () => {
    const single = await decoder.run(planBatch(manifest, bank, { action: 'run', length: 50, seed: 3, count: 2 }));
    const one = await decodeSequence(decoder, manifest, bank, { action: 'run', length: 50, seed: 3, count: 2, sequence: { segments: [{ action: 'run', frames: 50 }], transition: 12 } });
    let worst = 0;
    for (let i = 0; i < single.data.length; i++) worst = Math.max(worst, Math.abs(single.data[i]! - one.motion.data[i]!));
    expect(worst).toBeLessThan(1e-5);
  });

  it('returns the decoder\'s own motion: the seam smoothing is a motion step (web/motion/run) on the page\'s side', async () => {
    const req = { action: 'walk', length: 120, seed: 5, count: 1, sequence: { segments: [{ action: 'walk', frames: 60 }, { action: 'wave-both-hands', frames: 60 }], transition: 12 } };
    const seq = await decodeSequence(decoder, manifest, bank, req);
    const direct = await decoder.run(planSequence(manifest, bank, req));
    expect(direct.dims).toEqual(seq.motion.dims);
    expect(Array.from(seq.motion.data).every((v, i) => v === direct.data[i])).toBe(true);
  });
});

describe('decodeSequence (a stand-in decoder)', () => {
  const C = 9; // one joint
  const manifest = { ...makeManifest(), pose: { channels: C, rot6d: 'columns' as const } };
  const bank = makeBank(manifest);
  const request = { action: 'walk', length: 50, seed: 1, count: 2, sequence: { segments: [{ action: 'walk', frames: 30 }, { action: 'run', frames: 20 }], transition: 6 } };
  const runs: DecoderBatch[] = [];
  const decoder = {
    run: async (b: DecoderBatch): Promise<MotionTensor> => {
      runs.push(b);
      return { dims: [b.batch, b.length, C], data: new Float32Array(b.batch * b.length * C) };
    },
  };

  it('decodes the whole sequence in one run of its per-frame schedule', async () => {
    const r = await decodeSequence(decoder, manifest, bank, request);
    expect(runs.length).toBe(1);
    expect([runs[0]!.batch, runs[0]!.length, runs[0]!.gamma.length, runs[0]!.beta.length, runs[0]!.z.length]).toEqual([2, 50, 2 * 50 * LATENT, 2 * 50 * LATENT, 2 * LATENT]);
    expect(Object.keys(runs[0]!)).not.toContain('clock');
    expect(r.motion.dims).toEqual([2, 50, C]);
    expect(r.samples[0]!.sequence!.frames).toBe(50);
  });
});
