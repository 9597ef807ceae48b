import { describe, expect, it } from 'vitest';
import { PlaybackClock } from '../../../web/viewer/clock';

describe('PlaybackClock', () => {
  it('advances with speed and loops', () => {
    const c = new PlaybackClock();
    c.setClip(21, 20); // 1 s
    c.advance(0.5);
    expect(c.frame).toBeCloseTo(10);
    c.speed = 2;
    c.advance(0.5); // +1 s -> wraps to 0.5
    expect(c.time).toBeCloseTo(0.5);
  });

  it('stops at the end without loop and replays on toggle', () => {
    const c = new PlaybackClock();
    c.loop = false;
    c.setClip(21, 20);
    c.advance(5);
    expect(c.time).toBe(1);
    expect(c.playing).toBe(false);
    c.toggle();
    expect(c.playing).toBe(true);
    expect(c.time).toBe(0);
  });

  it('steps whole frames, pauses, wraps when looping', () => {
    const c = new PlaybackClock();
    c.setClip(10, 20);
    c.step(-1);
    expect(c.playing).toBe(false);
    expect(c.wholeFrame).toBe(9);
    c.step(1);
    expect(c.wholeFrame).toBe(0);
    c.seek(4.4);
    expect(c.wholeFrame).toBe(4);
    c.seek(Number.NaN);
    expect(c.frame).toBe(0);
  });

  it('keeps the time when the clip changes and clamps it when it no longer fits', () => {
    const c = new PlaybackClock();
    c.setClip(61, 20);
    c.seek(50);
    c.setClip(121, 20);
    expect(c.wholeFrame).toBe(50);
    c.loop = false;
    c.setClip(41, 20);
    expect(c.wholeFrame).toBe(40);
    c.advance(0);
    expect(c.frame).toBe(40);
  });
});
