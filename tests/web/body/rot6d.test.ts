import { describe, expect, it } from 'vitest';
import { matrixToRot6d, rot6dToMatrix } from '../../../web/body/rot6d';

function rotZ(deg: number): Float64Array {
  const c = Math.cos((deg * Math.PI) / 180), s = Math.sin((deg * Math.PI) / 180);
  return Float64Array.from([c, -s, 0, s, c, 0, 0, 0, 1]);
}

describe('rot6d', () => {
  it('holds the first two COLUMNS, first column first', () => {
    const m = rotZ(30);
    const x = matrixToRot6d(m, 0, new Float64Array(6));
    expect(Array.from(x)).toEqual([m[0], m[3], m[6], m[1], m[4], m[7]]);
    const back = rot6dToMatrix(x, 0, new Float64Array(9));
    back.forEach((v, i) => expect(v).toBeCloseTo(m[i]!, 14));
  });

  it('Gram-Schmidt turns any 6 numbers into a proper rotation', () => {
    const m = rot6dToMatrix([2, 0.3, -0.1, 0.5, 1.5, 0.2], 0, new Float64Array(9));
    for (let a = 0; a < 3; a++) {
      for (let b = 0; b < 3; b++) {
        let dot = 0;
        for (let k = 0; k < 3; k++) dot += m[3 * k + a]! * m[3 * k + b]!;
        expect(dot).toBeCloseTo(a === b ? 1 : 0, 12);
      }
    }
    const det = m[0]! * (m[4]! * m[8]! - m[5]! * m[7]!) - m[1]! * (m[3]! * m[8]! - m[5]! * m[6]!)
      + m[2]! * (m[3]! * m[7]! - m[4]! * m[6]!);
    expect(det).toBeCloseTo(1, 12);
    // the first column keeps the direction of the first 3 numbers
    const n = Math.hypot(2, 0.3, -0.1);
    expect([m[0], m[3], m[6]].map((v) => v! * n)).toEqual([expect.closeTo(2, 12), expect.closeTo(0.3, 12), expect.closeTo(-0.1, 12)]);
  });
});
