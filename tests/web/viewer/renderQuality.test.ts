import { describe, expect, it } from 'vitest';
import { FAR_OVER, QUALITY_LEVELS, RenderQuality, type QualityLevel } from '../../../web/viewer/renderQuality';

const feed = (r: RenderQuality, ms: number, frames: number) => {
  const changes: QualityLevel[] = [];
  for (let i = 0; i < frames; i++) {
    const s = r.frame(ms);
    if (s !== null) changes.push(s);
  }
  return changes;
};

describe('RenderQuality', () => {
  it('keeps full quality at the display rate', () => {
    const r = new RenderQuality();
    expect(feed(r, 16.7, 200)).toEqual([]);
    expect(r.level).toBe(QUALITY_LEVELS[0]);
  });

  it('steps down one level per window while frames are over budget, to the floor', () => {
    const r = new RenderQuality({ window: 4 });
    expect(feed(r, 80, 4 * 10)).toEqual(QUALITY_LEVELS.slice(1));
    expect(r.level).toBe(QUALITY_LEVELS[QUALITY_LEVELS.length - 1]);
    expect(r.level).toMatchObject({ scale: 0.25, lowDetail: true, cheapLighting: true });
  });

  it('drops pixels before detail: the full body and lighting stay while resolution can go', () => {
    const r = new RenderQuality({ window: 4 });
    const steps = feed(r, 80, 4 * 3);
    expect(steps.map((l) => l.scale)).toEqual([0.75, 0.5, 0.35]);
    expect(steps.every((l) => !l.lowDetail && !l.cheapLighting)).toBe(true);
    const next = feed(r, 80, 4);
    expect(next).toEqual([expect.objectContaining({ scale: 0.35, lowDetail: true, cheapLighting: false })]);
  });

  it('far over budget: decides after three frames and jumps to the first level predicted to fit', () => {
    const budget = 1000 / 30;
    const r = new RenderQuality({ window: 8 });
    // 300 ms at level 0 predicts 300 * 0.35^2 = 37 ms at 0.35 (over), 12 ms with the simplified body
    expect(feed(r, 300, 2)).toEqual([]);
    expect(feed(r, 300, 1)).toEqual([QUALITY_LEVELS[4]]);
    // a renderer whose cost is not in pixels stays far over: three frames later the floor
    expect(feed(r, 300, 3)).toEqual([QUALITY_LEVELS[QUALITY_LEVELS.length - 1]]);
    expect(300 > budget * FAR_OVER).toBe(true);
    // 3 frames per second reach the floor in two seconds, not 5 windows of 8 frames (13 s)
  });

  it('two frames in eight that miss the 30-frames-per-second slot step down; one does not', () => {
    const slot = 1000 / 30;
    const one = new RenderQuality({ window: 8 });
    expect(feed(one, slot, 7)).toEqual([]);
    expect(feed(one, 1.5 * slot, 1)).toEqual([]); // 29 frames per second over the window: stays
    const two = new RenderQuality({ window: 8 });
    feed(two, slot, 6);
    expect(feed(two, 1.5 * slot, 2)).toEqual([QUALITY_LEVELS[1]]); // 27 frames per second: down (the median was 33 ms)
  });

  it('one slow frame among fast ones is not far over budget', () => {
    const r = new RenderQuality({ window: 8 });
    expect(feed(r, 300, 1)).toEqual([]);
    expect(feed(r, 16.7, 7)).toEqual([]);
    expect(r.level).toBe(QUALITY_LEVELS[0]);
  });

  it('stops at the floor it was given, far over budget too', () => {
    const far = new RenderQuality({ window: 4, floor: 2 });
    feed(far, 1000, 3);
    expect(far.level).toBe(QUALITY_LEVELS[2]);
  });

  it('stops at the floor it was given', () => {
    const r = new RenderQuality({ window: 4, floor: 3 });
    feed(r, 80, 4 * 10);
    expect(r.level).toBe(QUALITY_LEVELS[3]);
    expect(r.level.lowDetail).toBe(false);
  });

  it('steps back up when the larger buffer is predicted to fit, after a cool-down', () => {
    const r = new RenderQuality({ window: 4 });
    feed(r, 50, 4); // one step down
    expect(r.scale).toBe(0.75);
    expect(feed(r, 16.7, 4)).toEqual([]); // cool-down: two windows after the first step down
    expect(feed(r, 16.7, 4)).toEqual([QUALITY_LEVELS[0]]);
  });

  it('does not step up when the predicted frame would break the budget', () => {
    const r = new RenderQuality({ window: 4 });
    feed(r, 60, 8); // 0.5
    expect(r.scale).toBe(0.5);
    // 30 ms at 0.5 would be about 30 * (0.75 / 0.5)^2 = 67 ms at 0.75
    expect(feed(r, 30, 4 * 40)).toEqual([]);
  });

  it('leaves the simplified body only when the full one is predicted to fit', () => {
    const r = new RenderQuality({ window: 4 });
    feed(r, 80, 4 * 4); // 0.35, simplified body
    expect(r.level.lowDetail).toBe(true);
    // 25 ms with the simplified body predicts 75 ms with the full one: stays
    expect(feed(r, 25, 4 * 80)).toEqual([]);
    // at the display rate the true cost is unknown but low: tries the full body again
    expect(feed(r, 16, 4 * 80)[0]).toMatchObject({ scale: 0.35, lowDetail: false });
  });

  it('ignores intervals that are not times', () => {
    const r = new RenderQuality({ window: 2 });
    expect([r.frame(NaN), r.frame(-1), r.frame(0), r.frame(Infinity)]).toEqual([null, null, null, null]);
    expect(r.scale).toBe(1);
  });
});
