import { describe, expect, it } from 'vitest';
import { crc32, zipStore } from '../../../web/io/zip';

describe('zip', () => {
  it('computes the standard CRC-32', () => {
    expect(crc32(new TextEncoder().encode('123456789'))).toBe(0xcbf43926);
    expect(crc32(new Uint8Array(0))).toBe(0);
  });

  it('writes stored entries a reader can walk: local headers, central directory, end record', () => {
    const zip = zipStore([
      { name: 'umcvae_walk_seed42_s1.bvh', data: 'HIERARCHY\n' },
      { name: 'ünï.txt', data: new Uint8Array([1, 2, 3]) },
    ]);
    const v = new DataView(zip.buffer);
    const end = zip.length - 22;
    expect(v.getUint32(end, true)).toBe(0x06054b50);
    expect(v.getUint16(end + 10, true)).toBe(2);
    let p = v.getUint32(end + 16, true);
    const dec = new TextDecoder();
    const found: { name: string; data: string }[] = [];
    for (let i = 0; i < 2; i++) {
      expect(v.getUint32(p, true)).toBe(0x02014b50);
      const size = v.getUint32(p + 24, true);
      const nameLen = v.getUint16(p + 28, true);
      const local = v.getUint32(p + 42, true);
      const name = dec.decode(zip.slice(p + 46, p + 46 + nameLen));
      expect(v.getUint32(local, true)).toBe(0x04034b50);
      const data = zip.slice(local + 30 + nameLen, local + 30 + nameLen + size);
      expect(crc32(data)).toBe(v.getUint32(p + 16, true));
      found.push({ name, data: Array.from(data).join(',') });
      p += 46 + nameLen;
    }
    expect(found[0]!.name).toBe('umcvae_walk_seed42_s1.bvh');
    expect(found[1]).toEqual({ name: 'ünï.txt', data: '1,2,3' });
    expect(zipStore([{ name: 'a', data: 'x' }])).toEqual(zipStore([{ name: 'a', data: 'x' }]));
  });

  it('refuses names that escape the folder', () => {
    expect(() => zipStore([{ name: '../x', data: '' }])).toThrow(/bad zip entry/);
    expect(() => zipStore([{ name: '/x', data: '' }])).toThrow(/bad zip entry/);
  });
});
