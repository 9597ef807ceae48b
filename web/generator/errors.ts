/**
 * The one error type of the generation engine. `code` says what failed so the page can tell the
 * visitor what to do; `message` is a sentence a person can read. Errors cross the worker boundary
 * as plain `{ code, message }` objects and are rebuilt with `GenerationError.fromJSON`.
 */
export type GenerationErrorCode =
  | 'manifest-missing' // manifest.json answered 404, or the server sent a web page in its place
  | 'manifest-invalid' // manifest.json not JSON, missing a field or of the wrong shape
  | 'file-missing' // a model file answered 404 / network error, or a web page came in its place
  | 'file-truncated' // fewer (or more) bytes than the manifest says
  | 'file-corrupt' // wrong first bytes for its kind, or its sha256 differs from the manifest's
  | 'file-unreadable' // size and sha256 match, but onnxruntime could not open the file
  | 'model-mismatch' // the decoder graph's inputs, outputs or shapes do not fit the manifest and the bank
  | 'index-invalid' // models/index.json (the model menu) missing, not JSON or of the wrong shape
  | 'model-unknown' // the link names a model the index does not list
  | 'model-absent' // the index lists the model, but its folder is not on the site (not built)
  | 'real-clips-invalid' // models/real_clips (the real test clips) missing, damaged or not in the model's layout
  | 'recognizer-invalid' // models/recognizer (the recogniser's verdict) missing or damaged
  | 'wasm-unsupported' // this browser cannot run WebAssembly (or onnxruntime's runtime would not start)
  | 'unknown-action'
  | 'unknown-style'
  | 'no-entries' // the bank has no entry for the requested action and style
  | 'bad-length'
  | 'bad-count'
  | 'bad-seed'
  | 'bad-weights' // NaN, negative, or all-zero blend weights
  | 'bad-entry' // a bank index out of range
  | 'bad-request' // anything else malformed in the request
  | 'not-loaded'
  | 'inference-failed' // the runtime threw while decoding
  | 'worker-crashed'; // the worker died or could not start

export interface GenerationErrorJSON {
  readonly code: GenerationErrorCode;
  readonly message: string;
}

export class GenerationError extends Error {
  readonly code: GenerationErrorCode;

  constructor(code: GenerationErrorCode, message: string) {
    super(message);
    this.name = 'GenerationError';
    this.code = code;
  }

  toJSON(): GenerationErrorJSON {
    return { code: this.code, message: this.message };
  }

  static fromJSON(json: GenerationErrorJSON): GenerationError {
    return new GenerationError(json.code, json.message);
  }

  /** Wraps anything thrown into a GenerationError, keeping one that already is. */
  static wrap(err: unknown, code: GenerationErrorCode, prefix: string): GenerationError {
    if (err instanceof GenerationError) return err;
    const detail = err instanceof Error ? err.message : String(err);
    return new GenerationError(code, `${prefix}: ${detail}`);
  }
}
