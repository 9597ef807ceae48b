import { describe, expect, it } from 'vitest';
import { FrameHold } from '../../../web/studio/frameHold';

/** A hold that has seen frames of `frameMs` and worker answers of `workMs`. */
function trained(frameMs: number, workMs: number): FrameHold {
  const h = new FrameHold();
  for (let i = 0; i < 30; i++) {
    h.frameInterval(frameMs);
    h.requested(i + 1, 0, 60);
    h.answered(i + 1);
    h.worked(workMs, 60);
  }
  return h;
}

describe('FrameHold', () => {
  it('holds frames on a slow renderer until the answer is due', () => {
    const h = trained(400, 50);
    h.requested(100, 1000, 60);
    expect(h.hold(1000)).toBe(true);
    expect(h.hold(1064)).toBe(true); // 50 ms expected, with a margin
    expect(h.hold(1066)).toBe(false); // overdue: draw
    h.answered(100);
    expect(h.hold(1020)).toBe(false);
  });

  it('with frames shorter than a decode, holds at most the last frame before the answer', () => {
    const h = trained(16.7, 50);
    h.requested(100, 1000, 60);
    expect(h.hold(1000)).toBe(false);
    expect(h.hold(1045)).toBe(false);
    expect(h.hold(1055)).toBe(true); // within a frame of the answer: at most one frame is skipped
    expect(h.hold(1066)).toBe(false);
  });

  it('waits for the newest of queued requests, and not at all with none pending', () => {
    const h = trained(400, 50);
    expect(h.hold(0)).toBe(false);
    h.requested(101, 1000, 60);
    h.requested(102, 1000, 60); // queued behind 101
    h.answered(101);
    expect(h.hold(1120)).toBe(true); // due at 1130
    h.answered(102);
    expect(h.hold(1120)).toBe(false);
  });

  it('expects a larger request to take proportionally longer until one was measured', () => {
    const h = trained(2000, 50); // 50 ms for 60 sample-frames
    h.requested(100, 0, 240);
    expect(h.hold(259)).toBe(true); // 200 ms expected, with the margin 260
    expect(h.hold(261)).toBe(false);
    h.answered(100);
    h.worked(100, 240); // measured: 100 ms for 240
    h.requested(101, 1000, 240);
    expect(h.hold(1129)).toBe(true);
    expect(h.hold(1131)).toBe(false);
  });
});
