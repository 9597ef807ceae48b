import { describe, expect, it } from 'vitest';
import { GenerationError, type GenerationErrorCode } from '../../../web/generator/errors';
import { latentFromSeed } from '../../../web/generator/prng';
import { planBatch, type GenerateRequest } from '../../../web/generator/request';
import { planSequence, validateSequenceRequest } from '../../../web/generator/schedule';
import { ease, frameWeights, layout, type SequenceSpec } from '../../../web/generator/sequenceSpec';
import { LATENT, makeBank, makeManifest } from './helpers';

const manifest = makeManifest();
const bank = makeBank(manifest);
const seq = (segments: SequenceSpec['segments'], transition = 12, easing?: SequenceSpec['easing']): GenerateRequest => ({
  action: 'walk', length: 60, seed: 7, count: 1, sequence: { segments, transition, easing },
});
const three = seq([{ action: 'walk', frames: 60 }, { action: 'wave_left_hand', frames: 60 }, { action: 'run', frames: 40 }]);

function codeOf(req: GenerateRequest): GenerationErrorCode | 'none' {
  try {
    validateSequenceRequest(manifest, req);
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    return (e as GenerationError).code;
  }
  return 'none';
}

describe('ease', () => {
  it('runs from 0 to 1, linear or smoothstep, clamped', () => {
    for (const e of ['linear', 'smooth'] as const) {
      expect(ease(0, e)).toBe(0);
      expect(ease(1, e)).toBe(1);
      expect(ease(0.5, e)).toBeCloseTo(0.5);
      expect(ease(-1, e)).toBe(0);
      expect(ease(2, e)).toBe(1);
    }
    expect(ease(0.25, 'linear')).toBe(0.25);
    expect(ease(0.25, 'smooth')).toBeCloseTo(0.15625);
  });
});

describe('layout and frameWeights', () => {
  it('places segments and clips each transition to its neighbours', () => {
    const l = layout([60, 20, 40], 30);
    expect(l.starts).toEqual([0, 60, 80]);
    expect(l.total).toBe(120);
    expect(l.seams).toEqual([{ frame: 60, width: 20 }, { frame: 80, width: 20 }]);
  });

  it('centres each transition on its seam and is monotone inside it', () => {
    for (const easing of ['linear', 'smooth'] as const) {
      const { from, weight } = frameWeights([60, 60, 40], 12, easing);
      expect(from.length).toBe(160);
      expect([from[0], from[53], from[54], from[65], from[66], from[159]]).toEqual([0, 0, 0, 0, 1, 2]); // inside a transition: the segment before it
      expect(weight[53]).toBe(0);
      expect(weight[66]).toBe(0);
      for (let t = 55; t < 66; t++) expect(weight[t]!).toBeGreaterThan(weight[t - 1]!);
      expect(weight[54]! + weight[65]!).toBeCloseTo(1); // symmetric about the seam
      expect(weight[54]!).toBeGreaterThan(0);
      expect(weight[65]!).toBeLessThan(1);
    }
  });

  it('a zero transition switches at the seam', () => {
    const { from, weight } = frameWeights([30, 30], 0, 'smooth');
    expect(from[29]).toBe(0);
    expect(from[30]).toBe(1);
    expect(Array.from(weight).every((w) => w === 0)).toBe(true);
  });
});

