import { describe, expect, it } from 'vitest';
import { Bone, Matrix4, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { depthFirstOrder, matrixToEulerZXY, writeBvh } from '../../../web/io/bvhWriter';
import { forwardKinematics } from '../../../web/body/kinematics';
import { poseRotations } from '../../../web/body/rot6d';
import { referenceJointPositions, rot6dMatrix } from './referenceFk';
import { REST_JOINTS_M, SMPL_JOINTS, SMPL_PARENTS, mulberry32, randomMotion } from './syntheticMotion';

const skeleton = { names: SMPL_JOINTS, parents: SMPL_PARENTS, restJointsM: REST_JOINTS_M };

/** Pose the loaded BVH skeleton at frame t from its clip and return world positions (metres) by name. */
function posedPositions(bones: Bone[], tracks: { name: string; values: ArrayLike<number> }[], t: number): Map<string, Vector3> {
  const byName = new Map(bones.map((b) => [b.name, b]));
  for (const tr of tracks) {
    const [name, prop] = tr.name.split('.') as [string, string];
    const bone = byName.get(name)!;
    if (prop === 'position') bone.position.fromArray(Array.from(tr.values).slice(t * 3, t * 3 + 3));
    else bone.quaternion.fromArray(Array.from(tr.values).slice(t * 4, t * 4 + 4));
  }
  bones[0]!.updateMatrixWorld(true);
  return new Map(bones.map((b) => [b.name, b.getWorldPosition(new Vector3()).multiplyScalar(0.01)]));
}

describe('bvhWriter', () => {
  it('round-trips through three.js BVHLoader: joints within 1 mm of our FK over all frames', () => {
    const frames = 48;
    const motion = randomMotion(frames, 1234);
    const text = writeBvh(motion, skeleton, 20);
    const { skeleton: loaded, clip } = new BVHLoader().parse(text);

    const names = loaded.bones.map((b) => b.name).filter((n) => n !== 'ENDSITE');
    expect(names).toEqual(depthFirstOrder(SMPL_PARENTS).map((j) => SMPL_JOINTS[j]));
    expect(clip.tracks.length).toBe(48); // 24 positions + 24 quaternions
    expect(clip.tracks[0]!.times.length).toBe(frames);
    expect(clip.tracks[0]!.times[1]).toBeCloseTo(0.05, 6);

    // "our" forward kinematics: the body module's (web/body), root at rest pelvis + translation
    const rest = REST_JOINTS_M.flat();
    const expected = Array.from({ length: frames }, (_, t) => {
      const { joints } = forwardKinematics(poseRotations(motion, 24, t * 147), rest, SMPL_PARENTS);
      return Array.from({ length: 24 }, (_, j) => new Vector3(joints[3 * j]!, joints[3 * j + 1]!, joints[3 * j + 2]!).add(new Vector3(motion[t * 147 + 144]!, motion[t * 147 + 145]!, motion[t * 147 + 146]!)));
    });
    // and the independent three.js-maths FK of the tests agrees with it
    const independent = referenceJointPositions(motion, SMPL_PARENTS, REST_JOINTS_M);
    for (let t = 0; t < frames; t++) for (let j = 0; j < 24; j++) expect(independent[t]![j]!.distanceTo(expected[t]![j]!)).toBeLessThan(1e-9);
    let worst = 0;
    for (let t = 0; t < frames; t++) {
      const got = posedPositions(loaded.bones, clip.tracks, t);
      for (let j = 0; j < 24; j++) {
        worst = Math.max(worst, got.get(SMPL_JOINTS[j]!)!.distanceTo(expected[t]![j]!));
      }
    }
    expect(worst).toBeLessThan(1e-3);
    expect(worst).toBeLessThan(1e-4); // in practice the printed precision: about 1e-5 m
    console.log(`BVH round trip: worst joint error ${(worst * 1000).toFixed(4)} mm over ${frames} frames`);
  });

  it('states units, channels, rotation order and frame time in the file', () => {
    const text = writeBvh(randomMotion(3, 1), skeleton, 20);
    const lines = text.split('\n');
    expect(lines[0]).toBe('HIERARCHY');
    expect(lines[1]).toBe('ROOT pelvis');
    expect(lines[3]).toBe('\tOFFSET 0.0000 0.0000 0.0000');
    expect(lines[4]).toBe('\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation');
    expect(text).toContain('\tJOINT left_hip\n\t{\n\t\tOFFSET 7.0000 -9.0000 0.0000\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation');
    expect(text.match(/End Site/g)?.length).toBe(5); // head, feet, hands
    expect(text).toContain('MOTION\nFrames: 3\nFrame Time: 0.050000\n');
    const frameLine = lines[lines.indexOf('Frame Time: 0.050000') + 1]!.split(' ');
    expect(frameLine.length).toBe(6 + 23 * 3);
    // the pelvis channels are absolute centimetres: rest height 93 cm + translation
    const m = randomMotion(3, 1);
    expect(Number(frameLine[1])).toBeCloseTo((0.93 + m[145]!) * 100, 3);
  });

  it('identity rotations give the T-pose (all angles zero)', () => {
    const m = new Float32Array(2 * 147);
    for (let t = 0; t < 2; t++) for (let j = 0; j < 24; j++) m.set([1, 0, 0, 0, 1, 0], t * 147 + 6 * j);
    const last = writeBvh(m, skeleton, 20).trim().split('\n').at(-1)!.split(' ').map(Number);
    expect(last.slice(0, 3)).toEqual([0, 93, 0]);
    expect(last.slice(3).every((v) => v === 0)).toBe(true);
  });

  it('decomposes matrices as Rz Rx Ry, including at gimbal lock, and unwraps angles over time', () => {
    const rand = mulberry32(5);
    const out = new Float64Array(3);
    for (let i = 0; i < 200; i++) {
      const six = Array.from({ length: 6 }, () => rand() * 2 - 1);
      if (i === 0) six.splice(0, 6, 1, 0, 0, 0, 0, 1); // x = +90 degrees exactly
      const r = rot6dMatrix(six, 0);
      const e = r.elements; // column-major
      const rowMajor = [e[0], e[4], e[8], e[1], e[5], e[9], e[2], e[6], e[10]] as number[];
      matrixToEulerZXY(rowMajor, 0, out, 0);
      const rz = new Matrix4().makeRotationZ(out[0]!);
      const rx = new Matrix4().makeRotationX(out[1]!);
      const ry = new Matrix4().makeRotationY(out[2]!);
      const back = rz.multiply(rx).multiply(ry).elements;
      for (let k = 0; k < 16; k++) expect(Math.abs(back[k]! - e[k]!)).toBeLessThan(1e-9);
    }
    // a root spinning about Y for 3 turns: the written angle grows steadily instead of jumping back
    const frames = 60;
    const m = new Float32Array(frames * 147);
    for (let t = 0; t < frames; t++) {
      for (let j = 0; j < 24; j++) m.set([1, 0, 0, 0, 1, 0], t * 147 + 6 * j);
      const a = (t / frames) * 6 * Math.PI;
      m.set([Math.cos(a), 0, -Math.sin(a), 0, 1, 0], t * 147);
    }
    const rows = writeBvh(m, skeleton, 20).trim().split('\n').slice(-frames).map((l) => l.split(' ').map(Number));
    const yRot = rows.map((r) => r[5]!);
    for (let t = 1; t < frames; t++) expect(Math.abs(yRot[t]! - yRot[t - 1]!)).toBeLessThan(20);
    expect(yRot.at(-1)! - yRot[0]!).toBeCloseTo(1080 - 18, 0);
  });

  it('rejects malformed input with a clear error', () => {
    expect(() => writeBvh(new Float32Array(146), skeleton, 20)).toThrow(/multiple of 147/);
    const nan = randomMotion(2, 3);
    nan[10] = Number.NaN;
    expect(() => writeBvh(nan, skeleton, 20)).toThrow(/not a finite number/);
    expect(() => writeBvh(randomMotion(2, 3), { ...skeleton, names: ['bad name', ...SMPL_JOINTS.slice(1)] }, 20)).toThrow(/BVH-safe/);
    expect(() => writeBvh(randomMotion(2, 3), skeleton, 0)).toThrow(/fps/);
  });
});
