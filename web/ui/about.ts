/**
 * The About panel: what UM-CVAE does in plain words (aboutText.ts), a diagram, the metrics table, the citation,
 * credits and licences.
 *
 * Built with createElement / textContent only (never innerHTML), so strings from manifest.json or
 * metrics.json cannot inject markup. `metricsTable` is a pure function (tested in Node); the DOM
 * builder takes the Document as a parameter. Styles: about.css (classes prefixed `about-`).
 */
import type { Manifest } from '../generator/manifest';
import { aboutFacts, explanation, reinforcedLayers } from './aboutText';

export const CITATION = {
  authors: 'Chongyang Zhong, Lei Hu, Zihao Zhang, Shihong Xia',
  title: 'Learning Uncoupled-Modulation CVAE for 3D Action-Conditioned Human Motion Synthesis',
  venue: 'European Conference on Computer Vision (ECCV)',
  year: 2022,
} as const;

export const BIBTEX = `@inproceedings{zhong2022umcvae,
  title     = {Learning Uncoupled-Modulation {CVAE} for {3D} Action-Conditioned Human Motion Synthesis},
  author    = {Zhong, Chongyang and Hu, Lei and Zhang, Zihao and Xia, Shihong},
  booktitle = {European Conference on Computer Vision (ECCV)},
  year      = {2022}
}`;

export const CREDITS: readonly { readonly what: string; readonly who: string; readonly licence: string }[] = [
  {
    what: 'Motion data',
    who: 'Bandai Namco Research Inc., Bandai-Namco-Research-Motiondataset',
    licence: 'CC BY-NC 4.0 \u2014 the model trained on it and the motions it makes are for NON-COMMERCIAL use only',
  },
  {
    what: 'Body model',
    who: 'MakeHuman / MPFB2 base mesh and rig data (via the anny package by NAVER), rigged to the SMPL 24-joint layout',
    licence: 'data CC0 1.0; anny code Apache-2.0',
  },
  { what: '3D rendering', who: 'three.js', licence: 'MIT' },
  { what: 'Neural network runtime', who: 'ONNX Runtime Web (onnxruntime-web)', licence: 'MIT' },
  { what: 'Method', who: `${CITATION.authors}, ${CITATION.venue} ${CITATION.year}`, licence: 'this implementation is independent of the authors\u2019 code' },
];

// ---------------------------------------------------------------------------------------------
// Metrics table (pure)

export interface MetricsTable {
  readonly status: 'ok' | 'missing';
  readonly caption: string;
  readonly headers: readonly string[];
  readonly rows: readonly (readonly string[])[];
  /** notes under the table (recognizer accuracy, protocol), may be empty */
  readonly notes: readonly string[];
}

const ROW_LABELS: Readonly<Record<string, string>> = {
  real: 'Real data (test vs train)',
  umcvae: 'UM-CVAE (this model)',
  umcvae_no_lock: 'the same decoder, no foot lock',
  umcvae_equal_budget: 'UM-CVAE as in the paper (equal budget)',
  shipped_equal_budget: 'UM-CVAE with the shipped switches (equal budget)',
  wo_in: 'shipped switches w/o instance norm (equal budget)',
  wo_film: 'shipped switches w/o FiLM (action bias, equal budget)',
  wo_lr: 'shipped switches w/o latent reinforcement (equal budget)',
};
const ROW_ORDER = Object.keys(ROW_LABELS);
/** A row's readable name; a row evaluated through the foot lock says so. */
const rowLabel = (name: string, footLock: boolean): string => {
  const label = ROW_LABELS[name] ?? name;
  return footLock && label.endsWith(')') ? `${label.slice(0, -1)}, with the foot lock)` : label;
};

export const METRIC_HEADERS = ['Model', 'Training (min)', 'FID train \u2193', 'FID test \u2193', 'Accuracy \u2191', 'Diversity \u2192', 'Multimodality \u2192'] as const;

