/**
 * The FiLM bank as a map (web/generator/bankMap): one point per bank entry, coloured by action,
 * the other styles faded when a style is picked. Hovering names the entry; a click plays it; a
 * drag from one point to another blends the two (then the handle on their segment sets the
 * blend); the current samples' entries are ringed in their colours. Keyboard: arrows move a
 * cursor to the nearest point that way, Enter plays it, B blends toward it. The points are drawn
 * once into a layer; a pointer move redraws only the marks over it.
 */
import type { BankMap } from '../generator/bankMap';
import type { BankEntry } from '../generator/manifest';
import { h } from '../ui/dom';
import { SAMPLE_COLORS } from '../viewer/viewer';
import { fitCanvas } from './canvas';
import { alongSegment, fitPoints, nearestInDirection, nearestPoint, screenPoints } from './mapGeometry';

const SNAP_PX = 14;
const DRAG_PX = 6;

export interface BankMapOptions {
  readonly map: BankMap;
  readonly entries: readonly BankEntry[];
  readonly colors: readonly string[];
  /** "#12 Walk · Normal · clip" */
  readonly describe: (index: number) => string;
  readonly onPlay: (index: number) => void;
  readonly onBlend: (a: number, b: number, t: number) => void;
  readonly onBlendT: (t: number) => void;
  readonly onSettle: () => void;
}

/** What the map marks: the entries of the samples on screen, and the blend (A, B, t) when there is one. */
export interface MapMarks {
  readonly samples: readonly (readonly number[])[];
  readonly blend: { readonly a: number; readonly b: number; readonly t: number } | null;
}

type Drag = { kind: 'link'; from: number; to: number; x: number; y: number; moved: boolean; x0: number; y0: number } | { kind: 'handle' };

export class BankMapView {
  readonly el: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  private readonly layer = document.createElement('canvas');
  private readonly tip = h('div', { class: 'teach-tip', role: 'status', hidden: true });
  private screen: Float32Array = new Float32Array(0);
  private style: number | null = null;
  private marks: MapMarks = { samples: [], blend: null };
  private hover = -1;
  private cursor = -1;
  private drag: Drag | null = null;
  private size = { w: 0, h: 0 };

  constructor(private readonly o: BankMapOptions) {
    this.canvas = h('canvas', { class: 'teach-map', tabindex: 0, 'data-control': 'bank-map', role: 'application', 'aria-label': 'FiLM bank map: arrow keys pick an entry, Enter plays it, B blends toward it' });
    this.el = h('div', { class: 'teach-map-box' }, this.canvas, this.tip);
    const c = this.canvas;
    c.addEventListener('pointerdown', (e) => this.down(e));
    c.addEventListener('pointermove', (e) => this.moveTo(e));
    c.addEventListener('pointerup', (e) => this.up(e));
    c.addEventListener('pointercancel', () => {
      this.drag = null;
      this.draw();
    });
    c.addEventListener('pointerleave', () => {
      if (!this.drag) this.setHover(-1);
    });
    c.addEventListener('keydown', (e) => this.key(e));
    new ResizeObserver(() => this.relayout()).observe(c);
  }

  get dragging(): boolean {
    return this.drag !== null;
  }

  /** Fades the entries of other styles (null: every style shows). */
  setStyle(style: number | null): void {
    this.style = style;
    this.paintLayer();
    this.draw();
  }

  setMarks(marks: MapMarks): void {
    this.marks = marks;
    if (!this.drag) this.draw();
  }

  /** Entry i's place on the page in client pixels (tests and the page bench point there). */
  clientPoint(i: number): { x: number; y: number } | null {
    if (2 * i + 1 >= this.screen.length) return null;
    const r = this.canvas.getBoundingClientRect();
    return { x: r.left + (this.screen[2 * i] as number), y: r.top + (this.screen[2 * i + 1] as number) };
  }

  private visible = (i: number) => this.style === null || this.o.entries[i]?.style === this.style;

  private local(e: PointerEvent): { x: number; y: number } {
    const r = this.canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  }

