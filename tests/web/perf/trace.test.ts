import { describe, expect, it } from 'vitest';
import { generationRows, percentile, summarize, unionMs, userSpans, type TraceEvent } from '../../../scripts/page-bench/trace.mjs';

const MAIN = { pid: 7, tid: 1 };
const WORKER = { pid: 7, tid: 2 };
const ut = (name: string, start: number, end: number, where = MAIN, id = `${name}@${start}`): TraceEvent[] => [
  { name: `studio:${name}`, cat: 'blink.user_timing', ph: 'b', ts: start * 1000, id, ...where },
  { name: `studio:${name}`, cat: 'blink.user_timing', ph: 'e', ts: end * 1000, id, ...where },
];

/** One generation as the page writes it: change at 100 ms, first frame drawn until 160 ms. */
function trace(): TraceEvent[] {
  return [
    { ph: 'M', name: 'thread_name', ts: 0, args: { name: 'CrRendererMain' }, ...MAIN },
    ...ut('generation', 100, 160),
    ...ut('plan', 100, 101),
    ...ut('roundtrip', 101, 141),
    ...ut('worker-plan', 103, 105, WORKER),
    ...ut('decode', 105, 135, WORKER),
    ...ut('clips', 141, 143),
    ...ut('setup', 143, 148),
    ...ut('wait', 148, 150),
    ...ut('render', 150, 160),
    // the main thread's commit of an earlier frame, then the one that puts this frame on screen
    { name: 'Commit', cat: 'disabled-by-default-devtools.timeline', ph: 'X', ts: 60_000, dur: 30_000, ...MAIN },
    { name: 'Commit', cat: 'disabled-by-default-devtools.timeline', ph: 'X', ts: 161_000, dur: 40_000, ...MAIN },
    { name: 'other', cat: 'blink.user_timing', ph: 'b', ts: 1, id: 'x', ...MAIN },
  ];
}

describe('page-bench trace reading', () => {
  it('pairs begin and end of the page and worker spans', () => {
    const spans = userSpans(trace());
    expect(spans.map((s) => s.name)).toEqual(['generation', 'plan', 'roundtrip', 'worker-plan', 'decode', 'clips', 'setup', 'wait', 'render']);
    expect(spans.find((s) => s.name === 'decode')).toMatchObject({ start: 105, end: 135, tid: 2 });
  });

  it('makes one row of stages per generation, with the commit after its first frame', () => {
    const [row, ...rest] = generationRows(trace());
    expect(rest).toHaveLength(0);
    expect(row).toEqual({ start: 100, plan: 1, workerPlan: 2, decode: 30, transit: 8, clips: 2, setup: 5, wait: 2, render: 10, total: 60, present: 41, screen: 101 });
  });

  it('percentiles by nearest rank, unions count overlaps once', () => {
    const v = [5, 1, 4, 2, 3, NaN];
    expect(percentile(v, 50)).toBe(3);
    expect(percentile(v, 95)).toBe(5);
    expect(percentile([], 50)).toBeNaN();
    expect(summarize([{ a: 1 }, { a: 3 }], ['a'])).toEqual({ a: { median: 1, p95: 3, n: 2 } });
    expect(unionMs([{ start: 0, end: 10 }, { start: 2, end: 5 }, { start: 8, end: 12 }, { start: 20, end: 21 }])).toBe(13);
  });
});
