/**
 * The About dialog: a <dialog> with a title bar around the About panel (about.ts: what UM-CVAE
 * does, the diagram, metrics, citation, credits and licences). Metrics come from the manifest
 * (which embeds metrics.json), so opening it costs no request.
 */
import type { Manifest } from '../generator/manifest';
import { buildAboutPanel } from './about';
import { h, iconButton } from './dom';

export class AboutDialog {
  readonly el: HTMLDialogElement;
  /** Container of the About panel's content. */
  readonly body: HTMLElement;

  constructor(manifest: Manifest) {
    const close = iconButton('reset', 'Close');
    close.innerHTML = '<svg viewBox="0 0 24 24" aria-hidden="true"><path d="M6 6l12 12M18 6 6 18" stroke="currentColor" stroke-width="1.8" stroke-linecap="round"/></svg>';
    this.body = h('div', { class: 'dialog-body', 'data-slot': 'about' });
    this.el = h('dialog', { class: 'dialog', 'aria-labelledby': 'about-title' }, h('div', { class: 'dialog-head' }, h('h2', { id: 'about-title' }, 'About UM-CVAE Motion Studio'), close), this.body);
    close.addEventListener('click', () => this.el.close());
    this.el.addEventListener('click', (e) => {
      if (e.target === this.el) this.el.close(); // a click on the backdrop
    });
    this.body.append(buildAboutPanel(document, { manifest, metrics: manifest.metrics, heading: false }));
  }

  open(): void {
    if (!this.el.open) this.el.showModal();
  }
}
