/**
 * The recogniser's Web Worker: one onnxruntime-web session of public/models/recognizer/recognizer.onnx
 * (wasm, 1 thread), apart from the generator's, so the decoder's worker is untouched and the
 * recogniser loads only when its verdict is asked for. poses [B, T, 147] in, probs and features out.
 */
import * as ort from 'onnxruntime-web/wasm';
import wasmUrl from 'onnxruntime-web/ort-wasm-simd-threaded.wasm?url';
import mjsUrl from 'onnxruntime-web/ort-wasm-simd-threaded.mjs?url';

export type ToVerdictWorker =
  | { readonly type: 'init'; readonly model: Uint8Array }
  | { readonly type: 'run'; readonly id: number; readonly dims: readonly [number, number, number]; readonly data: Float32Array };
export type FromVerdictWorker =
  | { readonly type: 'ready' }
  | { readonly type: 'result'; readonly id: number; readonly probs: Float32Array; readonly features: Float32Array }
  | { readonly type: 'error'; readonly id: number | null; readonly message: string };

const scope = self as unknown as DedicatedWorkerGlobalScope;
let session: Promise<ort.InferenceSession> | null = null;
const post = (m: FromVerdictWorker) => scope.postMessage(m);
const why = (err: unknown) => (err instanceof Error ? err.message : String(err));

scope.onmessage = async (ev: MessageEvent<ToVerdictWorker>) => {
  const msg = ev.data;
  if (msg.type === 'init') {
    ort.env.wasm.numThreads = 1;
    ort.env.wasm.wasmPaths = { wasm: new URL(wasmUrl, import.meta.url).href, mjs: new URL(mjsUrl, import.meta.url).href };
    session = ort.InferenceSession.create(msg.model, { executionProviders: ['wasm'] });
    session.then(() => post({ type: 'ready' }), (err: unknown) => post({ type: 'error', id: null, message: `recognizer.onnx could not be opened: ${why(err)}` }));
    return;
  }
  try {
    if (!session) throw new Error('the recogniser is not loaded');
    const s = await session;
    const out = await s.run({ poses: new ort.Tensor('float32', msg.data, [...msg.dims]) });
    post({ type: 'result', id: msg.id, probs: new Float32Array(out.probs!.data as Float32Array), features: new Float32Array(out.features!.data as Float32Array) });
  } catch (err) {
    post({ type: 'error', id: msg.id, message: `the recogniser failed: ${why(err)}` });
  }
};
