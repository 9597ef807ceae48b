/**
 * The latent pad: a square where the seed's z sits at the centre and the point is z moved along
 * the pad's two directions (web/generator/latentPad), +-extent standard deviations each way.
 * Pointer events (mouse, pen, touch) drag the point; with the pad focused the arrow keys move it
 * (Shift: five times as far) and Home brings it back. Moves reach `onMove` at most once per
 * animation frame; the studio's regeneration throttle paces the decoder from there.
 */
import { h } from '../ui/dom';
import type { PadPoint } from '../ui/padLink';
import { fitCanvas } from './canvas';

const STEP = 0.1;
const MARGIN = 14;

export interface LatentPadOptions {
  readonly extent: number;
  readonly onMove: (p: PadPoint) => void;
  /** the pointer let go (or a key moved the point): the time to refresh what is costly */
  readonly onSettle: () => void;
}

const round = (x: number) => Math.round(x * 100) / 100 || 0;

export class LatentPadView {
  readonly el: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  private readonly readout = h('output', { class: 'teach-readout mono' });
  private point: PadPoint = { u: 0, v: 0 };
  private queued: PadPoint | null = null;
  dragging = false;

  constructor(private readonly o: LatentPadOptions) {
    this.canvas = h('canvas', { class: 'teach-pad', tabindex: 0, role: 'application', 'aria-roledescription': 'latent pad', 'data-control': 'latent-pad', 'aria-label': 'Latent pad: move z along two directions (arrow keys; Home: back to the seed\u2019s z)' });
    const centre = h('button', { type: 'button', class: 'button', 'data-control': 'pad-centre' }, 'Back to the seed\u2019s z');
    centre.addEventListener('click', () => this.move({ u: 0, v: 0 }, true));
    this.el = h('div', { class: 'teach-pad-box' }, this.canvas, h('div', { class: 'teach-pad-foot' }, this.readout, centre));
    const c = this.canvas;
    c.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      c.setPointerCapture(e.pointerId);
      c.focus({ preventScroll: true });
      this.dragging = true;
      this.move(this.fromPointer(e), false);
    });
    c.addEventListener('pointermove', (e) => {
      if (this.dragging) this.move(this.fromPointer(e), false);
    });
    const end = () => {
      if (!this.dragging) return;
      this.dragging = false;
      this.o.onSettle();
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener('keydown', (e) => {
      const step = e.shiftKey ? 5 * STEP : STEP;
      const { u, v } = this.queued ?? this.point;
      const next = e.key === 'ArrowLeft' ? { u: u - step, v } : e.key === 'ArrowRight' ? { u: u + step, v } : e.key === 'ArrowUp' ? { u, v: v + step } : e.key === 'ArrowDown' ? { u, v: v - step } : e.key === 'Home' ? { u: 0, v: 0 } : null;
      if (!next) return;
      e.preventDefault();
      e.stopPropagation(); // the page's arrows step the clock; here they move the point
      this.move(next, true);
    });
    new ResizeObserver(() => this.draw()).observe(c);
  }

  /** The point as the store has it. */
  set(p: PadPoint): void {
    if (p.u === this.point.u && p.v === this.point.v) return;
    this.point = p;
    this.draw();
  }

  /** Where (u, v) is on the page, in client pixels (tests and the page bench drag there). */
  clientPoint(p: PadPoint = this.point): { x: number; y: number } {
    const r = this.canvas.getBoundingClientRect();
    const half = (Math.min(r.width, r.height) - 2 * MARGIN) / 2;
    return { x: r.left + r.width / 2 + (p.u / this.o.extent) * half, y: r.top + r.height / 2 - (p.v / this.o.extent) * half };
  }

  private fromPointer(e: PointerEvent): PadPoint {
    const r = this.canvas.getBoundingClientRect();
    const half = (Math.min(r.width, r.height) - 2 * MARGIN) / 2;
    return { u: ((e.clientX - r.left - r.width / 2) / half) * this.o.extent, v: (-(e.clientY - r.top - r.height / 2) / half) * this.o.extent };
  }

  private move(p: PadPoint, settle: boolean): void {
    const E = this.o.extent;
    const clamped = { u: round(Math.max(-E, Math.min(E, p.u))), v: round(Math.max(-E, Math.min(E, p.v))) };
    const first = this.queued === null;
    this.queued = clamped;
    this.point = clamped;
    this.draw();
    if (settle) {
      this.queued = null;
      this.o.onMove(clamped);
      this.o.onSettle();
      return;
    }
    if (first) {
      requestAnimationFrame(() => {
        const q = this.queued;
        this.queued = null;
        if (q) this.o.onMove(q);
      });
    }
  }

  private draw(): void {
    const { ctx, w, h: height } = fitCanvas(this.canvas);
    const E = this.o.extent;
    const cx = w / 2;
    const cy = height / 2;
    const half = (Math.min(w, height) - 2 * MARGIN) / 2;
    ctx.clearRect(0, 0, w, height);
    if (half <= 0) return; // not laid out yet
    ctx.strokeStyle = '#272c37';
    ctx.lineWidth = 1;
    for (let s = 1; s <= E; s++) {
      ctx.beginPath();
      ctx.arc(cx, cy, (s / E) * half, 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.strokeStyle = '#323846';
    ctx.beginPath();
    ctx.moveTo(cx - half, cy);
    ctx.lineTo(cx + half, cy);
    ctx.moveTo(cx, cy - half);
    ctx.lineTo(cx, cy + half);
    ctx.stroke();
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = '#6b7385';
    ctx.fillText('d\u2081 \u2192', cx + half - 26, cy - 6);
    ctx.fillText('d\u2082 \u2191', cx + 6, cy - half + 10);
    for (let s = 1; s <= E; s++) ctx.fillText(`${s}\u03c3`, cx + (s / E) * half - 12, cy + 14);
    ctx.fillStyle = '#98a1b3';
    ctx.beginPath();
    ctx.arc(cx, cy, 3, 0, 2 * Math.PI);
    ctx.fill();
    const px = cx + (this.point.u / E) * half;
    const py = cy - (this.point.v / E) * half;
    ctx.strokeStyle = 'rgba(242, 166, 90, 0.55)';
    ctx.setLineDash([3, 3]);
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(px, py);
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillStyle = 'rgba(242, 166, 90, 0.25)';
    ctx.beginPath();
    ctx.arc(px, py, 12, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = '#f2a65a';
    ctx.strokeStyle = '#e8ecf4';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(px, py, 6, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    const text = `z + ${this.point.u.toFixed(2)}\u03c3 d\u2081 + ${this.point.v.toFixed(2)}\u03c3 d\u2082`;
    this.readout.textContent = text; // an <output>: read out as it changes
  }
}
