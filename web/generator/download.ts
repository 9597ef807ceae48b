/**
 * Fetches one model file with byte-level progress and checks it: what it is (not a web page, the
 * first bytes of its kind: fileCheck.ts), then against the manifest's `files` entry (exact size,
 * then sha256). Used by the worker (decoder, bank, onnxruntime's wasm) and the page (body).
 */
import { GenerationError } from './errors';
import { checkContent } from './fileCheck';
import type { FileInfo } from './manifest';

/** The expected size and hash, and whose they are ("the manifest's" unless said otherwise). */
export interface Expected extends FileInfo {
  readonly source?: string;
}

export interface Progress {
  readonly file: string;
  readonly loaded: number;
  /** Expected bytes (from the manifest, else Content-Length, else 0 = unknown). */
  readonly total: number;
}

export type ProgressCallback = (p: Progress) => void;

/** Lowercase hex sha256 of the bytes (WebCrypto: browsers, workers and Node 20). */
export async function sha256Hex(bytes: Uint8Array): Promise<string> {
  const digest = await globalThis.crypto.subtle.digest('SHA-256', bytes as Uint8Array<ArrayBuffer>);
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

/** Reads a response body to the end, reporting progress; stops early if it overruns `limit`. */
async function readAll(res: Response, file: string, total: number, limit: number, onProgress?: ProgressCallback): Promise<Uint8Array> {
  const chunks: Uint8Array[] = [];
  let loaded = 0;
  if (!res.body) {
    const buf = new Uint8Array(await res.arrayBuffer());
    onProgress?.({ file, loaded: buf.byteLength, total });
    return buf;
  }
  const reader = res.body.getReader();
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    chunks.push(value);
    loaded += value.byteLength;
    onProgress?.({ file, loaded, total });
    if (loaded > limit) {
      await reader.cancel();
      break;
    }
  }
  const out = new Uint8Array(loaded);
  let offset = 0;
  for (const c of chunks) {
    out.set(c, offset);
    offset += c.byteLength;
  }
  return out;
}

/**
 * Downloads `url` (named `file` in messages). A failed request, or a web page in the file's place,
 * throws GenerationError 'file-missing'; wrong first bytes 'file-corrupt'; with `expected`, a size
 * mismatch 'file-truncated' and a hash mismatch 'file-corrupt'.
 */
export async function downloadFile(url: string, file: string, expected: Expected | null, onProgress?: ProgressCallback,
  onResponse?: (res: Response) => void): Promise<Uint8Array> {
  let res: Response;
  try {
    res = await fetch(url);
  } catch (err) {
    throw GenerationError.wrap(err, 'file-missing', `could not download ${file}`);
  }
  if (!res.ok) {
    throw new GenerationError('file-missing', `could not download ${file}: the server answered ${res.status} ${res.statusText}`.trim());
  }
  // onResponse gets the response itself (e.g. to compile the runtime's wasm as it streams in); the
  // checks below read a copy of its body
  if (onResponse) {
    const own = res;
    res = res.clone();
    onResponse(own);
  }
  const header = Number(res.headers.get('content-length') ?? 0);
  const total = expected?.bytes ?? (Number.isFinite(header) ? header : 0);
  onProgress?.({ file, loaded: 0, total });
  const bytes = await readAll(res, file, total, expected ? expected.bytes : Number.POSITIVE_INFINITY, onProgress);
  checkContent(file, res.headers.get('content-type'), bytes);
  if (expected) {
    const source = expected.source ?? "the manifest's";
    if (bytes.byteLength !== expected.bytes) {
      throw new GenerationError(
        'file-truncated',
        `${file} is ${bytes.byteLength > expected.bytes ? 'longer' : 'shorter'} than ${source} size (${bytes.byteLength}${bytes.byteLength > expected.bytes ? '+' : ''} of ${expected.bytes} bytes)`,
      );
    }
    const hash = await sha256Hex(bytes);
    if (hash !== expected.sha256) {
      throw new GenerationError('file-corrupt', `${file} is corrupt: its sha256 ${hash.slice(0, 12)}... differs from ${source} ${expected.sha256.slice(0, 12)}...`);
    }
  }
  return bytes;
}
