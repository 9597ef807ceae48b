/**
 * The side panel: every control of the studio, built from the manifest (actions, styles, bank
 * entries, length range) and the body's shape list, bound two-way to the StateStore.
 */
import { displayName, type Manifest } from '../generator/manifest';
import { stepSettings } from '../motion/run';
import { field, fillSelect, h, iconButton, section, segmented, toggle, type Option, type OptionGroup } from './dom';
import type { StateStore } from './store';
import type { FilmSource, Overlay, ShapeSpec, StudioState } from './urlState';

export interface PanelOptions {
  readonly store: StateStore;
  readonly manifest: Manifest;
  readonly shapes: readonly ShapeSpec[];
  /** Length slider bounds in frames (the UI range within the decoder's). */
  readonly lengthRange: readonly [number, number];
  readonly maxSamples: number;
  readonly onDice: () => void;
  readonly onDiceB: () => void;
  readonly onResetCamera: () => void;
  readonly onAbout: () => void;
}

function filmToValue(f: FilmSource): string {
  return f.kind === 'auto' ? 'auto' : f.kind === 'entry' ? `entry:${f.index}` : `action:${f.action}`;
}

function valueToFilm(v: string): FilmSource {
  if (v.startsWith('entry:')) return { kind: 'entry', index: Number(v.slice(6)) };
  if (v.startsWith('action:')) return { kind: 'action', action: v.slice(7) };
  return { kind: 'auto' };
}

export class ControlPanel {
  readonly el: HTMLElement;
  /** Where issue 8's downloads menu puts its buttons. */
  readonly downloads: HTMLElement;
  private readonly syncs: ((s: Readonly<StudioState>) => void)[] = [];
  private readonly status: HTMLElement;

