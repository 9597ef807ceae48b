/**
 * The Content-Security-Policy of the built page (a <meta http-equiv> in index.html).
 *
 * Why each allowance is there:
 *   script-src 'self' 'wasm-unsafe-eval'  onnxruntime-web compiles its .wasm (no 'unsafe-eval': import
 *                                         `onnxruntime-web/wasm`, whose glue has no `new Function`;
 *                                         the default `onnxruntime-web` bundle's JSEP glue has one)
 *   worker-src 'self' blob:               the inference module worker is a same-origin file; blob:
 *                                         covers onnxruntime-web's fallback of wrapping its worker
 *   connect-src 'self'                    fetch of manifest.json, decoder.onnx, film_bank.bin,
 *                                         body.glb, metrics.json and the .wasm, all same-origin
 *   img-src 'self' data: blob:            three.js GLTFLoader turns embedded glTF images into blob:
 *                                         URLs; data: for small inline icons
 *   style-src 'self'                      Vite's build emits CSS files; CSSOM writes (el.style.x = ..)
 *                                         are not governed by CSP, so no 'unsafe-inline' is needed
 *   object-src 'none'; base-uri 'self'; form-action 'self'   no plugins, no <base> or form hijacking
 * No request can leave the page's origin under this policy (frame-ancestors and report-uri only
 * work as HTTP headers, so they are not here).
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
  'connect-src': ["'self'"],
  'img-src': ["'self'", 'data:', 'blob:'],
  'style-src': ["'self'"],
  'font-src': ["'self'"],
  'object-src': ["'none'"],
  'base-uri': ["'self'"],
  'form-action': ["'self'"],
};

export const CONTENT_SECURITY_POLICY: string = Object.entries(CSP_DIRECTIVES)
  .map(([k, v]) => `${k} ${v.join(' ')}`)
  .join('; ');
