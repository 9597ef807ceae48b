import { describe, expect, it } from 'vitest';
import type { MotionTensor } from '../../../web/generator/decoder';
import type { DecoderBatch } from '../../../web/generator/request';
import { decodeSequence } from '../../../web/generator/sequenceDecode';
import { headingOf, stitchSegments } from '../../../web/generator/stitch';
import { LATENT, makeBank, makeManifest } from './helpers';

const J = 1;
const C = 6 * J + 3;

/** A root walking straight along its heading `yaw` at `speed` m/frame, T frames. */
function walking(T: number, yaw: number, speed: number): Float32Array {
  const out = new Float32Array(T * C);
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  for (let t = 0; t < T; t++) {
    // R = Ry(yaw): columns (c, 0, -s), (0, 1, 0)
    out.set([c, 0, -s, 0, 1, 0, s * speed * t, 0.1, c * speed * t], t * C);
  }
  return out;
}

describe('stitchSegments', () => {
  it('headingOf reads the yaw of the forward axis', () => {
    expect(headingOf(walking(1, 0.7, 0), 0)).toBeCloseTo(0.7);
  });

  it('continues the root where the previous segment ended, heading included', () => {
    const a = walking(20, Math.PI / 2, 0.05); // walks along +X
    const b = walking(20, 0, 0.05); // walks along +Z from the origin
    const out = stitchSegments([a, b], [20, 20], 1, C, [{ frame: 20, width: 0 }], 'smooth');
    const x = (t: number) => out[t * C + 6]!;
    const z = (t: number) => out[t * C + 8]!;
    for (let t = 1; t < 40; t++) {
      expect(Math.hypot(x(t) - x(t - 1), z(t) - z(t - 1))).toBeCloseTo(0.05, 5);
    }
    expect(z(39)).toBeCloseTo(0, 5); // still along +X: b was turned to a's heading
    expect(headingOf(out, 30 * C)).toBeCloseTo(Math.PI / 2, 5);
  });

  it('blends the rotations over the transition from the last pose', () => {
    const a = walking(20, 0, 0);
    const b = walking(20, 0, 0);
    for (let t = 0; t < 20; t++) b[t * C + 7] = 0.5; // height differs
    const out = stitchSegments([a, b], [20, 20], 1, C, [{ frame: 20, width: 4 }], 'linear');
    expect([20, 21, 22, 23, 24].map((t) => out[t * C + 7]!)).toEqual([0.1 + 0.4 * 0.125, 0.1 + 0.4 * 0.375, 0.1 + 0.4 * 0.625, 0.1 + 0.4 * 0.875, 0.5].map((v) => Math.fround(v)));
  });
});

describe('decodeSequence', () => {
  const manifest = { ...makeManifest(), pose: { channels: C, rot6d: 'columns' as const } };
  const bank = makeBank(manifest);
  const request = { action: 'walk', length: 60, seed: 1, count: 2, sequence: { segments: [{ action: 'walk', frames: 30 }, { action: 'run', frames: 20 }], transition: 6 } };
  const fake = (takesSchedules: boolean) => {
    const runs: DecoderBatch[] = [];
    return {
      runs,
      takesSchedules,
      run: async (b: DecoderBatch): Promise<MotionTensor> => {
        runs.push(b);
        const data = new Float32Array(b.batch * b.length * C);
        for (let i = 0; i < b.batch; i++) for (let t = 0; t < b.length; t++) data.set(walking(1, 0, 0), (i * b.length + t) * C);
        return { dims: [b.batch, b.length, C], data };
      },
    };
  };

  it('one pass with schedules when the decoder takes them', async () => {
    const d = fake(true);
    const r = await decodeSequence(d, manifest, bank, request);
    expect(r.mode).toBe('schedule');
    expect(d.runs.length).toBe(1);
    expect(d.runs[0]!.gamma.length).toBe(2 * 50 * LATENT);
    expect(r.motion.dims).toEqual([2, 50, C]);
    expect(r.samples[0]!.sequence!.frames).toBe(50);
  });

  it('segment by segment with an older decoder, one row per sample', async () => {
    const d = fake(false);
    const r = await decodeSequence(d, manifest, bank, request);
    expect(r.mode).toBe('segments');
    expect(d.runs.map((b) => [b.length, b.gamma.length])).toEqual([[30, 2 * LATENT], [20, 2 * LATENT]]);
    expect(r.motion.dims).toEqual([2, 50, C]);
    expect(r.motion.data.length).toBe(2 * 50 * C);
  });
});
