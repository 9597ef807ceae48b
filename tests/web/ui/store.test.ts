import { describe, expect, it, vi } from 'vitest';
import { StateStore } from '../../../web/ui/store';
import { defaultState } from '../../../web/ui/urlState';

const initial = defaultState({ actions: ['walk', 'run'], styles: [], bankCount: 3 });

describe('StateStore', () => {
  it('notifies only about keys that really changed', () => {
    const store = new StateStore(initial);
    const seen: string[][] = [];
    store.subscribe((_s, changed) => seen.push([...changed]));
    store.set({ seed: 42, action: 'walk' }); // no change
    store.set({ seed: 7, filmA: { kind: 'auto' } });
    store.set({ overlays: ['mesh'] }); // same content, new array
    store.set({ overlays: ['mesh', 'skel'] });
    expect(seen).toEqual([['seed'], ['overlays']]);
    expect(store.get().seed).toBe(7);
  });

  it('keeps its own copies of objects', () => {
    const shape = { height: 0.5 };
    const store = new StateStore(initial);
    store.set({ shape });
    shape.height = 1;
    expect(store.get().shape.height).toBe(0.5);
  });

  it('unsubscribes', () => {
    const store = new StateStore(initial);
    const fn = vi.fn();
    const off = store.subscribe(fn);
    off();
    store.set({ seed: 1 });
    expect(fn).not.toHaveBeenCalled();
  });
});
