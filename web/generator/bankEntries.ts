/**
 * The FiLM bank's per-entry metadata as manifest.json ships it (issue 36): one object of columns
 * instead of one object per row, which was most of the manifest (export/umcvae/bank_entries.py
 * writes it and documents the format; docs/architecture.md, "Model manifest"):
 *   { format: "columns/1", action: [value, count, ...], style: [...], start: [...],
 *     clip_suffix: ".bvh", clip: "0:dataset-2_walk_active_002\n24:3\n..." }
 * action, style and start are run-length (`count` rows in a row have `value`); clip is one line per
 * row, front-coded: the number of leading characters shared with the row before, ":", the rest,
 * and every name ends with clip_suffix. expandBankEntries gives the rows back (an older export's
 * list of objects passes as it is, for validateManifest to check row by row).
 */
import { GenerationError } from './errors';
import type { BankEntry } from './manifest';

export const ENTRIES_FORMAT = 'columns/1';

function fail(field: string, why: string): never {
  throw new GenerationError('manifest-invalid', `manifest.json: film_bank.entries.${field} ${why}`);
}

/** [value, count, ...] -> `count` values; every value a whole number >= `min`. */
function unrun(v: unknown, count: number, field: string, min: number): number[] {
  if (!Array.isArray(v) || v.length % 2 !== 0) fail(field, 'must be a list of [value, count] pairs');
  const out: number[] = [];
  for (let i = 0; i < v.length; i += 2) {
    const [value, n] = [v[i] as unknown, v[i + 1] as unknown];
    if (typeof value !== 'number' || !Number.isInteger(value) || value < min) fail(`${field}[${i}]`, `must be a whole number >= ${min}`);
    if (typeof n !== 'number' || !Number.isInteger(n) || n < 1 || out.length + n > count) fail(`${field}[${i + 1}]`, `must be a run length from 1 that keeps to ${count} rows`);
    for (let k = 0; k < n; k++) out.push(value);
  }
  if (out.length !== count) fail(field, `gives ${out.length} rows, count says ${count}`);
  return out;
}

/** The front-coded clip names (one line a row). */
function names(v: unknown, suffix: unknown, count: number): string[] {
  if (typeof v !== 'string') fail('clip', 'must be a string of front-coded lines');
  if (typeof suffix !== 'string') fail('clip_suffix', 'must be a string');
  const lines = count === 0 ? [] : v.split('\n');
  if (lines.length !== count) fail('clip', `has ${lines.length} lines, count says ${count}`);
  let prev = '';
  return lines.map((line, i) => {
    const colon = line.indexOf(':');
    const shared = colon > 0 ? Number(line.slice(0, colon)) : NaN;
    if (!Number.isInteger(shared) || shared < 0 || shared > prev.length) fail(`clip (line ${i + 1})`, `must start with a shared length from 0 to ${prev.length} and ":"`);
    prev = prev.slice(0, shared) + line.slice(colon + 1);
    return prev + suffix;
  });
}

/** The rows of film_bank.entries: the compact block expanded, or an older export's list as it is. */
export function expandBankEntries(v: unknown, count: number): unknown[] {
  if (Array.isArray(v)) return v;
  if (typeof v !== 'object' || v === null) fail('', 'must be a list or a columns object');
  const o = v as Record<string, unknown>;
  if (o.format !== ENTRIES_FORMAT) fail('format', `must be "${ENTRIES_FORMAT}", got ${JSON.stringify(o.format)}`);
  const action = unrun(o.action, count, 'action', 0);
  const style = unrun(o.style, count, 'style', 0);
  const start = unrun(o.start, count, 'start', -1);
  const clip = names(o.clip, o.clip_suffix, count);
  return action.map((a, i): BankEntry => ({ action: a, style: style[i]!, clip: clip[i]!, start: start[i]! }));
}
