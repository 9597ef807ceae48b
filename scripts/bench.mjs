#!/usr/bin/env node
// Decoder latency under onnxruntime-web in Node (wasm, 1 thread, or --threads N) for T = 60, 120
// and B = 1, 8, and of a 30-second action sequence (B = 1, 600 frames, three segments) as the page
// decodes it: ONE run of its per-frame gamma/beta schedule on one clock t = 0..T-1. The runtime's
// thread count is fixed per process: scripts/bench-threads.mjs (`npm run bench`) runs this once
// per count and sets them side by side.
// Usage: node scripts/bench.mjs [path/to/decoder.onnx] [--reps N] [--threads N]
// Prints human-readable lines on stderr and ONE JSON line on stdout, which the Python bench
// (python -m umcvae.bench) merges into its table:
//   {"bench":"decoder","runtime":"onnxruntime-web","backend":"wasm","threads":N,"node":"v20...",
//    "ort_version":"1.30.0","model":"public/models/decoder.onnx","model_sha256":"...",
//    "session_ms":..,"cold":{"session_ms":..,"first_run_ms":..,"next_runs_ms":[..],"settle_s":..},"results":[{"B":1,"T":60,"median_ms":..,"min_ms":..,"p90_ms":..,"reps":..},...],
//    "sequence":{"B":1,"T":600,"segments":3,"mode":"schedule","runs":1,"median_ms":..,...,"goal_ms":200}}
import { createHash } from 'node:crypto';
import { readFileSync, existsSync } from 'node:fs';
import * as ort from 'onnxruntime-web';

const args = process.argv.slice(2);
const repsAt = args.indexOf('--reps');
const reps = repsAt >= 0 ? Number(args[repsAt + 1]) : 30;
const threadsAt = args.indexOf('--threads');
const threads = threadsAt >= 0 ? Number(args[threadsAt + 1]) : 1;
const modelPath = args.find((a, i) => !a.startsWith('--') && args[i - 1] !== '--reps' && args[i - 1] !== '--threads') ?? 'public/models/decoder.onnx';
if (!Number.isInteger(threads) || threads < 1) {
  console.error(`bench: --threads must be a whole number >= 1, got ${args[threadsAt + 1]}`);
  process.exit(2);
}
if (!existsSync(modelPath)) {
  console.error(`bench: ${modelPath} does not exist (run the export first: python -m umcvae.export)`);
  process.exit(2);
}

ort.env.wasm.numThreads = threads;
const bytes = new Uint8Array(readFileSync(modelPath));
const t0 = performance.now();
const session = await ort.InferenceSession.create(bytes, { executionProviders: ['wasm'], graphOptimizationLevel: 'all' });
const sessionMs = performance.now() - t0;
if (ort.env.wasm.numThreads !== threads) {
  console.error(`bench: asked for ${threads} threads, the runtime started ${ort.env.wasm.numThreads}`);
  process.exit(2);
}
const label = `onnxruntime-web wasm ${threads} thread${threads === 1 ? ' ' : 's'}`;

// Latent width from the graph itself (z is declared [B, latent_dim]).
const zMeta = session.inputMetadata.find((m) => m.name === 'z');
const latent = zMeta && zMeta.isTensor ? Number(zMeta.shape[1]) : NaN;
if (!Number.isInteger(latent)) {
  console.error('bench: the graph does not declare the width of its z input');
  process.exit(2);
}

// The graph takes z [B, D] and the per-frame schedules gamma, beta [B, T, D], nothing else.
const expected = ['z', 'gamma', 'beta'];
if (session.inputNames.length !== expected.length || !expected.every((n) => session.inputNames.includes(n))) {
  console.error(`bench: ${modelPath} takes [${session.inputNames.join(', ')}], not [${expected.join(', ')}]: an older export, re-export it with python -m umcvae.export`);
  process.exit(2);
}

/** z [B, D] and per-frame FiLM schedules [B, T, D]: every frame of sample b the row `row(t)`. */
function feeds(B, T, row = () => 1) {
  const z = new Float32Array(B * latent);
  for (let i = 0; i < z.length; i++) z[i] = Math.sin(i * 12.9898) * 0.8; // fixed, non-trivial input
  const gamma = new Float32Array(B * T * latent);
  for (let b = 0; b < B; b++) for (let t = 0; t < T; t++) gamma.fill(row(t), (b * T + t) * latent, (b * T + t + 1) * latent);
  const shape = [B, T, latent];
  return {
    z: new ort.Tensor('float32', z, [B, latent]),
    gamma: new ort.Tensor('float32', gamma, shape),
    beta: new ort.Tensor('float32', new Float32Array(B * T * latent), shape),
  };
}

