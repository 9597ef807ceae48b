/**
 * The pipeline, step by step, for one sample on screen: z -> FiLM (gamma, beta) -> z' -> the
 * decoder's output over time -> the skinned body. Each stage is named in the paper's words and
 * shows its tensor's shape as the sample was decoded ([B, T, ...] from the motion on screen).
 */
import type { FilmBank } from '../generator/bank';
import type { GeneratedMotions } from '../generator/client';
import { displayName, type Manifest } from '../generator/manifest';
import { sampleLatent } from '../generator/request';
import { h } from '../ui/dom';
import { SAMPLE_COLORS } from '../viewer/viewer';
import { diverging, fitCanvas, swatch } from './canvas';
import { entryName, type Captions } from './captions';
import { curveJoints, jointAngles } from './jointCurves';

const CURVE_COLORS = ['#f2a65a', '#7fb0ff', '#8fd694', '#e88bb0'];

interface Strip {
  readonly canvas: HTMLCanvasElement;
  readonly range: HTMLElement;
}

function strip(label: string, control: string): Strip & { el: HTMLElement } {
  const canvas = h('canvas', { class: 'teach-strip', 'data-strip': control, 'aria-hidden': 'true' });
  const range = h('span', { class: 'teach-range mono' });
  return { el: h('div', { class: 'teach-strip-row' }, h('span', { class: 'teach-strip-label' }, label), canvas, range), canvas, range };
}

function stage(id: string, step: number, title: string, caption: string, ...body: HTMLElement[]): { el: HTMLElement; shape: HTMLElement } {
  const shape = h('code', { class: 'teach-shape', 'data-shape': id });
  const el = h(
    'article',
    { class: 'teach-stage', 'data-stage': id },
    h('header', { class: 'teach-stage-head' }, h('span', { class: 'teach-step', 'aria-hidden': 'true' }, String(step)), h('h4', {}, title), shape),
    h('p', { class: 'teach-caption' }, caption),
    ...body,
  );
  return { el, shape };
}

/** Draws values as coloured cells, `centre` grey, +-`scale` full colour; returns the text of its range. */
function drawStrip(s: Strip, values: Float32Array | null, centre: number, fixedScale?: number): void {
  const { ctx, w, h: height } = fitCanvas(s.canvas);
  ctx.clearRect(0, 0, w, height);
  if (!values || values.length === 0) {
    s.range.textContent = '…';
    return;
  }
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    lo = Math.min(lo, v);
    hi = Math.max(hi, v);
  }
  const scale = fixedScale ?? Math.max(1e-6, Math.abs(lo - centre), Math.abs(hi - centre));
  const cell = w / values.length;
  values.forEach((v, i) => {
    ctx.fillStyle = diverging((v - centre) / scale);
    ctx.fillRect(i * cell, 0, Math.ceil(cell), height);
  });
  s.range.textContent = `${lo.toFixed(1)} … ${hi.toFixed(1)}`;
}

export class PipelineView {
  readonly el: HTMLElement;
  private readonly picker: HTMLElement;
  private readonly source: HTMLElement;
  private readonly shapes: Record<string, HTMLElement> = {};
  private readonly strips: Record<'z' | 'gamma' | 'beta' | 'zp', Strip>;
  private readonly curves = h('canvas', { class: 'teach-curves', 'data-control': 'joint-curves', role: 'img' });
  private readonly legend = h('div', { class: 'teach-legend' });
  private readonly curveCache = document.createElement('canvas');
  private readonly joints: number[];
  private motions: GeneratedMotions | null = null;
  private bank: FilmBank | null = null;
  private sample = 0;
  private lastPlayhead = NaN;

  constructor(private readonly manifest: Manifest, caps: Captions) {
    this.joints = curveJoints(manifest.skeleton.joints);
    const z = strip('z', 'z');
    const g = strip('\u03b3', 'gamma');
    const b = strip('\u03b2', 'beta');
    const zp = strip('z\u2032', 'zp');
    this.strips = { z, gamma: g, beta: b, zp };
    this.picker = h('div', { class: 'segmented teach-picker', role: 'group', 'aria-label': 'Sample shown in the pipeline' });
    this.source = h('p', { class: 'teach-source mono' });
    this.legend.append(...this.joints.map((j, i) => h('span', { class: 'teach-chip' }, swatch(CURVE_COLORS[i] as string), displayName({ id: j, name: manifest.skeleton.joints[j] ?? '' }))));
    const stages = [
      stage('z', 1, 'Latent code z (action-agnostic)', caps.latent, z.el),
      stage('film', 2, 'FiLM parameters \u03b3, \u03b2 (the FiLM bank)', caps.film, g.el, b.el, this.source),
      stage('zp', 3, 'Modulation z\u2032 = \u03b3 \u00b7 z + \u03b2', caps.modulation, zp.el),
      stage('motion', 4, 'Recurrent decoder with latent reinforcement', caps.decoder, this.curves, this.legend),
      stage('body', 5, 'Skinned body', caps.body),
    ];
    stages.forEach((s) => (this.shapes[s.el.dataset.stage as string] = s.shape));
    const flow = h('div', { class: 'teach-flow' });
    stages.forEach((s, i) => flow.append(...(i > 0 ? [h('div', { class: 'teach-arrow', 'aria-hidden': 'true' }, '\u2193')] : []), s.el));
    this.el = h('div', { class: 'teach-pipeline' }, this.picker, flow);
    new ResizeObserver(() => this.draw()).observe(this.curves);
  }

