import { describe, expect, it } from 'vitest';
import { handles, withHeaders } from '../../../web/isolation/headers';
import { PAGE_HEADERS } from '../../../web/io/csp';

describe('the service worker', () => {
  it('adds the page headers (COOP, COEP, CSP) and keeps status, body and the other headers', async () => {
    const res = withHeaders(new Response('body', { status: 200, headers: { 'content-type': 'text/html' } }), PAGE_HEADERS);
    expect(res.status).toBe(200);
    expect(res.headers.get('content-type')).toBe('text/html');
    expect(res.headers.get('cross-origin-opener-policy')).toBe('same-origin');
    expect(res.headers.get('cross-origin-embedder-policy')).toBe('require-corp');
    expect(res.headers.get('content-security-policy')).toBe(PAGE_HEADERS['Content-Security-Policy']);
    expect(await res.text()).toBe('body');
  });

  it('answers same-origin requests only', () => {
    const origin = 'http://127.0.0.1:4173';
    expect(handles({ url: `${origin}/models/decoder.onnx`, mode: 'cors', cache: 'default' }, origin)).toBe(true);
    expect(handles({ url: 'https://example.org/x.js', mode: 'cors', cache: 'default' }, origin)).toBe(false);
    expect(handles({ url: `${origin}/`, mode: 'no-cors', cache: 'only-if-cached' }, origin)).toBe(false);
  });
});
