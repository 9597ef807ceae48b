import { describe, expect, it } from 'vitest';
import { decodeFloat16, decodeFloat32LE } from '../../../web/generator/float16';

describe('float16', () => {
  it('decodes special and ordinary halves exactly', () => {
    const halves = [0x0000, 0x8000, 0x3c00, 0xc000, 0x3555, 0x7bff, 0x0001, 0x7c00, 0xfc00, 0x7e00];
    const bytes = new Uint8Array(halves.length * 2);
    halves.forEach((h, i) => {
      bytes[2 * i] = h & 0xff;
      bytes[2 * i + 1] = h >> 8;
    });
    const out = decodeFloat16(bytes, halves.length);
    expect(Array.from(out.slice(0, 7))).toEqual([0, -0, 1, -2, 0.333251953125, 65504, 2 ** -24]);
    expect(out[7]).toBe(Infinity);
    expect(out[8]).toBe(-Infinity);
    expect(Number.isNaN(out[9])).toBe(true);
  });

  it('decodes little-endian float32 at any offset', () => {
    const src = new Float32Array([1.5, -2.25, 3e-8]);
    const padded = new Uint8Array(13);
    padded.set(new Uint8Array(src.buffer), 1);
    expect(Array.from(decodeFloat32LE(padded.subarray(1), 3))).toEqual(Array.from(src));
  });
});
