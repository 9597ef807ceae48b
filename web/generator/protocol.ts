/** Messages between the page (client.ts) and the engine worker (worker.ts). */
import type { GenerationErrorJSON } from './errors';
import type { Manifest } from './manifest';
import type { DecoderBatch, GenerateRequest, SampleInfo } from './request';

/** One decoder run's inputs: z, gamma and beta of a batch (DecoderBatch without its sample labels). */
export type DecoderInputs = Omit<DecoderBatch, 'samples'>;

export type ToWorker =
  /** `threads`: the count to ask the runtime for where the page is isolated (tests); absent: its default */
  /** `localFiles`: a folder chosen on this computer, name -> blob: URL (web/io/localModel) */
  | { readonly type: 'init'; readonly manifest: Manifest; readonly baseUrl: string; readonly threads?: number | null; readonly localFiles?: Readonly<Record<string, string>> | null }
  | { readonly type: 'generate'; readonly id: number; readonly request: GenerateRequest }
  /** one decoder run of given inputs (the browser tests' parity check against the torch goldens) */
  | { readonly type: 'decode'; readonly id: number; readonly inputs: DecoderInputs };

export interface LoadTimings {
  /** ms to download and verify the decoder, bank and wasm */
  readonly downloadMs: number;
  /** ms to create the InferenceSession */
  readonly sessionMs: number;
}

/** What the decoder runs on: the backend and the threads the runtime actually started. */
export interface RuntimeInfo {
  readonly backend: 'wasm';
  readonly threads: number;
  /** self.crossOriginIsolated in the worker */
  readonly isolated: boolean;
}

export type FromWorker =
  | { readonly type: 'progress'; readonly file: string; readonly loaded: number; readonly total: number }
  | { readonly type: 'ready'; readonly timings: LoadTimings; readonly runtime: RuntimeInfo }
  | { readonly type: 'result'; readonly id: number; readonly dims: readonly [number, number, number]; readonly data: Float32Array; readonly samples: readonly SampleInfo[]; readonly planMs: number; readonly runMs: number }
  | { readonly type: 'error'; readonly id: number | null; readonly error: GenerationErrorJSON };
