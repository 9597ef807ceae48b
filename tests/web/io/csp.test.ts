import { describe, expect, it } from 'vitest';
import { CONTENT_SECURITY_POLICY, CSP_DIRECTIVES } from '../../../web/io/csp';

describe('csp', () => {
  it('allows WASM compilation but never eval, and nothing outside the origin', () => {
    expect(CONTENT_SECURITY_POLICY).toBe(
      "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; worker-src 'self' blob:; connect-src 'self'; " +
        "img-src 'self' data: blob:; style-src 'self'; font-src 'self'; object-src 'none'; base-uri 'self'; form-action 'self'",
    );
    expect(CONTENT_SECURITY_POLICY).not.toMatch(/'unsafe-eval'|'unsafe-inline'|https?:|\*/);
    for (const [k, v] of Object.entries(CSP_DIRECTIVES)) {
      expect(k).toMatch(/^[a-z-]+$/);
      for (const s of v) expect(["'self'", "'none'", "'wasm-unsafe-eval'", 'blob:', 'data:']).toContain(s);
    }
  });
});