describe('validateSequenceRequest', () => {
  it.each([
    [three, 'none'],
    [seq([]), 'bad-request'],
    [seq(Array.from({ length: 13 }, () => ({ action: 'walk', frames: 20 }))), 'bad-request'],
    [seq(Array.from({ length: 7 }, () => ({ action: 'walk', frames: 200 }))), 'bad-length'],
    [seq([{ action: 'walk', frames: 19 }]), 'bad-length'],
    [seq([{ action: 'walk', frames: 201 }]), 'bad-length'],
    [seq([{ action: 'walk', frames: 30.5 }]), 'bad-length'],
    [seq([{ action: 'fly', frames: 30 }]), 'unknown-action'],
    [seq([{ action: 'run', style: 'elderly', frames: 30 }]), 'no-entries'],
    [seq([{ action: 'run', style: 'elderly', frames: 30, entry: 1 }]), 'none'],
    [seq([{ action: 'walk', frames: 30, entry: 5 }]), 'bad-entry'],
    [seq([{ action: 'walk', frames: 30 }], 31), 'bad-request'],
    [seq([{ action: 'walk', frames: 30 }], -1), 'bad-request'],
    [seq([{ action: 'walk', frames: 30 }], 12, 'bouncy' as never), 'bad-request'],
    [{ ...three, count: 0 }, 'bad-count'],
    [{ ...three, seed: -1 }, 'bad-seed'],
  ] as [GenerateRequest, string][])('%#: %s', (req, code) => {
    expect(codeOf(req)).toBe(code);
  });
});

describe('planSequence', () => {
  it('one z per sample and a per-frame schedule [B, T, D] following the segments', () => {
    const req = { ...three, count: 2, sequence: { ...three.sequence!, segments: three.sequence!.segments.map((s, k) => ({ ...s, entry: [0, 4, 2][k] })) } };
    const b = planSequence(manifest, bank, req);
    expect(b.length).toBe(160);
    expect(b.z.length).toBe(2 * LATENT);
    expect(b.gamma.length).toBe(2 * 160 * LATENT);
    expect(b.beta.length).toBe(2 * 160 * LATENT);
    expect(Array.from(b.z.subarray(LATENT))).toEqual(Array.from(latentFromSeed(7, 1, LATENT)));
    const g = (i: number, t: number) => b.gamma[(i * 160 + t) * LATENT]!;
    // bank row r has gamma 1 + r and beta -r
    expect([g(0, 0), g(0, 53), g(0, 66), g(0, 130), g(1, 159)]).toEqual([1, 1, 5, 3, 3]);
    expect(g(0, 60)).toBeGreaterThan(1);
    expect(g(0, 60)).toBeLessThan(5);
    expect(b.beta[(0 * 160 + 66) * LATENT]).toBe(-4);
    expect(b.sequence.segments.map((s) => [s.action, s.start, s.frames])).toEqual([[0, 0, 60], [2, 60, 60], [1, 120, 40]]);
    expect(b.sequence.seams).toEqual([{ frame: 60, width: 12 }, { frame: 120, width: 12 }]);
    expect(b.sequence.easing).toBe('linear'); // the default
    expect(b.samples[1]!.sequence).toBe(b.sequence);
    expect(Object.keys(b).sort()).toEqual(['batch', 'beta', 'gamma', 'length', 'samples', 'sequence', 'z']); // no clock: t = 0..T-1
  });

  it('a one-segment sequence is the single clip (same z, same bank draw)', () => {
    const single = planBatch(manifest, bank, { action: 'run', length: 40, seed: 9, count: 3 });
    const one = planSequence(manifest, bank, { ...seq([{ action: 'run', frames: 40 }]), seed: 9, count: 3 });
    expect(Array.from(one.z)).toEqual(Array.from(single.z));
    for (let i = 0; i < 3; i++) {
      expect(one.samples[i]!.film[0]!.index).toBe(single.samples[i]!.film[0]!.index);
      for (let t = 0; t < 40; t++) {
        expect(Array.from(one.gamma.subarray((i * 40 + t) * LATENT, (i * 40 + t + 1) * LATENT))).toEqual(Array.from(single.gamma.subarray(i * LATENT, (i + 1) * LATENT)));
      }
    }
  });

  it('is deterministic and seeded', () => {
    const a = planSequence(manifest, bank, three);
    const b = planSequence(manifest, bank, three);
    expect(Array.from(a.gamma)).toEqual(Array.from(b.gamma));
    const c = planSequence(manifest, bank, { ...three, seed: 8 });
    expect(Array.from(c.z)).not.toEqual(Array.from(a.z));
  });
});
