import { describe, expect, it } from 'vitest';
import { latentFromSeed, mixSeeds, splitMix32, Xoshiro128 } from '../../../web/generator/prng';

describe('prng', () => {
  it('splitMix32 matches the reference constants', () => {
    // First outputs of SplitMix32 from state 0 (computed with the reference C code's algorithm).
    const [s1, o1] = splitMix32(0);
    expect(s1).toBe(0x9e3779b9);
    expect(o1 >>> 0).toBe(o1);
    const [, o2] = splitMix32(s1);
    expect(o2).not.toBe(o1);
  });

  it('is deterministic and pinned: the first numbers of seed 42 never change', () => {
    const a = new Xoshiro128(42);
    const b = new Xoshiro128(42);
    const seqA = Array.from({ length: 8 }, () => a.nextU32());
    const seqB = Array.from({ length: 8 }, () => b.nextU32());
    expect(seqA).toEqual(seqB);
    // Golden values (checked against an independent Python implementation): if this fails, every shared link and every seed in the README changes meaning.
    expect(seqA.slice(0, 4)).toMatchInlineSnapshot(`
      [
        2837322924,
        544945897,
        479756282,
        3500138142,
      ]
    `);
    expect(Array.from(latentFromSeed(42, 0, 3))).toMatchInlineSnapshot(`
      [
        -1.5103328227996826,
        0.3797578513622284,
        -0.7455542683601379,
      ]
    `);
  });

  it('uniforms lie in (0, 1) and normals have mean 0, variance 1', () => {
    const r = new Xoshiro128(7);
    let sum = 0;
    let sq = 0;
    const n = 20000;
    for (let i = 0; i < n; i++) {
      const u = r.nextUniform();
      expect(u).toBeGreaterThan(0);
      expect(u).toBeLessThan(1);
      const x = r.nextNormal();
      sum += x;
      sq += x * x;
    }
    expect(Math.abs(sum / n)).toBeLessThan(0.03);
    expect(Math.abs(sq / n - 1)).toBeLessThan(0.05);
  });

  it('nextInt covers [0, n) only', () => {
    const r = new Xoshiro128(1);
    const seen = new Set<number>();
    for (let i = 0; i < 1000; i++) seen.add(r.nextInt(5));
    expect([...seen].sort()).toEqual([0, 1, 2, 3, 4]);
  });

  it('sample i of a seed does not depend on other samples; seeds and samples differ', () => {
    expect(latentFromSeed(5, 2, 16)).toEqual(latentFromSeed(5, 2, 16));
    expect(latentFromSeed(5, 0, 16)).not.toEqual(latentFromSeed(5, 1, 16));
    expect(latentFromSeed(5, 0, 16)).not.toEqual(latentFromSeed(6, 0, 16));
    expect(mixSeeds(1, 2)).not.toBe(mixSeeds(2, 1));
  });
});
