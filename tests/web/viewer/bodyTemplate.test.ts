import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { Color, Vector3 } from 'three';
import { BodyTemplate, BodyTemplateError } from '../../../web/viewer/bodyTemplate';
import { SMPL_JOINTS, SMPL_PARENTS } from '../../../web/body/skeleton';

const path = 'public/models/body.glb';
const present = existsSync(path);
if (!present) console.log(`bodyTemplate tests skipped: ${path} does not exist yet`);

describe.skipIf(!present)('BodyTemplate (committed body.glb)', () => {
  const bytes = present ? new Uint8Array(readFileSync(path)) : new Uint8Array();

  it('rejects a skeleton that is not the manifest one', async () => {
    const wrong = [...SMPL_JOINTS];
    [wrong[1], wrong[2]] = [wrong[2]!, wrong[1]!];
    await expect(BodyTemplate.parse(bytes, wrong, SMPL_PARENTS)).rejects.toBeInstanceOf(BodyTemplateError);
    await expect(BodyTemplate.parse(bytes.slice(0, 100), SMPL_JOINTS, SMPL_PARENTS)).rejects.toBeInstanceOf(BodyTemplateError);
  });

  it('instances share one geometry, which outlives a disposed instance', async () => {
    const t = await BodyTemplate.parse(bytes, SMPL_JOINTS, SMPL_PARENTS);
    const a = t.instantiate(new Color('#fff'));
    const b = t.instantiate(new Color('#000'));
    expect(a.mesh.geometry).toBe(b.mesh.geometry);
    expect(a.mesh.skeleton).not.toBe(b.mesh.skeleton);
    expect(a.material).not.toBe(b.material);
    let disposed = false;
    a.mesh.geometry.addEventListener('dispose', () => (disposed = true));
    a.dispose();
    expect(disposed).toBe(false);
    // shapes stay per instance
    b.setShape(Object.fromEntries(t.shapes.map((s) => [s.name, 0.5])));
    expect(a.mesh.morphTargetInfluences?.every((w) => w === 0)).toBe(true);
    expect(b.mesh.morphTargetInfluences?.some((w) => w !== 0)).toBe(true);
  });

  it('poses bones at the shaped rest joints and moves the root where asked', async () => {
    const t = await BodyTemplate.parse(bytes, SMPL_JOINTS, SMPL_PARENTS);
    const body = t.instantiate(new Color('#fff'));
    const shape = Object.fromEntries(t.shapes.map((s) => [s.name, 0.8]));
    body.setShape(shape);
    const J = t.joints.length;
    const identity = new Float32Array(J * 4);
    for (let j = 0; j < J; j++) identity[j * 4 + 3] = 1;
    const root = body.restRoot.clone().add(new Vector3(0.5, 0, 1));
    body.setPose(identity, root);
    body.root.updateMatrixWorld(true);
    body.bones.forEach((b, j) => {
      const world = new Vector3().setFromMatrixPosition(b.matrixWorld);
      const expected = body.restJoints[j]!.clone().add(new Vector3(0.5, 0, 1));
      expect(world.distanceTo(expected)).toBeLessThan(1e-5);
    });
    if (t.shapes.length > 0) expect(body.restJoints.some((v, j) => v.distanceTo(t.restJoints[j]!) > 1e-4)).toBe(true);
    body.dispose();
  });
});
