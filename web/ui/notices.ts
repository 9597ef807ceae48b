/**
 * The notice box in the view's corner: what the page wants the visitor to know about the link it
 * was opened with (parameters it ignored, urlState.ts) and about the body it shows. A count, then
 * a list that scrolls instead of running off the screen; text from the link sits in <bdi>, so
 * right-to-left text cannot reorder the sentence around it. It closes itself after a while unless
 * the visitor is reading it, and on its close button.
 */
import { h } from './dom';
import { noticeParts, type UrlNotice } from './urlNotice';

/** A notice from the link, or a plain sentence. */
export type Notice = UrlNotice | string;

const HIDE_AFTER_MS = 12000;

export class NoticeBox {
  readonly el: HTMLElement;
  private readonly count: HTMLElement;
  private readonly list: HTMLUListElement;
  private timer: ReturnType<typeof setTimeout> | null = null;

  constructor() {
    this.count = h('span', { class: 'notice-count' });
    const close = h('button', { type: 'button', class: 'notice-close', 'aria-label': 'Close the notices', title: 'Close' }, '×');
    close.addEventListener('click', () => this.hide());
    this.list = h('ul', { class: 'notice-list', dir: 'ltr' });
    this.el = h('div', { class: 'pill notice-pill', role: 'status', hidden: true }, h('div', { class: 'notice-head' }, this.count, close), this.list);
    // reading (pointer over it, focus inside, scrolling) keeps it open
    for (const ev of ['pointerenter', 'focusin', 'wheel', 'touchstart']) this.el.addEventListener(ev, () => this.stopTimer(), { passive: true });
  }

  /** Replaces what is shown; an empty list hides the box. */
  show(notices: readonly Notice[]): void {
    this.stopTimer();
    this.list.replaceChildren(...notices.map(item));
    this.count.textContent = notices.length === 1 ? '1 notice' : `${notices.length} notices`;
    this.el.hidden = notices.length === 0;
    if (notices.length > 0) this.timer = setTimeout(() => this.hide(), HIDE_AFTER_MS);
  }

  hide(): void {
    this.stopTimer();
    this.el.hidden = true;
  }

  private stopTimer(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }
}

function item(n: Notice): HTMLLIElement {
  if (typeof n === 'string') return h('li', { 'data-notice': '' }, n);
  const [before, echoed, after] = noticeParts(n);
  return h('li', { 'data-notice': n.key }, before, echoed ? h('bdi', {}, echoed) : null, after);
}
