import { beforeAll, describe, expect, it } from 'vitest';
import { Bone, BufferGeometry, Float32BufferAttribute, Group, Skeleton, SkinnedMesh, Uint16BufferAttribute } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { buildExport } from '../../../web/io/exports';
import { generated, manifest } from './fixtureManifest';
import { installFileReader } from './nodeFileReader';
import { REST_JOINTS_M, SMPL_JOINTS, SMPL_PARENTS } from './syntheticMotion';

beforeAll(installFileReader);

function tinyBody(): Group {
  const bones = SMPL_JOINTS.map((name) => Object.assign(new Bone(), { name }));
  SMPL_PARENTS.forEach((p, j) => {
    const r = REST_JOINTS_M[j]!;
    const rp = p < 0 ? [0, 0, 0] : REST_JOINTS_M[p]!;
    bones[j]!.position.set(r[0]! - rp[0]!, r[1]! - rp[1]!, r[2]! - rp[2]!);
    if (p >= 0) bones[p]!.add(bones[j]!);
  });
  const geo = new BufferGeometry();
  geo.setAttribute('position', new Float32BufferAttribute(REST_JOINTS_M.flat(), 3));
  geo.setAttribute('skinIndex', new Uint16BufferAttribute(SMPL_JOINTS.flatMap((_, j) => [j, 0, 0, 0]), 4));
  geo.setAttribute('skinWeight', new Float32BufferAttribute(SMPL_JOINTS.flatMap(() => [1, 0, 0, 0]), 4));
  const mesh = new SkinnedMesh(geo);
  const g = new Group();
  g.add(mesh, bones[0]!);
  g.updateMatrixWorld(true);
  mesh.bind(new Skeleton(bones));
  return g;
}

describe('exports', () => {
  it('one sample: a .bvh named after action, seed and length that BVHLoader reads', async () => {
    const f = await buildExport('bvh', { motions: generated(1, 6), manifest });
    expect(f.filename).toBe('umcvae_walk_seed42_6f.bvh');
    const { clip } = new BVHLoader().parse(await f.blob.text());
    expect(clip.tracks[0]!.times.length).toBe(6);
  });

  it('several samples: one .zip holding a .bvh per sample', async () => {
    const f = await buildExport('bvh', { motions: generated(3, 4), manifest });
    expect(f.filename).toBe('umcvae_walk_seed42_4f.zip');
    const bytes = new Uint8Array(await f.blob.arrayBuffer());
    const text = new TextDecoder().decode(bytes);
    for (const s of [1, 2, 3]) expect(text).toContain(`umcvae_walk_seed42_4f_s${s}.bvh`);
    expect(text.match(/HIERARCHY/g)?.length).toBe(3);
  });

  it('glb: the body with one clip per sample', async () => {
    const f = await buildExport('glb', { motions: generated(2, 5), manifest, body: tinyBody() });
    expect(f.filename).toBe('umcvae_walk_seed42_5f.glb');
    expect(f.blob.type).toBe('model/gltf-binary');
    const gltf = await new GLTFLoader().parseAsync(await f.blob.arrayBuffer(), '');
    expect(gltf.animations.map((a) => a.name)).toEqual(['umcvae_walk_seed42_5f_s1', 'umcvae_walk_seed42_5f_s2']);
    await expect(buildExport('glb', { motions: generated(1, 5), manifest })).rejects.toThrow(/needs the body/);
  });

  it('json and npy', async () => {
    const j = await buildExport('json', { motions: generated(2, 3), manifest, shareUrl: 'https://x/#a=walk' });
    expect(j.filename).toBe('umcvae_walk_seed42_3f.json');
    expect(JSON.parse(await j.blob.text()).share_url).toBe('https://x/#a=walk');
    const n = await buildExport('npy', { motions: generated(2, 3), manifest });
    expect(n.filename).toBe('umcvae_walk_seed42_3f.npy');
    expect(n.blob.size).toBe(128 + 2 * 3 * 147 * 4);
  });

  it('names mixed-action (review) exports "review"', async () => {
    const m = generated(2, 3);
    const mixed = { ...m, samples: [m.samples[0]!, { ...m.samples[1]!, action: 1 }] };
    expect((await buildExport('npy', { motions: mixed, manifest })).filename).toBe('umcvae_review_seed42_3f.npy');
  });
});
