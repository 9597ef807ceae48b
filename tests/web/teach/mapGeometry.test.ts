import { describe, expect, it } from 'vitest';
import { actionColors, alongSegment, fitPoints, nearestInDirection, nearestPoint, screenPoints } from '../../../web/teach/mapGeometry';

const points = Float32Array.from([0, 0, 10, 0, 0, 5, -10, -5]);

describe('the bank map geometry', () => {
  it('fits the points with one scale, y up, centred', () => {
    const fit = fitPoints(points, 220, 120, 10);
    expect(fit.scale).toBeCloseTo(10); // x spans 20 in 200 px, y spans 10 in 100 px
    const s = screenPoints(points, fit);
    expect(Array.from(s)).toEqual([110, 60, 210, 60, 110, 10, 10, 110]);
  });

  it('finds the visible point nearest the pointer within a radius', () => {
    const s = screenPoints(points, fitPoints(points, 220, 120, 10));
    expect(nearestPoint(s, 205, 62, 14)).toBe(1);
    expect(nearestPoint(s, 160, 60, 14)).toBe(-1);
    expect(nearestPoint(s, 205, 62, 14, (i) => i !== 1)).toBe(-1);
    expect(nearestPoint(s, 112, 58, 14, undefined, 0)).toBe(-1); // the point being dragged from is skipped
  });

  it('moves an arrow key to the nearest point that way', () => {
    const s = screenPoints(points, fitPoints(points, 220, 120, 10));
    expect(nearestInDirection(s, 0, 1, 0)).toBe(1);
    expect(nearestInDirection(s, 0, 0, -1)).toBe(2); // up on the screen
    expect(nearestInDirection(s, 1, 1, 0)).toBe(-1);
  });

  it('places a pointer along a segment, clamped', () => {
    expect(alongSegment(0, 0, 10, 0, 2.5, 4)).toBeCloseTo(0.25);
    expect(alongSegment(0, 0, 10, 0, -3, 0)).toBe(0);
    expect(alongSegment(0, 0, 10, 0, 30, 0)).toBe(1);
    expect(alongSegment(1, 1, 1, 1, 5, 5)).toBe(0);
  });

  it('gives every action its own colour', () => {
    const c = actionColors(20);
    expect(new Set(c).size).toBe(20);
  });
});
