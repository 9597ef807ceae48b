import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { Vector3 } from 'three';
import { BodyTemplate } from '../../../web/viewer/bodyTemplate';
import { LOD_RATIO, loadSimplifier, simplifiedGeometry } from '../../../web/viewer/bodyLod';
import { SMPL_JOINTS, SMPL_PARENTS } from '../../../web/body/skeleton';

const path = 'public/models/body.glb';
const present = existsSync(path);
if (!present) console.log(`bodyLod tests skipped: ${path} does not exist yet`);

describe.skipIf(!present)('simplifiedGeometry (committed body.glb)', () => {
  const bytes = present ? new Uint8Array(readFileSync(path)) : new Uint8Array();

  it('keeps the vertex buffers and about LOD_RATIO of the triangles, covering the same body', async () => {
    const t = await BodyTemplate.parse(bytes, SMPL_JOINTS, SMPL_PARENTS);
    const full = t.geometry();
    const t0 = performance.now();
    const lod = simplifiedGeometry(full, await loadSimplifier());
    const ms = performance.now() - t0;
    const fullTris = (full.getIndex()?.count ?? 0) / 3;
    const lodTris = (lod.getIndex()?.count ?? 0) / 3;
    console.log(`body LOD: ${fullTris} -> ${lodTris} triangles in ${ms.toFixed(0)} ms`);
    expect(lodTris).toBeGreaterThan(fullTris * LOD_RATIO * 0.5);
    expect(lodTris).toBeLessThanOrEqual(Math.ceil(fullTris * LOD_RATIO) + 1);
    // same attribute objects (one GPU upload), same shape morphs
    for (const name of Object.keys(full.attributes)) expect(lod.getAttribute(name)).toBe(full.getAttribute(name));
    expect(lod.morphAttributes).toBe(full.morphAttributes);
    // every index is a vertex of the full mesh, and the kept vertices span the same box
    const idx = lod.getIndex()!.array;
    const pos = full.getAttribute('position');
    const box = (ids: ArrayLike<number>) => {
      const lo = new Vector3(Infinity, Infinity, Infinity);
      const hi = new Vector3(-Infinity, -Infinity, -Infinity);
      const v = new Vector3();
      for (let i = 0; i < ids.length; i++) {
        v.fromBufferAttribute(pos, ids[i] as number);
        lo.min(v);
        hi.max(v);
      }
      return [lo, hi] as const;
    };
    for (let i = 0; i < idx.length; i++) expect((idx[i] as number) < pos.count).toBe(true);
    const [flo, fhi] = box(full.getIndex()!.array);
    const [llo, lhi] = box(idx);
    expect(llo.distanceTo(flo)).toBeLessThan(0.03);
    expect(lhi.distanceTo(fhi)).toBeLessThan(0.03);
  });

  it('refuses a geometry without an index', async () => {
    const t = await BodyTemplate.parse(bytes, SMPL_JOINTS, SMPL_PARENTS);
    const g = t.geometry().clone();
    g.setIndex(null);
    expect(() => simplifiedGeometry(g, { ready: Promise.resolve(), simplify: () => [new Uint32Array(0), 0] })).toThrow(/indexed/);
  });
});
