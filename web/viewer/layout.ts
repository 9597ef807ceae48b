/**
 * Where each sample stands. Pure functions on ground-plane extents (metres, X = body's left,
 * Z = forward), so samples never overlap however far they walk.
 */

/** The ground-plane box a sample's body covers over its whole clip, before placement. */
export interface Extent {
  readonly minX: number;
  readonly maxX: number;
  readonly minZ: number;
  readonly maxZ: number;
}

export interface Placement {
  /** Translation added to the sample's root (x, z). */
  readonly x: number;
  readonly z: number;
}

/** Extent of a root path (x, z pairs) grown by the body's half-width. */
export function extentOfPath(rootXZ: ArrayLike<number>, halfWidthM: number): Extent {
  let minX = Infinity;
  let maxX = -Infinity;
  let minZ = Infinity;
  let maxZ = -Infinity;
  for (let i = 0; i + 1 < rootXZ.length; i += 2) {
    const x = rootXZ[i] as number;
    const z = rootXZ[i + 1] as number;
    minX = Math.min(minX, x);
    maxX = Math.max(maxX, x);
    minZ = Math.min(minZ, z);
    maxZ = Math.max(maxZ, z);
  }
  if (!Number.isFinite(minX)) return { minX: -halfWidthM, maxX: halfWidthM, minZ: -halfWidthM, maxZ: halfWidthM };
  return { minX: minX - halfWidthM, maxX: maxX + halfWidthM, minZ: minZ - halfWidthM, maxZ: maxZ + halfWidthM };
}

/**
 * Side by side along X in screen order, left to right. The default camera sits in front of the
 * bodies (they face +Z, it looks along -Z), so screen-right is +X. Boxes are `gapM` apart, the
 * row is centred on x = 0 and each path is centred on z = 0.
 */
export function layoutRow(extents: readonly Extent[], gapM: number): Placement[] {
  const widths = extents.map((e) => e.maxX - e.minX);
  const total = widths.reduce((s, w) => s + w, 0) + gapM * Math.max(0, extents.length - 1);
  let cursor = -total / 2; // left (-X) edge of the next box
  return extents.map((e, i) => {
    const x = cursor - e.minX;
    cursor += (widths[i] as number) + gapM;
    return { x, z: -(e.minZ + e.maxZ) / 2 };
  });
}

/**
 * A grid of equal cells (the review mode): `columns` per row (default: near-square), cell size
 * the largest extent plus the gap; reading order: row 0 at the back (-Z, top of the screen),
 * each row left (-X) to right.
 */
export function layoutGrid(extents: readonly Extent[], gapM: number, columns?: number): Placement[] {
  const n = extents.length;
  const cols = Math.max(1, columns ?? Math.ceil(Math.sqrt(n)));
  const rows = Math.ceil(n / cols);
  const cellW = Math.max(0, ...extents.map((e) => e.maxX - e.minX)) + gapM;
  const cellD = Math.max(0, ...extents.map((e) => e.maxZ - e.minZ)) + gapM;
  return extents.map((e, i) => {
    const cx = ((i % cols) - (cols - 1) / 2) * cellW;
    const cz = (Math.floor(i / cols) - (rows - 1) / 2) * cellD;
    return { x: cx - (e.minX + e.maxX) / 2, z: cz - (e.minZ + e.maxZ) / 2 };
  });
}

/** True when two placed extents overlap (used by tests and as a sanity check). */
export function overlaps(a: Extent, pa: Placement, b: Extent, pb: Placement): boolean {
  return a.minX + pa.x < b.maxX + pb.x && b.minX + pb.x < a.maxX + pa.x && a.minZ + pa.z < b.maxZ + pb.z && b.minZ + pb.z < a.maxZ + pa.z;
}
