import { describe, expect, it } from 'vitest';
import { GenerationTiming, measure } from '../../../web/perf/stages';

describe('GenerationTiming', () => {
  it('splits the change-to-frame time into stages that add up', () => {
    const t = new GenerationTiming(100);
    t.posted = 102;
    t.received = 160;
    t.workerPlanMs = 3;
    t.decodeMs = 50;
    t.clipsBuilt = 163;
    t.setUp = 170;
    t.samples = 4;
    const b = t.breakdown(180, 195);
    expect(b).toEqual({ plan: 2, workerPlan: 3, decode: 50, transit: 5, clips: 3, setup: 7, wait: 10, render: 15, total: 95, samples: 4 });
    expect(b.plan + b.workerPlan + b.decode + b.transit + b.clips + b.setup + b.wait + b.render).toBeCloseTo(b.total, 9);
  });

  it('reports unknown spans as 0 and never a negative transit', () => {
    const t = new GenerationTiming(0);
    t.posted = 1;
    t.received = 2;
    t.decodeMs = 5; // clocks of two threads: the worker's own time can exceed the round trip
    const b = t.breakdown(10, 12);
    expect(b.transit).toBe(0);
    expect(b.clips).toBe(0);
    expect(b.total).toBe(12);
  });
});

describe('measure', () => {
  it('adds no entry to the timeline and ignores spans it cannot place', () => {
    const now = performance.now();
    expect(() => measure('test', now - 5, now)).not.toThrow();
    expect(() => measure('test', NaN, now)).not.toThrow();
    expect(() => measure('test', now, now - 1)).not.toThrow();
    expect(performance.getEntriesByName('studio:test')).toHaveLength(0);
  });
});
