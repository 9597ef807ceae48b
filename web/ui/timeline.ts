/**
 * The sequence timeline under the stage: one block per segment (width by length) with its
 * action, style, length and optional bank entry; add and remove; reorder by dragging a block or
 * from the keyboard (a focused block: Alt or Shift + left / right moves it, Delete removes it);
 * the transition length and easing. A playhead shows which segment plays, and the bodies' labels
 * name that segment (`labels`). Every edit goes to the store as a new `sequence`. `toggle` (for
 * the control panel) starts a sequence from the current motion or goes back to single clips; the
 * timeline itself is hidden while there is no sequence, so the page's layout is as before.
 */
import './timeline.css';
import { displayName, type Manifest } from '../generator/manifest';
import { DEFAULT_EASING, DEFAULT_TRANSITION, EASINGS, SEGMENT_FRAMES, TRANSITION_FRAMES, type Easing } from '../generator/sequenceSpec';
import type { PlaybackClock } from '../viewer/clock';
import { h } from './dom';
import { addSegment, canAdd, moveSegment, removeSegment, segmentAt, setTransition, totalFrames, typeEntry, typeLength, updateSegment, type TypedEdit } from './sequenceEdit';
import { DEFAULT_SEGMENT_FRAMES, type SegmentState, type SequenceState } from './sequenceLink';
import type { StateStore } from './store';

export interface TimelineOptions {
  readonly store: StateStore;
  readonly manifest: Manifest;
  readonly clock: PlaybackClock;
  /** the label elements of the bodies on stage (their title follows the playing segment) */
  readonly labels: () => Iterable<HTMLElement>;
}

function select(values: readonly { value: string; label: string }[], current: string, aria: string, control: string): HTMLSelectElement {
  const el = h('select', { class: 'select compact', 'aria-label': aria, 'data-control': control });
  for (const v of values) el.append(h('option', { value: v.value }, v.label));
  el.value = current;
  return el;
}

export class Timeline {
  readonly el: HTMLElement;
  private readonly strip: HTMLElement;
  private readonly playhead: HTMLElement;
  readonly toggle: HTMLButtonElement;
  private readonly add: HTMLButtonElement;
  private readonly transition: HTMLInputElement;
  private readonly transitionOut: HTMLOutputElement;
  private readonly easing: HTMLSelectElement;
  private readonly total: HTMLElement;
  private readonly why: HTMLElement;
  private blocks: HTMLElement[] = [];
  private playing = -1;
  private dragFrom = -1;

  constructor(private readonly o: TimelineOptions) {
    const { store } = o;
    this.toggle = h('button', { type: 'button', class: 'button', 'data-control': 'compose-sequence', title: 'Chain actions into one continuous motion' }, 'Compose a sequence');
    this.toggle.addEventListener('click', () => {
      const s = store.get();
      if (s.sequence) store.set({ sequence: null });
      else {
        const first: SegmentState = { action: s.action, frames: Math.max(SEGMENT_FRAMES[0], Math.min(SEGMENT_FRAMES[1], s.lengthFrames)), style: s.style, entry: null };
        const next = o.manifest.actions.find((a) => a.name !== s.action)?.name ?? s.action;
        store.set({ sequence: addSegment({ segments: [first], transition: DEFAULT_TRANSITION, easing: DEFAULT_EASING }, { action: next, frames: DEFAULT_SEGMENT_FRAMES, style: 'any', entry: null }) });
      }
    });
    this.add = h('button', { type: 'button', class: 'button', 'data-control': 'add-segment', title: 'Add a segment at the end' }, '+ Segment');
    this.add.addEventListener('click', () => this.edit((q) => addSegment(q, { ...(q.segments.at(-1) as SegmentState), entry: null })));
    const [tLo, tHi] = TRANSITION_FRAMES;
    this.transition = h('input', { type: 'range', class: 'range', min: tLo, max: tHi, step: 1, value: DEFAULT_TRANSITION, 'aria-label': 'Transition length (frames)', 'data-control': 'transition' });
    this.transitionOut = h('output', { class: 'mono readout-small' });
    this.transition.addEventListener('input', () => this.edit((q) => setTransition(q, Number(this.transition.value))));
    this.easing = select(EASINGS.map((e) => ({ value: e, label: e === 'smooth' ? 'Eased' : 'Linear' })), DEFAULT_EASING, 'Transition easing', 'easing');
    this.easing.addEventListener('change', () => this.edit((q) => ({ ...q, easing: this.easing.value as Easing })));
    this.total = h('span', { class: 'mono readout-small', 'data-role': 'sequence-total' });
    this.why = h('span', { class: 'readout-small', role: 'status', 'data-role': 'sequence-why', hidden: true });
    this.strip = h('div', { class: 'seq-strip', role: 'list', 'aria-label': 'Segments' });
    this.playhead = h('div', { class: 'seq-playhead', 'aria-hidden': 'true' });
    const controls = h('div', { class: 'seq-controls' }, h('b', {}, 'Sequence'), this.add, h('label', { class: 'seq-tr' }, 'Transition', this.transition, this.transitionOut), this.easing, this.total, this.why);
    this.el = h('section', { class: 'sequence', 'aria-label': 'Sequence timeline', 'data-control': 'sequence' }, h('div', { class: 'seq-track' }, this.strip, this.playhead), controls);
    store.subscribe((s, changed) => {
      if (changed.has('sequence')) this.render(s.sequence);
    });
    this.render(store.get().sequence);
  }

