/**
 * The state refresh's plan and its piece-by-piece decoding (web/generator/stateRefresh.ts) with a
 * recording fake decoder: pieces cover the sequence once, transitions go one frame a run pulled
 * toward the next segment, each run starts from the state the run before returned. Its numbers
 * against torch: parity.test.ts (sequence.json).
 */
import { describe, expect, it } from 'vitest';
import type { MotionTensor, PieceStart } from '../../../web/generator/decoder';
import type { DecoderBatch } from '../../../web/generator/request';
import { planSequence } from '../../../web/generator/schedule';
import { decodeRefreshed, perFramePull, refreshPlan, type PieceDecoder } from '../../../web/generator/stateRefresh';
import { LATENT, makeBank, makeManifest } from './helpers';

describe('perFramePull', () => {
  it('leaves (1 - fraction) of the state after the transition', () => {
    expect(Math.pow(1 - perFramePull(12, 0.5), 12)).toBeCloseTo(0.5, 12);
    expect(perFramePull(12, 0)).toBe(0);
    expect(perFramePull(0, 0.5)).toBe(0);
    expect(perFramePull(4, 1)).toBe(1);
    expect(() => perFramePull(12, -0.1)).toThrow(/\[0, 1\]/);
  });
});

describe('refreshPlan (mirrors umcvae.state_refresh.refresh_plan)', () => {
  it('steps each transition one frame at a time toward the next segment', () => {
    const plan = refreshPlan([60, 60, 40], 12, 0.5);
    const f = perFramePull(12, 0.5);
    expect(plan[0]).toEqual({ start: 0, end: 54, target: 0, pull: 1 });
    expect(plan.length).toBe(27);
    expect(plan.slice(1, 13).map((p) => [p.start, p.end - p.start, p.target, p.pull])).toEqual(
      Array.from({ length: 12 }, (_, i) => [54 + i, 1, 1, f]),
    );
    expect(plan[13]).toEqual({ start: 66, end: 114, target: 1, pull: 0 });
    expect(plan[26]).toEqual({ start: 126, end: 160, target: 2, pull: 0 });
    const covered = plan.flatMap((p) => Array.from({ length: p.end - p.start }, (_, i) => p.start + i));
    expect(covered).toEqual(Array.from({ length: 160 }, (_, t) => t));
  });

  it('is one piece without transitions or without a refresh', () => {
    expect(refreshPlan([60, 60], 0, 0.5)).toEqual([{ start: 0, end: 120, target: 0, pull: 1 }]);
    expect(refreshPlan([60, 60, 30], 12, 0)).toEqual([{ start: 0, end: 150, target: 0, pull: 1 }]);
  });

  it('clips a transition to a short neighbour as the schedule does', () => {
    const plan = refreshPlan([20, 6, 20], 12, 0.5);
    expect(plan.filter((p) => p.pull > 0 && p.pull < 1).length).toBe(12); // 6 + 6
  });
});

/** Records every run; its motion is the frame's clock t in channel 0 and the state the sum of the pulls so far. */
function fakeDecoder(layers = 2, hidden = 3) {
  const runs: { batch: DecoderBatch; start: PieceStart }[] = [];
  const dec: PieceDecoder = {
    stateShape: [layers, hidden],
    async runPiece(batch: DecoderBatch, start?: PieceStart) {
      runs.push({ batch, start: start! });
      const C = 3 * 6 + 3;
      const data = new Float32Array(batch.batch * batch.length * C);
      for (let b = 0; b < batch.batch; b++) for (let t = 0; t < batch.length; t++) data[(b * batch.length + t) * C] = batch.clock![3 * t]!;
      const state = new Float32Array(layers * batch.batch * hidden).fill(runs.length);
      const motion: MotionTensor = { dims: [batch.batch, batch.length, C], data };
      return { motion, state };
    },
  };
  return { dec, runs };
}

describe('decodeRefreshed', () => {
  // rot6d 'rows': no root continuation, so the fake motion comes back as the runs wrote it
  const base = makeManifest();
  const manifest = { ...base, pose: { ...base.pose, rot6d: 'rows' as const }, state_refresh: { fraction: 0.5 } };
  const bank = makeBank(manifest);
  const req = { action: 'walk', length: 100, seed: 3, count: 2, sequence: { segments: [{ action: 'walk', frames: 40 }, { action: 'run', frames: 30, entry: 3 }, { action: 'walk', frames: 30 }], transition: 8 } };

  it('runs the plan, threading the state and pulling toward the next segment', async () => {
    const plan = planSequence(manifest, bank, req);
    const { dec, runs } = fakeDecoder();
    const motion = await decodeRefreshed(dec, manifest, bank, plan, 0.5);
    const pieces = refreshPlan([40, 30, 30], 8, 0.5);
    expect(runs.length).toBe(pieces.length);
    expect(motion.dims).toEqual([2, 100, manifest.pose.channels]);
    runs.forEach((r, i) => {
      const p = pieces[i]!;
      expect(r.batch.length).toBe(p.end - p.start);
      expect(r.start.pull).toBe(p.pull);
      // the state in is the one the previous run returned (the first: zeros)
      expect(Array.from(r.start.state)).toEqual(new Array(2 * 2 * 3).fill(i));
      // the target's z' = gamma * z + beta of the target segment's bank row, per sample
      for (let b = 0; b < 2; b++) {
        const f = bank.film(plan.sequence.segments[p.target]!.entries[b]!);
        for (let j = 0; j < LATENT; j++) {
          expect(r.start.stateZ[b * LATENT + j]).toBeCloseTo(f.gamma[j]! * plan.z[b * LATENT + j]! + f.beta[j]!, 6);
        }
      }
      // the run's schedule is the plan's frames
      expect(Array.from(r.batch.gamma.subarray(0, LATENT))).toEqual(Array.from(plan.gamma.subarray(p.start * LATENT, (p.start + 1) * LATENT)));
    });
    // every frame written once, in place: channel 0 carries each frame's clock t
    const C = manifest.pose.channels;
    for (let b = 0; b < 2; b++) for (let t = 0; t < 100; t++) expect(motion.data[(b * 100 + t) * C]).toBe(plan.clock![3 * t]);
  });
});
