/**
 * Parity: the TypeScript CPU skinning reproduces the Python golden fixture (made by
 * `python -m umcvae.body.fixture`), and three.js's SkinnedMesh (the GPU path's math, via
 * getVertexPosition) reproduces the TypeScript skinning, both within 1e-5 m.
 */
import { createHash } from 'node:crypto';
import { beforeAll, describe, expect, it } from 'vitest';
import { Vector3 } from 'three';
import { parseBody, type BodyAsset } from '../../../web/body/asset';
import { skinPose147 } from '../../../web/body/lbs';
import { SkinnedBody } from '../../../web/body/skinnedBody';
import { bodyBytes, skinningFixture, type SkinningFixture } from './helpers';

const TOL_M = 1e-5;
let asset: BodyAsset;
let fixture: SkinningFixture;
let bytes: Uint8Array;

function maxError(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let m = 0;
  for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs((a[i] as number) - (b[i] as number)));
  return m;
}

beforeAll(() => {
  bytes = bodyBytes();
  asset = parseBody(bytes);
  fixture = skinningFixture();
});

describe('body skinning parity', () => {
  it('fixture was made from this body.glb', () => {
    expect(createHash('sha256').update(bytes).digest('hex')).toBe(fixture.bodySha256);
    expect(fixture.shapeNames).toEqual(asset.shapeNames);
  });

  it('TypeScript CPU skinning matches the Python fixture within 1e-5 m', () => {
    fixture.poses.forEach((pose, k) => {
      const { joints, vertices } = skinPose147(asset, pose, fixture.shapes[k]);
      expect(maxError(joints, fixture.joints[k]!.flat())).toBeLessThan(TOL_M);
      const sampled = fixture.vertexIndices.flatMap((i) => [vertices[3 * i]!, vertices[3 * i + 1]!, vertices[3 * i + 2]!]);
      expect(maxError(sampled, fixture.vertices[k]!.flat())).toBeLessThan(TOL_M);
    });
  });

  it('SkinnedMesh.getVertexPosition matches the TypeScript skinning within 1e-5 m', () => {
    const body = new SkinnedBody(asset);
    const v = new Vector3();
    fixture.poses.forEach((pose, k) => {
      const shape = fixture.shapes[k]!;
      body.setShape(shape);
      body.setPose(pose);
      body.mesh.updateMatrixWorld(true);
      const { joints, vertices } = skinPose147(asset, pose, shape);
      let err = 0;
      for (const i of fixture.vertexIndices) {
        body.mesh.getVertexPosition(i, v);
        err = Math.max(err, Math.abs(v.x - vertices[3 * i]!), Math.abs(v.y - vertices[3 * i + 1]!), Math.abs(v.z - vertices[3 * i + 2]!));
      }
      expect(err).toBeLessThan(TOL_M);
      body.bones.forEach((bone, j) => {
        bone.getWorldPosition(v);
        expect(maxError([v.x, v.y, v.z], joints.subarray(3 * j, 3 * j + 3))).toBeLessThan(TOL_M);
      });
    });
    body.dispose();
  });

  it('rest pose with the default shape is the asset itself', () => {
    const body = new SkinnedBody(asset);
    body.mesh.updateMatrixWorld(true);
    const v = new Vector3();
    for (const i of [0, 100, asset.vertexCount - 1]) {
      body.mesh.getVertexPosition(i, v);
      expect(maxError([v.x, v.y, v.z], asset.positions.subarray(3 * i, 3 * i + 3))).toBeLessThan(1e-6);
    }
  });
});
