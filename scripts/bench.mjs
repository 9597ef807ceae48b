#!/usr/bin/env node
// Decoder latency under onnxruntime-web in Node (wasm, 1 thread) for T = 60, 120 and B = 1, 8,
// and of a 30-second action sequence (B = 1, 600 frames, three segments): as the page decodes it,
// with the state refresh when the graph takes a GRU state (each 12-frame transition's frames one run
// at a time, the frames between in one run each: web/generator/stateRefresh.ts), else one pass with
// per-frame gamma/beta schedules, else its three 200-frame segments one by one; with a state, the one
// pass is timed as well ("one_pass_median_ms").
// Usage: npm run bench [-- path/to/decoder.onnx] [--reps N]
// Prints human-readable lines on stderr and ONE JSON line on stdout, which the Python bench
// (python -m umcvae.bench) merges into its table:
//   {"bench":"decoder","runtime":"onnxruntime-web","backend":"wasm","threads":1,"node":"v20...",
//    "ort_version":"1.30.0","model":"public/models/decoder.onnx","model_sha256":"...",
//    "session_ms":..,"results":[{"B":1,"T":60,"median_ms":..,"min_ms":..,"p90_ms":..,"reps":..},...],
//    "sequence":{"B":1,"T":600,"segments":3,"mode":"refresh"|"schedule"|"segments","runs":..,"median_ms":..,...,"goal_ms":200}}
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
// A decoder exported with the state refresh takes the GRUs' state [L, B, H], state_z [B, D] and pull [1].
const sMeta = session.inputMetadata.find((m) => m.name === 'state');
const stateShape = sMeta && sMeta.isTensor ? [Number(sMeta.shape[0]), Number(sMeta.shape[2])] : null;

/** FiLM rows: one per sample ([B, D]) or, for a schedule, one per frame ([B, T, D]) from `row(t)`. */
function feeds(B, T, row = () => 1) {
  const z = new Float32Array(B * latent);
  for (let i = 0; i < z.length; i++) z[i] = Math.sin(i * 12.9898) * 0.8; // fixed, non-trivial input
  const rows = schedules ? T : 1;
  const gamma = new Float32Array(B * rows * latent);
  for (let b = 0; b < B; b++) for (let t = 0; t < rows; t++) gamma.fill(row(t), (b * rows + t) * latent, (b * rows + t + 1) * latent);
  const shape = schedules ? [B, T, latent] : [B, latent];
  const state = stateShape
    ? {
        state: new ort.Tensor('float32', new Float32Array(stateShape[0] * B * stateShape[1]), [stateShape[0], B, stateShape[1]]),
        state_z: new ort.Tensor('float32', z.slice(), [B, latent]),
        pull: new ort.Tensor('float32', Float32Array.from([1]), [1]),
      }
    : {};
  return {
    ...state,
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
let runs = 1;
let onePass = null;
if (schedules && stateShape) {
  const TR = 12;
  const whole = feeds(1, SEQ_T, segmentRow);
  const f = 1 - Math.pow(0.5, 1 / TR); // half the state refreshed over each transition (the manifest's fraction)
  const pieces = [];
  let at = 0;
  for (const seam of [SEG, 2 * SEG]) {
    pieces.push([at, seam - TR / 2, 1]);
    for (let t = seam - TR / 2; t < seam + TR / 2; t++) pieces.push([t, t + 1, f]);
    at = seam + TR / 2;
  }
  pieces.push([at, SEQ_T, 0]);
  pieces[0][2] = 1;
  const slice = (tensor, a, b) => new ort.Tensor('float32', tensor.data.slice(a * latent, b * latent), [1, b - a, latent]);
  const parts = pieces.map(([a, b, pull]) => ({
    ...feeds(1, b - a), gamma: slice(whole.gamma, a, b), beta: slice(whole.beta, a, b),
    clock: new ort.Tensor('float32', whole.clock.data.slice(3 * a, 3 * b), [b - a, 3]),
    pull: new ort.Tensor('float32', Float32Array.from([pull]), [1]),
  }));
  runs = parts.length;
  runSequence = async () => {
    let state = parts[0].state;
    for (const p of parts) state = (await session.run({ ...p, state })).state_out;
  };
  onePass = await time(() => session.run(whole));
} else if (schedules) {
  const f = feeds(1, SEQ_T, segmentRow);
  runSequence = () => session.run(f);
} else {
  const parts = [0, 1, 2].map((k) => feeds(1, SEG, () => segmentRow(k * SEG)));
  runs = parts.length;
  runSequence = async () => {
    for (const f of parts) await session.run(f);
  };
}
const mode = schedules ? (stateShape ? 'refresh' : 'schedule') : 'segments';
const sequence = { B: 1, T: SEQ_T, segments: 3, mode, runs, ...(await time(runSequence)), goal_ms: 200,
  ...(onePass ? { one_pass_median_ms: onePass.median_ms } : {}) };
console.error(`onnxruntime-web wasm 1 thread  sequence B=1 T=${SEQ_T} (${sequence.mode}, ${runs} runs): median ${sequence.median_ms} ms (min ${sequence.min_ms}, p90 ${sequence.p90_ms}; goal <= 200 ms)` +
  (onePass ? `; one pass ${onePass.median_ms} ms` : ''));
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
