/**
 * The page's single state object (`StudioState`, defined with the URL format in urlState.ts)
 * with change notification. Every control writes here; the viewer, the generator driver and the
 * URL writer read from here.
 */
import type { StudioState } from './urlState';

export type StateKey = keyof StudioState;
export type Listener = (state: Readonly<StudioState>, changed: ReadonlySet<StateKey>) => void;

function same(a: unknown, b: unknown): boolean {
  if (a === b) return true;
  return typeof a === 'object' && typeof b === 'object' && JSON.stringify(a) === JSON.stringify(b);
}

export class StateStore {
  private state: StudioState;
  private readonly listeners = new Set<Listener>();

  constructor(initial: StudioState) {
    this.state = structuredClone(initial);
  }

  get(): Readonly<StudioState> {
    return this.state;
  }

  /** Applies a patch; listeners hear only about keys whose value really changed. */
  set(patch: Partial<StudioState>): void {
    const changed = new Set<StateKey>();
    const next = { ...this.state };
    for (const key of Object.keys(patch) as StateKey[]) {
      const value = patch[key];
      if (value === undefined || same(this.state[key], value)) continue;
      (next as Record<StateKey, unknown>)[key] = structuredClone(value);
      changed.add(key);
    }
    if (changed.size === 0) return;
    this.state = next;
    for (const l of this.listeners) l(this.state, changed);
  }

  subscribe(listener: Listener): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }
}
