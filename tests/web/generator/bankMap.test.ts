import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { parseBankMap, type BankMapSettings } from '../../../web/generator/bankMap';
import { GenerationError } from '../../../web/generator/errors';
import { validateManifest } from '../../../web/generator/manifest';
import { makeManifest, mutable } from './helpers';

const sha = 'a'.repeat(64);

function withMap(): Record<string, any> {
  const m = mutable(makeManifest());
  m.bank_map = { file: 'bank_map.bin', dtype: 'float32', count: m.film_bank.count, dims: 2, method: 'pca', variance: [0.3, 0.1] };
  m.files['bank_map.bin'] = { bytes: m.film_bank.count * 8, sha256: sha };
  return m;
}

function message(fn: () => unknown): string {
  try {
    fn();
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    return `${(e as GenerationError).code}: ${(e as Error).message}`;
  }
  return 'no error';
}

describe('the manifest bank_map', () => {
  it('is optional and accepted when it fits the bank', () => {
    expect(validateManifest(mutable(makeManifest())).bank_map).toBeUndefined();
    expect(validateManifest(withMap()).bank_map?.variance).toEqual([0.3, 0.1]);
  });

  const breakers: [string, (m: Record<string, any>) => void, string][] = [
    ['not an object', (m) => (m.bank_map = [1]), 'manifest.json: bank_map must be an object'],
    ['another dtype', (m) => (m.bank_map.dtype = 'float16'), 'manifest.json: bank_map.dtype must be "float32"'],
    ['a count other than the bank', (m) => (m.bank_map.count = 4), 'manifest.json: bank_map.count is 4, the bank has 5 entries'],
    ['three dimensions', (m) => (m.bank_map.dims = 3), 'manifest.json: bank_map.dims must be 2'],
    ['a variance above 1', (m) => (m.bank_map.variance = [1.5, 0]), 'manifest.json: bank_map.variance must be 2 numbers in [0, 1]'],
    ['no files entry', (m) => delete m.files['bank_map.bin'], 'manifest.json: files["bank_map.bin"] must be an object'],
    ['a wrong size', (m) => (m.files['bank_map.bin'].bytes = 41), 'manifest.json: files["bank_map.bin"].bytes is 41, count x 2 x float32 gives 40'],
    ['a bad hash', (m) => (m.files['bank_map.bin'].sha256 = 'x'), 'manifest.json: files["bank_map.bin"].sha256 must be 64 lowercase hex digits'],
  ];
  it('rejects a path outside the models folder (the manifest\u2019s own path check)', () => {
    const m = withMap();
    m.bank_map.file = '../map.bin';
    expect(message(() => validateManifest(m))).toMatch(/^manifest-invalid: manifest\.json: bank_map\.file must be .*"\.\.\/map\.bin"$/);
  });

  for (const [name, mutate, want] of breakers) {
    it(`rejects ${name}`, () => {
      const m = withMap();
      mutate(m);
      expect(message(() => validateManifest(m))).toBe(`manifest-invalid: ${want}`);
    });
  }
});

describe('parseBankMap', () => {
  const settings: BankMapSettings = { file: 'bank_map.bin', dtype: 'float32', count: 2, dims: 2, variance: [0.5, 0.2] };
  const bytes = (values: number[]) => {
    const b = new Uint8Array(values.length * 4);
    const view = new DataView(b.buffer);
    values.forEach((v, i) => view.setFloat32(4 * i, v, true));
    return b;
  };

  it('reads little-endian (x, y) rows', () => {
    const map = parseBankMap(bytes([1, -2, 3.5, 0]), settings);
    expect(Array.from(map.points)).toEqual([1, -2, 3.5, 0]);
    expect(map.count).toBe(2);
  });

  it('names a short file and a non-finite point', () => {
    expect(message(() => parseBankMap(bytes([1, 2, 3]), settings))).toBe('file-truncated: bank_map.bin has 12 bytes, expected 16 (2 x 2 float32)');
    expect(message(() => parseBankMap(bytes([1, 2, Number.NaN, 0]), settings))).toBe('file-corrupt: bank_map.bin holds a non-finite value at entry 1');
  });

  it('reads the committed map of the committed bank', () => {
    if (!existsSync('public/models/bank_map.bin')) return;
    const m = validateManifest(JSON.parse(readFileSync('public/models/manifest.json', 'utf8')));
    const map = parseBankMap(new Uint8Array(readFileSync('public/models/bank_map.bin')), m.bank_map!);
    expect(map.count).toBe(m.film_bank.count);
  });
});
