import { afterEach, describe, expect, it, vi } from 'vitest';
import { throttle } from '../../../web/ui/throttle';

afterEach(() => vi.useRealTimers());

describe('throttle', () => {
  it('runs the first call at once and collapses the rest into one trailing call with the latest arguments', () => {
    vi.useFakeTimers();
    let now = 0;
    const calls: number[] = [];
    const t = throttle((x: number) => calls.push(x), 100, () => now);
    t(1);
    expect(calls).toEqual([1]);
    now = 10;
    t(2);
    now = 20;
    t(3);
    expect(t.pending()).toBe(true);
    expect(calls).toEqual([1]);
    now = 100;
    vi.advanceTimersByTime(100);
    expect(calls).toEqual([1, 3]);
    expect(t.pending()).toBe(false);
    now = 500;
    t(4);
    expect(calls).toEqual([1, 3, 4]);
    t(5);
    t.cancel();
    vi.advanceTimersByTime(500);
    expect(calls).toEqual([1, 3, 4]);
  });
});
