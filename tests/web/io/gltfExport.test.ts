import { existsSync, readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import {
  AnimationMixer,
  LoopOnce,
  Bone,
  BufferGeometry,
  Float32BufferAttribute,
  Group,
  MeshStandardMaterial,
  Quaternion,
  Skeleton,
  SkinnedMesh,
  Uint16BufferAttribute,
  Vector3,
  type AnimationClip,
  type Object3D,
} from 'three';
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { exportGlb, motionClip, restBonePosition } from '../../../web/io/gltfExport';
import { simplifiedGeometry } from '../../../web/viewer/bodyLod';
import { installFileReader } from './nodeFileReader';
import { parseBody } from '../../../web/body/asset';
import { SkinnedBody } from '../../../web/body/skinnedBody';
import { referenceJointPositions } from './referenceFk';
import { REST_JOINTS_M, SMPL_JOINTS, SMPL_PARENTS, mulberry32, randomMotion } from './syntheticMotion';

beforeAll(installFileReader);

const FPS = 20;

/** 24 bones at the rest joints and 300 vertices around them, each with 4 random weights, plus one morph target. */
function syntheticBody(): Group {
  const rand = mulberry32(99);
  const bones = SMPL_JOINTS.map((name) => Object.assign(new Bone(), { name }));
  SMPL_PARENTS.forEach((p, j) => {
    const r = REST_JOINTS_M[j]!;
    if (p < 0) bones[j]!.position.set(r[0]!, r[1]!, r[2]!);
    else {
      const rp = REST_JOINTS_M[p]!;
      bones[j]!.position.set(r[0]! - rp[0]!, r[1]! - rp[1]!, r[2]! - rp[2]!);
      bones[p]!.add(bones[j]!);
    }
  });
  const n = 300;
  const pos: number[] = [], idx: number[] = [], wts: number[] = [], morph: number[] = [];
  for (let v = 0; v < n; v++) {
    const j = v % 24;
    const r = REST_JOINTS_M[j]!;
    pos.push(r[0]! + (rand() - 0.5) * 0.1, r[1]! + (rand() - 0.5) * 0.1, r[2]! + (rand() - 0.5) * 0.1);
    const js = [j, SMPL_PARENTS[j]! < 0 ? 3 : SMPL_PARENTS[j]!, Math.floor(rand() * 24), Math.floor(rand() * 24)];
    const w = [0.4 + rand(), rand(), rand() * 0.3, rand() * 0.1];
    const s = w.reduce((a, b) => a + b, 0);
    idx.push(...js);
    wts.push(...w.map((x) => x / s));
    morph.push(0, 0.05 * rand(), 0.02 * rand());
  }
  const geo = new BufferGeometry();
  geo.setAttribute('position', new Float32BufferAttribute(pos, 3));
  geo.setAttribute('skinIndex', new Uint16BufferAttribute(idx, 4));
  geo.setAttribute('skinWeight', new Float32BufferAttribute(wts, 4));
  geo.morphAttributes.position = [new Float32BufferAttribute(morph, 3)];
  geo.morphTargetsRelative = true;
  const mesh = new SkinnedMesh(geo, new MeshStandardMaterial());
  mesh.name = 'body';
  mesh.morphTargetInfluences = [0.7];
  const group = new Group();
  group.add(mesh, bones[0]!);
  group.updateMatrixWorld(true);
  mesh.bind(new Skeleton(bones));
  return group;
}

function findMesh(root: Object3D): SkinnedMesh {
  let m: SkinnedMesh | undefined;
  root.traverse((o) => {
    if (!m && (o as SkinnedMesh).isSkinnedMesh) m = o as SkinnedMesh;
  });
  return m!;
}

/** Once and clamped: with the default LoopRepeat the last frame's time would wrap to frame 0. */
function playOnce(mixer: AnimationMixer, clip: AnimationClip): void {
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
}

function posedVertices(root: Object3D, clip: AnimationClip, frame: number, indices: number[]): Vector3[] {
  const mixer = new AnimationMixer(root);
  playOnce(mixer, clip);
  mixer.setTime(frame / FPS);
  root.updateMatrixWorld(true);
  const mesh = findMesh(root);
  return indices.map((i) => mesh.getVertexPosition(i, new Vector3()));
}

async function roundTrip(body: Object3D, clips: AnimationClip[]): Promise<GLTF> {
  const glb = await exportGlb(body, clips);
  expect(new TextDecoder().decode(new Uint8Array(glb, 0, 4))).toBe('glTF');
  return new GLTFLoader().parseAsync(glb, '');
}

describe('gltfExport', () => {
  it('the clip poses joints exactly as the forward kinematics of the pose layout', () => {
    const motion = randomMotion(10, 5);
    const body = syntheticBody();
    const clip = motionClip('m', motion, FPS, SMPL_JOINTS, REST_JOINTS_M[0]!);
    expect(clip.tracks.length).toBe(25);
    expect(clip.duration).toBeCloseTo(9 / FPS, 6);
    const expected = referenceJointPositions(motion, SMPL_PARENTS, REST_JOINTS_M);
    const mixer = new AnimationMixer(body);
    playOnce(mixer, clip);
    for (const t of [0, 4, 9]) {
      mixer.setTime(t / FPS);
      body.updateMatrixWorld(true);
      const bones = findMesh(body).skeleton.bones;
      for (let j = 0; j < 24; j++) expect(bones[j]!.getWorldPosition(new Vector3()).distanceTo(expected[t]![j]!)).toBeLessThan(1e-5);
    }
  });

  it('exports a synthetic skinned body and loads back with GLTFLoader: posed vertices within 1e-4 m', async () => {
    const body = syntheticBody();
    const motions = [randomMotion(12, 1), randomMotion(12, 2)];
    const clips = motions.map((m, i) => motionClip(`walk_seed42_s${i + 1}`, m, FPS, SMPL_JOINTS, REST_JOINTS_M[0]!));
    // the page's body is posed and offset when a visitor downloads; none of that may leak into the file
    body.position.set(3, 0, 1);
    findMesh(body).skeleton.bones[5]!.rotation.set(1, 0, 0);

    const gltf = await roundTrip(body, clips);
    expect(gltf.animations.map((c) => c.name)).toEqual(['walk_seed42_s1', 'walk_seed42_s2']);
    const loadedMesh = findMesh(gltf.scene);
    expect(loadedMesh.skeleton.bones.map((b) => b.name).sort()).toEqual([...SMPL_JOINTS].sort());
    expect(loadedMesh.morphTargetInfluences?.[0]).toBeCloseTo(0.7, 6);
    // exported in the bind pose at the origin, whatever the page showed
    const knee = loadedMesh.skeleton.bones.find((b) => b.name === 'right_knee')!;
    expect(knee.quaternion.angleTo(new Quaternion())).toBeLessThan(1e-6);
    loadedMesh.skeleton.bones[0]!.updateWorldMatrix(true, false);
    expect(loadedMesh.skeleton.bones[0]!.getWorldPosition(new Vector3()).distanceTo(new Vector3(...REST_JOINTS_M[0]!))).toBeLessThan(1e-6);

    body.position.set(0, 0, 0);
    const indices = [0, 7, 31, 100, 157, 222, 299];
    let worst = 0;
    for (const [c, frame] of [[0, 0], [0, 6], [1, 11]] as const) {
      const want = posedVertices(body, clips[c]!, frame, indices);
      const got = posedVertices(gltf.scene, gltf.animations[c]!, frame, indices);
      want.forEach((w, k) => (worst = Math.max(worst, w.distanceTo(got[k]!))));
    }
    expect(worst).toBeLessThan(1e-4);
    console.log(`glTF round trip (synthetic body): worst posed-vertex error ${worst.toExponential(2)} m`);
  });

  const bodyGlb = 'public/models/body.glb';
  it.skipIf(!existsSync(bodyGlb))('round-trips the real body asset (GLTFLoader scene of body.glb) with a clip', async () => {
    const bytes = readFileSync(bodyGlb);
    const source = await new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
    const mesh = findMesh(source.scene);
    const pelvis = restBonePosition(source.scene, 'pelvis');
    expect(pelvis[1]).toBeGreaterThan(0.5);
    const clip = motionClip('walk_seed42', randomMotion(8, 3), FPS, SMPL_JOINTS, pelvis);
    const gltf = await roundTrip(source.scene, [clip]);
    const count = mesh.geometry.getAttribute('position').count;
    const indices = [0, 1000, 5000, 9000, count - 1];
    const rest = indices.map((i) => mesh.getVertexPosition(i, new Vector3()));
    let worst = 0;
    let moved = 0;
    for (const frame of [0, 5]) {
      const want = posedVertices(source.scene, clip, frame, indices);
      const got = posedVertices(gltf.scene, gltf.animations[0]!, frame, indices);
      want.forEach((w, k) => {
        worst = Math.max(worst, w.distanceTo(got[k]!));
        moved = Math.max(moved, w.distanceTo(rest[k]!));
      });
    }
    expect(moved).toBeGreaterThan(0.05); // the clip really poses the body
    expect(worst).toBeLessThan(1e-4);
    console.log(`glTF round trip (body.glb, ${count} vertices): worst posed-vertex error ${worst.toExponential(2)} m`);
  });

  it.skipIf(!existsSync(bodyGlb))('round-trips the page\'s SkinnedBody (web/body) with a changed shape', async () => {
    const bytes = readFileSync(bodyGlb);
    const asset = parseBody(new Uint8Array(bytes));
    const body = new SkinnedBody(asset);
    const shape = asset.shapeNames.map((_, i) => (i % 2 === 0 ? 0.8 : -0.6));
    body.setShape(shape);
    body.mesh.position.set(1.5, 0, 0); // a side-by-side slot in the viewer
    const pelvis = restBonePosition(body.mesh, 'pelvis');
    expect(pelvis[1]).not.toBeCloseTo(asset.jointsRest[1]!, 4); // the shape moved the joints
    const motion = randomMotion(6, 8);
    const clip = motionClip('run_seed7', motion, FPS, asset.jointNames, pelvis);
    const gltf = await roundTrip(body.mesh, [clip]);
    const loaded = findMesh(gltf.scene);
    shape.forEach((v, i) => expect(loaded.morphTargetInfluences?.[i]).toBeCloseTo(v, 6));
    body.mesh.position.set(0, 0, 0);
    const indices = [0, 2000, 7000, asset.vertexCount - 1];
    let worst = 0;
    for (const frame of [1, 5]) {
      // the page poses its body with setPose; the loaded file with its clip
      body.setPose(motion, frame * 147);
      body.mesh.updateMatrixWorld(true);
      const want = indices.map((i) => body.mesh.getVertexPosition(i, new Vector3()));
      const got = posedVertices(gltf.scene, gltf.animations[0]!, frame, indices);
      want.forEach((w, k) => (worst = Math.max(worst, w.distanceTo(got[k]!))));
    }
    expect(worst).toBeLessThan(1e-4);
    console.log(`glTF round trip (SkinnedBody, shape [${shape.join(', ')}]): worst posed-vertex error ${worst.toExponential(2)} m`);
  });

  it('exports the full body while the page draws the simplified one (a low render quality)', async () => {
    const body = syntheticBody();
    const mesh = findMesh(body);
    const full = mesh.geometry;
    full.setIndex(Array.from({ length: 300 }, (_, i) => i)); // 100 triangles
    // a stand-in simplifier keeping the first 12 triangles, as meshoptimizer would keep some
    const simplifier = { ready: Promise.resolve(), simplify: (ix: Uint32Array, _p: Float32Array, _s: number, n: number): [Uint32Array, number] => [ix.slice(0, 36), 0] };
    mesh.geometry = simplifiedGeometry(full, simplifier);
    expect(mesh.geometry.getIndex()!.count).toBe(36);
    const gltf = await roundTrip(body, [motionClip('walk', randomMotion(4, 1), FPS, SMPL_JOINTS, REST_JOINTS_M[0]!)]);
    expect(findMesh(gltf.scene).geometry.getIndex()!.count).toBe(300);
    expect(mesh.geometry.getIndex()!.count).toBe(36); // the page's own body is left as it draws
  });

  it('rejects a clip for a skeleton of the wrong size', () => {
    expect(() => motionClip('x', randomMotion(2, 1), FPS, SMPL_JOINTS.slice(1), [0, 0.9, 0])).toThrow(/24 joint names/);
  });
});
