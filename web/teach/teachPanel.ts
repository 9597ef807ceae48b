/**
 * "See inside": the studio's teaching view (the link's view=teach). A column beside the stage
 * follows the samples on screen through the model (the pipeline), lets a class move their latent
 * z (the pad and its small multiples) and pick or blend FiLM bank entries (the map), with captions
 * read from the manifest. It opens from the panel's View section (`entry`) and leaves with "Back
 * to the studio"; what it downloads (the bank map, the bank) waits for the first opening.
 */
import type { FilmBank } from '../generator/bank';
import type { GeneratedMotions, MotionGenerator } from '../generator/client';
import type { Manifest } from '../generator/manifest';
import { h, section } from '../ui/dom';
import type { StateStore } from '../ui/store';
import type { StudioState } from '../ui/urlState';
import { BankMapSection } from './bankMapSection';
import { captions, teachFacts } from './captions';
import { LatentSection } from './latentSection';
import { actionColors } from './mapGeometry';
import { PipelineView } from './pipelineView';
import { loadTeachSources } from './teachSources';

export interface TeachOptions {
  readonly app: HTMLElement;
  readonly store: StateStore;
  readonly manifest: Manifest;
  readonly generator: MotionGenerator;
  readonly baseUrl: string;
  /** the motions on the stage */
  readonly current: () => GeneratedMotions | null;
  /** true while the studio is regenerating (the small multiples wait) */
  readonly busy: () => boolean;
}

/** What the browser tests and the page bench read and point at (window.__studio.teach). */
export interface TeachProbe {
  readonly open: () => boolean;
  readonly mapReady: () => boolean;
  readonly mapPoint: (index: number) => { x: number; y: number } | null;
  readonly padPoint: (u: number, v: number) => { x: number; y: number };
  readonly multiplesDecoded: () => number;
}

export class TeachPanel {
  readonly el: HTMLElement;
  /** the button that opens the view (the panel's View section shows it) */
  readonly entry: HTMLButtonElement;
  readonly probe: TeachProbe;
  private readonly pipeline: PipelineView;
  private readonly latent: LatentSection;
  private readonly bankSection: BankMapSection;
  private bank: FilmBank | null = null;
  private shown: GeneratedMotions | null = null;
  private loaded = false;
  private isOpen = false;

  constructor(private readonly o: TeachOptions) {
    const { manifest, store } = o;
    const facts = teachFacts(manifest);
    const caps = captions(facts);
    const colors = actionColors(manifest.actions.length);
    this.entry = h('button', { type: 'button', class: 'button teach-entry', 'data-control': 'teach-open', title: 'A teaching view: z, FiLM and the decoder at work' }, h('span', { class: 'teach-entry-mark', 'aria-hidden': 'true' }), 'See inside the model');
    this.entry.addEventListener('click', () => store.set({ view: 'teach' }));
    const back = h('button', { type: 'button', class: 'button', 'data-control': 'teach-close' }, '← Back to the studio');
    back.addEventListener('click', () => store.set({ view: 'samples' }));

    this.pipeline = new PipelineView(manifest, caps);
    this.latent = new LatentSection(manifest, store, o.generator, colors, caps, () => o.current()?.samples[0] ?? null, () => o.busy() || (this.bankSection.view?.dragging ?? false));
    this.bankSection = new BankMapSection(manifest, store, colors, caps.bank, () => this.latent.refresh());
    const chips = [
      `${facts.actions.length} actions`,
      `z: ${facts.latent} numbers`,
      facts.gruLayers > 0 ? `${facts.gruLayers} GRU layers` : 'a GRU decoder',
      `${facts.bankCount.toLocaleString('en-US')} bank entries`,
    ];
    this.el = h(
      'aside',
      { class: 'teach', 'aria-label': 'See inside the model', hidden: true },
      h(
        'header',
        { class: 'teach-head' },
        h('div', {}, h('h2', {}, 'See inside UM-CVAE'), h('p', { class: 'brand-sub' }, 'z, FiLM and the decoder at work')),
        back,
      ),
      h(
        'div',
        { class: 'teach-body' },
        h('p', { class: 'teach-intro' }, caps.intro),
        h('ul', { class: 'teach-facts', 'aria-label': 'This model' }, ...chips.map((c) => h('li', {}, c))),
        section('1 · The pipeline, step by step', this.pipeline.el),
        section('2 · Move the latent z', this.latent.el),
        section('3 · The FiLM bank', this.bankSection.el),
      ),
    );
    this.probe = {
      open: () => this.isOpen,
      mapReady: () => this.bankSection.view !== null,
      mapPoint: (i) => this.bankSection.view?.clientPoint(i) ?? null,
      padPoint: (u, v) => this.latent.pad.clientPoint({ u, v }),
      multiplesDecoded: () => this.latent.decoded,
    };
    store.subscribe((s, changed) => {
      if (changed.has('view')) this.setOpen(s.view === 'teach');
      if (this.isOpen) this.sync(s);
    });
    this.setOpen(store.get().view === 'teach');
  }

  /** Call every animation frame with the stage's frame: new motions reach every stage, the playheads move. */
  frame(frame: number): void {
    if (!this.isOpen) return;
    const current = this.o.current();
    if (current !== this.shown) {
      this.shown = current;
      this.pipeline.show(current, this.bank);
      this.sync(this.o.store.get());
      this.latent.refresh();
    }
    this.pipeline.frame(frame);
    this.latent.frame(frame);
  }

  private sync(s: Readonly<StudioState>): void {
    this.latent.sync(s);
    this.bankSection.sync(s, this.shown?.samples ?? []);
  }

  private setOpen(open: boolean): void {
    this.isOpen = open;
    this.el.hidden = !open;
    this.o.app.classList.toggle('teaching', open);
    this.entry.setAttribute('aria-pressed', String(open));
    if (!open || this.loaded) return;
    this.loaded = true;
    const sources = loadTeachSources(this.o.manifest, this.o.baseUrl);
    sources.map.then((m) => this.bankSection.setMap(m), (err: unknown) => this.bankSection.setMap(err instanceof Error ? err : new Error(String(err))));
    sources.bank.then(
      (b) => {
        this.bank = b;
        this.pipeline.show(this.shown, b);
      },
      () => undefined, // the strips stay empty; the worker's own copy of the bank still decodes
    );
  }
}
