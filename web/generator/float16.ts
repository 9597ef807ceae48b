/** IEEE-754 binary16 -> float32 decoding (film bank storage, manifest `film_bank.dtype`). */

const TABLE_SIZE = 65536;
let lookup: Float32Array | null = null;

function halfToFloat(h: number): number {
  const sign = h & 0x8000 ? -1 : 1;
  const exponent = (h >>> 10) & 0x1f;
  const mantissa = h & 0x3ff;
  if (exponent === 0) return sign * mantissa * 2 ** -24; // subnormal (and zero)
  if (exponent === 0x1f) return mantissa ? Number.NaN : sign * Number.POSITIVE_INFINITY;
  return sign * (1 + mantissa / 1024) * 2 ** (exponent - 15);
}

/** Decodes little-endian float16 values (a whole table is built once: 256 kB, exact). */
export function decodeFloat16(bytes: ArrayBuffer | Uint8Array, count: number): Float32Array {
  if (lookup === null) {
    lookup = new Float32Array(TABLE_SIZE);
    for (let h = 0; h < TABLE_SIZE; h++) lookup[h] = halfToFloat(h);
  }
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const out = new Float32Array(count);
  for (let i = 0; i < count; i++) {
    const h = (u8[2 * i] ?? 0) | ((u8[2 * i + 1] ?? 0) << 8);
    out[i] = lookup[h] ?? 0;
  }
  return out;
}

/** Decodes little-endian float32 values without assuming the platform's byte order or alignment. */
export function decodeFloat32LE(bytes: ArrayBuffer | Uint8Array, count: number): Float32Array {
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const view = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  const out = new Float32Array(count);
  for (let i = 0; i < count; i++) out[i] = view.getFloat32(4 * i, true);
  return out;
}
