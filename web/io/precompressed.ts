/**
 * The site's large assets compressed once, when it is built, instead of on every request.
 *
 * `vite preview` gzips JavaScript and WebAssembly as it sends them: onnxruntime's 14 MB runtime
 * costs the server about half a second of CPU on every first visit (level 6 on a 2-core CPU), on
 * the same cores the page starts on when both run on one machine (the demo, the benchmarks). A
 * static host serves stored files. So the build writes `<file>.br` (brotli) beside every large
 * asset, and the preview server answers a request that accepts brotli with that file, with the
 * page's headers (COOP/COEP and the CSP), an ETag and `Cache-Control: no-cache` as its own files
 * get; any other request falls through to vite's own handling.
 * Node only: used by vite.config.ts.
 */
import { createReadStream, type Stats } from 'node:fs';
import { readdir, readFile, rename, stat, writeFile } from 'node:fs/promises';
import type { IncomingMessage, ServerResponse } from 'node:http';
import { extname, join, resolve, sep } from 'node:path';
import { brotliCompressSync, constants } from 'node:zlib';

/** Assets stored compressed: the built site's scripts and WebAssembly of at least MIN_BYTES. */
export const COMPRESSED_TYPES: Readonly<Record<string, string>> = { '.wasm': 'application/wasm', '.js': 'text/javascript' };
export const MIN_BYTES = 64 * 1024;
/** brotli quality 9: the runtime in 2.69 MB (gzip 6: 3.70 MB), 5 s to build, 63 ms to decode on a 2-core CPU */
const QUALITY = 9;

export function compress(bytes: Uint8Array): Buffer {
  return brotliCompressSync(bytes, { params: { [constants.BROTLI_PARAM_QUALITY]: QUALITY, [constants.BROTLI_PARAM_SIZE_HINT]: bytes.byteLength } });
}

/** Writes `<file>.br` beside every large script and wasm under dir (recursively); returns the files compressed. */
export async function compressAssets(dir: string): Promise<string[]> {
  const done: string[] = [];
  for (const entry of await readdir(dir, { withFileTypes: true })) {
    const path = join(dir, entry.name);
    if (entry.isDirectory()) done.push(...(await compressAssets(path)));
    else if (entry.isFile() && extname(entry.name) in COMPRESSED_TYPES) {
      const bytes = await readFile(path);
      if (bytes.byteLength < MIN_BYTES) continue;
      // written whole, then renamed: a server never answers with half a file
      await writeFile(`${path}.br.tmp`, compress(bytes));
      await rename(`${path}.br.tmp`, `${path}.br`);
      done.push(path);
    }
  }
  return done;
}

type Next = (err?: unknown) => void;

async function statOrNull(path: string): Promise<Stats | null> {
  try {
    return await stat(path);
  } catch {
    return null;
  }
}

/**
 * Connect middleware: a GET or HEAD of a file under root that has a current `.br` beside it, from a
 * client that accepts brotli, is answered with the stored file; every other request goes on (next).
 */
export function servePrecompressed(root: string, headers: Readonly<Record<string, string>>) {
  const base = resolve(root);
  return (req: IncomingMessage, res: ServerResponse, next: Next): void => {
    const accepts = /(^|[\s,])br(\s*(;|,|$))/.test(String(req.headers['accept-encoding'] ?? ''));
    if ((req.method !== 'GET' && req.method !== 'HEAD') || !accepts) return next();
    let pathname: string;
    try {
      pathname = decodeURIComponent(new URL(req.url ?? '/', 'http://localhost').pathname);
    } catch {
      return next();
    }
    const type = COMPRESSED_TYPES[extname(pathname)];
    const file = resolve(base, `.${pathname}`);
    if (type === undefined || !file.startsWith(base + sep)) return next();
    void Promise.all([statOrNull(file), statOrNull(`${file}.br`)]).then(([plain, packed]) => {
      // a stale .br (the file rebuilt after it) is never served
      if (!plain?.isFile() || !packed?.isFile() || packed.mtimeMs < plain.mtimeMs) return next();
      const etag = `W/"br-${packed.size}-${Math.floor(packed.mtimeMs)}"`;
      for (const [name, value] of Object.entries(headers)) res.setHeader(name, value);
      res.setHeader('Content-Type', type);
      res.setHeader('Content-Encoding', 'br');
      res.setHeader('Vary', 'Accept-Encoding');
      res.setHeader('Cache-Control', 'no-cache');
      res.setHeader('ETag', etag);
      if (req.headers['if-none-match'] === etag) {
        res.statusCode = 304;
        res.end();
        return;
      }
      res.setHeader('Content-Length', String(packed.size));
      if (req.method === 'HEAD') {
        res.end();
        return;
      }
      createReadStream(`${file}.br`).on('error', next).pipe(res);
    }, next);
  };
}
