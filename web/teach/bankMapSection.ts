/**
 * The "FiLM bank" section of the "see inside" view: the map (bankMapView), its style filter, the
 * actions' colour legend and the blend it set (A, B and a slider for t), bound to the studio's
 * FiLM sources and blend in the store.
 */
import type { BankMap } from '../generator/bankMap';
import { displayName, type Manifest } from '../generator/manifest';
import type { SampleInfo } from '../generator/request';
import { fillSelect, h } from '../ui/dom';
import type { StateStore } from '../ui/store';
import type { StudioState } from '../ui/urlState';
import { BankMapView, type MapMarks } from './bankMapView';
import { swatch } from './canvas';
import { entryName } from './captions';

export class BankMapSection {
  readonly el: HTMLElement;
  view: BankMapView | null = null;
  private readonly box = h('div', { class: 'teach-map-slot', 'data-state': 'loading' }, h('p', { class: 'hint' }, 'Loading the bank map…'));
  private readonly blendLine = h('p', { class: 'teach-blend-line' });
  private readonly blendT = h('input', { type: 'range', class: 'range', min: 0, max: 1, step: 0.01, 'data-control': 'teach-blend', 'aria-label': 'FiLM blend from A to B' });
  private readonly blendRow: HTMLElement;
  private samples: readonly SampleInfo[] = [];

  constructor(private readonly manifest: Manifest, private readonly store: StateStore, private readonly colors: readonly string[], caption: string, private readonly onSettle: () => void) {
    const style = h('select', { class: 'select compact', 'data-control': 'map-style', 'aria-label': 'Show the entries of one style' });
    fillSelect(style, [{ value: '', label: 'Every style' }, ...manifest.styles.map((s) => ({ value: String(s.id), label: displayName(s) }))]);
    style.hidden = manifest.styles.length === 0;
    style.addEventListener('change', () => this.view?.setStyle(style.value === '' ? null : Number(style.value)));
    const legend = h('div', { class: 'teach-legend' }, ...manifest.actions.map((a, i) => h('span', { class: 'teach-chip' }, swatch(colors[i] as string), displayName(a))));
    this.blendT.addEventListener('input', () => store.set({ filmBlend: Number(this.blendT.value) }));
    this.blendRow = h('div', { class: 'teach-blend' }, this.blendLine, this.blendT);
    this.el = h('div', { class: 'teach-bank' }, h('p', { class: 'teach-caption' }, caption), h('div', { class: 'teach-map-tools' }, legend, style), this.box, this.blendRow);
  }

  /** The map arrived (or failed: its message takes the map's place). */
  setMap(map: BankMap | Error): void {
    if (map instanceof Error) {
      this.box.dataset.state = 'failed';
      this.box.replaceChildren(h('p', { class: 'notice' }, `The bank map could not be shown: ${map.message}`));
      return;
    }
    const { entries } = this.manifest.film_bank;
    const view = new BankMapView({
      map,
      entries,
      colors: this.colors,
      describe: (i) => this.describe(i),
      onPlay: (i) => this.play(i),
      onBlend: (a, b, t) => this.store.set({ filmA: { kind: 'entry', index: a }, filmB: { kind: 'entry', index: b }, filmBlend: t }),
      onBlendT: (t) => this.store.set({ filmBlend: t }),
      onSettle: this.onSettle,
    });
    this.view = view;
    this.box.dataset.state = 'ready';
    this.box.replaceChildren(view.el);
    this.sync(this.store.get(), this.samples);
  }

  /** The store's blend and the samples on screen, marked on the map and said under it. */
  sync(s: Readonly<StudioState>, samples: readonly SampleInfo[]): void {
    this.samples = samples;
    const blend = s.filmA.kind === 'entry' && s.filmB.kind === 'entry' && s.filmBlend > 0 ? { a: s.filmA.index, b: s.filmB.index, t: s.filmBlend } : null;
    const marks: MapMarks = { samples: samples.map((x) => x.film.map((f) => f.index)), blend };
    this.view?.setMarks(marks);
    this.blendRow.hidden = blend === null;
    if (blend) {
      this.blendLine.replaceChildren(h('b', {}, 'Blend '), `A ${this.describe(blend.a)} → B ${this.describe(blend.b)}`);
      if (document.activeElement !== this.blendT) this.blendT.value = String(blend.t);
    }
  }

  /** Plays entry i: source A, no blend, and the panel's action and style set to the entry's. */
  private play(i: number): void {
    const e = this.manifest.film_bank.entries[i];
    const action = this.manifest.actions[e?.action ?? -1]?.name ?? this.store.get().action;
    const style = this.manifest.styles[e?.style ?? -1]?.name ?? 'any';
    this.store.set({ filmA: { kind: 'entry', index: i }, filmBlend: 0, action, style });
  }

  private describe(i: number): string {
    return entryName(this.manifest, i);
  }
}
