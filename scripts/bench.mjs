#!/usr/bin/env node
// Decoder latency under onnxruntime-web in Node (wasm, 1 thread) for T = 60, 120 and B = 1, 8.
// Usage: npm run bench [-- path/to/decoder.onnx] [--reps N]
// Prints human-readable lines on stderr and ONE JSON line on stdout, which the Python bench
// (python -m umcvae.bench) merges into its table:
//   {"bench":"decoder","runtime":"onnxruntime-web","backend":"wasm","threads":1,"node":"v20...",
//    "ort_version":"1.30.0","model":"public/models/decoder.onnx","model_sha256":"...",
//    "session_ms":..,"results":[{"B":1,"T":60,"median_ms":..,"min_ms":..,"p90_ms":..,"reps":..},...]}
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

function feeds(B, T) {
  const z = new Float32Array(B * latent);
  for (let i = 0; i < z.length; i++) z[i] = Math.sin(i * 12.9898) * 0.8; // fixed, non-trivial input
  return {
    z: new ort.Tensor('float32', z, [B, latent]),
    gamma: new ort.Tensor('float32', new Float32Array(B * latent).fill(1), [B, latent]),
    beta: new ort.Tensor('float32', new Float32Array(B * latent), [B, latent]),
    length: new ort.Tensor('int64', BigInt64Array.from([BigInt(T)]), [1]),
  };
}

const results = [];
for (const T of [60, 120]) {
  for (const B of [1, 8]) {
    const f = feeds(B, T);
    for (let i = 0; i < 3; i++) await session.run(f); // warm-up
    const times = [];
    for (let i = 0; i < reps; i++) {
      const s = performance.now();
      await session.run(f);
      times.push(performance.now() - s);
    }
    times.sort((a, b) => a - b);
    const q = (p) => times[Math.min(times.length - 1, Math.floor(p * times.length))];
    const r = { B, T, median_ms: +q(0.5).toFixed(3), min_ms: +times[0].toFixed(3), p90_ms: +q(0.9).toFixed(3), reps };
    results.push(r);
    console.error(`onnxruntime-web wasm 1 thread  B=${B} T=${T}: median ${r.median_ms} ms (min ${r.min_ms}, p90 ${r.p90_ms})`);
  }
}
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
  }),
);
