/** Messages between the page (client.ts) and the engine worker (worker.ts). */
import type { GenerationErrorJSON } from './errors';
import type { Manifest } from './manifest';
import type { GenerateRequest, SampleInfo } from './request';

export type ToWorker =
  | { readonly type: 'init'; readonly manifest: Manifest; readonly baseUrl: string }
  | { readonly type: 'generate'; readonly id: number; readonly request: GenerateRequest };

export interface LoadTimings {
  /** ms to download and verify the decoder, bank and wasm */
  readonly downloadMs: number;
  /** ms to create the InferenceSession */
  readonly sessionMs: number;
}

export type FromWorker =
  | { readonly type: 'progress'; readonly file: string; readonly loaded: number; readonly total: number }
  | { readonly type: 'ready'; readonly timings: LoadTimings }
  | { readonly type: 'result'; readonly id: number; readonly dims: readonly [number, number, number]; readonly data: Float32Array; readonly samples: readonly SampleInfo[]; readonly planMs: number; readonly runMs: number }
  | { readonly type: 'error'; readonly id: number | null; readonly error: GenerationErrorJSON };
