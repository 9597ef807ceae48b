import { createHash } from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { defineConfig } from 'vitest/config';
import { CONTENT_SECURITY_POLICY, DEV_HEADERS, PAGE_HEADERS } from './web/io/csp.ts';
import { describeUserBody } from './web/io/userBody.ts';
import { SERVICE_WORKER_FILE } from './web/isolation/register.ts';
import type { Plugin } from 'vite';
import { compressAssets, servePrecompressed } from './web/io/precompressed.ts';

const SERVICE_WORKER = SERVICE_WORKER_FILE.replace(/\.js$/, '');

// A user's own SMPL body (python -m umcvae.body.from_smpl), looked up once when the dev server
// starts or the site is built: the page learns of it without probing the server.
const sha256 = (d: Uint8Array) => createHash('sha256').update(d).digest('hex');
const userBody = describeUserBody('public', fs, sha256);
// onnxruntime-web's runtime as this build ships it: the loading bar counts its size from the start,
// and the worker checks the downloaded copy against its sha256 like a model file.
const ortWasm = fs.readFileSync(createRequire(import.meta.url).resolve('onnxruntime-web/ort-wasm-simd-threaded.wasm'));
const runtimeWasm = { file: 'ort-wasm-simd-threaded.wasm', bytes: ortWasm.byteLength, sha256: sha256(ortWasm) };

// Large scripts and the runtime's wasm stored as brotli when built, and served so by `vite preview`
// (web/io/precompressed.ts): not gzipped again on every request.
function precompressedAssets(): Plugin {
  let assets = '';
  return {
    name: 'precompressed-assets',
    apply: 'build',
    configResolved(c) {
      assets = path.resolve(c.root, c.build.outDir, c.build.assetsDir);
    },
    async closeBundle() {
      await compressAssets(assets);
    },
  };
}

// base './' makes the built site work from any sub-path of any static host.
export default defineConfig({
  root: '.',
  base: './',
  publicDir: 'public',
  worker: { format: 'es' },
  define: { __USER_BODY__: JSON.stringify(userBody), __ORT_WASM__: JSON.stringify(runtimeWasm) },
  build: {
    outDir: 'dist',
    target: 'es2022',
    chunkSizeWarningLimit: 1500,
    // The page's service worker (web/isolation/sw.ts) at a fixed name next to index.html: its
    // scope is the folder the site is served from (static hosts: web/isolation/register.ts).
    rollupOptions: {
      input: { index: 'index.html', [SERVICE_WORKER]: 'web/isolation/sw.ts' },
      output: { entryFileNames: (chunk) => (chunk.name === SERVICE_WORKER ? SERVICE_WORKER_FILE : 'assets/[name]-[hash].js') },
    },
  },
  // The policy as a header too: it governs the inference worker, which the <meta> tag does not;
  // with COOP/COEP (ISOLATION_HEADERS) the page is cross-origin isolated and decodes on several threads.
  server: { host: '127.0.0.1', headers: { ...DEV_HEADERS } },
  preview: { headers: { ...PAGE_HEADERS } },
  plugins: [
    precompressedAssets(),
    {
      name: 'precompressed-preview',
      configurePreviewServer(server) {
        server.middlewares.use(servePrecompressed(path.resolve(server.config.root, server.config.build.outDir), PAGE_HEADERS));
      },
    },
    {
      // The built page carries the CSP (web/io/csp.ts) for hosts that set no headers; the dev
      // server's page does not (its header, DEV_HEADERS, allows the hot-reload client's inline styles).
      name: 'content-security-policy',
      apply: 'build',
      // Written as raw HTML so the policy's single quotes stay literal (no &#39; entities).
      transformIndexHtml: (html: string) =>
        html.replace('<head>', `<head>\n    <meta http-equiv="Content-Security-Policy" content="${CONTENT_SECURITY_POLICY}">`),
    },
  ],
  test: {
    include: ['tests/web/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60000,
  },
});
