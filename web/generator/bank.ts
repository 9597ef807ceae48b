/**
 * The FiLM bank: N precomputed (gamma, beta) pairs, each labelled with the action, style and
 * source clip it came from (manifest `film_bank`). Row i = [gamma (latent_dim), beta (latent_dim)].
 */
import { GenerationError } from './errors';
import { decodeFloat16, decodeFloat32LE } from './float16';
import type { BankEntry, Manifest } from './manifest';

export interface Film {
  readonly gamma: Float32Array;
  readonly beta: Float32Array;
}

export interface WeightedEntry {
  readonly index: number;
  readonly weight: number;
}

export class FilmBank {
  readonly count: number;
  readonly latentDim: number;
  readonly entries: readonly BankEntry[];
  /** [count, 2 * latentDim] row-major float32. */
  readonly values: Float32Array;

  constructor(values: Float32Array, count: number, latentDim: number, entries: readonly BankEntry[]) {
    if (values.length !== count * 2 * latentDim) {
      throw new GenerationError('file-truncated', `film bank holds ${values.length} values, expected ${count} x ${2 * latentDim}`);
    }
    this.values = values;
    this.count = count;
    this.latentDim = latentDim;
    this.entries = entries;
  }

  /** Decodes film_bank.bin as described by the manifest (float16 or float32, little-endian). */
  static fromBytes(bytes: ArrayBuffer | Uint8Array, manifest: Manifest): FilmBank {
    const { count, dim, dtype, entries, file } = manifest.film_bank;
    const n = count * dim;
    const width = dtype === 'float16' ? 2 : 4;
    if (bytes.byteLength !== n * width) {
      throw new GenerationError('file-truncated', `${file} has ${bytes.byteLength} bytes, expected ${n * width} (${count} x ${dim} ${dtype})`);
    }
    const values = dtype === 'float16' ? decodeFloat16(bytes, n) : decodeFloat32LE(bytes, n);
    for (let i = 0; i < n; i++) {
      if (!Number.isFinite(values[i] as number)) {
        throw new GenerationError('file-corrupt', `${file} holds a non-finite value at row ${Math.floor(i / dim)}`);
      }
    }
    return new FilmBank(values, count, dim / 2, entries);
  }

  /** Row indices of the entries of `action` (and `style`, when given). */
  indicesOf(action: number, style?: number): number[] {
    const out: number[] = [];
    this.entries.forEach((e, i) => {
      if (e.action === action && (style === undefined || e.style === style)) out.push(i);
    });
    return out;
  }

  /** The (gamma, beta) of one row, as views into the bank. */
  film(index: number): Film {
    if (!Number.isInteger(index) || index < 0 || index >= this.count) {
      throw new GenerationError('bad-entry', `bank entry ${index} does not exist (the bank has ${this.count})`);
    }
    const d = this.latentDim;
    const row = index * 2 * d;
    return { gamma: this.values.subarray(row, row + d), beta: this.values.subarray(row + d, row + 2 * d) };
  }

  /**
   * Weighted blend of rows: gamma = sum w_i gamma_i / sum w_i, beta likewise. Weights must be
   * finite, non-negative and not all zero (checked by the request validator).
   */
  blend(weighted: readonly WeightedEntry[]): Film {
    const d = this.latentDim;
    const gamma = new Float32Array(d);
    const beta = new Float32Array(d);
    let total = 0;
    for (const { weight } of weighted) total += weight;
    if (!(total > 0)) throw new GenerationError('bad-weights', 'blend weights must add up to more than zero');
    for (const { index, weight } of weighted) {
      if (weight === 0) continue;
      const f = this.film(index);
      const w = weight / total;
      for (let i = 0; i < d; i++) {
        gamma[i] = (gamma[i] as number) + w * (f.gamma[i] as number);
        beta[i] = (beta[i] as number) + w * (f.beta[i] as number);
      }
    }
    return { gamma, beta };
  }
}