  private edit(change: (q: SequenceState) => SequenceState): void {
    const q = this.o.store.get().sequence;
    if (q) this.o.store.set({ sequence: change(q) });
  }

  /** A typed field's edit: the store gets what is used, the field shows it (also when the
   * sequence is unchanged, so nothing re-renders), and the timeline says why it differs. */
  private typed(field: HTMLInputElement, change: (q: SequenceState) => TypedEdit): void {
    const q = this.o.store.get().sequence;
    if (!q) return;
    const r = change(q);
    this.why.textContent = r.why ?? '';
    this.why.hidden = r.why === null;
    this.o.store.set({ sequence: r.seq });
    field.value = r.shown;
  }

  private render(seq: SequenceState | null): void {
    this.toggle.textContent = seq ? 'Back to single clips' : 'Compose a sequence';
    this.el.hidden = seq === null;
    this.playing = -1;
    if (!seq) {
      this.strip.replaceChildren();
      this.blocks = [];
      return;
    }
    const focused = this.blocks.findIndex((b) => b.contains(document.activeElement));
    this.blocks = seq.segments.map((s, k) => this.block(s, k, seq.segments.length));
    this.strip.replaceChildren(...this.blocks);
    if (focused >= 0) (this.blocks[Math.min(focused, this.blocks.length - 1)] as HTMLElement).focus();
    this.add.disabled = !canAdd(seq);
    this.transition.value = String(seq.transition);
    this.transitionOut.textContent = `${seq.transition} fr`;
    this.easing.value = seq.easing;
    const frames = totalFrames(seq);
    this.total.textContent = `${frames} frames · ${(frames / this.o.manifest.fps).toFixed(1)} s`;
  }

