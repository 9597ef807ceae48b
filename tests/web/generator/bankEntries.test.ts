import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { expandBankEntries } from '../../../web/generator/bankEntries';
import { validateManifest } from '../../../web/generator/manifest';
import { makeManifest, mutable } from './helpers';

// What the Python export writes (tests/python/test_bank_entries.py checks the same file)
const fixture = JSON.parse(readFileSync('tests/fixtures/bank_entries.json', 'utf8')) as { block: Record<string, unknown>; rows: unknown[] };

describe('bank entries (compact columns)', () => {
  it("expands the export's block to its rows", () => {
    expect(expandBankEntries(fixture.block, fixture.rows.length)).toEqual(fixture.rows);
  });

  it("passes an older export's list of rows as it is", () => {
    expect(expandBankEntries(fixture.rows, fixture.rows.length)).toBe(fixture.rows);
  });

  it('names the field of a damaged block', () => {
    const n = fixture.rows.length;
    const bad: [string, Record<string, unknown>, RegExp][] = [
      ['format', { format: 'columns/9' }, /entries\.format/],
      ['short runs', { action: [0, n - 1] }, /entries\.action gives/],
      ['long runs', { style: [0, n + 1] }, /entries\.style\[1\]/],
      ['a negative action', { action: [-1, n] }, /entries\.action\[0\]/],
      ['odd runs', { start: [-1] }, /entries\.start must be a list/],
      ['missing lines', { clip: '0:a' }, /entries\.clip has 1 lines/],
      ['a shared length past the line before', { clip: (fixture.block.clip as string).replace(/^0:/, '3:') }, /clip \(line 1\)/],
      ['no suffix', { clip_suffix: 4 }, /clip_suffix/],
    ];
    for (const [what, change, message] of bad) expect(() => expandBankEntries({ ...fixture.block, ...change }, n), what).toThrow(message);
  });

  it('validateManifest turns the block into rows and checks them like the list', () => {
    const m = mutable(makeManifest());
    const rows = m.film_bank.entries as { action: number; style: number; clip: string }[];
    const block = {
      format: 'columns/1', action: rows.flatMap((r) => [r.action, 1]), style: rows.flatMap((r) => [r.style, 1]),
      start: [-1, rows.length], clip_suffix: '', clip: rows.map((r) => `0:${r.clip}`).join('\n'),
    };
    m.film_bank.entries = block;
    const v = validateManifest(JSON.parse(JSON.stringify(m)));
    expect(v.film_bank.entries.map((e) => [e.action, e.style, e.clip])).toEqual(rows.map((r) => [r.action, r.style, r.clip]));
    m.film_bank.entries = { ...block, action: [99, rows.length] };
    expect(() => validateManifest(m)).toThrow(/entries\[0\]\.action/);
  });

  it('the shipped manifest: rows for every entry, a manifest a sixth of its former 303 kB', () => {
    const text = readFileSync('public/models/manifest.json', 'utf8');
    const m = validateManifest(JSON.parse(text));
    expect(m.film_bank.entries).toHaveLength(m.film_bank.count);
    expect(m.film_bank.entries.every((e) => e.clip.endsWith('.bvh') && Number.isInteger(e.action))).toBe(true);
    expect(text.length).toBeLessThan(120_000);
  });
});