  constructor(private readonly opts: PanelOptions) {
    const { store, manifest } = opts;
    const set = (patch: Partial<StudioState>) => store.set(patch);
    const seconds = (frames: number) => `${(frames / manifest.fps).toFixed(1)} s`;

    // --- Generate -------------------------------------------------------------------------
    const action = h('select', { class: 'select', 'data-control': 'action' });
    fillSelect(action, manifest.actions.map((a) => ({ value: a.name, label: displayName(a) })));
    action.addEventListener('change', () => {
      const style = store.get().style;
      const keep = style === 'any' || this.hasEntries(action.value, style);
      set({ action: action.value, style: keep ? style : 'any' });
    });

    const style = h('select', { class: 'select', 'data-control': 'style' });
    style.addEventListener('change', () => set({ style: style.value }));
    const styleField = field('Style', style);
    if (manifest.styles.length === 0) styleField.hidden = true;

    const [lo, hi] = opts.lengthRange;
    const length = h('input', { type: 'range', class: 'range', min: lo, max: hi, step: 1, 'data-control': 'length' });
    const lengthOut = h('output', { class: 'hint' });
    length.addEventListener('input', () => set({ lengthFrames: Number(length.value) }));

    const samples = segmented(
      'Number of samples',
      Array.from({ length: opts.maxSamples }, (_, i) => ({ value: String(i + 1), label: String(i + 1) })),
      (v) => set({ samples: Number(v) }),
    );
    samples.el.dataset.control = 'samples';

    const seed = h('input', { type: 'number', class: 'input mono', min: 0, max: 4294967295, step: 1, inputmode: 'numeric', 'data-control': 'seed' });
    seed.addEventListener('change', () => {
      const v = Number(seed.value);
      if (Number.isInteger(v) && v >= 0 && v <= 4294967295) set({ seed: v });
      else seed.value = String(store.get().seed);
    });
    const dice = iconButton('dice', 'New random seed (R)', 'dice');
    dice.dataset.control = 'dice';
    dice.addEventListener('click', () => opts.onDice());

    // --- View ------------------------------------------------------------------------------
    const view = segmented(
      'View',
      [
        { value: 'samples', label: 'Side by side' },
        { value: 'review_actions', label: 'Every action' },
        { value: 'review_samples', label: 'Many samples' },
      ],
      (v) => set({ view: v as StudioState['view'] }),
    );
    view.el.dataset.control = 'view';

    const camera = segmented(
      'Camera',
      [
        { value: 'orbit', label: 'Orbit' },
        { value: 'follow', label: 'Follow' },
      ],
      (v) => set({ camera: v as StudioState['camera'] }),
    );
    const reset = iconButton('reset', 'Reset view');
    reset.addEventListener('click', () => opts.onResetCamera());

    const overlayToggle = (o: Overlay, label: string) => {
      const t = toggle(label, (on) => {
        const cur = store.get().overlays.filter((x) => x !== o);
        set({ overlays: on ? [...cur, o] : cur });
      });
      t.el.dataset.control = `overlay-${o}`; // on the visible switch (the checkbox itself is hidden)
      this.syncs.push((s) => (t.input.checked = s.overlays.includes(o)));
      return t.el;
    };

    // the foot lock (web/motion/footLock), only where the manifest's motion steps have one
    let footLock: HTMLElement | null = null;
    if (stepSettings(opts.manifest.motion_steps, 'foot_lock')) {
      const t = toggle('Foot lock', (on) => set({ footLock: on }));
      t.el.dataset.control = 'foot-lock';
      t.el.title = 'After decoding, move the body so that a planted foot stays put (off: the decoder\'s own root)';
      this.syncs.push((s) => (t.input.checked = s.footLock));
      footLock = t.el;
    }

    // --- Blend -----------------------------------------------------------------------------
    const filmItems = this.filmOptions();
    const filmA = h('select', { class: 'select', 'data-control': 'film-a' });
    const filmB = h('select', { class: 'select', 'data-control': 'film-b' });
    fillSelect(filmA, filmItems);
    fillSelect(filmB, filmItems);
    filmA.addEventListener('change', () => set({ filmA: valueToFilm(filmA.value) }));
    filmB.addEventListener('change', () => set({ filmB: valueToFilm(filmB.value) }));
    const filmT = h('input', { type: 'range', class: 'range', min: 0, max: 1, step: 0.01, 'data-control': 'film-t', 'aria-label': 'FiLM blend from A to B' });
    const filmTOut = h('output', { class: 'hint mono' });
    filmT.addEventListener('input', () => set({ filmBlend: Number(filmT.value) }));

    const zSeed = h('input', { type: 'number', class: 'input mono', min: 0, max: 4294967295, step: 1, 'data-control': 'z-seed' });
    zSeed.addEventListener('change', () => {
      const v = Number(zSeed.value);
      if (Number.isInteger(v) && v >= 0 && v <= 4294967295) set({ zSeedB: v });
      else zSeed.value = String(store.get().zSeedB);
    });
    const zDice = iconButton('dice', 'New random second seed', 'dice');
    zDice.addEventListener('click', () => opts.onDiceB());
    const zT = h('input', { type: 'range', class: 'range', min: 0, max: 1, step: 0.01, 'data-control': 'z-t', 'aria-label': 'Latent blend between the two seeds' });
    const zTOut = h('output', { class: 'hint mono' });
    zT.addEventListener('input', () => set({ zBlend: Number(zT.value) }));

    // --- Body ------------------------------------------------------------------------------
    const shapeRows = opts.shapes.map((spec) => {
      const r = h('input', { type: 'range', class: 'range', min: spec.min, max: spec.max, step: 0.01, 'data-control': `shape-${spec.name}` });
      const out = h('output', { class: 'hint mono' });
      r.addEventListener('input', () => set({ shape: { ...store.get().shape, [spec.name]: Number(r.value) } }));
      this.syncs.push((s) => {
        const v = s.shape[spec.name] ?? spec.default;
        r.value = String(v);
        out.textContent = (v >= 0 ? '+' : '') + v.toFixed(2);
      });
      return field(displayName({ id: 0, name: spec.name }), r, out);
    });

    this.status = h('div', { class: 'panel-status', role: 'status', 'aria-live': 'polite' });
    this.downloads = h('div', { class: 'downloads', 'data-slot': 'downloads' });

    const about = iconButton('info', 'About UM-CVAE', 'about-btn');
    about.addEventListener('click', () => opts.onAbout());
    const collapse = iconButton('menu', 'Show or hide the controls', 'collapse-btn');
    collapse.setAttribute('aria-expanded', 'true');
    collapse.addEventListener('click', () => {
      const open = this.el.classList.toggle('collapsed') === false;
      collapse.setAttribute('aria-expanded', String(open));
    });

    // Phones start with the panel folded, so the first thing a visitor sees is the motion.
    const startFolded = typeof matchMedia === 'function' && matchMedia('(max-width: 760px)').matches;
    const trained = manifest.model?.trained !== false;
    this.el = h(
      'aside',
      { class: 'panel', 'aria-label': 'Controls' },
      h(
        'header',
        { class: 'panel-header' },
        h('div', { class: 'brand' }, h('div', { class: 'brand-mark', 'aria-hidden': 'true' }), h('div', {}, h('h1', {}, 'Motion Studio'), h('p', { class: 'brand-sub' }, 'UM-CVAE · ECCV 2022'))),
        h('div', { class: 'header-actions' }, about, collapse),
      ),
      h(
        'div',
        { class: 'panel-body' },
        trained ? null : h('p', { class: 'notice' }, 'Preview model: this export comes from an untrained network, so motions are not meaningful yet.'),
        section(
          'Generate',
          field('Action', action),
          styleField,
          field('Length', length, lengthOut),
          field('Samples', samples.el),
          field('Seed', h('div', { class: 'seed-row' }, seed, dice)),
        ),
        section('View', view.el, h('div', { class: 'row' }, camera.el, reset), h('div', { class: 'toggles' }, overlayToggle('mesh', 'Body'), overlayToggle('skel', 'Skeleton'), overlayToggle('trails', 'Trails'), footLock)),
        section(
          'Blend FiLM (γ, β)',
          field('Source A', filmA),
          field('Source B', filmB),
          field('A → B', filmT, filmTOut),
          h('p', { class: 'help' }, 'Drag to blend the modulation of two bank entries or actions: watch one action turn into another.'),
        ),
        section('Blend latent z', field('Second seed', h('div', { class: 'seed-row' }, zSeed, zDice)), field('Seed → second seed', zT, zTOut)),
        opts.shapes.length > 0 ? section('Body shape', ...shapeRows) : null,
        section('Share and export', this.downloads),
      ),
      h('footer', { class: 'panel-footer' }, this.status),
    );

    this.syncs.push((s) => {
      action.value = s.action;
      fillSelect(
        style,
        [{ value: 'any', label: 'Any style' }, ...manifest.styles.map((st) => ({ value: st.name, label: displayName(st), disabled: !this.hasEntries(s.action, st.name) }))],
      );
      style.value = s.style;
      length.value = String(s.lengthFrames);
      lengthOut.textContent = `${s.lengthFrames} frames · ${seconds(s.lengthFrames)}`;
      samples.set(String(s.samples));
      for (const b of samples.el.querySelectorAll('button')) b.disabled = s.view !== 'samples' && s.view !== 'teach';
      if (document.activeElement !== seed) seed.value = String(s.seed);
      view.set(s.view);
      camera.set(s.camera);
      filmA.value = filmToValue(s.filmA);
      filmB.value = filmToValue(s.filmB);
      filmT.value = String(s.filmBlend);
      filmTOut.textContent = s.filmBlend.toFixed(2);
      if (document.activeElement !== zSeed) zSeed.value = String(s.zSeedB);
      zT.value = String(s.zBlend);
      zTOut.textContent = s.zBlend.toFixed(2);
    });
    store.subscribe((s) => this.sync(s));
    this.sync(store.get());
    if (startFolded) {
      this.el.classList.add('collapsed');
      collapse.setAttribute('aria-expanded', 'false');
    }
  }

