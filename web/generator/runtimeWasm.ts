/**
 * onnxruntime-web's wasm, compiled while it downloads. Given the bytes (env.wasm.wasmBinary), the
 * runtime compiles them only once the download is whole, with WebAssembly.instantiate. So the
 * worker compiles the response as it streams in (WebAssembly.compileStreaming), checks the bytes as
 * every model file is checked (size, sha256: download.ts), and answers the runtime's instantiate of
 * exactly those bytes with the module already compiled (InferenceSession creation 15-23% shorter:
 * docs/results.md, "Start-up"; headless Chromium kept no compiled code for a reload either way).
 * Where a streamed compile is not possible (no compileStreaming, a server that does not send
 * application/wasm) the runtime compiles the bytes itself, as before.
 */
import { downloadFile, type Expected, type ProgressCallback } from './download';

export interface RuntimeWasm {
  /** The checked bytes; their ArrayBuffer is what the runtime is given (env.wasm.wasmBinary). */
  readonly bytes: Uint8Array;
  /** The same bytes compiled while they streamed in, or null where that was not possible. */
  readonly module: WebAssembly.Module | null;
}

export async function downloadRuntimeWasm(url: string, file: string, expected: Expected, onProgress?: ProgressCallback): Promise<RuntimeWasm> {
  let compiled: Promise<WebAssembly.Module | null> = Promise.resolve(null);
  const bytes = await downloadFile(url, file, expected, onProgress, (res) => {
    if (typeof WebAssembly.compileStreaming === 'function') compiled = WebAssembly.compileStreaming(res).catch(() => null);
  });
  return { bytes, module: await compiled };
}

type Instantiate = (source: unknown, imports?: WebAssembly.Imports) => Promise<unknown>;

/**
 * From now on, `target.instantiate` of a view of `wasm.bytes`'s buffer (the runtime wraps the
 * buffer it is given in a Uint8Array) instantiates `wasm.module` and answers as instantiate of bytes
 * does ({ instance, module }); anything else goes to the original. Returns the undo.
 */
export function answerWithCompiled(wasm: RuntimeWasm, target: { instantiate: unknown } = WebAssembly): () => void {
  const module = wasm.module;
  const original = target.instantiate as Instantiate;
  if (!module) return () => {};
  const ours = (source: unknown) => ArrayBuffer.isView(source) ? source.buffer === wasm.bytes.buffer : source === wasm.bytes.buffer;
  const replaced: Instantiate = (source, imports) =>
    ours(source)
      ? (original.call(target, module, imports) as Promise<WebAssembly.Instance>).then((instance) => ({ instance, module }))
      : original.call(target, source, imports);
  target.instantiate = replaced;
  return () => {
    if (target.instantiate === replaced) target.instantiate = original;
  };
}
