/**
 * Small multiples of the "see inside" view: one decoded batch as a row of stick figures on one
 * canvas, played in place on the stage's clock (the same z under every action, or one action
 * under several z). Each figure's joints are computed once per batch (jointCurves.inPlaceJoints);
 * a frame redraws only when the whole frame index changes.
 */
import type { GeneratedMotions } from '../generator/client';
import type { Manifest } from '../generator/manifest';
import { h } from '../ui/dom';
import { fitCanvas } from './canvas';
import { inPlaceJoints } from './jointCurves';

/** The camera turned this far round the vertical (radians): a three-quarter view reads depth. */
const YAW = 0.5;
const BODY_M = 2.0;

interface Figure {
  readonly joints: Float32Array;
  readonly label: string;
  readonly color: string;
}

export class SmallMultiples {
  readonly el: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  private figures: Figure[] = [];
  private frames = 1;
  private lastFrame = -1;
  private readonly rest: number[];
  /** the joint the head dot sits on: the skeleton's "head", else its last joint */
  private readonly head: number;

  constructor(private readonly manifest: Manifest, title: string, caption: string, control: string, private readonly columns: number) {
    this.rest = manifest.skeleton.rest_joints_m.flat();
    const head = manifest.skeleton.joints.indexOf('head');
    this.head = head >= 0 ? head : manifest.skeleton.joints.length - 1;
    this.canvas = h('canvas', { class: 'teach-multiples', 'data-control': control, role: 'img', 'aria-label': title });
    this.el = h('figure', { class: 'teach-figure' }, h('figcaption', {}, h('b', {}, title), ' ', caption), this.canvas);
    new ResizeObserver(() => this.draw(Math.max(0, this.lastFrame))).observe(this.canvas);
  }

  /** A decoded batch with one label and colour per sample (null: waiting for one). */
  show(motions: GeneratedMotions | null, labels: readonly string[], colors: readonly string[]): void {
    this.el.dataset.state = motions ? 'ready' : 'waiting';
    if (!motions) return;
    const { parents } = this.manifest.skeleton;
    this.frames = motions.dims[1];
    this.figures = Array.from({ length: motions.dims[0] }, (_, b) => ({
      joints: inPlaceJoints(motions.data, motions.dims, b, this.rest, parents),
      label: labels[b] ?? '',
      color: colors[b] ?? '#d9c4ae',
    }));
    this.lastFrame = -1;
  }

  /** Draws the figures at the stage's frame (call every animation frame; cheap when it has not moved). */
  frame(frame: number): void {
    const f = Math.min(this.frames - 1, Math.max(0, Math.round(frame) % Math.max(1, this.frames)));
    if (f === this.lastFrame || this.figures.length === 0) return;
    this.draw(f);
  }

  private draw(f: number): void {
    this.lastFrame = f;
    const { ctx, w, h: height } = fitCanvas(this.canvas);
    ctx.clearRect(0, 0, w, height);
    const n = this.figures.length;
    if (n === 0) return;
    const cols = Math.min(this.columns, n);
    const rows = Math.ceil(n / cols);
    const cw = w / cols;
    const ch = height / rows;
    const scale = (ch - 22) / BODY_M;
    const { parents } = this.manifest.skeleton;
    const J = parents.length;
    const cos = Math.cos(YAW);
    const sin = Math.sin(YAW);
    ctx.font = '10.5px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.lineCap = 'round';
    this.figures.forEach((fig, k) => {
      const ox = (k % cols) * cw + cw / 2;
      const base = Math.floor(k / cols) * ch + ch - 16;
      ctx.strokeStyle = '#272c37';
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.ellipse(ox, base, cw * 0.3, 3, 0, 0, 2 * Math.PI);
      ctx.stroke();
      const at = (j: number) => {
        const o = (f * J + j) * 3;
        const x = fig.joints[o] as number;
        const z = fig.joints[o + 2] as number;
        return [ox + scale * (x * cos + z * sin), base - scale * (fig.joints[o + 1] as number)] as const;
      };
      ctx.strokeStyle = fig.color;
      ctx.lineWidth = 2;
      ctx.beginPath();
      for (let j = 1; j < J; j++) {
        const [x0, y0] = at(parents[j] as number);
        const [x1, y1] = at(j);
        ctx.moveTo(x0, y0);
        ctx.lineTo(x1, y1);
      }
      ctx.stroke();
      const [hx, hy] = at(this.head);
      ctx.fillStyle = fig.color;
      ctx.beginPath();
      ctx.arc(hx, hy - 3, 3.5, 0, 2 * Math.PI);
      ctx.fill();
      ctx.fillStyle = '#98a1b3';
      ctx.fillText(fig.label, ox, base + 13, cw - 4);
    });
  }
}
