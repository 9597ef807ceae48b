/**
 * A tiny writer of NumPy's .npy format, version 1.0, for float32 arrays in C order.
 *
 * Layout (numpy.lib.format): the magic "\x93NUMPY", version bytes 1 0, a little-endian uint16
 * HEADER_LEN, then an ASCII Python dict literal
 * `{'descr': '<f4', 'fortran_order': False, 'shape': (2, 60, 147), }` padded with spaces and
 * ended by "\n" so that magic + version + length + header is a multiple of 64 bytes, then the
 * raw little-endian data.
 */
const MAGIC = [0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59]; // \x93 N U M P Y
const ALIGN = 64;

/** The header dict text, without padding. */
export function npyHeaderDict(shape: readonly number[]): string {
  const dims = shape.length === 1 ? `(${shape[0]},)` : `(${shape.join(', ')})`;
  return `{'descr': '<f4', 'fortran_order': False, 'shape': ${dims}, }`;
}

/** data: float32 values in C order; shape: its dimensions (product must equal data.length). */
export function encodeNpyFloat32(data: ArrayLike<number>, shape: readonly number[]): Uint8Array<ArrayBuffer> {
  if (!shape.every((d) => Number.isInteger(d) && d >= 0)) throw new Error(`bad .npy shape (${shape.join(', ')})`);
  const count = shape.reduce((a, b) => a * b, 1);
  if (count !== data.length) throw new Error(`shape (${shape.join(', ')}) holds ${count} values, data has ${data.length}`);
  const dict = npyHeaderDict(shape);
  const preamble = MAGIC.length + 2 + 2;
  const headerLen = Math.ceil((preamble + dict.length + 1) / ALIGN) * ALIGN - preamble;
  if (headerLen > 0xffff) throw new Error('.npy header too long for version 1.0');
  const out = new Uint8Array(preamble + headerLen + 4 * count);
  out.set(MAGIC, 0);
  out[6] = 1;
  out[7] = 0;
  out[8] = headerLen & 0xff;
  out[9] = headerLen >> 8;
  const header = dict.padEnd(headerLen - 1, ' ') + '\n';
  for (let i = 0; i < header.length; i++) out[preamble + i] = header.charCodeAt(i);
  const view = new DataView(out.buffer, preamble + headerLen);
  for (let i = 0; i < count; i++) view.setFloat32(4 * i, data[i] as number, true);
  return out;
}
