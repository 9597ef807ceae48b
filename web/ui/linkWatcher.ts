/**
 * The link in the address bar after the page has loaded: a visitor who edits the hash of an open
 * tab, or goes back or forward between links, sees what the address now says, as a fresh load
 * would show it. The page's own writes (history.replaceState, which raises no event) are recorded
 * with `wrote()`, so that a later edit back to an earlier link still counts as a change.
 */

export interface WindowLike {
  readonly location: { readonly search: string; readonly hash: string };
  addEventListener(type: 'hashchange' | 'popstate', listener: () => void): void;
  removeEventListener(type: 'hashchange' | 'popstate', listener: () => void): void;
}

export class LinkWatcher {
  private last: string;
  private readonly listener = () => this.check();

  /** `apply` runs once per change of the link (a hash edit raises popstate and hashchange both). */
  constructor(
    private readonly win: WindowLike,
    private readonly apply: () => void,
  ) {
    this.last = this.link();
    win.addEventListener('hashchange', this.listener);
    win.addEventListener('popstate', this.listener);
  }

  /** Call after the page rewrote the address itself. */
  wrote(): void {
    this.last = this.link();
  }

  dispose(): void {
    this.win.removeEventListener('hashchange', this.listener);
    this.win.removeEventListener('popstate', this.listener);
  }

  private link(): string {
    return `${this.win.location.search}${this.win.location.hash}`;
  }

  private check(): void {
    const now = this.link();
    if (now === this.last) return;
    this.last = now;
    this.apply();
  }
}
