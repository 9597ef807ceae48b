import { describe, expect, it } from 'vitest';
import { ensureIsolation, type IsolationEnv } from '../../../web/isolation/register';

function env(over: Partial<IsolationEnv> = {}, register: () => Promise<unknown> = () => Promise.resolve()) {
  const store = new Map<string, string>();
  const calls = { reloads: 0, registered: [] as string[] };
  const e: IsolationEnv = {
    isolated: false,
    serviceWorker: { register: (url) => (calls.registered.push(url), register()), ready: Promise.resolve() },
    storage: { getItem: (k) => store.get(k) ?? null, setItem: (k, v) => void store.set(k, v) },
    reload: () => void calls.reloads++,
    ...over,
  };
  return { e, calls };
}

describe('ensureIsolation', () => {
  it('an isolated page (headers) registers nothing', async () => {
    const { e, calls } = env({ isolated: true });
    expect(await ensureIsolation(e, '/isolation-sw.js')).toBe('isolated');
    expect(calls.registered).toEqual([]);
  });

  it('a page without headers registers the worker and reloads once, never twice', async () => {
    const { e, calls } = env();
    expect(await ensureIsolation(e, '/isolation-sw.js')).toBe('reloading');
    expect(calls.registered).toEqual(['/isolation-sw.js']);
    expect(calls.reloads).toBe(1);
    // after the reload, still not isolated (a browser that ignores the worker's headers): one thread
    expect(await ensureIsolation(e, '/isolation-sw.js')).toBe('unavailable');
    expect(calls.reloads).toBe(1);
  });

  it('no service workers, no storage, a failing or hanging registration: one thread, no reload', async () => {
    for (const over of [{ serviceWorker: undefined }, { storage: null }]) {
      const { e, calls } = env(over);
      expect(await ensureIsolation(e, '/sw.js')).toBe('unavailable');
      expect(calls.reloads).toBe(0);
    }
    const failing = env({}, () => Promise.reject(new Error('SecurityError')));
    expect(await ensureIsolation(failing.e, '/sw.js')).toBe('unavailable');
    const hanging = env({}, () => new Promise(() => {}));
    expect(await ensureIsolation(hanging.e, '/sw.js', 20)).toBe('unavailable');
    expect(failing.calls.reloads + hanging.calls.reloads).toBe(0);
  });
});
