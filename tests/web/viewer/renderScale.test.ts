import { describe, expect, it } from 'vitest';
import { RenderScale, SCALE_LEVELS } from '../../../web/viewer/renderScale';

const feed = (r: RenderScale, ms: number, frames: number) => {
  const changes: number[] = [];
  for (let i = 0; i < frames; i++) {
    const s = r.frame(ms);
    if (s !== null) changes.push(s);
  }
  return changes;
};

describe('RenderScale', () => {
  it('keeps full resolution at the display rate', () => {
    const r = new RenderScale();
    expect(feed(r, 16.7, 200)).toEqual([]);
    expect(r.scale).toBe(1);
  });

  it('steps down one level per window while frames are over budget, to the floor', () => {
    const r = new RenderScale({ window: 4 });
    expect(feed(r, 300, 4 * 10)).toEqual(SCALE_LEVELS.slice(1));
    expect(r.scale).toBe(SCALE_LEVELS[SCALE_LEVELS.length - 1]);
  });

  it('steps back up when the larger buffer is predicted to fit, after a cool-down', () => {
    const r = new RenderScale({ window: 4 });
    feed(r, 50, 4); // one step down
    expect(r.scale).toBe(0.75);
    expect(feed(r, 16.7, 4)).toEqual([]); // cool-down: two windows after the first step down
    expect(feed(r, 16.7, 4)).toEqual([1]);
  });

  it('does not step up when the predicted frame would break the budget', () => {
    const r = new RenderScale({ window: 4 });
    feed(r, 60, 8); // 0.5
    expect(r.scale).toBe(0.5);
    // 30 ms at 0.5 would be about 30 * (0.75 / 0.5)^2 = 67 ms at 0.75
    expect(feed(r, 30, 4 * 40)).toEqual([]);
  });

  it('ignores intervals that are not times', () => {
    const r = new RenderScale({ window: 2 });
    expect([r.frame(NaN), r.frame(-1), r.frame(0), r.frame(Infinity)]).toEqual([null, null, null, null]);
    expect(r.scale).toBe(1);
  });
});