  /** The motions on screen (and the bank, once loaded): redraws every stage. */
  show(motions: GeneratedMotions | null, bank: FilmBank | null): void {
    this.motions = motions;
    this.bank = bank;
    if (motions && this.sample >= motions.dims[0]) this.sample = 0;
    this.renderPicker();
    this.draw();
  }

  /** Moves the playhead over the curves (call every animation frame). */
  frame(frame: number): void {
    if (frame === this.lastPlayhead || !this.motions) return;
    this.lastPlayhead = frame;
    const { ctx, w, h: height } = fitCanvas(this.curves);
    ctx.clearRect(0, 0, w, height);
    ctx.drawImage(this.curveCache, 0, 0, w, height);
    const T = this.motions.dims[1];
    const x = 28 + ((w - 34) * frame) / Math.max(1, T - 1);
    ctx.strokeStyle = '#e8ecf4';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(x, 4);
    ctx.lineTo(x, height - 16);
    ctx.stroke();
  }

  private renderPicker(): void {
    const n = this.motions?.dims[0] ?? 0;
    this.picker.hidden = n < 2;
    if (this.picker.childElementCount === n && n > 0) {
      for (const [i, el] of [...this.picker.children].entries()) el.setAttribute('aria-pressed', String(i === this.sample));
      return;
    }
    this.picker.replaceChildren(
      ...Array.from({ length: n }, (_, i) => {
        const b = h('button', { type: 'button', class: 'seg', 'aria-pressed': String(i === this.sample), 'data-sample': i }, swatch(SAMPLE_COLORS[i % SAMPLE_COLORS.length] as string), `Sample ${i + 1}`);
        b.addEventListener('click', () => {
          this.sample = i;
          this.renderPicker();
          this.draw();
        });
        return b;
      }),
    );
  }

  private draw(): void {
    const m = this.motions;
    const d = this.manifest.decoder.latent_dim;
    if (!m) return;
    const [B, T, C] = m.dims;
    const info = m.samples[this.sample];
    const z = sampleLatent(m.request, this.sample, d);
    const film = this.bank && info ? this.bank.blend(info.film) : null;
    const zp = film ? z.map((x, i) => (film.gamma[i] as number) * x + (film.beta[i] as number)) : null;
    this.shapes.z!.textContent = `z [${B}, ${d}]`;
    this.shapes.film!.textContent = `\u03b3, \u03b2 [${B}, ${T}, ${d}]`;
    this.shapes.zp!.textContent = `z\u2032 [${B}, ${T}, ${d}]`;
    this.shapes.motion!.textContent = `motion [${B}, ${T}, ${C}]`;
    this.shapes.body!.textContent = `${T} frames \u00d7 ${this.manifest.skeleton.joints.length} joints`;
    drawStrip(this.strips.z, z, 0, 3);
    drawStrip(this.strips.gamma, film?.gamma ?? null, 0);
    drawStrip(this.strips.beta, film?.beta ?? null, 0);
    drawStrip(this.strips.zp, zp, 0);
    this.source.textContent = info ? this.describeFilm(info.film) : '';
    this.drawCurves(m);
  }

  private describeFilm(film: readonly { index: number; weight: number }[]): string {
    if (film.length === 1) return `bank entry ${entryName(this.manifest, film[0]!.index)}`;
    return film.map((f) => `${Math.round(f.weight * 100)}% ${entryName(this.manifest, f.index)}`).join(' + ');
  }

  private drawCurves(m: GeneratedMotions): void {
    const cache = this.curveCache;
    const w = Math.max(1, this.curves.clientWidth);
    const height = Math.max(1, this.curves.clientHeight);
    const ratio = Math.min(2, window.devicePixelRatio || 1);
    cache.width = Math.round(w * ratio);
    cache.height = Math.round(height * ratio);
    const ctx = cache.getContext('2d') as CanvasRenderingContext2D;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    const T = m.dims[1];
    const series = this.joints.map((j) => jointAngles(m.data, m.dims, this.sample, j));
    const top = Math.max(30, Math.ceil(Math.max(...series.map((s) => Math.max(...s))) / 30) * 30);
    const x = (t: number) => 28 + ((w - 34) * t) / Math.max(1, T - 1);
    const y = (deg: number) => 6 + (height - 24) * (1 - deg / top);
    ctx.font = '10px system-ui, sans-serif';
    ctx.fillStyle = '#6b7385';
    ctx.strokeStyle = '#272c37';
    ctx.lineWidth = 1;
    for (const deg of [0, top / 2, top]) {
      ctx.beginPath();
      ctx.moveTo(28, y(deg));
      ctx.lineTo(w - 6, y(deg));
      ctx.stroke();
      ctx.fillText(`${deg}\u00b0`, 2, y(deg) + 3);
    }
    ctx.fillText('frame 0', 28, height - 3);
    ctx.textAlign = 'right';
    ctx.fillText(`${T - 1}`, w - 6, height - 3);
    ctx.textAlign = 'left';
    series.forEach((s, k) => {
      ctx.strokeStyle = CURVE_COLORS[k % CURVE_COLORS.length] as string;
      ctx.lineWidth = 1.6;
      ctx.beginPath();
      s.forEach((v, t) => (t === 0 ? ctx.moveTo(x(t), y(v)) : ctx.lineTo(x(t), y(v))));
      ctx.stroke();
    });
    this.curves.setAttribute('aria-label', `Angles of ${this.joints.map((j) => this.manifest.skeleton.joints[j]).join(', ')} over ${T} frames`);
    this.lastPlayhead = NaN;
  }
}
