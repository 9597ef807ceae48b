import { describe, expect, it } from 'vitest';
import { defaultState } from '../../../web/ui/urlState';
import { filmSpec, REVIEW_SAMPLES, requestsFor } from '../../../web/ui/requests';
import { MAX_COUNT, validateRequest } from '../../../web/generator/request';
import { validateSequenceRequest } from '../../../web/generator/schedule';
import { makeManifest } from '../generator/helpers';

const manifest = makeManifest();
const ctx = { actions: manifest.actions.map((a) => a.name), styles: manifest.styles.map((s) => s.name), bankCount: manifest.film_bank.count };
const base = defaultState(ctx);

describe('requestsFor', () => {
  it('defaults to the paper sampling: one request, random bank entry, no z blend', () => {
    const [r, ...rest] = requestsFor(base, manifest);
    expect(rest).toHaveLength(0);
    expect(r).toMatchObject({ action: 'walk', style: null, length: 60, seed: 42, count: 1, film: { kind: 'random' }, z: null });
    validateRequest(manifest, r!);
  });

  it('blends FiLM sources A and B with weights 1 - t and t', () => {
    const s = { ...base, style: 'active', filmA: { kind: 'entry' as const, index: 0 }, filmB: { kind: 'action' as const, action: 'run' }, filmBlend: 0.25 };
    expect(filmSpec(s)).toEqual({ kind: 'blend', entries: [{ index: 0, weight: 0.75 }, { action: 'run', weight: 0.25 }] });
    // "auto" means the chosen action with the chosen style; zero weights are dropped.
    expect(filmSpec({ ...s, filmA: { kind: 'auto' }, filmBlend: 0.5 }).kind).toBe('blend');
    expect(filmSpec({ ...s, filmA: { kind: 'auto' }, filmBlend: 1 })).toEqual({ kind: 'blend', entries: [{ action: 'run', weight: 1 }] });
    expect(filmSpec({ ...s, filmA: { kind: 'auto' }, filmB: { kind: 'auto' }, filmBlend: 0.5 })).toEqual({
      kind: 'blend',
      entries: [
        { action: 'walk', style: 'active', weight: 0.5 },
        { action: 'walk', style: 'active', weight: 0.5 },
      ],
    });
    for (const r of requestsFor(s, manifest)) validateRequest(manifest, r);
  });

  it('slerps z only when the z slider is above 0', () => {
    expect(requestsFor({ ...base, zBlend: 0.4, zSeedB: 9 }, manifest)[0]!.z).toEqual({ seedB: 9, t: 0.4 });
  });

  it('asks for every action once in the review grid, and for many samples in the other review', () => {
    const all = requestsFor({ ...base, view: 'review_actions', filmBlend: 0.5 }, manifest);
    expect(all).toHaveLength(1); // one batch
    expect(all[0]).toMatchObject({ actions: ['walk', 'run', 'wave_left_hand'], count: 3, film: { kind: 'random' }, style: null });
    validateRequest(manifest, all[0]!);
    expect(requestsFor({ ...base, view: 'review_samples' }, manifest)[0]!.count).toBe(REVIEW_SAMPLES);
    // more actions than one batch holds: batches of MAX_COUNT in the manifest's order, whatever the actions
    const many = { ...manifest, actions: Array.from({ length: MAX_COUNT + 3 }, (_, id) => ({ id, name: `a${id}` })) };
    const batches = requestsFor({ ...base, view: 'review_actions' }, many);
    expect(batches.map((r) => r.count)).toEqual([MAX_COUNT, 3]);
    expect(batches.flatMap((r) => r.actions)).toEqual(many.actions.map((a) => a.name));
  });

  it('asks for the whole sequence in one request when the state has one', () => {
    const sequence = { segments: [{ action: 'walk', frames: 60, style: 'any', entry: null }, { action: 'run', frames: 40, style: 'active', entry: 3 }], transition: 12, easing: 'smooth' as const };
    const rs = requestsFor({ ...base, view: 'review_actions', samples: 2, seed: 7, sequence }, manifest);
    expect(rs).toHaveLength(1);
    expect(rs[0]).toMatchObject({ length: 100, seed: 7, count: 2, sequence: { segments: [{ action: 'walk', frames: 60, style: null, entry: null }, { action: 'run', frames: 40, style: 'active', entry: 3 }], transition: 12, easing: 'smooth' } });
    validateSequenceRequest(manifest, rs[0]!);
  });

  it('moves z on the pad in the teach view only, with the samples and never the sequence', () => {
    const sequence = { segments: [{ action: 'walk', frames: 60, style: 'any', entry: null }], transition: 12, easing: 'linear' as const };
    const teach = { ...base, view: 'teach' as const, samples: 2, pad: { u: 1.5, v: -1 }, sequence };
    const [r] = requestsFor(teach, manifest);
    expect(r).toMatchObject({ action: 'walk', count: 2, pad: { u: 1.5, v: -1 } });
    expect(r!.sequence).toBeUndefined();
    validateRequest(manifest, r!);
    expect(requestsFor({ ...teach, pad: { u: 0, v: 0 } }, manifest)[0]).not.toHaveProperty('pad');
    expect(requestsFor({ ...teach, view: 'samples', sequence: null }, manifest)[0]).not.toHaveProperty('pad');
  });
});
