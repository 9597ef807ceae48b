/**
 * Cross-origin isolation for hosts that cannot send headers: where the page is not isolated, it
 * registers its own service worker (sw.ts, built to isolation-sw.js) and reloads once, after which
 * every response carries COOP/COEP and the decoder may use several threads. Where that cannot
 * happen (no service workers, storage off, a browser that stays unisolated) the page goes on with
 * one thread and no error. At most one reload per tab: the mark in sessionStorage stops a loop.
 */

export const SERVICE_WORKER_FILE = 'isolation-sw.js';
const RELOADED = 'umcvae-isolation-reload';

export type Isolation = 'isolated' | 'reloading' | 'unavailable';

/** What ensureIsolation needs from the page (passed in, so Node tests drive it). */
export interface IsolationEnv {
  readonly isolated: boolean;
  readonly serviceWorker?: { register(url: string): Promise<unknown>; readonly ready: Promise<unknown> } | undefined;
  readonly storage: { getItem(key: string): string | null; setItem(key: string, value: string): void } | null;
  reload(): void;
}

const within = <T>(p: Promise<T>, ms: number): Promise<T> =>
  Promise.race([p, new Promise<never>((_, reject) => setTimeout(() => reject(new Error('timed out')), ms))]);

/**
 * 'isolated': already so (headers); 'reloading': the worker is active and the page reloads (stop
 * starting up); 'unavailable': one thread from here on.
 */
export async function ensureIsolation(env: IsolationEnv, scriptUrl: string, timeoutMs = 5000): Promise<Isolation> {
  if (env.isolated) return 'isolated';
  if (!env.serviceWorker || !env.storage) return 'unavailable';
  try {
    if (env.storage.getItem(RELOADED) !== null) return 'unavailable'; // reloaded once and still not isolated
    await within(env.serviceWorker.register(scriptUrl), timeoutMs);
    await within(env.serviceWorker.ready, timeoutMs);
    env.storage.setItem(RELOADED, '1');
  } catch {
    return 'unavailable';
  }
  env.reload();
  return 'reloading';
}

/** The page's own environment (a browser page; service workers need a secure context). */
export function pageIsolationEnv(): IsolationEnv {
  let storage: IsolationEnv['storage'] = null;
  try {
    storage = window.sessionStorage;
  } catch {
    // storage disabled: no reload, one thread
  }
  return {
    isolated: self.crossOriginIsolated === true,
    serviceWorker: window.isSecureContext && 'serviceWorker' in navigator ? navigator.serviceWorker : undefined,
    storage,
    reload: () => location.reload(),
  };
}
