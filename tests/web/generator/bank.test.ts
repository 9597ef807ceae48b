import { describe, expect, it } from 'vitest';
import { FilmBank } from '../../../web/generator/bank';
import { GenerationError } from '../../../web/generator/errors';
import { LATENT, makeBank, makeManifest, mutable } from './helpers';

describe('FilmBank', () => {
  it('reads rows as gamma then beta', () => {
    const bank = makeBank();
    const f = bank.film(2);
    expect(Array.from(f.gamma)).toEqual([3, 3, 3, 3]);
    expect(Array.from(f.beta)).toEqual([-2, -2, -2, -2]);
  });

  it('finds the entries of an action and style', () => {
    const bank = makeBank();
    expect(bank.indicesOf(0)).toEqual([0, 1]);
    expect(bank.indicesOf(0, 1)).toEqual([1]);
    expect(bank.indicesOf(1, 1)).toEqual([]);
  });

  it('blends with normalised weights', () => {
    const f = makeBank().blend([
      { index: 0, weight: 1 },
      { index: 2, weight: 3 },
    ]);
    expect(f.gamma[0]).toBeCloseTo(0.25 * 1 + 0.75 * 3);
    expect(f.beta[0]).toBeCloseTo(0.75 * -2);
  });

  it('rejects a missing row and all-zero weights', () => {
    const bank = makeBank();
    expect(() => bank.film(99)).toThrow(GenerationError);
    expect(() => bank.blend([{ index: 0, weight: 0 }])).toThrow(/more than zero/);
  });

  it('decodes float16 bytes and checks their size', () => {
    const m = mutable(makeManifest());
    m.film_bank.dtype = 'float16';
    const n = m.film_bank.count * 2 * LATENT;
    const bytes = new Uint8Array(n * 2);
    for (let i = 0; i < n; i++) bytes[2 * i + 1] = 0x3c; // 1.0
    const bank = FilmBank.fromBytes(bytes, m as never);
    expect(bank.film(4).beta[3]).toBe(1);
    try {
      FilmBank.fromBytes(bytes.subarray(0, 10), m as never);
      expect.unreachable();
    } catch (e) {
      expect((e as GenerationError).code).toBe('file-truncated');
    }
    bytes[1] = 0x7c; // +Inf
    expect(() => FilmBank.fromBytes(bytes, m as never)).toThrow(/non-finite/);
  });
});
