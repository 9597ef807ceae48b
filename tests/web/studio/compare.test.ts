import { describe, expect, it } from 'vitest';
import type { Manifest } from '../../../web/generator/manifest';
import { compareParam, compareRequests, sharedActions, stateFor } from '../../../web/studio/compare';
import { linkWithModel, withoutModel } from '../../../web/studio/modelChoice';
import { requestsFor } from '../../../web/ui/requests';
import { defaultState, type StudioState } from '../../../web/ui/urlState';
import { makeManifest } from '../generator/helpers';

const a = makeManifest(); // walk, run, wave_left_hand; styles active, elderly
/** A second model: run and walk (another order), a bow, one style, another latent size. */
function other(latent = a.decoder.latent_dim): Manifest {
  return {
    ...a,
    actions: [
      { id: 0, name: 'run' },
      { id: 1, name: 'walk' },
      { id: 2, name: 'bow' },
    ],
    styles: [{ id: 0, name: 'active' }],
    decoder: { ...a.decoder, latent_dim: latent },
  };
}
const state = (patch: Partial<StudioState> = {}): StudioState => ({ ...defaultState({ actions: a.actions.map((x) => x.name), styles: ['active', 'elderly'], bankCount: 5 }), ...patch });

describe('the link', () => {
  it('reads ?compare= and keeps it, with ?model=, apart from the settings', () => {
    expect(compareParam('?model=wo_in&compare=bandai10')).toBe('bandai10');
    expect(compareParam('?compare=')).toBeNull();
    expect(withoutModel('?model=wo_in&compare=wo_lr&seed=3')).toBe('?seed=3');
    expect(linkWithModel('http://h/p/#seed=3', 'wo_in', 'wo_lr')).toBe('http://h/p/?model=wo_in&compare=wo_lr#seed=3');
    expect(linkWithModel('http://h/p/?compare=wo_lr#seed=3', null, 'wo_lr')).toBe('http://h/p/?compare=wo_lr#seed=3');
    expect(linkWithModel('http://h/p/?compare=wo_lr#seed=3', null)).toBe('http://h/p/#seed=3');
  });
});

describe('compareRequests', () => {
  it('asks the second model for the same action, length, count and seed', () => {
    const s = state({ action: 'run', samples: 3, seed: 7, lengthFrames: 50 });
    const got = compareRequests(s, a, other());
    expect(got.missing).toEqual([]);
    expect(got.sameZ).toBe(true);
    expect(got.requests).toEqual(requestsFor(s, other()));
    expect(got.requests[0]).toMatchObject({ action: 'run', count: 3, seed: 7, length: 50, film: { kind: 'random' } });
  });

  it('says which action the second model lacks and asks it for nothing', () => {
    const got = compareRequests(state({ action: 'wave_left_hand' }), a, other());
    expect(got).toMatchObject({ requests: [], missing: ['wave_left_hand'] });
  });

  it('reads a style it lacks as any style, and a bank row of the first model as a random entry of the action', () => {
    const s = state({ action: 'walk', style: 'elderly', filmA: { kind: 'entry', index: 1 }, filmB: { kind: 'action', action: 'wave_left_hand' }, filmBlend: 0.5 });
    const mapped = stateFor(s, other()).state;
    expect(mapped).toMatchObject({ style: 'any', filmA: { kind: 'auto' }, filmB: { kind: 'auto' }, filmBlend: 0 });
    expect(compareRequests(s, a, other()).requests[0]).toMatchObject({ style: null, film: { kind: 'random' } });
    // a blend towards an action both models have stays a blend
    const blend = stateFor(state({ action: 'walk', filmB: { kind: 'action', action: 'run' }, filmBlend: 0.25 }), other()).state;
    expect(blend).toMatchObject({ filmB: { kind: 'action', action: 'run' }, filmBlend: 0.25 });
  });

  it('shows the shared actions in the all-actions view, in the first model\'s order', () => {
    expect(sharedActions(a, other())).toEqual(['walk', 'run']);
    const got = compareRequests(state({ view: 'review_actions' }), a, other());
    expect(got.missing).toEqual(['wave_left_hand']);
    expect(got.requests.flatMap((r) => r.actions ?? [])).toEqual(['run', 'walk']);
  });

  it('decodes a sequence only when the second model has every segment\'s action, its bank rows as random entries', () => {
    const seq = { segments: [{ action: 'walk', frames: 40, style: 'elderly', entry: 1 }, { action: 'run', frames: 40, style: 'any', entry: null }], transition: 8, easing: 'smooth' } as StudioState['sequence'];
    const got = compareRequests(state({ sequence: seq }), a, other());
    expect(got.missing).toEqual([]);
    expect(got.requests[0]?.sequence?.segments).toEqual([
      { action: 'walk', frames: 40, style: null, entry: null },
      { action: 'run', frames: 40, style: null, entry: null },
    ]);
    const lacking = { ...seq!, segments: [...seq!.segments, { action: 'wave_left_hand', frames: 40, style: 'any', entry: null }] };
    expect(compareRequests(state({ sequence: lacking }), a, other()).missing).toEqual(['wave_left_hand']);
  });

  it('says when the latent sizes differ (the same seed, another z)', () => {
    expect(compareRequests(state(), a, other(a.decoder.latent_dim * 2)).sameZ).toBe(false);
  });
});
