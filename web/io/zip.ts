/**
 * A minimal ZIP writer (stored entries, no compression), so several BVH files download as one.
 *
 * Format (PKWARE APPNOTE 6.3): per file a local header (signature 0x04034b50) + name + data;
 * then a central directory entry per file (0x02014b50) and the end record (0x06054b50). CRC-32
 * (polynomial 0xEDB88320), UTF-8 names (flag bit 11), a fixed DOS time of 1980-01-01 00:00 so
 * that the same motions give the same bytes. Limits: < 65535 files, < 4 GiB (no ZIP64).
 */
export interface ZipEntry {
  readonly name: string;
  readonly data: Uint8Array | string;
}

let crcTable: Uint32Array | null = null;

export function crc32(bytes: Uint8Array): number {
  if (!crcTable) {
    crcTable = new Uint32Array(256);
    for (let n = 0; n < 256; n++) {
      let c = n;
      for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
      crcTable[n] = c >>> 0;
    }
  }
  let crc = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) crc = (crcTable[(crc ^ (bytes[i] as number)) & 0xff] as number) ^ (crc >>> 8);
  return (crc ^ 0xffffffff) >>> 0;
}

const DOS_DATE = (0 << 9) | (1 << 5) | 1; // 1980-01-01
const DOS_TIME = 0;

/**
 * The fields a local header (at its offset 4) and a central directory entry (at its offset 6)
 * share: version needed 2.0, UTF-8 names, method "stored", time, date, CRC, both sizes, name length.
 */
function writeEntryFields(v: DataView, at: number, f: { crc: number; data: Uint8Array; name: Uint8Array }): void {
  v.setUint16(at, 20, true);
  v.setUint16(at + 2, 0x0800, true);
  v.setUint16(at + 4, 0, true);
  v.setUint16(at + 6, DOS_TIME, true);
  v.setUint16(at + 8, DOS_DATE, true);
  v.setUint32(at + 10, f.crc, true);
  v.setUint32(at + 14, f.data.length, true);
  v.setUint32(at + 18, f.data.length, true);
  v.setUint16(at + 22, f.name.length, true);
}

export function zipStore(entries: readonly ZipEntry[]): Uint8Array<ArrayBuffer> {
  const enc = new TextEncoder();
  const files = entries.map((e) => {
    if (!e.name || e.name.startsWith('/') || e.name.split('/').includes('..')) throw new Error(`bad zip entry name "${e.name}"`);
    const data = typeof e.data === 'string' ? enc.encode(e.data) : e.data;
    return { name: enc.encode(e.name), data, crc: crc32(data) };
  });
  if (files.length >= 0xffff) throw new Error('too many zip entries');
  const localSize = files.reduce((s, f) => s + 30 + f.name.length + f.data.length, 0);
  const centralSize = files.reduce((s, f) => s + 46 + f.name.length, 0);
  if (localSize + centralSize + 22 > 0xffffffff) throw new Error('zip too large');
  const out = new Uint8Array(localSize + centralSize + 22);
  const v = new DataView(out.buffer);
  let p = 0;
  const offsets: number[] = [];
  for (const f of files) {
    offsets.push(p);
    v.setUint32(p, 0x04034b50, true);
    writeEntryFields(v, p + 4, f);
    v.setUint16(p + 28, 0, true);
    out.set(f.name, p + 30);
    out.set(f.data, p + 30 + f.name.length);
    p += 30 + f.name.length + f.data.length;
  }
  const centralStart = p;
  files.forEach((f, i) => {
    v.setUint32(p, 0x02014b50, true);
    v.setUint16(p + 4, 20, true); // made by
    writeEntryFields(v, p + 6, f);
    // extra, comment, disk, internal attrs, external attrs: 0
    v.setUint32(p + 42, offsets[i] as number, true);
    out.set(f.name, p + 46);
    p += 46 + f.name.length;
  });
  v.setUint32(p, 0x06054b50, true);
  v.setUint16(p + 8, files.length, true);
  v.setUint16(p + 10, files.length, true);
  v.setUint32(p + 12, p - centralStart, true);
  v.setUint32(p + 16, centralStart, true);
  return out;
}
