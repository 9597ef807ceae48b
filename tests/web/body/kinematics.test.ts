import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../../web/body/kinematics';
import { linearBlendSkinning } from '../../../web/body/lbs';

const I = [1, 0, 0, 0, 1, 0, 0, 0, 1];
const RZ90 = [0, -1, 0, 1, 0, 0, 0, 0, 1];

describe('forwardKinematics', () => {
  it('matches a chain computed by hand', () => {
    // three joints 1 m apart along +X; root and middle joint turned 90 degrees about Z
    const { joints, globalRotations } = forwardKinematics([...RZ90, ...RZ90, ...I], [0, 0, 0, 1, 0, 0, 2, 0, 0], [-1, 0, 1]);
    const expected = [0, 0, 0, 0, 1, 0, -1, 1, 0];
    joints.forEach((v, i) => expect(v).toBeCloseTo(expected[i]!, 14));
    const rz180 = [-1, 0, 0, 0, -1, 0, 0, 0, 1];
    Array.from(globalRotations.subarray(18, 27)).forEach((v, i) => expect(v).toBeCloseTo(rz180[i]!, 14));
  });

  it('refuses a parent listed after its child', () => {
    expect(() => forwardKinematics([...I, ...I], [0, 0, 0, 1, 0, 0], [1, -1])).toThrow(/precede/);
  });
});

describe('linearBlendSkinning', () => {
  it('blends the joint transforms by weight (two-joint rod by hand)', () => {
    const rest = [0, 0, 0, 1, 0, 0];
    const { joints, globalRotations } = forwardKinematics([...I, ...RZ90], rest, [-1, 0]);
    const out = linearBlendSkinning([2, 0, 0, 0.5, 0, 0], [1, 0, 0, 0, 0, 1, 0, 0], [1, 0, 0, 0, 0.5, 0.5, 0, 0],
      globalRotations, joints, rest);
    [1, 1, 0, 0.75, -0.25, 0].forEach((v, i) => expect(out[i]).toBeCloseTo(v, 14));
  });
});
