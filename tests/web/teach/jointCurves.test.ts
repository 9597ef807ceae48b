import { describe, expect, it } from 'vitest';
import { curveJoints, inPlaceJoints, jointAngles } from '../../../web/teach/jointCurves';

/** A [1, T, 3 * 6 + 3] motion: joint 1 turns about z by t * 10 degrees, the root walks along x. */
function motion(T: number): { data: Float32Array; dims: [number, number, number] } {
  const C = 3 * 6 + 3;
  const data = new Float32Array(T * C);
  for (let t = 0; t < T; t++) {
    const o = t * C;
    for (let j = 0; j < 3; j++) data.set([1, 0, 0, 0, 1, 0], o + 6 * j);
    const a = (t * 10 * Math.PI) / 180;
    data.set([Math.cos(a), Math.sin(a), 0, -Math.sin(a), Math.cos(a), 0], o + 6);
    data.set([0.5 * t, 0.02, 0.1 * t], o + C - 3);
  }
  return { data, dims: [1, T, C] };
}

describe('the decoder output as the view draws it', () => {
  it('picks the knees, an elbow and a shoulder when the skeleton has them', () => {
    expect(curveJoints(['pelvis', 'left_knee', 'right_knee', 'spine', 'right_elbow', 'left_shoulder'])).toEqual([1, 2, 4, 5]);
    expect(curveJoints(['pelvis', 'a', 'b'])).toEqual([1, 2]);
  });

  it('reads each frame\u2019s rotation angle in degrees', () => {
    const { data, dims } = motion(5);
    const a = jointAngles(data, dims, 0, 1);
    expect(Array.from(a).map((x) => Math.round(x))).toEqual([0, 10, 20, 30, 40]);
    expect(Array.from(jointAngles(data, dims, 0, 2))).toEqual([0, 0, 0, 0, 0]);
  });

  it('holds the root over the origin and keeps its height', () => {
    const { data, dims } = motion(3);
    const rest = [0, 1, 0, 0.2, 1, 0, 0, 1.5, 0];
    const j = inPlaceJoints(data, dims, 0, rest, [-1, 0, 0]);
    for (let t = 0; t < 3; t++) {
      expect(j[t * 9]).toBeCloseTo(0);
      expect(j[t * 9 + 1]).toBeCloseTo(1.02);
      expect(j[t * 9 + 2]).toBeCloseTo(0);
    }
    expect(j[3 + 0]).toBeCloseTo(0.2); // joint 1 at its rest offset
    expect(j[9 + 3 + 0]).toBeCloseTo(0.2); // rotating it does not move it (it is the bone's start)
  });
});
