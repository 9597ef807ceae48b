import { describe, expect, it } from 'vitest';
import { encodeNpyFloat32, npyHeaderDict } from '../../../web/io/npy';

const ascii = (b: Uint8Array): string => String.fromCharCode(...b);

describe('npy', () => {
  it('writes the format 1.0 header byte for byte: magic, version, length, dict padded to 64', () => {
    const data = new Float32Array([1, -2.5, 3.25, 0, 1e-8, 65504]);
    const out = encodeNpyFloat32(data, [1, 2, 3]);
    expect(Array.from(out.slice(0, 6))).toEqual([0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59]);
    expect(ascii(out.slice(1, 6))).toBe('NUMPY');
    expect([out[6], out[7]]).toEqual([1, 0]);
    const headerLen = out[8]! | (out[9]! << 8);
    expect((10 + headerLen) % 64).toBe(0);
    const header = ascii(out.slice(10, 10 + headerLen));
    expect(header).toBe(`{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), }`.padEnd(headerLen - 1, ' ') + '\n');
    expect(headerLen).toBe(118);
    expect(out.length).toBe(10 + headerLen + 4 * 6);
    const back = new Float32Array(out.slice(10 + headerLen).buffer);
    expect(Array.from(back)).toEqual(Array.from(data));
    // little-endian: 1.0f is 00 00 80 3f
    expect(Array.from(out.slice(10 + headerLen, 14 + headerLen))).toEqual([0, 0, 0x80, 0x3f]);
  });

  it('matches the bytes numpy 2.x writes for the same array', () => {
    // np.save(f, np.arange(6, dtype='<f4').reshape(2, 3)): the header numpy writes
    const out = encodeNpyFloat32(new Float32Array([0, 1, 2, 3, 4, 5]), [2, 3]);
    const expectedHeader = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
    expect(ascii(out.slice(10, 10 + expectedHeader.length))).toBe(expectedHeader);
    expect(out[8]! | (out[9]! << 8)).toBe(118);
  });

  it('writes 1-d shapes as a one-tuple and rejects a shape that does not fit the data', () => {
    expect(npyHeaderDict([5])).toContain("'shape': (5,)");
    expect(npyHeaderDict([2, 60, 147])).toContain("'shape': (2, 60, 147)");
    expect(() => encodeNpyFloat32(new Float32Array(5), [2, 3])).toThrow(/holds 6 values/);
    expect(() => encodeNpyFloat32(new Float32Array(0), [-1])).toThrow(/bad .npy shape/);
  });
});
