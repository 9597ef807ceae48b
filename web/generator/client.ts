/**
 * The page's handle on the generation engine. `MotionGenerator.load` starts the worker, downloads
 * and verifies the model (progress callback) and resolves once the session exists;
 * `generate` returns [count, T, channels] motions. Every failure, including a worker that dies,
 * rejects with a GenerationError.
 */
import { GenerationError, type GenerationErrorJSON } from './errors';
import type { Manifest } from './manifest';
import { localFilesOf } from './modelUrl';
import type { MotionStep } from '../motion/run';
import type { DecoderInputs, FromWorker, LoadTimings, RuntimeInfo, ToWorker } from './protocol';
import { validateRequest, type GenerateRequest, type SampleInfo } from './request';
import { validateSequenceRequest } from './schedule';
import type { Progress } from './download';

export interface GeneratedMotions {
  /** [count, T, channels] */
  readonly dims: readonly [number, number, number];
  readonly data: Float32Array;
  readonly samples: readonly SampleInfo[];
  readonly request: GenerateRequest;
  /** ms spent in the worker (planning + decoder run) */
  readonly decodeMs: number;
  /** of which: latents and FiLM parameters (planBatch) */
  readonly planMs: number;
  /** of which: the decoder's session run */
  readonly runMs: number;
  /** the motion steps that acted on it after decoding (web/motion/run), in order; absent: none (the decoder's own) */
  readonly steps?: readonly MotionStep[];
}

export interface LoadOptions {
  readonly manifest: Manifest;
  /** URL of the folder holding manifest.json (model files are relative to it). */
  readonly baseUrl: string;
  readonly onProgress?: (p: Progress) => void;
  /** threads to ask for where the page is isolated (the browser tests); absent: the runtime's default */
  readonly threads?: number | null;
}

type Result = Extract<FromWorker, { type: 'result' }>;

interface Pending {
  readonly resolve: (m: Result) => void;
  readonly reject: (e: GenerationError) => void;
}

const newWorker = (): Worker => new Worker(new URL('./worker.ts', import.meta.url), { type: 'module', name: 'umcvae-generator' });

/** A worker started by prestart(): the error it met and its latest progress per file before load() took it over. */
interface Early {
  readonly worker: Worker;
  error: string | null;
  readonly progress: Map<string, Progress>;
}
let early: Early | null = null;

export class MotionGenerator {
  readonly manifest: Manifest;
  readonly timings: LoadTimings;
  /** the backend and the threads the decoder runs on */
  readonly runtime: RuntimeInfo;
  private readonly worker: Worker;
  private readonly pending = new Map<number, Pending>();
  private nextId = 1;
  private dead: GenerationError | null = null;

  private constructor(worker: Worker, manifest: Manifest, timings: LoadTimings, runtime: RuntimeInfo) {
    this.worker = worker;
    this.manifest = manifest;
    this.timings = timings;
    this.runtime = runtime;
    worker.onmessage = (ev: MessageEvent<FromWorker>) => this.onMessage(ev.data);
    worker.onerror = (ev: ErrorEvent) => {
      ev.preventDefault();
      this.fail(new GenerationError('worker-crashed', `the generator stopped: ${ev.message || 'unknown error'}`));
    };
    worker.onmessageerror = () => this.fail(new GenerationError('worker-crashed', 'the generator sent an unreadable message'));
  }

  /**
   * Starts the worker before the manifest is in, so that it downloads the runtime's wasm meanwhile;
   * the next load() takes it over (a failure to start is reported there).
   */
  static prestart(): void {
    if (early) return;
    try {
      const started: Early = { worker: newWorker(), error: null, progress: new Map() };
      started.worker.onmessage = (ev: MessageEvent<FromWorker>) => {
        if (ev.data.type === 'progress') started.progress.set(ev.data.file, ev.data);
      };
      started.worker.onerror = (ev: ErrorEvent) => {
        ev.preventDefault();
        started.error = ev.message || 'script error';
      };
      early = started;
    } catch {
      // load() tries again and reports it
    }
  }

  static load(options: LoadOptions): Promise<MotionGenerator> {
    return new Promise((resolve, reject) => {
      const pre = early;
      early = null;
      let worker: Worker;
      try {
        worker = pre?.worker ?? newWorker();
      } catch (err) {
        reject(GenerationError.wrap(err, 'worker-crashed', 'could not start the generator worker'));
        return;
      }
      if (pre?.error) {
        worker.terminate();
        reject(new GenerationError('worker-crashed', `the generator worker failed to start: ${pre.error}`));
        return;
      }
      worker.onmessage = (ev: MessageEvent<FromWorker>) => {
        const msg = ev.data;
        if (msg.type === 'progress') options.onProgress?.(msg);
        else if (msg.type === 'ready') resolve(new MotionGenerator(worker, options.manifest, msg.timings, msg.runtime));
        else if (msg.type === 'error' && msg.id === null) {
          worker.terminate();
          reject(GenerationError.fromJSON(msg.error));
        }
      };
      worker.onerror = (ev: ErrorEvent) => {
        ev.preventDefault();
        worker.terminate();
        reject(new GenerationError('worker-crashed', `the generator worker failed to start: ${ev.message || 'script error'}`));
      };
      for (const p of pre?.progress.values() ?? []) options.onProgress?.(p);
      const init: ToWorker = { type: 'init', manifest: options.manifest, baseUrl: options.baseUrl, threads: options.threads ?? null, localFiles: localFilesOf(options.baseUrl) };
      worker.postMessage(init);
    });
  }

  /** Generates `request.count` motions in one batched decoder call. */
  generate(request: GenerateRequest): Promise<GeneratedMotions> {
    if (this.dead) return Promise.reject(this.dead);
    try {
      // fail fast, with the same errors the worker gives
      if (request.sequence) validateSequenceRequest(this.manifest, request);
      else validateRequest(this.manifest, request);
    } catch (err) {
      return Promise.reject(GenerationError.wrap(err, 'bad-request', 'bad request'));
    }
    return this.post((id) => ({ type: 'generate', id, request })).then((msg) => ({
      dims: msg.dims, data: msg.data, samples: msg.samples, request, decodeMs: msg.planMs + msg.runMs, planMs: msg.planMs, runMs: msg.runMs,
    }));
  }

  /** One decoder run of given z, gamma and beta (the browser tests' parity check): [B, T, channels]. */
  decode(inputs: DecoderInputs): Promise<{ dims: readonly [number, number, number]; data: Float32Array; runMs: number }> {
    if (this.dead) return Promise.reject(this.dead);
    return this.post((id) => ({ type: 'decode', id, inputs })).then((msg) => ({ dims: msg.dims, data: msg.data, runMs: msg.runMs }));
  }

  private post(message: (id: number) => ToWorker): Promise<Result> {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage(message(id));
    });
  }

  terminate(): void {
    this.worker.terminate();
    this.fail(new GenerationError('worker-crashed', 'the generator was shut down'));
  }

  private onMessage(msg: FromWorker): void {
    if (msg.type === 'result') {
      const p = this.pending.get(msg.id);
      this.pending.delete(msg.id);
      p?.resolve(msg);
    } else if (msg.type === 'error') {
      if (msg.id === null) {
        this.fail(GenerationError.fromJSON(msg.error));
        return;
      }
      const p = this.pending.get(msg.id);
      this.pending.delete(msg.id);
      p?.reject(GenerationError.fromJSON(msg.error as GenerationErrorJSON));
    }
  }

  private fail(err: GenerationError): void {
    this.dead ??= err;
    for (const p of this.pending.values()) p.reject(err);
    this.pending.clear();
  }
}
