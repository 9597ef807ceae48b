import { describe, expect, it } from 'vitest';
import { concatMotions } from '../../../web/studio/motions';
import { generated as fixtureMotions } from '../io/fixtureManifest';

describe('concatMotions', () => {
  it('returns a single result as it is and null for none', () => {
    const m = fixtureMotions(2, 5);
    expect(concatMotions([m])).toBe(m);
    expect(concatMotions([])).toBeNull();
  });

  it('stacks batches in order and sums the worker times', () => {
    const a = { ...fixtureMotions(2, 5), decodeMs: 3, planMs: 1, runMs: 2 };
    const b = { ...fixtureMotions(1, 5), decodeMs: 7, planMs: 2, runMs: 5 };
    const c = concatMotions([a, b])!;
    expect(c.dims).toEqual([3, 5, 147]);
    expect(Array.from(c.data.subarray(0, a.data.length))).toEqual(Array.from(a.data));
    expect(Array.from(c.data.subarray(a.data.length))).toEqual(Array.from(b.data));
    expect(c.samples).toHaveLength(3);
    expect([c.decodeMs, c.planMs, c.runMs]).toEqual([10, 3, 7]);
  });
});
