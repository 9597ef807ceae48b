import { describe, expect, it } from 'vitest';
import { clipClock, clipClockFor, isCyclic, restartClock } from '../../../web/generator/clock';
import type { Manifest } from '../../../web/generator/manifest';
import { validateManifest } from '../../../web/generator/manifest';
import { planBatch } from '../../../web/generator/request';
import { planSequence, segmentClock } from '../../../web/generator/schedule';
import { requestsFor } from '../../../web/ui/requests';
import { defaultState } from '../../../web/ui/urlState';
import { makeBank, makeManifest, mutable } from './helpers';

const rows = (c: Float32Array) => Array.from({ length: c.length / 3 }, (_, t) => Array.from(c.subarray(3 * t, 3 * t + 3)));
const withClock = (cyclic: string[] = ['walk']): Manifest => ({ ...makeManifest(), clock: { restart_every: 6, crossfade: 2, cyclic_actions: cyclic } });

// the same cases as tests/python/test_decoder_clock.py (export/umcvae/decoder_clock.py)
describe('restartClock', () => {
  it('restarts a clip every n frames with a crossfade and never passes n + crossfade', () => {
    const c = rows(restartClock(clipClock(20), 6, 2));
    expect(c.slice(0, 6)).toEqual([0, 1, 2, 3, 4, 5].map((t) => [t, t, 0]));
    expect(c[6]).toEqual([6, 0, 0.25]);
    expect(c[7]).toEqual([7, 1, 0.75]);
    expect(c[8]).toEqual([2, 2, 0]);
    expect(c[12]).toEqual([6, 0, 0.25]);
    expect(c[14]).toEqual([2, 2, 0]);
    expect(Math.max(...c.flatMap((r) => [r[0] as number, r[1] as number]))).toBeLessThan(8);
  });

  it('keeps short clips as they are', () => {
    expect(restartClock(clipClock(6), 6, 2)).toEqual(clipClock(6));
  });

  it('restarts only inside cyclic segments of a sequence and leaves its transitions', () => {
    const base = segmentClock([20, 20], 4, 'linear');
    const cyclic = Array.from({ length: 40 }, (_, t) => t >= 20);
    const c = rows(restartClock(base, 6, 2, cyclic));
    expect(c.slice(0, 22)).toEqual(rows(base).slice(0, 22));
    expect(c[22]).toEqual([4, 4, 0]);
    expect(c[24]).toEqual([6, 0, 0.25]);
  });

  it('refuses a clock of the wrong shape', () => {
    expect(() => restartClock(new Float32Array(4), 6, 2)).toThrow(/3 values per frame/);
    expect(() => restartClock(clipClock(4), 0, 2)).toThrow(/restartEvery/);
    expect(() => restartClock(clipClock(4), 6, 2, [true])).toThrow(/cyclic has 1 frames/);
  });
});

describe('the clock of a request', () => {
  const m = withClock();
  const bank = makeBank(m);

  it('restarts for a clip of a cyclic action, not for the others or without settings', () => {
    expect(isCyclic(m, 0)).toBe(true);
    expect(isCyclic(m, 1)).toBe(false);
    expect(isCyclic(makeManifest(), 0)).toBe(false);
    expect(clipClockFor(m, 20, [0])).toEqual(restartClock(clipClock(20), 6, 2));
    expect(clipClockFor(m, 20, [0, 1])).toEqual(clipClock(20));
    expect(planBatch(m, bank, { action: 'walk', length: 20, seed: 1, count: 2 }).clock).toEqual(restartClock(clipClock(20), 6, 2));
    expect(planBatch(m, bank, { action: 'run', length: 20, seed: 1, count: 2 }).clock).toEqual(clipClock(20));
  });

  it('restarts inside a sequence only in the cyclic segments', () => {
    const req = { action: 'run', length: 40, seed: 1, count: 1, sequence: { segments: [{ action: 'run', frames: 20 }, { action: 'walk', frames: 20 }], transition: 4, easing: 'linear' as const } };
    const cyclic = Array.from({ length: 40 }, (_, t) => t >= 18);
    expect(planSequence(m, bank, req).clock).toEqual(restartClock(segmentClock([20, 20], 4, 'linear'), 6, 2, cyclic));
  });

  it('splits the review grid into runs of cyclic and other actions, in the manifest order', () => {
    const ctx = { actions: m.actions.map((a) => a.name), styles: m.styles.map((s) => s.name), bankCount: m.film_bank.count };
    const reqs = requestsFor({ ...defaultState(ctx), view: 'review_actions' }, m);
    expect(reqs.map((r) => r.actions)).toEqual([['walk'], ['run', 'wave_left_hand']]);
  });

  it('is checked in the manifest', () => {
    const bad = mutable(withClock(['fly'])) as Record<string, unknown>;
    expect(() => validateManifest(bad)).toThrow(/clock.cyclic_actions\[0\]/);
    const zero = mutable(withClock()) as { clock: { restart_every: number } };
    zero.clock.restart_every = 0;
    expect(() => validateManifest(zero)).toThrow(/clock.restart_every/);
  });
});

describe('restartClock near the end and before a transition', () => {
  it('does not begin a restart that the clip or a transition would cut off', () => {
    expect(restartClock(clipClock(11), 6, 2)).toEqual(clipClock(11));
    expect(Array.from(restartClock(clipClock(12), 6, 2).subarray(18, 21))).toEqual([6, 0, 0.25]);
    const base = segmentClock([10, 20], 4, 'linear');
    expect(restartClock(base, 6, 2).subarray(0, 36)).toEqual(base.subarray(0, 36));
  });
});
