/**
 * Keyboard shortcuts: space play/pause, left/right step one frame, R new seed. A focused control
 * keeps the keys it needs (text fields and menus all of them, sliders the arrows, buttons space).
 */
export interface KeyActions {
  readonly togglePlay: () => void;
  readonly step: (delta: number) => void;
  readonly newSeed: () => void;
}

/** Which of our keys the focused element needs for itself. */
function ownKeys(t: EventTarget | null): 'all' | 'arrows' | 'space' | 'none' {
  if (!(t instanceof HTMLElement)) return 'none';
  if (t.isContentEditable || t instanceof HTMLTextAreaElement || t instanceof HTMLSelectElement) return 'all';
  if (t instanceof HTMLInputElement) {
    if (t.type === 'range') return 'arrows'; // arrows move the slider
    if (t.type === 'checkbox' || t.type === 'radio' || t.type === 'button') return 'space';
    return 'all'; // text and number fields: every key is typing
  }
  if (t instanceof HTMLButtonElement) return 'space'; // space presses the focused button
  return 'none';
}

export function bindKeyboard(target: Window, actions: KeyActions): () => void {
  const onKey = (e: KeyboardEvent) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    const own = ownKeys(e.target);
    if (own === 'all') return;
    if (e.code === 'Space' || e.key === ' ') {
      if (own === 'space') return;
      e.preventDefault();
      actions.togglePlay();
    } else if (e.key === 'ArrowLeft' || e.key === 'ArrowRight') {
      if (own === 'arrows') return;
      e.preventDefault();
      actions.step(e.key === 'ArrowLeft' ? -1 : 1);
    } else if (e.key === 'r' || e.key === 'R') {
      actions.newSeed();
    }
  };
  target.addEventListener('keydown', onKey);
  return () => target.removeEventListener('keydown', onKey);
}