  /** Text in the panel footer (model info, decode time). */
  setStatus(text: string): void {
    this.status.textContent = text;
  }

  private sync(s: Readonly<StudioState>): void {
    for (const f of this.syncs) f(s);
  }

  private hasEntries(actionName: string, styleName: string): boolean {
    const m = this.opts.manifest;
    const a = m.actions.findIndex((x) => x.name === actionName);
    const st = m.styles.findIndex((x) => x.name === styleName);
    return m.film_bank.entries.some((e) => e.action === a && e.style === st);
  }

  private filmOptions(): (Option | OptionGroup)[] {
    const m = this.opts.manifest;
    const items: (Option | OptionGroup)[] = [{ value: 'auto', label: 'Chosen action (random entry)' }];
    items.push({ label: 'Random entry of', options: m.actions.map((a) => ({ value: `action:${a.name}`, label: displayName(a) })) });
    for (const a of m.actions) {
      const options: Option[] = [];
      m.film_bank.entries.forEach((e, i) => {
        if (e.action !== a.id) return;
        const st = m.styles[e.style];
        options.push({ value: `entry:${i}`, label: `#${i}${st ? ` · ${displayName(st)}` : ''} · ${e.clip}` });
      });
      if (options.length > 0) items.push({ label: `Bank entries: ${displayName(a)}`, options });
    }
    return items;
  }
}
