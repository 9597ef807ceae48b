/**
 * What a downloaded file is, before its size and checksum are compared: a web page where a model
 * file should be (a static host's single-page-app fallback answers a missing file with index.html
 * and status 200), or a file whose first bytes are not those of its kind. Each check names the
 * file and says what was found and what was expected.
 */
import { GenerationError } from './errors';

interface Kind {
  readonly magic: readonly number[];
  readonly what: string;
}

/** First bytes by file extension. ONNX is a protobuf ModelProto: field 1 (ir_version), a varint. */
const KINDS: Readonly<Record<string, Kind>> = {
  wasm: { magic: [0x00, 0x61, 0x73, 0x6d], what: 'a WebAssembly module' },
  glb: { magic: [0x67, 0x6c, 0x54, 0x46], what: 'a binary glTF file' },
  onnx: { magic: [0x08], what: 'an ONNX model' },
};

const HTML_START = /^(\ufeff)?\s*<(!doctype\s+html|html[\s>]|head[\s>]|body[\s>]|!--)/i;

function extension(file: string): string {
  const m = /\.([a-z0-9]+)$/i.exec(file);
  return m ? m[1]!.toLowerCase() : '';
}

const hex = (bytes: ArrayLike<number>) => Array.from(bytes, (b) => b.toString(16).padStart(2, '0')).join(' ');

/** True when the response is a web page: an HTML content type, or a body that opens like HTML. */
export function looksLikeHtml(contentType: string | null, body?: Uint8Array | string): boolean {
  if (contentType && /^\s*(text\/html|application\/xhtml\+xml)\b/i.test(contentType)) return true;
  if (body === undefined) return false;
  const head = typeof body === 'string' ? body.slice(0, 256) : new TextDecoder('utf-8', { fatal: false }).decode(body.subarray(0, 256));
  return HTML_START.test(head);
}

/** The error for a web page served in place of `file`. */
export function htmlInsteadOf(file: string, code: 'file-missing' | 'manifest-missing', contentType: string | null, bytes?: number): GenerationError {
  const what = [contentType?.split(';')[0]?.trim() || 'HTML', bytes === undefined ? '' : `${bytes} bytes`].filter(Boolean).join(', ');
  return new GenerationError(
    code,
    `${file} is missing on the server: it answered with a web page (${what}) instead of the file, as a host does that serves its index.html for every unknown path`,
  );
}

/**
 * Throws for a web page ('file-missing') or for first bytes that are not those of the file's kind
 * ('file-corrupt'); files of other extensions only get the web-page check.
 */
export function checkContent(file: string, contentType: string | null, bytes: Uint8Array): void {
  const kind = KINDS[extension(file)];
  if (kind && bytes.byteLength >= kind.magic.length && kind.magic.every((b, i) => bytes[i] === b)) return;
  if (looksLikeHtml(contentType, bytes)) throw htmlInsteadOf(file, 'file-missing', contentType, bytes.byteLength);
  if (!kind) return;
  const found = bytes.byteLength === 0 ? 'nothing (the file is empty)' : `bytes ${hex(bytes.subarray(0, kind.magic.length))}`;
  throw new GenerationError('file-corrupt', `${file} is corrupt or not ${kind.what}: it starts with ${found}, expected ${hex(kind.magic)}`);
}
