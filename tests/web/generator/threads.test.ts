import { describe, expect, it } from 'vitest';
import { defaultThreads, pageThreads, runtimeLabel, threadsFor } from '../../../web/generator/threads';

describe('threads', () => {
  it("the runtime's default: min(4, ceil(cores / 2)), at least 1", () => {
    expect([1, 2, 3, 4, 8, 16, 64].map(defaultThreads)).toEqual([1, 1, 2, 2, 4, 4, 4]);
    expect(defaultThreads(0)).toBe(1);
    expect(defaultThreads(Number.NaN)).toBe(1);
  });

  it("the page's count: the default, but 2 on a 2- or 3-core machine, never more than the cores", () => {
    expect([1, 2, 3, 4, 6, 8, 16].map(pageThreads)).toEqual([1, 2, 2, 2, 3, 4, 4]);
  });

  it('one thread where the page is not isolated, whatever was asked', () => {
    expect(threadsFor(false, 8)).toBe(1);
    expect(threadsFor(false, 8, 2)).toBe(1);
  });

  it('where isolated: the count asked for, else the default', () => {
    expect(threadsFor(true, 8)).toBe(4);
    expect(threadsFor(true, 2, null)).toBe(2);
    expect(threadsFor(true, 1)).toBe(1);
    expect(threadsFor(true, 2, 2)).toBe(2);
    expect(threadsFor(true, 8, 1)).toBe(1);
    for (const bad of [0, -1, 1.5, Number.NaN]) expect(threadsFor(true, 8, bad)).toBe(4);
  });

  it("the footer's words", () => {
    expect(runtimeLabel('wasm', 1)).toBe('wasm, 1 thread');
    expect(runtimeLabel('wasm', 4)).toBe('wasm, 4 threads');
  });
});
