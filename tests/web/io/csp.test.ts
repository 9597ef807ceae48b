import { describe, expect, it } from 'vitest';
import { CONTENT_SECURITY_POLICY, CSP_DIRECTIVES, DEV_HEADERS, PAGE_HEADERS } from '../../../web/io/csp';

describe('csp', () => {
  it('allows WASM compilation but never eval, and nothing outside the origin', () => {
    expect(CONTENT_SECURITY_POLICY).toBe(
      "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self' blob:; connect-src 'self' blob:; " +
        "img-src 'self' data: blob:; style-src 'self'; font-src 'self'; object-src 'none'; base-uri 'self'; form-action 'self'",
    );
    expect(CONTENT_SECURITY_POLICY).not.toMatch(/'unsafe-eval'|'unsafe-inline'|https?:|\*/);
    for (const [k, v] of Object.entries(CSP_DIRECTIVES)) {
      expect(k).toMatch(/^[a-z-]+$/);
      for (const s of v) expect(["'self'", "'none'", "'wasm-unsafe-eval'", 'blob:', 'data:']).toContain(s);
    }
  });
});

describe('headers', () => {
  it('the preview server sends the policy as a header (it governs the worker, the <meta> tag does not)', async () => {
    const config = (await import('../../../vite.config')).default as { server: { headers: Record<string, string> }; preview: { headers: Record<string, string> } };
    expect(config.preview.headers).toEqual(PAGE_HEADERS);
    expect(config.server.headers).toEqual(DEV_HEADERS);
    expect(PAGE_HEADERS['Content-Security-Policy']).toBe(CONTENT_SECURITY_POLICY);
    // cross-origin isolated (the decoder's threads): on dev and preview alike
    for (const h of [PAGE_HEADERS, DEV_HEADERS]) {
      expect(h['Cross-Origin-Opener-Policy']).toBe('same-origin');
      expect(h['Cross-Origin-Embedder-Policy']).toBe('require-corp');
    }
    // the dev server differs only in the inline styles Vite's hot-reload client injects
    expect(DEV_HEADERS['Content-Security-Policy']).toBe(CONTENT_SECURITY_POLICY.replace("style-src 'self'", "style-src 'self' 'unsafe-inline'"));
  });
});
