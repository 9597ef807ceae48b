/**
 * The loading overlay: one progress bar for all downloads (wasm runtime, decoder, FiLM bank,
 * body), with bytes known from the manifest, plus a line per file.
 */
import { h } from './dom';

export class LoadingOverlay {
  readonly el: HTMLElement;
  private readonly bar: HTMLElement;
  private readonly detail: HTMLElement;
  private readonly files = new Map<string, { loaded: number; total: number }>();

  constructor() {
    this.bar = h('div', { class: 'progress-fill' });
    this.detail = h('p', { class: 'loading-detail mono' }, 'Reading the model manifest…');
    const track = h('div', { class: 'progress', role: 'progressbar', 'aria-label': 'Download progress', 'aria-valuemin': 0, 'aria-valuemax': 100, 'aria-valuenow': 0 }, this.bar);
    this.el = h(
      'div',
      { class: 'loading', 'data-state': 'loading' },
      h('div', { class: 'loading-card' }, h('div', { class: 'brand-mark large', 'aria-hidden': 'true' }), h('h2', {}, 'Loading the motion model'), track, this.detail),
    );
  }

  /** Declares a file before its download starts, so the total is right from the start. */
  expect(file: string, bytes: number): void {
    if (!this.files.has(file)) this.files.set(file, { loaded: 0, total: bytes });
    this.render(file);
  }

  progress(file: string, loaded: number, total: number): void {
    const prev = this.files.get(file);
    this.files.set(file, { loaded, total: total || prev?.total || 0 });
    this.render(file);
  }

  setMessage(text: string): void {
    this.detail.textContent = text;
  }

  hide(): void {
    this.el.dataset.state = 'done';
    setTimeout(() => this.el.remove(), 400);
  }

  private render(current: string): void {
    let loaded = 0;
    let total = 0;
    for (const f of this.files.values()) {
      loaded += Math.min(f.loaded, f.total || f.loaded);
      total += f.total || f.loaded;
    }
    const pct = total > 0 ? Math.min(100, (100 * loaded) / total) : 0;
    this.bar.style.width = `${pct.toFixed(1)}%`;
    this.bar.parentElement?.setAttribute('aria-valuenow', pct.toFixed(0));
    const mb = (b: number) => (b / 1048576).toFixed(1);
    this.detail.textContent = `${current} · ${mb(loaded)} / ${mb(total)} MB`;
  }
}