/** "mean ± ci95" with the metric's precision; accuracy (a fraction) as a percentage; "—" if absent. */
export function formatMetric(cell: unknown, kind: 'fid' | 'acc' | 'div' | 'mm'): string {
  if (!isRecord(cell) || !isFiniteNumber(cell.mean)) return '\u2014';
  const scale = kind === 'acc' ? 100 : 1;
  const digits = kind === 'acc' ? 1 : kind === 'fid' ? 3 : 2;
  const unit = kind === 'acc' ? ' %' : '';
  const mean = (cell.mean * scale).toFixed(digits);
  return isFiniteNumber(cell.ci95) ? `${mean} \u00b1 ${(cell.ci95 * scale).toFixed(digits)}${unit}` : `${mean}${unit}`;
}

/** The table for metrics.json (schema of issue 6), or a "not evaluated yet" table when it is missing or unusable. */
export function metricsTable(metrics: unknown): MetricsTable {
  const rowsIn = isRecord(metrics) && Array.isArray(metrics.rows) ? metrics.rows.filter(isRecord) : [];
  if (rowsIn.length === 0) {
    return {
      status: 'missing',
      caption: 'Not evaluated yet: the metrics appear here once the evaluation (python -m umcvae.evaluate) has run on this model.',
      headers: METRIC_HEADERS,
      rows: [],
      notes: [],
    };
  }
  const m = metrics as Record<string, unknown>;
  const rank = (name: unknown): number => {
    const i = ROW_ORDER.indexOf(typeof name === 'string' ? name : '');
    return i < 0 ? ROW_ORDER.length : i;
  };
  const rows = [...rowsIn]
    .sort((a, b) => rank(a.name) - rank(b.name))
    .map((r) => [
      typeof r.name === 'string' ? rowLabel(r.name, r.foot_lock === true) : '?',
      isFiniteNumber(r.train_minutes) ? String(Math.round(r.train_minutes)) : '\u2014',
      formatMetric(r.fid_tr, 'fid'),
      formatMetric(r.fid_te, 'fid'),
      formatMetric(r.acc, 'acc'),
      formatMetric(r.div, 'div'),
      formatMetric(r.mm, 'mm'),
    ]);
  const dataset = typeof m.dataset === 'string' ? m.dataset : 'the dataset';
  const notes: string[] = [];
  if (isRecord(m.recognizer) && isFiniteNumber(m.recognizer.acc_real_test)) {
    notes.push(`Recognizer accuracy on real test motions: ${(m.recognizer.acc_real_test * 100).toFixed(1)} %.`);
  }
  notes.push(
    'Mean \u00b1 95 % confidence interval over repeated generations. FID: lower is better; accuracy: higher is ' +
      'better; diversity and multimodality: closer to the real data is better.',
  );
  return { status: 'ok', caption: `Evaluation on ${dataset} (protocol of Action2Motion / ACTOR / UM-CVAE)`, headers: METRIC_HEADERS, rows, notes };
}

// ---------------------------------------------------------------------------------------------
// DOM

export interface AboutInput {
  readonly manifest?: Manifest | null;
  /** contents of metrics.json (or manifest.metrics); anything else shows "not evaluated yet" */
  readonly metrics?: unknown;
  /** false when the panel goes into a container that already has its title (e.g. a dialog) */
  readonly heading?: boolean;
}

/** metrics.json from the models folder, or null when it is missing or not JSON (never throws). */
export async function fetchMetrics(url: string): Promise<unknown> {
  try {
    const res = await fetch(url, { cache: 'no-cache' });
    return res.ok ? await res.json() : null;
  } catch {
    return null;
  }
}

