/**
 * What the page's service worker (sw.ts) does to a response: the same response with the site's
 * headers (PAGE_HEADERS of web/io/csp.ts: COOP, COEP, the CSP) added, so that a static host that
 * cannot set headers still serves a cross-origin isolated page. Opaque responses (which cannot be
 * read or rebuilt) pass unchanged.
 */
export function withHeaders(res: Response, headers: Readonly<Record<string, string>>): Response {
  if (res.status === 0 || res.type === 'opaque' || res.type === 'opaqueredirect') return res;
  const merged = new Headers(res.headers);
  for (const [name, value] of Object.entries(headers)) merged.set(name, value);
  return new Response(res.body, { status: res.status, statusText: res.statusText, headers: merged });
}

/** Whether the worker answers a request: same-origin only (it never touches another origin's). */
export function handles(request: { readonly url: string; readonly mode: string; readonly cache: string }, origin: string): boolean {
  // a devtools quirk: 'only-if-cached' is only allowed for same-origin mode
  if (request.cache === 'only-if-cached' && request.mode !== 'same-origin') return false;
  return new URL(request.url).origin === origin;
}
