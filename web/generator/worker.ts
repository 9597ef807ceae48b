/**
 * The engine's module Web Worker: owns the one InferenceSession (onnxruntime-web, wasm, on the
 * threads the page's isolation allows: threads.ts) and the FiLM bank; answers generate requests
 * with batched decoder runs. The runtime's wasm downloads from the worker's start; the session is
 * created while the bank still downloads. Every failure is posted back as an 'error' message (with
 * the request id, or null for loading).
 */
import * as ort from 'onnxruntime-web/wasm';
import wasmUrl from 'onnxruntime-web/ort-wasm-simd-threaded.wasm?url';
import mjsUrl from 'onnxruntime-web/ort-wasm-simd-threaded.mjs?url';
import { FilmBank } from './bank';
import { Decoder } from './decoder';
import { downloadFile } from './download';
import { answerWithCompiled, downloadRuntimeWasm } from './runtimeWasm';
import { GenerationError } from './errors';
import type { Manifest } from './manifest';
import { modelFileUrl, registerLocalFiles } from './modelUrl';
import type { DecoderInputs, FromWorker, ToWorker } from './protocol';
import { planBatch } from './request';
import { decodeSequence } from './sequenceDecode';
import { threadsFor } from './threads';
import { measure } from '../perf/stages';

const scope = self as unknown as DedicatedWorkerGlobalScope;

let manifest: Manifest | null = null;
let bank: FilmBank | null = null;
let decoder: Decoder | null = null;
let loading: Promise<void> | null = null;
// Requests are decoded one after another (one session; its threads share each run).
let queue: Promise<void> = Promise.resolve();
const WARM_UP_FRAMES = 8;

function post(msg: FromWorker, transfer: Transferable[] = []): void {
  scope.postMessage(msg, transfer);
}

const progress = (p: { file: string; loaded: number; total: number }) => post({ type: 'progress', ...p });
const wasmAbsolute = new URL(wasmUrl, import.meta.url).href;
// The runtime's wasm does not depend on the model: its download (and its compile, as it streams in:
// runtimeWasm.ts) starts with the worker (which the page starts before its manifest is in: client.ts
// prestart), not with the init message.
const wasmDownload = downloadRuntimeWasm(wasmAbsolute, __ORT_WASM__.file, { ...__ORT_WASM__, source: "this build's" }, progress);
wasmDownload.catch(() => {}); // reported by load(), which awaits it

async function load(m: Manifest, baseUrl: string, threads: number | null | undefined): Promise<void> {
  if (typeof WebAssembly !== 'object') throw new GenerationError('wasm-unsupported', 'this browser cannot run WebAssembly');
  const started = performance.now();
  const url = (file: string) => modelFileUrl(file, baseUrl); // only plain names inside the models folder
  const isolated = self.crossOriginIsolated === true;
  let sessionStart = 0;
  let created = 0;
  // the session is created as soon as the graph and the runtime are in, while the bank still loads
  const session = Promise.all([
    downloadFile(url(m.decoder.file), m.decoder.file, m.files[m.decoder.file] ?? null, progress),
    wasmDownload,
  ]).then(async ([modelBytes, wasm]) => {
    sessionStart = performance.now();
    ort.env.wasm.numThreads = threadsFor(isolated, navigator.hardwareConcurrency, threads);
    ort.env.wasm.wasmPaths = { wasm: wasmAbsolute, mjs: new URL(mjsUrl, import.meta.url).href };
    // the whole buffer, which the runtime wraps without a copy, so that its instantiate is answered
    // with the module compiled during the download
    const whole = wasm.bytes.byteOffset === 0 && wasm.bytes.byteLength === wasm.bytes.buffer.byteLength;
    ort.env.wasm.wasmBinary = whole ? wasm.bytes.buffer : wasm.bytes;
    const undo = answerWithCompiled(wasm);
    try {
      const made = await Decoder.create(ort, modelBytes, m);
      created = performance.now();
      return made;
    } finally {
      undo();
    }
  });
  let downloaded = 0;
  const bankBytes = downloadFile(url(m.film_bank.file), m.film_bank.file, m.files[m.film_bank.file] ?? null, progress).then((b) => {
    downloaded = performance.now();
    return b;
  });
  const [d, b] = await Promise.all([session, bankBytes]);
  bank = FilmBank.fromBytes(b, m);
  decoder = d;
  manifest = m;
  // what the runtime started with (it falls back to 1 where threads cannot start)
  const runtime = { backend: 'wasm', threads: ort.env.wasm.numThreads ?? 1, isolated } as const;
  const timings = { downloadMs: Math.max(downloaded, sessionStart) - started, sessionMs: created - sessionStart };
  post({ type: 'ready', timings, runtime });
  // The session's first run is several times slower than the next ones (in Node, 1 x 60 frames:
  // 707 ms, then 150-210 on a busy core): one tiny run now, while the page builds its stage,
  // keeps that out of the first motion the visitor waits for (docs/results.md, "Start-up").
  queue = queue.then(() => warmUp(d, m.decoder.latent_dim));
}

