#!/usr/bin/env node
// Decoder latency under onnxruntime-web in Node (wasm, 1 thread) for T = 60, 120 and B = 1, 8,
// and of a 30-second action sequence (B = 1, 600 frames, three segments): one pass with per-frame
// gamma/beta schedules when the decoder takes them, else its three 200-frame segments one by one.
// Usage: npm run bench [-- path/to/decoder.onnx] [--reps N]
// Prints human-readable lines on stderr and ONE JSON line on stdout, which the Python bench
// (python -m umcvae.bench) merges into its table:
//   {"bench":"decoder","runtime":"onnxruntime-web","backend":"wasm","threads":1,"node":"v20...",
//    "ort_version":"1.30.0","model":"public/models/decoder.onnx","model_sha256":"...",
//    "session_ms":..,"results":[{"B":1,"T":60,"median_ms":..,"min_ms":..,"p90_ms":..,"reps":..},...],
//    "sequence":{"B":1,"T":600,"segments":3,"mode":"schedule"|"segments","median_ms":..,...,"goal_ms":200}}
import { createHash } from 'node:crypto';
import { readFileSync, existsSync } from 'node:fs';
import * as ort from 'onnxruntime-web';

const args = process.argv.slice(2);
const repsAt = args.indexOf('--reps');
const reps = repsAt >= 0 ? Number(args[repsAt + 1]) : 30;
const modelPath = args.find((a, i) => !a.startsWith('--') && args[i - 1] !== '--reps') ?? 'public/models/decoder.onnx';
if (!existsSync(modelPath)) {
  console.error(`bench: ${modelPath} does not exist (run the export first: python -m umcvae.export)`);
  process.exit(2);
}

ort.env.wasm.numThreads = 1;
const bytes = new Uint8Array(readFileSync(modelPath));
const t0 = performance.now();
const session = await ort.InferenceSession.create(bytes, { executionProviders: ['wasm'], graphOptimizationLevel: 'all' });
const sessionMs = performance.now() - t0;

// Latent width from the graph itself (z is declared [B, latent_dim]).
const zMeta = session.inputMetadata.find((m) => m.name === 'z');
const latent = zMeta && zMeta.isTensor ? Number(zMeta.shape[1]) : NaN;
if (!Number.isInteger(latent)) {
  console.error('bench: the graph does not declare the width of its z input');
  process.exit(2);
}

// A decoder exported with per-frame schedules declares gamma [B, T, latent_dim].
const gMeta = session.inputMetadata.find((m) => m.name === 'gamma');
const schedules = !!gMeta && gMeta.isTensor && gMeta.shape.length === 3;
// A decoder exported with a clock takes each frame's (t, t_next, w) [T, 3] instead of length [1]: a clip's (t, t, 0).
const clocked = session.inputNames.includes('clock');

/** FiLM rows: one per sample ([B, D]) or, for a schedule, one per frame ([B, T, D]) from `row(t)`. */
function feeds(B, T, row = () => 1) {
  const z = new Float32Array(B * latent);
  for (let i = 0; i < z.length; i++) z[i] = Math.sin(i * 12.9898) * 0.8; // fixed, non-trivial input
  const rows = schedules ? T : 1;
  const gamma = new Float32Array(B * rows * latent);
  for (let b = 0; b < B; b++) for (let t = 0; t < rows; t++) gamma.fill(row(t), (b * rows + t) * latent, (b * rows + t + 1) * latent);
  const shape = schedules ? [B, T, latent] : [B, latent];
  return {
    z: new ort.Tensor('float32', z, [B, latent]),
    gamma: new ort.Tensor('float32', gamma, shape),
    beta: new ort.Tensor('float32', new Float32Array(B * rows * latent), shape),
    ...(clocked
      ? { clock: new ort.Tensor('float32', Float32Array.from({ length: 3 * T }, (_, i) => (i % 3 === 2 ? 0 : Math.floor(i / 3))), [T, 3]) }
      : { length: new ort.Tensor('int64', BigInt64Array.from([BigInt(T)]), [1]) }),
  };
}

/** Median, min and p90 of `reps` timed calls of `fn` after 3 warm-up calls. */
async function time(fn) {
  for (let i = 0; i < 3; i++) await fn(); // warm-up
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

const results = [];
for (const T of [60, 120]) {
  for (const B of [1, 8]) {
    const f = feeds(B, T);
    const r = { B, T, ...(await time(() => session.run(f))) };
    results.push(r);
    console.error(`onnxruntime-web wasm 1 thread  B=${B} T=${T}: median ${r.median_ms} ms (min ${r.min_ms}, p90 ${r.p90_ms})`);
  }
}

// 30 s at 20 fps: three 200-frame segments with 12-frame transitions (the row changes per segment).
const SEQ_T = 600;
const SEG = 200;
const segmentRow = (t) => 1 + 0.1 * Math.min(2, Math.floor((t + 6) / SEG));
let runSequence;
if (schedules) {
  const f = feeds(1, SEQ_T, segmentRow);
  runSequence = () => session.run(f);
} else {
  const parts = [0, 1, 2].map((k) => feeds(1, SEG, () => segmentRow(k * SEG)));
  runSequence = async () => {
    for (const f of parts) await session.run(f);
  };
}
const sequence = { B: 1, T: SEQ_T, segments: 3, mode: schedules ? 'schedule' : 'segments', ...(await time(runSequence)), goal_ms: 200 };
console.error(`onnxruntime-web wasm 1 thread  sequence B=1 T=${SEQ_T} (${sequence.mode}): median ${sequence.median_ms} ms (min ${sequence.min_ms}, p90 ${sequence.p90_ms}; goal <= 200 ms)`);
const ortVersion = JSON.parse(readFileSync(new URL('../node_modules/onnxruntime-web/package.json', import.meta.url), 'utf8')).version;
console.log(
  JSON.stringify({
    bench: 'decoder',
    runtime: 'onnxruntime-web',
    backend: 'wasm',
    threads: 1,
    node: process.version,
    ort_version: ortVersion,
    model: modelPath,
    model_sha256: createHash('sha256').update(bytes).digest('hex'),
    session_ms: +sessionMs.toFixed(1),
    results,
    sequence,
  }),
);
