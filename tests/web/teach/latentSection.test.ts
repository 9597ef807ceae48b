import { describe, expect, it } from 'vitest';
import { validateRequest } from '../../../web/generator/request';
import { defaultState } from '../../../web/ui/urlState';
import { multiplesRequests, SEVERAL_Z } from '../../../web/teach/latentSection';
import { makeManifest } from '../generator/helpers';

const manifest = makeManifest();
const ctx = { actions: manifest.actions.map((a) => a.name), styles: [], bankCount: 5 };

describe('the small multiples\u2019 requests', () => {
  it('decode the pad\u2019s one z under every action and one bank entry under several z', () => {
    const s = { ...defaultState(ctx), seed: 9, lengthFrames: 50, pad: { u: 1, v: -2 } };
    const first = { action: 1, style: null, seed: 9, sampleIndex: 0, film: [{ index: 3, weight: 1 }] };
    const { everyAction, severalZ } = multiplesRequests(s, manifest, first);
    expect(everyAction).toMatchObject({ actions: ['walk', 'run', 'wave_left_hand'], count: 3, length: 50, seed: 9, pad: { u: 1, v: -2, shared: true } });
    expect(severalZ).toMatchObject({ action: 1, count: SEVERAL_Z, film: { kind: 'blend', entries: [{ index: 3, weight: 1 }] } });
    expect(severalZ).not.toHaveProperty('pad');
    validateRequest(manifest, everyAction);
    validateRequest(manifest, severalZ!);
    expect(multiplesRequests(s, manifest, null).severalZ).toBeNull();
  });
});