async function warmUp(d: Decoder, latent: number): Promise<void> {
  const zeros = new Float32Array(latent);
  await d.run({ batch: 1, length: WARM_UP_FRAMES, z: zeros, gamma: new Float32Array(latent).fill(1), beta: zeros, samples: [] }).catch(() => undefined);
}

/** One decoder run of given inputs, answered like a generate request with no samples. */
async function decodeInputs(id: number, inputs: DecoderInputs): Promise<void> {
  try {
    await loading;
    if (!decoder) throw new GenerationError('not-loaded', 'the model is not loaded');
    const t0 = performance.now();
    const motion = await decoder.run({ ...inputs, samples: [] });
    post({ type: 'result', id, dims: motion.dims, data: motion.data, samples: [], planMs: 0, runMs: performance.now() - t0 }, [motion.data.buffer]);
  } catch (err) {
    post({ type: 'error', id, error: errorJSON(err, 'inference-failed') });
  }
}

function errorJSON(err: unknown, fallback: 'inference-failed' | 'worker-crashed') {
  return GenerationError.wrap(err, fallback, 'unexpected failure in the generator').toJSON();
}

scope.onmessage = (ev: MessageEvent<ToWorker>) => {
  const msg = ev.data;
  if (msg.type === 'init') {
    loading ??= Promise.resolve()
      .then(() => {
        if (msg.localFiles) registerLocalFiles(msg.baseUrl, msg.localFiles);
        return load(msg.manifest, msg.baseUrl, msg.threads);
      })
      .catch((err: unknown) => {
        post({ type: 'error', id: null, error: errorJSON(err, 'worker-crashed') });
      });
    return;
  }
  if (msg.type === 'decode') {
    queue = queue.then(() => decodeInputs(msg.id, msg.inputs));
    return;
  }
  if (msg.type === 'generate') {
    queue = queue.then(async () => {
      try {
        await loading;
        if (!manifest || !bank || !decoder) throw new GenerationError('not-loaded', 'the model is not loaded');
        const t0 = performance.now();
        if (msg.request.sequence) {
          const r = await decodeSequence(decoder, manifest, bank, msg.request);
          const t2 = performance.now();
          measure('worker-plan', t0, t0 + r.planMs);
          measure('decode', t0 + r.planMs, t2);
          post({ type: 'result', id: msg.id, dims: r.motion.dims, data: r.motion.data, samples: r.samples, planMs: r.planMs, runMs: t2 - t0 - r.planMs }, [r.motion.data.buffer]);
          return;
        }
        const batch = planBatch(manifest, bank, msg.request);
        const t1 = performance.now();
        const motion = await decoder.run(batch);
        const t2 = performance.now();
        measure('worker-plan', t0, t1);
        measure('decode', t1, t2);
        // transferred, not copied: the page owns the buffer from here on
        post({ type: 'result', id: msg.id, dims: motion.dims, data: motion.data, samples: batch.samples, planMs: t1 - t0, runMs: t2 - t1 }, [motion.data.buffer]);
      } catch (err) {
        post({ type: 'error', id: msg.id, error: errorJSON(err, 'inference-failed') });
      }
    });
  }
};
