/**
 * The FiLM bank as a map (manifest `bank_map`, written by umcvae.bank_map at export): each bank
 * entry's (gamma, beta) row on the bank's first two principal components, [count, 2] float32
 * little-endian. Checked like the rest of the manifest (the same 'manifest-invalid' sentences)
 * and, once downloaded, like the bank itself.
 */
import { GenerationError } from './errors';
import { decodeFloat32LE } from './float16';

export interface BankMapSettings {
  readonly file: string;
  readonly dtype: 'float32';
  readonly count: number;
  readonly dims: 2;
  readonly method?: string;
  /** share of the bank's variance along each axis, in [0, 1] */
  readonly variance: readonly [number, number];
  readonly layout?: string;
}

export interface BankMap {
  readonly count: number;
  /** [count * 2] row-major (x, y) */
  readonly points: Float32Array;
  readonly variance: readonly [number, number];
}

function fail(field: string, why: string): never {
  throw new GenerationError('manifest-invalid', `manifest.json: ${field} ${why}`);
}

/**
 * Checks the manifest's `bank_map` (an object whose `file` validateManifest has checked as a
 * relative path) against the bank's size and the files list; returns it typed.
 */
export function validateBankMap(v: Record<string, unknown>, bankCount: number, files: Record<string, unknown>): BankMapSettings {
  const m = v;
  const file = String(m.file);
  if (m.dtype !== 'float32') fail('bank_map.dtype', 'must be "float32"');
  if (m.count !== bankCount) fail('bank_map.count', `is ${String(m.count)}, the bank has ${bankCount} entries`);
  if (m.dims !== 2) fail('bank_map.dims', 'must be 2');
  const variance = m.variance;
  if (!Array.isArray(variance) || variance.length !== 2 || !variance.every((x) => typeof x === 'number' && x >= 0 && x <= 1)) {
    fail('bank_map.variance', 'must be 2 numbers in [0, 1]');
  }
  const info = files[file];
  if (typeof info !== 'object' || info === null) fail(`files["${file}"]`, 'must be an object');
  const { bytes, sha256 } = info as Record<string, unknown>;
  if (bytes !== bankCount * 2 * 4) fail(`files["${file}"].bytes`, `is ${String(bytes)}, count x 2 x float32 gives ${bankCount * 8}`);
  if (typeof sha256 !== 'string' || !/^[0-9a-f]{64}$/.test(sha256)) fail(`files["${file}"].sha256`, 'must be 64 lowercase hex digits');
  return v as unknown as BankMapSettings;
}

/** bank_map.bin's bytes -> the map ('file-truncated' for a wrong size, 'file-corrupt' for a non-finite point). */
export function parseBankMap(bytes: Uint8Array, settings: BankMapSettings): BankMap {
  const n = settings.count * 2;
  if (bytes.byteLength !== n * 4) {
    throw new GenerationError('file-truncated', `${settings.file} has ${bytes.byteLength} bytes, expected ${n * 4} (${settings.count} x 2 float32)`);
  }
  const points = decodeFloat32LE(bytes, n);
  for (let i = 0; i < n; i++) {
    if (!Number.isFinite(points[i] as number)) throw new GenerationError('file-corrupt', `${settings.file} holds a non-finite value at entry ${Math.floor(i / 2)}`);
  }
  return { count: settings.count, points, variance: settings.variance };
}
