import { mkdtempSync, mkdirSync, utimesSync, writeFileSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { brotliDecompressSync } from 'node:zlib';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { compressAssets, MIN_BYTES, servePrecompressed } from '../../../web/io/precompressed';

const HEADERS = { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' };
// compressible but not trivial: a repeating ramp with some noise
const bytesOf = (n: number, seed: number) => Uint8Array.from({ length: n }, (_, i) => (i % 251) ^ ((i * seed) >>> 13));

let root: string;
let server: Server;
let base: string;
const big = bytesOf(MIN_BYTES + 1000, 7);

beforeAll(async () => {
  root = mkdtempSync(join(tmpdir(), 'precompressed-'));
  mkdirSync(join(root, 'assets', 'deep'), { recursive: true });
  writeFileSync(join(root, 'assets', 'runtime.wasm'), big);
  writeFileSync(join(root, 'assets', 'deep', 'app.js'), bytesOf(MIN_BYTES * 2, 3));
  writeFileSync(join(root, 'assets', 'small.js'), bytesOf(100, 5));
  writeFileSync(join(root, 'assets', 'model.onnx'), bytesOf(MIN_BYTES * 2, 9));
  writeFileSync(join(root, 'assets', 'stale.js'), bytesOf(MIN_BYTES, 1));
  await compressAssets(join(root, 'assets'));
  // rebuilt after its .br was written: the .br is stale
  const later = new Date(Date.now() + 60_000);
  utimesSync(join(root, 'assets', 'stale.js'), later, later);
  const serve = servePrecompressed(root, HEADERS);
  server = createServer((req, res) =>
    serve(req, res, () => {
      res.statusCode = 299; // "fell through to the next handler"
      res.end('next');
    }),
  );
  await new Promise<void>((r) => server.listen(0, '127.0.0.1', r));
  const addr = server.address();
  base = `http://127.0.0.1:${typeof addr === 'object' && addr ? addr.port : 0}`;
});

afterAll(() => server.close());

const get = (path: string, headers: Record<string, string> = { 'Accept-Encoding': 'gzip, deflate, br' }, method = 'GET') =>
  new Promise<{ status: number; headers: Record<string, string | string[] | undefined>; body: Buffer }>((resolve, reject) => {
    // node:http, not fetch: fetch would decode the brotli itself and hide what was sent
    import('node:http').then(({ request }) => {
      const req = request(`${base}${path}`, { method, headers }, (res) => {
        const chunks: Buffer[] = [];
        res.on('data', (c: Buffer) => chunks.push(c));
        res.on('end', () => resolve({ status: res.statusCode ?? 0, headers: res.headers, body: Buffer.concat(chunks) }));
      });
      req.on('error', reject);
      req.end();
    }, reject);
  });

describe('precompressed assets', () => {
  it('the build stores large scripts and wasm as brotli, nothing else', async () => {
    const r = await get('/assets/runtime.wasm');
    expect(r.status).toBe(200);
    expect(r.headers['content-encoding']).toBe('br');
    expect(r.headers['content-type']).toBe('application/wasm');
    expect(Number(r.headers['content-length'])).toBe(r.body.byteLength);
    expect(r.body.byteLength).toBeLessThan(big.byteLength);
    expect(new Uint8Array(brotliDecompressSync(r.body))).toEqual(big);
    expect((await get('/assets/deep/app.js')).headers['content-type']).toBe('text/javascript');
    // small files, other types: vite's own handling
    expect((await get('/assets/small.js')).status).toBe(299);
    expect((await get('/assets/model.onnx')).status).toBe(299);
  });

  it('sends the page headers, revalidates with its ETag and answers HEAD without a body', async () => {
    const r = await get('/assets/runtime.wasm');
    expect(r.headers['cross-origin-opener-policy']).toBe('same-origin');
    expect(r.headers['cross-origin-embedder-policy']).toBe('require-corp');
    expect(r.headers['cache-control']).toBe('no-cache');
    expect(r.headers.vary).toBe('Accept-Encoding');
    const etag = String(r.headers.etag);
    const again = await get('/assets/runtime.wasm', { 'Accept-Encoding': 'br', 'If-None-Match': etag });
    expect(again.status).toBe(304);
    expect(again.body.byteLength).toBe(0);
    const head = await get('/assets/runtime.wasm', { 'Accept-Encoding': 'br' }, 'HEAD');
    expect(head.status).toBe(200);
    expect(head.body.byteLength).toBe(0);
  });

  it('falls through without brotli in Accept-Encoding, for a stale .br, a missing file or a path outside the folder', async () => {
    expect((await get('/assets/runtime.wasm', { 'Accept-Encoding': 'gzip' })).status).toBe(299);
    expect((await get('/assets/runtime.wasm', { 'Accept-Encoding': 'brx' })).status).toBe(299);
    expect((await get('/assets/runtime.wasm', {})).status).toBe(299);
    expect((await get('/assets/stale.js')).status).toBe(299);
    expect((await get('/assets/absent.js')).status).toBe(299);
    expect((await get('/assets/%2e%2e/%2e%2e/etc/passwd.js')).status).toBe(299);
    expect((await get('/assets/runtime.wasm', { 'Accept-Encoding': 'br' }, 'POST')).status).toBe(299);
  });
});