/** The whole panel as a <section class="about">. */
export function buildAboutPanel(doc: Document, input: AboutInput = {}): HTMLElement {
  const el = <K extends keyof HTMLElementTagNameMap>(tag: K, text?: string, cls?: string): HTMLElementTagNameMap[K] => {
    const e = doc.createElement(tag);
    if (text !== undefined) e.textContent = text;
    if (cls) e.className = cls;
    return e;
  };
  const section = el('section', undefined, 'about');
  if (input.heading !== false) {
    section.setAttribute('aria-labelledby', 'about-panel-title');
    const title = el('h2', 'About UM-CVAE Motion Studio', 'about-title');
    title.id = 'about-panel-title';
    section.append(title);
  }

  const model = input.manifest?.model;
  if (model && model.trained === false) {
    section.append(el('p', 'This is a provisional model (short training run); motions will improve with the trained model.', 'about-warning'));
  }
  section.append(el('p', 'Non-commercial use only: the model is trained on motion data licensed CC BY-NC 4.0.', 'about-licence-banner'));

  section.append(el('h3', 'What it does'));
  for (const p of explanation(input.manifest)) section.append(el('p', p));
  const figure = el('figure', undefined, 'about-figure');
  figure.append(buildDiagram(doc, aboutFacts(input.manifest)?.gruLayers ?? 0));
  figure.append(el('figcaption', 'Training uses the teacher (top); the page replaces it with the FiLM bank (bottom).'));
  section.append(figure);

  section.append(el('h3', 'How well it works'));
  section.append(buildMetricsTable(doc, metricsTable(input.metrics ?? input.manifest?.metrics)));

  section.append(el('h3', 'Paper'));
  const cite = el('p', undefined, 'about-citation');
  cite.append(`${CITATION.authors}. `, el('cite', `${CITATION.title}.`), ` ${CITATION.venue}, ${CITATION.year}.`);
  section.append(cite);
  const bib = el('pre', BIBTEX, 'about-bibtex');
  bib.tabIndex = 0;
  section.append(bib);

  section.append(el('h3', 'Credits and licences'));
  const list = el('ul', undefined, 'about-credits');
  for (const c of CREDITS) {
    const li = el('li');
    li.append(el('strong', `${c.what}: `), `${c.who} \u2014 ${c.licence}.`);
    list.append(li);
  }
  section.append(list);

  const sha = typeof model?.checkpoint_sha256 === 'string' ? model.checkpoint_sha256 : null;
  const minutes = typeof model?.train_minutes === 'number' ? model.train_minutes : null;
  if (sha || minutes !== null) {
    const parts = [
      minutes !== null ? `trained ${Math.round(minutes)} min` : '',
      sha ? `checkpoint sha256 ${sha.slice(0, 12)}\u2026` : '',
    ].filter(Boolean);
    section.append(el('p', `Model: ${parts.join(', ')}.`, 'about-model'));
  }
  return section;
}

export function buildMetricsTable(doc: Document, t: MetricsTable): HTMLElement {
  const wrap = doc.createElement('div');
  wrap.className = 'about-metrics';
  if (t.status === 'missing') {
    const p = doc.createElement('p');
    p.className = 'about-metrics-missing';
    p.textContent = t.caption;
    wrap.append(p);
    return wrap;
  }
  const table = doc.createElement('table');
  const caption = doc.createElement('caption');
  caption.textContent = t.caption;
  table.append(caption);
  const thead = doc.createElement('thead');
  const hr = doc.createElement('tr');
  for (const h of t.headers) {
    const th = doc.createElement('th');
    th.scope = 'col';
    th.textContent = h;
    hr.append(th);
  }
  thead.append(hr);
  const tbody = doc.createElement('tbody');
  for (const r of t.rows) {
    const tr = doc.createElement('tr');
    r.forEach((cell, i) => {
      const td = doc.createElement(i === 0 ? 'th' : 'td');
      if (i === 0) (td as HTMLTableCellElement).scope = 'row';
      td.textContent = cell;
      tr.append(td);
    });
    tbody.append(tr);
  }
  table.append(thead, tbody);
  wrap.append(table);
  for (const n of t.notes) {
    const p = doc.createElement('p');
    p.className = 'about-metrics-note';
    p.textContent = n;
    wrap.append(p);
  }
  return wrap;
}

const SVG_NS = 'http://www.w3.org/2000/svg';

