import { describe, expect, it } from 'vitest';
import { extentOfPath, layoutGrid, layoutRow, overlaps, type Extent } from '../../../web/viewer/layout';

function noOverlap(ex: Extent[], pl: { x: number; z: number }[]) {
  for (let i = 0; i < ex.length; i++) for (let j = i + 1; j < ex.length; j++) expect(overlaps(ex[i]!, pl[i]!, ex[j]!, pl[j]!)).toBe(false);
}

describe('layout', () => {
  it('grows a path by the half-width', () => {
    expect(extentOfPath([0, 0, 1, 3, -0.5, 2], 0.5)).toEqual({ minX: -1, maxX: 1.5, minZ: -0.5, maxZ: 3.5 });
    expect(extentOfPath([], 0.4)).toEqual({ minX: -0.4, maxX: 0.4, minZ: -0.4, maxZ: 0.4 });
  });

  it('puts samples side by side, left to right, centred, never overlapping, even when they drift sideways', () => {
    const ex = [extentOfPath([0, 0, 2, 3], 0.5), extentOfPath([0, 0, -1.5, 4], 0.5), extentOfPath([0, 0, 0, 0], 0.5)];
    const pl = layoutRow(ex, 0.3);
    noOverlap(ex, pl);
    const left = ex.map((e, i) => e.minX + pl[i]!.x);
    expect(left[0]).toBeLessThan(left[1]!);
    expect(left[1]).toBeLessThan(left[2]!);
    const right = ex[2]!.maxX + pl[2]!.x;
    expect(left[0]! + right).toBeCloseTo(0); // centred
    expect(ex[0]!.minZ + pl[0]!.z + ex[0]!.maxZ + pl[0]!.z).toBeCloseTo(0);
  });

  it('lays a review grid in reading order without overlap', () => {
    const ex = Array.from({ length: 10 }, (_, i) => extentOfPath([0, 0, i * 0.1, i * 0.4], 0.45));
    const pl = layoutGrid(ex, 0.4);
    noOverlap(ex, pl);
    const centre = (i: number) => ({ x: (ex[i]!.minX + ex[i]!.maxX) / 2 + pl[i]!.x, z: (ex[i]!.minZ + ex[i]!.maxZ) / 2 + pl[i]!.z });
    expect(centre(0).x).toBeLessThan(centre(1).x); // 4 columns for 10
    expect(centre(0).z).toBeLessThan(centre(4).z); // row 1 is nearer the camera
    expect(centre(4).x).toBeCloseTo(centre(0).x);
  });
});
