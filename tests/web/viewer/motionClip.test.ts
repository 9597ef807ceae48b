import { describe, expect, it } from 'vitest';
import { Matrix4, Quaternion, Vector3 } from 'three';
import { clipFromMotion, groundShift, jointPaths, rootTravel, rot6dToQuaternion, sampleClip } from '../../../web/viewer/motionClip';

function sixD(m: Matrix4, layout: 'columns' | 'rows'): number[] {
  const e = m.elements; // column-major
  const col = (c: number) => [e[c * 4]!, e[c * 4 + 1]!, e[c * 4 + 2]!];
  const row = (r: number) => [e[r]!, e[4 + r]!, e[8 + r]!];
  return layout === 'columns' ? [...col(0), ...col(1)] : [...row(0), ...row(1)];
}

describe('motionClip', () => {
  const R = new Matrix4().makeRotationFromQuaternion(new Quaternion(0.3, -0.5, 0.2, 0.78).normalize());
  const expected = new Quaternion().setFromRotationMatrix(R);

  it.each(['columns', 'rows'] as const)('6D (%s) round-trips a rotation', (layout) => {
    const q = rot6dToQuaternion(sixD(R, layout), 0, layout, new Quaternion());
    expect(Math.abs(q.dot(expected))).toBeCloseTo(1, 6);
  });

  it('orthonormalises noisy 6D and survives degenerate input', () => {
    const v = sixD(R, 'columns').map((x, i) => x * 1.7 + (i === 4 ? 0.05 : 0));
    const q = rot6dToQuaternion(v, 0, 'columns', new Quaternion());
    expect(q.length()).toBeCloseTo(1, 6);
    expect(Math.abs(q.dot(expected))).toBeGreaterThan(0.99);
    const z = rot6dToQuaternion([0, 0, 0, 0, 0, 0], 0, 'columns', new Quaternion());
    expect(z.length()).toBeCloseTo(1, 6);
  });

  it('reads the sample, interpolates between frames and measures travel', () => {
    const J = 2;
    const C = J * 6 + 3;
    const T = 3;
    const data = new Float32Array(2 * T * C);
    for (let s = 0; s < 2; s++)
      for (let t = 0; t < T; t++) {
        const f = (s * T + t) * C;
        for (let j = 0; j < J; j++) data.set([1, 0, 0, 0, 1, 0], f + 6 * j);
        data.set([0, 0.1 * s, t * (s + 1)], f + 6 * J);
      }
    const clip = clipFromMotion(data, [2, T, C], 1, 'columns');
    expect(clip.joints).toBe(2);
    expect(Array.from(clip.quaternions.subarray(0, 4))).toEqual([0, 0, 0, 1]);
    const qs = new Float32Array(J * 4);
    const tr = new Float32Array(3);
    sampleClip(clip, 0.5, qs, tr);
    expect(tr[2]).toBeCloseTo(1);
    expect(tr[1]).toBeCloseTo(0.1);
    expect(rootTravel(clip)).toBeCloseTo(4);
  });
});

describe('forward kinematics and grounding', () => {
  // A 3-joint chain: root at (0, 1, 0), child 0.5 below, grandchild 0.5 further below.
  const rest = [new Vector3(0, 1, 0), new Vector3(0, 0.5, 0), new Vector3(0, 0.0, 0)];
  const parents = [-1, 0, 1];
  const T = 2;
  const J = 3;
  const quats = new Float32Array(T * J * 4);
  for (let i = 0; i < T * J; i++) quats[i * 4 + 3] = 1;
  // Frame 1: the root turns 90 degrees about Z, so the chain points along +X.
  quats.set([0, 0, Math.SQRT1_2, Math.SQRT1_2], J * 4);
  const clip = { frames: T, joints: J, quaternions: quats, translation: new Float32Array(T * 3) };

  it('chains rotations down the tree', () => {
    const p = jointPaths(clip, rest, parents, (_t, out) => out.set(0, 1, 0));
    expect(Array.from(p.subarray(0, 9)).map((x) => +x.toFixed(5))).toEqual([0, 1, 0, 0, 0.5, 0, 0, 0, 0]);
    // (0, -0.5, 0) rotated +90 degrees about Z is (0.5, 0, 0).
    expect(Array.from(p.subarray(9, 18)).map((x) => +x.toFixed(5))).toEqual([0, 1, 0, 0.5, 1, 0, 1, 1, 0]);
  });

  it('writes into a buffer of the right length instead of allocating', () => {
    const reuse = new Float32Array(T * J * 3).fill(7);
    const p = jointPaths(clip, rest, parents, (_t, out) => out.set(0, 1, 0), reuse);
    expect(p).toBe(reuse);
    expect(Array.from(p)).toEqual(Array.from(jointPaths(clip, rest, parents, (_t, out) => out.set(0, 1, 0))));
    expect(jointPaths(clip, rest, parents, (_t, out) => out.set(0, 1, 0), new Float32Array(3))).toHaveLength(T * J * 3);
  });

  it('shifts a sinking clip up to the floor', () => {
    const p = jointPaths(clip, rest, parents, (_t, out) => out.set(0, 0.9, 0)); // 10 cm too low
    expect(groundShift(p, T, [1, 0.5, 0])).toBeCloseTo(0.1, 5);
  });
});