  private handleAt(x: number, y: number): boolean {
    const b = this.marks.blend;
    if (!b) return false;
    const p = this.handlePoint(b);
    return Math.hypot(p.x - x, p.y - y) <= SNAP_PX;
  }

  private handlePoint(b: { a: number; b: number; t: number }): { x: number; y: number } {
    const s = this.screen;
    return { x: (s[2 * b.a] as number) + b.t * ((s[2 * b.b] as number) - (s[2 * b.a] as number)), y: (s[2 * b.a + 1] as number) + b.t * ((s[2 * b.b + 1] as number) - (s[2 * b.a + 1] as number)) };
  }

  private down(e: PointerEvent): void {
    if (e.button !== 0) return;
    const { x, y } = this.local(e);
    this.canvas.focus({ preventScroll: true });
    if (this.handleAt(x, y)) {
      this.canvas.setPointerCapture(e.pointerId);
      this.drag = { kind: 'handle' };
      return;
    }
    const i = nearestPoint(this.screen, x, y, SNAP_PX, this.visible);
    if (i < 0) return;
    this.canvas.setPointerCapture(e.pointerId);
    this.drag = { kind: 'link', from: i, to: -1, x, y, x0: x, y0: y, moved: false };
    this.cursor = i;
  }

  private moveTo(e: PointerEvent): void {
    const { x, y } = this.local(e);
    const d = this.drag;
    if (d?.kind === 'handle') {
      const b = this.marks.blend!;
      const s = this.screen;
      const t = Math.round(alongSegment(s[2 * b.a] as number, s[2 * b.a + 1] as number, s[2 * b.b] as number, s[2 * b.b + 1] as number, x, y) * 100) / 100;
      this.marks = { ...this.marks, blend: { ...b, t } };
      this.draw();
      this.o.onBlendT(t);
      return;
    }
    if (d?.kind === 'link') {
      d.x = x;
      d.y = y;
      d.moved ||= Math.hypot(x - d.x0, y - d.y0) > DRAG_PX;
      d.to = d.moved ? nearestPoint(this.screen, x, y, SNAP_PX, this.visible, d.from) : -1;
      this.setHover(d.to >= 0 ? d.to : d.from);
      return;
    }
    this.setHover(nearestPoint(this.screen, x, y, SNAP_PX, this.visible));
  }

  private up(e: PointerEvent): void {
    const d = this.drag;
    this.drag = null;
    if (d?.kind === 'link') {
      this.moveTo(e);
      if (!d.moved) this.o.onPlay(d.from);
      else if (d.to >= 0) this.o.onBlend(d.from, d.to, 0.5);
    }
    this.draw();
    if (d) this.o.onSettle();
  }

  private key(e: KeyboardEvent): void {
    const dirs: Record<string, [number, number]> = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
    const dir = dirs[e.key];
    if (dir) {
      const from = this.cursor >= 0 ? this.cursor : (this.marks.samples[0]?.[0] ?? 0);
      const next = nearestInDirection(this.screen, from, dir[0], dir[1], this.visible);
      this.cursor = next >= 0 ? next : from;
      this.setHover(this.cursor);
    } else if ((e.key === 'Enter' || e.key === ' ') && this.cursor >= 0) {
      this.o.onPlay(this.cursor);
    } else if ((e.key === 'b' || e.key === 'B') && this.cursor >= 0) {
      const a = this.marks.samples[0]?.[0] ?? this.cursor;
      if (a !== this.cursor) this.o.onBlend(a, this.cursor, 0.5);
    } else return;
    e.preventDefault();
    e.stopPropagation(); // the page's arrows, space and R mean other things
  }

  private setHover(i: number): void {
    this.hover = i;
    this.canvas.style.cursor = i >= 0 || this.drag ? 'pointer' : 'default';
    this.tip.hidden = i < 0;
    if (i >= 0) {
      this.tip.textContent = this.o.describe(i);
      const x = this.screen[2 * i] as number;
      const y = this.screen[2 * i + 1] as number;
      const right = x > this.size.w * 0.6;
      this.tip.style.left = right ? '' : `${Math.round(x + 12)}px`;
      this.tip.style.right = right ? `${Math.round(this.size.w - x + 12)}px` : '';
      this.tip.style.top = `${Math.round(Math.max(4, y - 30))}px`;
    }
    this.draw();
  }

