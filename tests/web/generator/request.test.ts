import { describe, expect, it } from 'vitest';
import { GenerationError, type GenerationErrorCode } from '../../../web/generator/errors';
import { latentFromSeed } from '../../../web/generator/prng';
import { planBatch, validateRequest, type GenerateRequest } from '../../../web/generator/request';
import { slerp } from '../../../web/generator/slerp';
import { LATENT, makeBank, makeManifest } from './helpers';

const manifest = makeManifest();
const bank = makeBank(manifest);
const base: GenerateRequest = { action: 'walk', length: 60, seed: 42, count: 2 };

function codeOf(req: unknown): GenerationErrorCode | 'none' {
  try {
    validateRequest(manifest, req as GenerateRequest);
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    expect((e as Error).message.length).toBeGreaterThan(10);
    return (e as GenerationError).code;
  }
  return 'none';
}

describe('validateRequest', () => {
  it('accepts good requests by name or id', () => {
    expect(codeOf(base)).toBe('none');
    expect(codeOf({ ...base, action: 1, style: 'active' })).toBe('none');
    expect(codeOf({ ...base, action: 'Run' })).toBe('none'); // the label works too
  });

  it.each([
    [{ ...base, action: 'fly' }, 'unknown-action'],
    [{ ...base, action: 7 }, 'unknown-action'],
    [{ ...base, style: 'sleepy' }, 'unknown-style'],
    [{ ...base, action: 'run', style: 'elderly' }, 'no-entries'],
    [{ ...base, length: 15 }, 'bad-length'],
    [{ ...base, length: 201 }, 'bad-length'],
    [{ ...base, length: 60.5 }, 'bad-length'],
    [{ ...base, length: Number.NaN }, 'bad-length'],
    [{ ...base, count: 0 }, 'bad-count'],
    [{ ...base, count: 33 }, 'bad-count'],
    [{ ...base, seed: -1 }, 'bad-seed'],
    [{ ...base, seed: 2 ** 32 }, 'bad-seed'],
    [{ ...base, z: { seedB: 1, t: 1.5 } }, 'bad-request'],
    [{ ...base, z: { seedB: 1.5, t: 0.5 } }, 'bad-seed'],
    [{ ...base, film: { kind: 'blend', entries: [] } }, 'bad-weights'],
    [{ ...base, film: { kind: 'blend', entries: [{ index: 0, weight: Number.NaN }] } }, 'bad-weights'],
    [{ ...base, film: { kind: 'blend', entries: [{ index: 0, weight: -0.5 }] } }, 'bad-weights'],
    [{ ...base, film: { kind: 'blend', entries: [{ index: 0, weight: Infinity }] } }, 'bad-weights'],
    [{ ...base, film: { kind: 'blend', entries: [{ index: 0, weight: 0 }] } }, 'bad-weights'],
    [{ ...base, film: { kind: 'blend', entries: [{ index: 5, weight: 1 }] } }, 'bad-entry'],
    [{ ...base, film: { kind: 'blend', entries: [{ action: 'swim', weight: 1 }] } }, 'unknown-action'],
    [{ ...base, film: { kind: 'nope' } }, 'bad-request'],
    [null, 'bad-request'],
    [{ ...base, actions: ['walk'] }, 'bad-request'],
    [{ ...base, actions: ['walk', 'fly'] }, 'unknown-action'],
    [{ ...base, actions: ['walk', 'run'], style: 'elderly' }, 'no-entries'],
  ] as [unknown, GenerationErrorCode][])('rejects %j with %s', (req, code) => {
    expect(codeOf(req)).toBe(code);
  });
});

describe('planBatch', () => {
  it('builds one batch with seeded z and a random entry of the action', () => {
    const b = planBatch(manifest, bank, base);
    expect(b.batch).toBe(2);
    expect(b.length).toBe(60);
    expect(b.z.subarray(0, LATENT)).toEqual(latentFromSeed(42, 0, LATENT));
    expect(b.z.subarray(LATENT)).toEqual(latentFromSeed(42, 1, LATENT));
    for (const s of b.samples) {
      expect(s.film).toHaveLength(1);
      expect([0, 1]).toContain(s.film[0]!.index); // walk rows
      const row = s.film[0]!.index;
      expect(b.gamma[s.sampleIndex * LATENT]).toBe(1 + row);
    }
  });

  it('is reproducible and sample i does not depend on count', () => {
    const a = planBatch(manifest, bank, { ...base, count: 4 });
    const b = planBatch(manifest, bank, { ...base, count: 1 });
    expect(a.z.subarray(0, LATENT)).toEqual(b.z);
    expect(a.samples[0]!.film).toEqual(b.samples[0]!.film);
    expect(planBatch(manifest, bank, base)).toEqual(planBatch(manifest, bank, base));
  });

  it('respects the style', () => {
    const b = planBatch(manifest, bank, { ...base, style: 'elderly', count: 6 });
    for (const s of b.samples) expect(s.film[0]!.index).toBe(1);
  });

  it('blends fixed rows and random rows of other actions with normalised weights', () => {
    const b = planBatch(manifest, bank, {
      ...base,
      count: 1,
      film: { kind: 'blend', entries: [{ index: 0, weight: 1 }, { action: 'wave_left_hand', weight: 3 }] },
    });
    expect(b.samples[0]!.film).toEqual([
      { index: 0, weight: 0.25 },
      { index: 4, weight: 0.75 },
    ]);
    expect(b.gamma[0]).toBeCloseTo(0.25 * 1 + 0.75 * 5);
  });

  it('takes one action per sample from `actions`', () => {
    const b = planBatch(manifest, bank, { ...base, count: 3, actions: ['walk', 'run', 2] });
    expect(b.samples.map((s) => s.action)).toEqual([0, 1, 2]);
    expect([2, 3]).toContain(b.samples[1]!.film[0]!.index);
    expect(b.samples[2]!.film[0]!.index).toBe(4);
  });

  it('slerps z between two seeds', () => {
    const b = planBatch(manifest, bank, { ...base, count: 1, z: { seedB: 7, t: 0.3 } });
    expect(b.z).toEqual(slerp(latentFromSeed(42, 0, LATENT), latentFromSeed(7, 0, LATENT), 0.3));
    const end = planBatch(manifest, bank, { ...base, count: 1, z: { seedB: 7, t: 1 } });
    end.z.forEach((v, i) => expect(v).toBeCloseTo(latentFromSeed(7, 0, LATENT)[i]!, 5));
  });
});
