import { describe, expect, it } from 'vitest';
import { slerp } from '../../../web/generator/slerp';

const norm = (v: Float32Array) => Math.hypot(...v);

describe('slerp', () => {
  it('returns the endpoints at t = 0 and t = 1', () => {
    const a = new Float32Array([1, 2, 3]);
    const b = new Float32Array([-3, 0.5, 2]);
    slerp(a, b, 0).forEach((x, i) => expect(x).toBeCloseTo(a[i]!, 5));
    slerp(a, b, 1).forEach((x, i) => expect(x).toBeCloseTo(b[i]!, 5));
  });

  it('keeps the norm for equal-norm endpoints (a lerp would shrink it)', () => {
    const a = new Float32Array([1, 0, 0]);
    const b = new Float32Array([0, 1, 0]);
    const m = slerp(a, b, 0.5);
    expect(norm(m)).toBeCloseTo(1, 5);
    expect(m[0]).toBeCloseTo(Math.SQRT1_2, 5);
  });

  it('handles parallel and zero vectors', () => {
    const a = new Float32Array([2, 0]);
    expect(Array.from(slerp(a, a, 0.3))).toEqual([2, 0]);
    expect(Array.from(slerp(new Float32Array(2), a, 0.5))).toEqual([1, 0]);
  });

  it('rejects different lengths', () => {
    expect(() => slerp(new Float32Array(2), new Float32Array(3), 0.5)).toThrow(RangeError);
  });
});
