/**
 * The Content-Security-Policy of the built page (a <meta http-equiv> in index.html, and the
 * header of every response where the project serves the page: PAGE_HEADERS below).
 *
 * Why each allowance is there:
 *   script-src 'self' 'wasm-unsafe-eval'  onnxruntime-web compiles its .wasm (no 'unsafe-eval': import
 *                                         `onnxruntime-web/wasm`, whose glue has no `new Function`;
 *                                         the default `onnxruntime-web` bundle's JSEP glue has one)
 *   worker-src 'self' blob:               the inference module worker is a same-origin file; blob:
 *                                         covers onnxruntime-web's fallback of wrapping its worker
 *   connect-src 'self' blob:              fetch of manifest.json, decoder.onnx, film_bank.bin,
 *                                         body.glb, metrics.json and the .wasm, all same-origin; blob:
 *                                         for the files of a model folder chosen on the visitor's own
 *                                         computer (io/localModel.ts): data in the page, no network
 *   img-src 'self' data: blob:            three.js GLTFLoader turns embedded glTF images into blob:
 *                                         URLs; data: for small inline icons
 *   style-src 'self'                      Vite's build emits CSS files; CSSOM writes (el.style.x = ..)
 *                                         are not governed by CSP, so no 'unsafe-inline' is needed
 *   object-src 'none'; base-uri 'self'; form-action 'self'   no plugins, no <base> or form hijacking
 * No request can leave the page's origin under this policy (frame-ancestors and report-uri only
 * work as HTTP headers, so they are not here). The <meta> policy does not reach the worker; the
 * worker fetches only plain file names inside the models folder (generator/modelUrl.ts) and,
 * where the header is sent, is held to the same policy.
 *
 * Apply it at build time only: Vite's dev server injects inline <style> and a websocket, which
 * this policy (rightly) blocks. A vite.config.ts plugin:
 *   { name: 'csp', apply: 'build', transformIndexHtml: () => [{ tag: 'meta', injectTo: 'head-prepend',
 *     attrs: { 'http-equiv': 'Content-Security-Policy', content: CONTENT_SECURITY_POLICY } }] }
 */
export const CSP_DIRECTIVES: Readonly<Record<string, readonly string[]>> = {
  'default-src': ["'self'"],
  'script-src': ["'self'", "'wasm-unsafe-eval'"],
  'worker-src': ["'self'", 'blob:'],
  'connect-src': ["'self'", 'blob:'],
  'img-src': ["'self'", 'data:', 'blob:'],
  'style-src': ["'self'"],
  'font-src': ["'self'"],
  'object-src': ["'none'"],
  'base-uri': ["'self'"],
  'form-action': ["'self'"],
};

const policy = (directives: Readonly<Record<string, readonly string[]>>): string =>
  Object.entries(directives)
    .map(([k, v]) => `${k} ${v.join(' ')}`)
    .join('; ');

export const CONTENT_SECURITY_POLICY: string = policy(CSP_DIRECTIVES);

/**
 * Cross-origin isolation (self.crossOriginIsolated): what onnxruntime-web needs to decode on more
 * than one thread (SharedArrayBuffer). Every file of the site is same-origin, so `require-corp`
 * blocks nothing. Static hosts that cannot set headers get them from the page's own service
 * worker (web/isolation/sw.ts), which adds PAGE_HEADERS to every response.
 */
export const ISOLATION_HEADERS: Readonly<Record<string, string>> = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

/**
 * The HTTP headers of every response the project serves (vite.config.ts: `npm run preview`), and
 * the ones a static host should set (docs/architecture.md, "Headers"). Unlike the <meta> policy,
 * a header also governs the inference worker: a worker takes its policy from its own script's
 * response, not from the page. With ISOLATION_HEADERS the page is cross-origin isolated. One
 * object, so that further headers join it in one place.
 */
export const PAGE_HEADERS: Readonly<Record<string, string>> = {
  'Content-Security-Policy': CONTENT_SECURITY_POLICY,
  'X-Content-Type-Options': 'nosniff',
  ...ISOLATION_HEADERS,
};

/** `npm run dev`: the same, but Vite's hot-reload client injects inline <style> elements. */
export const DEV_HEADERS: Readonly<Record<string, string>> = {
  ...PAGE_HEADERS,
  'Content-Security-Policy': policy({ ...CSP_DIRECTIVES, 'style-src': ["'self'", "'unsafe-inline'"] }),
};
