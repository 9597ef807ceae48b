#!/usr/bin/env node
// `npm run bench`: the decoder under onnxruntime-web (Node, wasm) at 1, 2 and the default thread
// counts side by side (scripts/bench.mjs once per count: the runtime fixes its threads per
// process), with torch eager and native onnxruntime on one thread from the same run
// (`python -m umcvae.bench --no-web`, where the project's .venv has it) and issue 36's targets.
// Usage: npm run bench [-- path/to/decoder.onnx] [--reps N] [--threads 1,2,4] [--no-python]
// Prints a Markdown table on stdout, then ONE JSON line:
//   {"bench":"decoder-threads","cores":..,"runs":[<bench.mjs's JSON at each count>],"reference":[{B,T,torch_ms,ort_ms}]|null,
//    "results":<the 1-thread run's results>,"sequence":<its sequence>}
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { availableParallelism } from 'node:os';

const args = process.argv.slice(2);
const value = (flag) => (args.includes(flag) ? args[args.indexOf(flag) + 1] : undefined);
const reps = value('--reps') ?? '30';
const model = args.find((a, i) => !a.startsWith('--') && !['--reps', '--threads'].includes(args[i - 1])) ?? 'public/models/decoder.onnx';
const cores = availableParallelism();
// the runtime's default (web/generator/threads.ts defaultThreads) and the page's (pageThreads)
const runtimeDefault = Math.min(4, Math.ceil(cores / 2));
const pageDefault = Math.min(cores, Math.max(2, runtimeDefault));
const counts = value('--threads')?.split(',').map(Number) ?? [...new Set([1, 2, runtimeDefault, pageDefault])].sort((a, b) => a - b);

const lastJson = (out) => JSON.parse(out.trim().split('\n').filter((l) => l.startsWith('{')).pop());
const runs = counts.map((n) => {
  console.error(`--- ${n} thread${n === 1 ? '' : 's'}`);
  return lastJson(execFileSync(process.execPath, ['scripts/bench.mjs', model, '--reps', reps, '--threads', String(n)], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] }));
});

let reference = null;
const python = '.venv/bin/python';
if (!args.includes('--no-python') && existsSync(python)) {
  try {
    console.error('--- torch eager and native onnxruntime, one thread');
    const env = { ...process.env, PYTHONPATH: ['export', process.env.PYTHONPATH].filter(Boolean).join(':') };
    reference = lastJson(execFileSync(python, ['-m', 'umcvae.bench', '--no-web', '--decoder', model, '--repeats', reps], { encoding: 'utf8', env, stdio: ['ignore', 'pipe', 'inherit'] })).results;
  } catch (err) {
    console.error(`bench: the torch / onnxruntime reference was skipped: ${err.message.split('\n')[0]}`);
  }
}

const f = (x) => (x === undefined || x === null ? 'n/a' : x.toFixed(1));
const x = (a, b) => (a && b ? `${(a / b).toFixed(2)}x` : 'n/a');
const label = (n) => `${n} thread${n === 1 ? '' : 's'}${n === runtimeDefault ? ' (runtime default)' : ''}${n === pageDefault && n !== runtimeDefault ? ' (page default)' : ''}`;
console.log(`Decoder latency, median ms (${cores} cores available; ratios: web / torch eager, web / web on 1 thread)\n`);
console.log(`| B | T | torch eager | onnxruntime | ${counts.map((n) => `web, ${label(n)}`).join(' | ')} |`);
console.log(`|${' --- |'.repeat(4 + counts.length)}`);
const one = runs[counts.indexOf(1)];
const cases = runs[0].results.map((r) => [r.B, r.T]);
for (const [B, T] of [...cases, [1, 600]]) {
  const at = (run) => (T === 600 ? run.sequence : run.results.find((r) => r.B === B && r.T === T))?.median_ms;
  const ref = reference?.find((r) => r.B === B && r.T === T);
  const cells = runs.map((run) => `${f(at(run))} (${x(at(run), ref?.torch_ms)}, ${x(at(run), one && at(one))})`);
  console.log(`| ${B} | ${T}${T === 600 ? ' (sequence, one run)' : ''} | ${f(ref?.torch_ms)} | ${f(ref?.ort_ms)} | ${cells.join(' | ')} |`);
}
// issue 36's targets: 8 x 60 at two threads <= 1.0x torch eager (one thread); every case at two threads <= 0.6x its one-thread time
const two = runs[counts.indexOf(2)];
if (one && two) {
  const ratios = cases.map(([B, T]) => two.results.find((r) => r.B === B && r.T === T).median_ms / one.results.find((r) => r.B === B && r.T === T).median_ms);
  console.log(`\nTwo threads / one: ${ratios.map((r) => r.toFixed(2)).join(', ')} (target <= 0.6 each: ${ratios.every((r) => r <= 0.6) ? 'met' : 'not met'})`);
  const ref = reference?.find((r) => r.B === 8 && r.T === 60);
  const w = two.results.find((r) => r.B === 8 && r.T === 60)?.median_ms;
  if (ref && w) console.log(`8 x 60 at two threads / torch eager: ${(w / ref.torch_ms).toFixed(2)}x (target <= 1.0: ${w <= ref.torch_ms ? 'met' : 'not met'})`);
}
// the cold start before those medians: the session, the page's 8-frame warm-up run, three 1 x 60 runs, and how long the runtime's optimised code took to arrive
console.log(`\nCold start (ms): ${runs.map((r) => `${label(r.threads)}: session ${f(r.cold?.session_ms)}, first run (1 x 8) ${f(r.cold?.first_run_ms)}, then 1 x 60 ${(r.cold?.next_runs_ms ?? []).map(f).join(', ')}, settled after ${f(r.cold?.settle_s)} s`).join('; ')}`);
console.log(JSON.stringify({ bench: 'decoder-threads', cores, runs, reference, results: (one ?? runs[0]).results, sequence: (one ?? runs[0]).sequence }));
