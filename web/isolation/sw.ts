/**
 * The page's service worker (built to isolation-sw.js next to index.html; registered by
 * register.ts only where the page is not cross-origin isolated already, i.e. on a static host
 * that sends no COOP/COEP headers). It adds PAGE_HEADERS to every same-origin response, which
 * makes the page isolated after one reload, so the decoder can run on several threads. It caches
 * nothing and talks to no other origin: requests go to the network as they would without it.
 */
import { PAGE_HEADERS } from '../io/csp';
import { handles, withHeaders } from './headers';

interface FetchEventLike extends Event {
  readonly request: Request;
  respondWith(response: Promise<Response>): void;
}
interface ExtendableEventLike extends Event {
  waitUntil(promise: Promise<unknown>): void;
}
const sw = self as unknown as {
  readonly location: Location;
  skipWaiting(): Promise<void>;
  readonly clients: { claim(): Promise<void> };
  addEventListener(type: 'install' | 'activate', fn: (ev: ExtendableEventLike) => void): void;
  addEventListener(type: 'fetch', fn: (ev: FetchEventLike) => void): void;
};

sw.addEventListener('install', (ev) => ev.waitUntil(sw.skipWaiting()));
sw.addEventListener('activate', (ev) => ev.waitUntil(sw.clients.claim()));
sw.addEventListener('fetch', (ev) => {
  if (!handles(ev.request, sw.location.origin)) return;
  ev.respondWith(fetch(ev.request).then((res) => withHeaders(res, PAGE_HEADERS)));
});