/** Boxes and arrows of the model: encoder -> z -> FiLM -> z' -> GRU decoder, teacher and bank feeding FiLM. */
export function buildDiagram(doc: Document, gruLayers = 0): SVGSVGElement {
  const svg = doc.createElementNS(SVG_NS, 'svg');
  svg.setAttribute('viewBox', '0 0 640 236');
  svg.setAttribute('role', 'img');
  svg.setAttribute('class', 'about-diagram');
  const titleEl = doc.createElementNS(SVG_NS, 'title');
  titleEl.textContent =
    'Diagram: the action-agnostic encoder maps a motion to z; FiLM modulates z with gamma and beta into z\u2032; ' +
    'the GRU decoder turns z\u2032 into a motion. Gamma and beta come from the action-aware teacher in training and ' +
    'from the FiLM bank on this page. z is also added to the decoder (latent reinforcement).';
  svg.append(titleEl);

  const defs = doc.createElementNS(SVG_NS, 'defs');
  const marker = doc.createElementNS(SVG_NS, 'marker');
  for (const [k, v] of [['id', 'about-arrow'], ['viewBox', '0 0 10 10'], ['refX', '9'], ['refY', '5'], ['markerWidth', '7'], ['markerHeight', '7'], ['orient', 'auto-start-reverse']]) {
    marker.setAttribute(k as string, v as string);
  }
  const head = doc.createElementNS(SVG_NS, 'path');
  head.setAttribute('d', 'M 0 0 L 10 5 L 0 10 z');
  head.setAttribute('class', 'about-arrowhead');
  marker.append(head);
  defs.append(marker);
  svg.append(defs);

  const box = (x: number, y: number, w: number, h: number, label: string, cls: string, sub?: string): void => {
    const g = doc.createElementNS(SVG_NS, 'g');
    g.setAttribute('class', cls);
    const r = doc.createElementNS(SVG_NS, 'rect');
    for (const [k, v] of [['x', x], ['y', y], ['width', w], ['height', h], ['rx', 8]] as const) r.setAttribute(k, String(v));
    g.append(r);
    const t = doc.createElementNS(SVG_NS, 'text');
    t.setAttribute('x', String(x + w / 2));
    t.setAttribute('y', String(y + h / 2 + (sub ? -2 : 5)));
    t.setAttribute('text-anchor', 'middle');
    t.textContent = label;
    g.append(t);
    if (sub) {
      const s = doc.createElementNS(SVG_NS, 'text');
      s.setAttribute('x', String(x + w / 2));
      s.setAttribute('y', String(y + h / 2 + 13));
      s.setAttribute('text-anchor', 'middle');
      s.setAttribute('class', 'about-sub');
      s.textContent = sub;
      g.append(s);
    }
    svg.append(g);
  };
  const arrow = (d: string, label?: string, lx?: number, ly?: number, dashed = false): void => {
    const p = doc.createElementNS(SVG_NS, 'path');
    p.setAttribute('d', d);
    p.setAttribute('class', dashed ? 'about-link about-link-dashed' : 'about-link');
    p.setAttribute('marker-end', 'url(#about-arrow)');
    svg.append(p);
    if (label && lx !== undefined && ly !== undefined) {
      const t = doc.createElementNS(SVG_NS, 'text');
      t.setAttribute('x', String(lx));
      t.setAttribute('y', String(ly));
      t.setAttribute('class', 'about-sub');
      t.textContent = label;
      svg.append(t);
    }
  };

  box(10, 80, 120, 44, 'Encoder', 'about-box', 'action-agnostic');
  box(160, 84, 44, 36, 'z', 'about-box about-latent');
  box(240, 80, 110, 44, 'FiLM', 'about-box about-film', '\u03b3 \u2299 z + \u03b2');
  box(380, 84, 44, 36, 'z\u2032', 'about-box about-latent');
  box(460, 80, 120, 44, 'GRU decoder', 'about-box', '\u2192 motion');
  box(225, 8, 140, 44, 'Teacher', 'about-box about-teacher', 'action-aware (training)');
  box(225, 148, 140, 44, 'FiLM bank', 'about-box about-bank', '(\u03b3, \u03b2) per clip (page)');

  arrow('M 130 102 L 158 102');
  arrow('M 204 102 L 238 102');
  arrow('M 350 102 L 378 102');
  arrow('M 424 102 L 458 102');
  arrow('M 295 52 L 295 78', '\u03b3, \u03b2', 302, 70, true);
  arrow('M 295 148 L 295 126', '\u03b3, \u03b2', 302, 142);
  arrow('M 182 120 L 182 214 L 520 214 L 520 126', `latent reinforcement: z added to ${reinforcedLayers(gruLayers)}`, 196, 230, true);
  return svg;
}

function isRecord(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function isFiniteNumber(v: unknown): v is number {
  return typeof v === 'number' && Number.isFinite(v);
}
