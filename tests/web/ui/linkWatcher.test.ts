import { describe, expect, it } from 'vitest';
import { LinkWatcher } from '../../../web/ui/linkWatcher';

/** A window whose address the test edits: `visit` is the visitor typing a hash or pressing back
 * (popstate, then hashchange, as browsers send them); `replace` is history.replaceState. */
function fakeWindow(hash: string) {
  const target = new EventTarget();
  const location = { search: '', hash };
  const win = {
    location,
    addEventListener: (t: string, l: () => void) => target.addEventListener(t, l),
    removeEventListener: (t: string, l: () => void) => target.removeEventListener(t, l),
  };
  return {
    win,
    visit(next: string) {
      location.hash = next;
      target.dispatchEvent(new Event('popstate'));
      target.dispatchEvent(new Event('hashchange'));
    },
    replace(next: string) {
      location.hash = next;
    },
  };
}

describe('LinkWatcher', () => {
  it('applies an edited link once, and ignores events that change nothing', () => {
    const w = fakeWindow('#a=walk');
    const seen: string[] = [];
    new LinkWatcher(w.win, () => seen.push(w.win.location.hash));
    w.visit('#a=run');
    w.visit('#a=run');
    expect(seen).toEqual(['#a=run']);
  });

  it('an edit back to the first link counts after the page rewrote the address', () => {
    const w = fakeWindow('#a=walk');
    const seen: string[] = [];
    const watcher = new LinkWatcher(w.win, () => seen.push(w.win.location.hash));
    w.replace('#a=walk&seed=7'); // the page's own write after a control change
    watcher.wrote();
    w.visit('#a=walk'); // back to the link the tab was opened with
    expect(seen).toEqual(['#a=walk']);
    watcher.dispose();
    w.visit('#a=run');
    expect(seen).toEqual(['#a=walk']);
  });
});