  private relayout(): void {
    const w = this.canvas.clientWidth;
    const height = this.canvas.clientHeight;
    if (w === 0 || height === 0) return;
    this.size = { w, h: height };
    this.screen = screenPoints(this.o.map.points, fitPoints(this.o.map.points, w, height, 14));
    this.paintLayer();
    this.draw();
  }

  /** Every point, once per size or style change. */
  private paintLayer(): void {
    const { w, h: height } = this.size;
    if (w === 0) return;
    const ratio = Math.min(2, window.devicePixelRatio || 1);
    this.layer.width = Math.round(w * ratio);
    this.layer.height = Math.round(height * ratio);
    const ctx = this.layer.getContext('2d') as CanvasRenderingContext2D;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    const s = this.screen;
    for (const pass of [false, true]) {
      for (let i = 0; i < this.o.map.count; i++) {
        if (this.visible(i) !== pass) continue;
        ctx.globalAlpha = pass ? 0.9 : 0.12;
        ctx.fillStyle = this.o.colors[this.o.entries[i]?.action ?? 0] ?? '#98a1b3';
        ctx.beginPath();
        ctx.arc(s[2 * i] as number, s[2 * i + 1] as number, pass ? 2.6 : 2, 0, 2 * Math.PI);
        ctx.fill();
      }
    }
    ctx.globalAlpha = 1;
  }

  private ring(ctx: CanvasRenderingContext2D, i: number, color: string, r: number, width = 2): void {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath();
    ctx.arc(this.screen[2 * i] as number, this.screen[2 * i + 1] as number, r, 0, 2 * Math.PI);
    ctx.stroke();
  }

  private draw(): void {
    const { ctx, w, h: height } = fitCanvas(this.canvas);
    ctx.clearRect(0, 0, w, height);
    ctx.drawImage(this.layer, 0, 0, w, height);
    const s = this.screen;
    if (s.length === 0) return;
    const b = this.marks.blend;
    if (b) {
      ctx.strokeStyle = 'rgba(232, 236, 244, 0.7)';
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(s[2 * b.a] as number, s[2 * b.a + 1] as number);
      ctx.lineTo(s[2 * b.b] as number, s[2 * b.b + 1] as number);
      ctx.stroke();
      this.ring(ctx, b.b, '#e8ecf4', 7, 1.5);
      const p = this.handlePoint(b);
      ctx.fillStyle = '#f2a65a';
      ctx.strokeStyle = '#e8ecf4';
      ctx.beginPath();
      ctx.arc(p.x, p.y, 6, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    ctx.font = '600 11px system-ui, sans-serif';
    this.marks.samples.forEach((rows, k) => {
      const color = SAMPLE_COLORS[k % SAMPLE_COLORS.length] as string;
      for (const i of rows) {
        const r = 7 + 2 * (k % 3);
        this.ring(ctx, i, 'rgba(15, 17, 21, 0.85)', r, 5);
        this.ring(ctx, i, color, r, 2.5);
        ctx.fillStyle = color;
        ctx.fillText(String(k + 1), (s[2 * i] as number) + r + 2, (s[2 * i + 1] as number) - r + 2);
      }
    });
    const d = this.drag;
    if (d?.kind === 'link' && d.moved) {
      ctx.strokeStyle = '#f2a65a';
      ctx.setLineDash([4, 3]);
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(s[2 * d.from] as number, s[2 * d.from + 1] as number);
      ctx.lineTo(d.to >= 0 ? (s[2 * d.to] as number) : d.x, d.to >= 0 ? (s[2 * d.to + 1] as number) : d.y);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    if (this.hover >= 0) this.ring(ctx, this.hover, '#e8ecf4', 5, 1.5);
    if (this.cursor >= 0 && document.activeElement === this.canvas) this.ring(ctx, this.cursor, '#7fb0ff', 9, 1.5);
  }
}
