import { describe, expect, it } from 'vitest';
import { GenerationError } from '../../../web/generator/errors';
import { PAD_EXTENT, padCoordinates, padDirections, padLatent, validatePad } from '../../../web/generator/latentPad';
import { latentFromSeed } from '../../../web/generator/prng';
import { planBatch, sampleLatent, validateRequest, type GenerateRequest } from '../../../web/generator/request';
import { LATENT, makeBank, makeManifest } from './helpers';

const dot = (a: Float32Array, b: Float32Array) => a.reduce((s, x, i) => s + x * (b[i] as number), 0);

describe('the latent pad', () => {
  it('has two orthonormal directions that depend on the seed only', () => {
    const [d1, d2] = padDirections(7, 256);
    expect(dot(d1, d1)).toBeCloseTo(1, 5);
    expect(dot(d2, d2)).toBeCloseTo(1, 5);
    expect(Math.abs(dot(d1, d2))).toBeLessThan(1e-6);
    expect(padDirections(7, 256)[0]).toEqual(d1);
    expect(padDirections(8, 256)[0]).not.toEqual(d1);
  });

  it('moves z by u d1 + v d2, which its coordinates read back', () => {
    const dirs = padDirections(3, 64);
    const z = latentFromSeed(3, 0, 64);
    const moved = padLatent(z, dirs, 1.5, -2);
    const { u, v } = padCoordinates(moved, z, dirs);
    expect(u).toBeCloseTo(1.5, 5);
    expect(v).toBeCloseTo(-2, 5);
    expect(padLatent(z, dirs, 0, 0)).toEqual(z);
    // the move's length is sqrt(u^2 + v^2): the pad is a flat plane in z's units
    const step = moved.map((x, i) => x - (z[i] as number));
    expect(Math.sqrt(dot(step, step))).toBeCloseTo(2.5, 5);
  });

  it('refuses a point off the pad', () => {
    expect(() => validatePad({ u: PAD_EXTENT + 0.01, v: 0 })).toThrow(GenerationError);
    expect(() => validatePad({ u: 0, v: Number.NaN })).toThrow(/pad\.v must be a number in \[-3, 3\]/);
    expect(() => validatePad({ u: -PAD_EXTENT, v: PAD_EXTENT })).not.toThrow();
  });
});

describe('requests on the pad', () => {
  const manifest = makeManifest();
  const bank = makeBank(manifest);
  const base: GenerateRequest = { action: 'walk', length: 40, seed: 11, count: 3 };

  it('decodes the z the page computes for each sample', () => {
    const req = { ...base, pad: { u: 1, v: -0.5 } };
    const batch = planBatch(manifest, bank, req);
    const dirs = padDirections(11, LATENT);
    for (let i = 0; i < 3; i++) {
      const want = padLatent(latentFromSeed(11, i, LATENT), dirs, 1, -0.5);
      expect(Array.from(batch.z.subarray(i * LATENT, (i + 1) * LATENT))).toEqual(Array.from(want));
      expect(sampleLatent(req, i, LATENT)).toEqual(want);
    }
  });

  it('gives every sample the same z when shared, each its own bank draw', () => {
    const batch = planBatch(manifest, bank, { ...base, actions: ['walk', 'run', 'wave_left_hand'], pad: { u: 0, v: 0, shared: true } });
    const z0 = Array.from(batch.z.subarray(0, LATENT));
    expect(Array.from(batch.z.subarray(LATENT, 2 * LATENT))).toEqual(z0);
    expect(Array.from(batch.z.subarray(2 * LATENT))).toEqual(z0);
    expect(batch.samples.map((s) => s.action)).toEqual([0, 1, 2]);
    expect(z0).toEqual(Array.from(latentFromSeed(11, 0, LATENT)));
  });

  it('without a pad keeps the old z', () => {
    const batch = planBatch(manifest, bank, base);
    expect(Array.from(batch.z.subarray(LATENT, 2 * LATENT))).toEqual(Array.from(latentFromSeed(11, 1, LATENT)));
  });

  it('is validated with the request', () => {
    expect(() => validateRequest(manifest, { ...base, pad: { u: 9, v: 0 } })).toThrow(/pad\.u/);
  });
});
