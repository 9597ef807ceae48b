/**
 * `npm run bench` (scripts/bench-threads.mjs, running scripts/bench.mjs once per thread count) runs
 * against the committed decoder: it feeds every input the graph takes (z, gamma, beta) and prints
 * its JSON summary, the 30-s sequence in one decoder run, at one and at two threads. Timings are
 * not checked (they are the benchmark's job).
 */
import { describe, expect, it } from 'vitest';
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';

const model = 'public/models/decoder.onnx';

describe.skipIf(!existsSync(model))('npm run bench', () => {
  it('decodes every case with the committed graph and reports each', () => {
    const out = execFileSync(process.execPath, ['scripts/bench-threads.mjs', '--reps', '1', '--threads', '1,2', '--no-python'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
    const summary = JSON.parse(out.trim().split('\n').pop()!) as { runs: { threads: number; cold: { first_run_ms: number; next_runs_ms: number[]; settle_s: number } }[]; results: { B: number; T: number; median_ms: number }[]; sequence: { T: number; mode: string; runs: number; median_ms: number } };
    expect(summary.runs.map((r) => r.threads)).toEqual([1, 2]);
    expect(out).toMatch(/\| web, 1 thread[^|]*\| web, 2 threads/);
    // the cold start: the first run and the next three, then the time the optimised code took
    for (const r of summary.runs) {
      expect(r.cold.first_run_ms).toBeGreaterThan(0);
      expect(r.cold.next_runs_ms).toHaveLength(3);
      expect(r.cold.settle_s).toBeGreaterThanOrEqual(3);
    }
    expect(out).toMatch(/Cold start \(ms\): 1 thread[^:]*: session [\d.]+, first run \(1 x 8\) [\d.]+/);
    expect(summary.results.map((r) => [r.B, r.T])).toEqual([[1, 60], [8, 60], [1, 120], [8, 120]]);
    expect(summary.results.every((r) => r.median_ms > 0)).toBe(true);
    expect(summary.sequence).toMatchObject({ T: 600, mode: 'schedule', runs: 1 });
    expect(summary.sequence.median_ms).toBeGreaterThan(0);
  }, 300_000);
});