  private block(s: SegmentState, k: number, n: number): HTMLElement {
    const { manifest } = this.o;
    const action = select(manifest.actions.map((a) => ({ value: a.name, label: displayName(a) })), s.action, `Segment ${k + 1} action`, 'segment-action');
    action.addEventListener('change', () => this.edit((q) => updateSegment(q, k, { action: action.value, entry: null })));
    const style = select([{ value: 'any', label: 'Any style' }, ...manifest.styles.map((st) => ({ value: st.name, label: displayName(st) }))], s.style, `Segment ${k + 1} style`, 'segment-style');
    style.addEventListener('change', () => this.edit((q) => updateSegment(q, k, { style: style.value, entry: null })));
    const frames = h('input', { type: 'number', class: 'input compact', min: SEGMENT_FRAMES[0], max: SEGMENT_FRAMES[1], step: 1, value: s.frames, 'aria-label': `Segment ${k + 1} length (frames)`, 'data-control': 'segment-frames' });
    frames.addEventListener('change', () => this.typed(frames, (q) => typeLength(q, k, frames.value)));
    const entry = h('input', { type: 'number', class: 'input compact', min: 0, max: manifest.film_bank.count - 1, step: 1, placeholder: 'auto', value: s.entry ?? '', 'aria-label': `Segment ${k + 1} bank entry (empty: a random one)`, 'data-control': 'segment-entry' });
    entry.addEventListener('change', () => this.typed(entry, (q) => typeEntry(q, k, entry.value, manifest.film_bank.count)));
    const button = (text: string, title: string, control: string, disabled: boolean, act: () => void) => {
      const b = h('button', { type: 'button', class: 'icon-mini', title, 'aria-label': title, 'data-control': control, disabled }, text);
      b.addEventListener('click', act);
      return b;
    };
    const tools = h(
      'div',
      { class: 'seq-tools' },
      button('◀', `Move segment ${k + 1} earlier`, 'segment-earlier', k === 0, () => this.edit((q) => moveSegment(q, k, k - 1))),
      button('▶', `Move segment ${k + 1} later`, 'segment-later', k === n - 1, () => this.edit((q) => moveSegment(q, k, k + 1))),
      button('✕', `Remove segment ${k + 1}`, 'segment-remove', n <= 1, () => this.edit((q) => removeSegment(q, k))),
    );
    const el = h('div', { class: 'seq-block', role: 'listitem', tabindex: 0, draggable: 'true', 'data-segment': k, 'aria-label': `Segment ${k + 1}: ${s.action}, ${s.frames} frames (Alt+arrows move it, Delete removes it)` }, h('span', { class: 'seq-index mono' }, String(k + 1)), action, style, h('div', { class: 'seq-row' }, frames, entry), tools);
    el.style.flexGrow = String(s.frames);
    el.addEventListener('keydown', (e) => {
      if (e.target !== el) return; // the block's own fields keep their keys
      const move = (e.altKey || e.shiftKey) && (e.key === 'ArrowLeft' || e.key === 'ArrowRight');
      if (move) this.edit((q) => moveSegment(q, k, k + (e.key === 'ArrowLeft' ? -1 : 1)));
      else if (e.key === 'Delete' || e.key === 'Backspace') this.edit((q) => removeSegment(q, k));
      else return;
      e.preventDefault();
      e.stopPropagation();
      const to = move ? Math.max(0, Math.min(n - 1, k + (e.key === 'ArrowLeft' ? -1 : 1))) : Math.min(k, this.blocks.length - 1);
      this.blocks[to]?.focus();
    });
    el.addEventListener('dragstart', (e) => {
      this.dragFrom = k;
      e.dataTransfer?.setData('text/plain', String(k));
      if (e.dataTransfer) e.dataTransfer.effectAllowed = 'move';
    });
    el.addEventListener('dragover', (e) => {
      if (this.dragFrom < 0) return;
      e.preventDefault();
      el.dataset.dropTarget = 'true';
    });
    el.addEventListener('dragleave', () => delete el.dataset.dropTarget);
    el.addEventListener('drop', (e) => {
      e.preventDefault();
      delete el.dataset.dropTarget;
      const from = this.dragFrom;
      this.dragFrom = -1;
      if (from >= 0) this.edit((q) => moveSegment(q, from, k));
    });
    el.addEventListener('dragend', () => (this.dragFrom = -1));
    return el;
  }

  /** Follows the clock on its own animation frames (after the render loop's, same frame). */
  start(): void {
    const tick = () => {
      this.update();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  /** Per animation frame: the playhead, the playing segment, and the bodies' labels. */
  update(): void {
    const seq = this.o.store.get().sequence;
    if (!seq) return;
    const { clock, manifest } = this.o;
    const frames = totalFrames(seq);
    if (clock.frames !== frames) return; // the sequence on stage is not this one yet
    const frame = clock.frame;
    this.playhead.style.left = `${(100 * (frame + 0.5)) / frames}%`;
    const k = segmentAt(seq, frame);
    if (k !== this.playing) {
      this.playing = k;
      this.blocks.forEach((b, i) => (b.dataset.playing = String(i === k)));
    }
    // A new generation rebuilds the labels: each frame checks their text (no write when unchanged).
    const s = seq.segments[k] as SegmentState;
    const a = manifest.actions.find((x) => x.name === s.action);
    const st = manifest.styles.find((x) => x.name === s.style);
    const text = { b: a ? displayName(a) : s.action, '.style': st ? ` · ${displayName(st)}` : '', '.sub': `segment ${k + 1} / ${seq.segments.length}` };
    for (const label of this.o.labels()) {
      for (const [sel, value] of Object.entries(text)) {
        const part = label.querySelector(sel);
        if (part && part.textContent !== value) part.textContent = value;
      }
    }
    this.el.dataset.playing = String(k);
  }
}