/**
 * Median, min and p90 of `reps` timed calls of `fn` after a warm-up of 3 calls and at least 1 s
 * (the runtime's wasm starts on V8's baseline code; the optimised code arrives in the background).
 */
async function time(fn) {
  const warm = performance.now();
  for (let i = 0; i < 3 || performance.now() - warm < 1000; i++) await fn();
  const times = [];
  for (let i = 0; i < reps; i++) {
    const s = performance.now();
    await fn();
    times.push(performance.now() - s);
  }
  times.sort((a, b) => a - b);
  const q = (p) => times[Math.min(times.length - 1, Math.floor(p * times.length))];
  return { median_ms: +q(0.5).toFixed(3), min_ms: +times[0].toFixed(3), p90_ms: +q(0.9).toFixed(3), reps };
}

// The cold start as the page meets it: the worker's 8-frame warm-up run, then three 1 x 60 runs,
// before any other call (V8 runs the runtime's wasm on its baseline code first and compiles the
// optimised code in the background, on the same cores: `node --liftoff-only` or `--no-liftoff`
// runs this bench with one tier only).
const cold = { session_ms: +sessionMs.toFixed(1), first_run_ms: 0, next_runs_ms: [] };
{
  let s = performance.now();
  await session.run(feeds(1, 8));
  cold.first_run_ms = +(performance.now() - s).toFixed(1);
  const f = feeds(1, 60);
  for (let i = 0; i < 3; i++) {
    s = performance.now();
    await session.run(f);
    cold.next_runs_ms.push(+(performance.now() - s).toFixed(1));
  }
}
console.error(`${label} cold: session ${cold.session_ms} ms, first run (1 x 8) ${cold.first_run_ms} ms, then 1 x 60 ${cold.next_runs_ms.join(', ')} ms`);

// Settle: the optimised code takes seconds of background compiling (6-7 s on one busy core), and a
// case timed before it is done measures the baseline code. Every case in turn until the 1 x 60 run's
// median over the last five rounds is within 5% of the five before (at least 3 s, at most 30 s).
const settleCases = [[1, 60], [8, 60], [1, 120], [8, 120]].map(([B, T]) => feeds(B, T));
const settleStart = performance.now();
const firstCase = [];
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
for (;;) {
  for (const [i, f] of settleCases.entries()) {
    const s = performance.now();
    await session.run(f);
    if (i === 0) firstCase.push(performance.now() - s);
  }
  const elapsed = performance.now() - settleStart;
  const n = firstCase.length;
  const steady = n >= 10 && Math.abs(median(firstCase.slice(n - 5)) / median(firstCase.slice(n - 10, n - 5)) - 1) <= 0.05;
  if (elapsed > 30000 || (elapsed > 3000 && steady)) break;
}
cold.settle_s = +((performance.now() - settleStart) / 1000).toFixed(1);
console.error(`${label} settled after ${cold.settle_s} s`);

const results = [];
for (const T of [60, 120]) {
  for (const B of [1, 8]) {
    const f = feeds(B, T);
    const r = { B, T, ...(await time(() => session.run(f))) };
    results.push(r);
    console.error(`${label} B=${B} T=${T}: median ${r.median_ms} ms (min ${r.min_ms}, p90 ${r.p90_ms})`);
  }
}

// 30 s at 20 fps: three 200-frame segments with 12-frame transitions (the row changes per segment).
const SEQ_T = 600;
const SEG = 200;
const segmentRow = (t) => 1 + 0.1 * Math.min(2, Math.floor((t + 6) / SEG));
const seqFeeds = feeds(1, SEQ_T, segmentRow);
const sequence = { B: 1, T: SEQ_T, segments: 3, mode: 'schedule', runs: 1, ...(await time(() => session.run(seqFeeds))), goal_ms: 200 };
console.error(`${label} sequence B=1 T=${SEQ_T} (one run): median ${sequence.median_ms} ms (min ${sequence.min_ms}, p90 ${sequence.p90_ms}; goal <= 200 ms)`);
const ortVersion = JSON.parse(readFileSync(new URL('../node_modules/onnxruntime-web/package.json', import.meta.url), 'utf8')).version;
console.log(
  JSON.stringify({
    bench: 'decoder',
    runtime: 'onnxruntime-web',
    backend: 'wasm',
    threads,
    node: process.version,
    ort_version: ortVersion,
    model: modelPath,
    model_sha256: createHash('sha256').update(bytes).digest('hex'),
    session_ms: +sessionMs.toFixed(1),
    cold,
    results,
    sequence,
  }),
);
