import { describe, expect, it } from 'vitest';
import { BIBTEX, CITATION, CREDITS, METRIC_HEADERS, buildAboutPanel, fetchMetrics, formatMetric, metricsTable } from '../../../web/ui/about';

const metrics = {
  dataset: 'bandai10',
  protocol: { repetitions: 20 },
  recognizer: { acc_real_test: 0.934 },
  rows: [
    { name: 'wo_lr', train_minutes: 30, fid_tr: { mean: 1.5, ci95: 0.1 }, fid_te: { mean: 2, ci95: 0.2 }, acc: { mean: 0.8, ci95: 0.01 }, div: { mean: 5.1, ci95: 0.05 }, mm: { mean: 2.1, ci95: 0.04 } },
    { name: 'real', train_minutes: 0, fid_tr: { mean: 0.0123, ci95: 0.001 }, fid_te: { mean: 0.05, ci95: 0.002 }, acc: { mean: 0.934, ci95: 0.004 }, div: { mean: 6.5, ci95: 0.07 }, mm: { mean: 2.6, ci95: 0.05 } },
    { name: 'umcvae', train_minutes: 61.6, fid_tr: { mean: 0.9, ci95: 0.05 }, fid_te: { mean: 1.2, ci95: 0.06 }, acc: { mean: 0.9012, ci95: 0.0051 }, div: { mean: 6.4, ci95: 0.06 }, mm: { mean: 2.7, ci95: 0.05 } },
    { name: '<img src=x onerror=alert(1)>', fid_tr: 'bad', acc: { mean: Number.NaN, ci95: 1 } },
  ],
};

describe('about: metrics table (pure)', () => {
  it('formats mean ± ci95 per metric, accuracy as percent', () => {
    expect(formatMetric({ mean: 0.9012, ci95: 0.0051 }, 'acc')).toBe('90.1 ± 0.5 %');
    expect(formatMetric({ mean: 0.0123, ci95: 0.001 }, 'fid')).toBe('0.012 ± 0.001');
    expect(formatMetric({ mean: 6.4 }, 'div')).toBe('6.40');
    expect(formatMetric(undefined, 'mm')).toBe('—');
    expect(formatMetric({ mean: 'x' }, 'mm')).toBe('—');
    expect(formatMetric({ mean: Infinity, ci95: 1 }, 'fid')).toBe('—');
  });

  it('names the foot lock where a row was evaluated through it, and the decoder-alone row', () => {
    const rows = [{ name: 'umcvae_no_lock', acc: { mean: 0.95 } }, { name: 'umcvae', foot_lock: true, acc: { mean: 0.94 } }];
    expect(metricsTable({ rows }).rows.map((r) => r[0])).toEqual(['UM-CVAE (this model, with the foot lock)', 'the same decoder, no foot lock']);
  });

  it('builds rows in the paper order with readable names and notes', () => {
    const t = metricsTable(metrics);
    expect(t.status).toBe('ok');
    expect(t.headers).toEqual(METRIC_HEADERS);
    expect(t.rows.map((r) => r[0])).toEqual(['Real data (test vs train)', 'UM-CVAE (this model)', 'shipped switches w/o latent reinforcement (equal budget)', '<img src=x onerror=alert(1)>']);
    expect(t.rows[1]).toEqual(['UM-CVAE (this model)', '62', '0.900 ± 0.050', '1.200 ± 0.060', '90.1 ± 0.5 %', '6.40 ± 0.06', '2.70 ± 0.05']);
    expect(t.rows[3]!.slice(1)).toEqual(['—', '—', '—', '—', '—', '—']);
    expect(t.caption).toMatch(/bandai10/);
    expect(t.notes[0]).toBe('Recognizer accuracy on real test motions: 93.4 %.');
    for (const r of t.rows) expect(r.length).toBe(METRIC_HEADERS.length);
  });

  it('says "not evaluated yet" when metrics are missing or unusable', () => {
    for (const m of [undefined, null, 'x', 42, [], {}, { rows: [] }, { rows: 'no' }, { rows: [1, 'a', null] }]) {
      const t = metricsTable(m);
      expect(t.status).toBe('missing');
      expect(t.caption).toMatch(/^Not evaluated yet/);
      expect(t.rows).toEqual([]);
    }
  });
});

// A stand-in DOM just big enough for the builder: it records the tree, and innerHTML is a trap.
class FakeNode {
  children: (FakeNode | string)[] = [];
  attributes = new Map<string, string>();
  className = '';
  id = '';
  scope = '';
  tabIndex = -1;
  private text: string | null = null;
  constructor(readonly tagName: string, readonly ns: string | null = null) {}
  set innerHTML(_v: string) {
    throw new Error('innerHTML must not be used');
  }
  set textContent(v: string) {
    this.text = v;
    this.children = [];
  }
  get textContent(): string {
    return this.text ?? this.children.map((c) => (typeof c === 'string' ? c : c.textContent)).join('');
  }
  setAttribute(k: string, v: string): void {
    this.attributes.set(k, v);
  }
  append(...nodes: (FakeNode | string)[]): void {
    this.children.push(...nodes);
  }
  all(): FakeNode[] {
    return [this, ...this.children.flatMap((c) => (typeof c === 'string' ? [] : c.all()))];
  }
}
const fakeDoc = {
  createElement: (tag: string) => new FakeNode(tag),
  createElementNS: (ns: string, tag: string) => new FakeNode(tag, ns),
} as unknown as Document;

describe('about: panel DOM (stand-in document)', () => {
  it('explains the model, shows the diagram, citation, credits, licences and the table', () => {
    const root = buildAboutPanel(fakeDoc, { metrics }) as unknown as FakeNode;
    const text = root.textContent;
    for (const words of ['action-agnostic', 'teacher', 'FiLM bank', 'Latent reinforcement', CITATION.title, 'ECCV', '2022', 'CC BY-NC 4.0', 'NON-COMMERCIAL', 'CC0', 'Apache-2.0', 'three.js', 'onnxruntime-web', 'MIT', 'Bandai Namco Research Inc., Bandai-Namco-Research-Motiondataset']) {
      expect(text).toContain(words);
    }
    expect(CREDITS.length).toBeGreaterThanOrEqual(4);
    expect(BIBTEX).toMatch(/Zhong, Chongyang and Hu, Lei and Zhang, Zihao and Xia, Shihong/);
    const nodes = root.all();
    const svg = nodes.find((n) => n.tagName === 'svg')!;
    expect(svg.ns).toBe('http://www.w3.org/2000/svg');
    expect(svg.attributes.get('role')).toBe('img');
    const svgText = svg.all().filter((n) => n.tagName === 'text').map((n) => n.textContent);
    for (const label of ['Encoder', 'z', 'FiLM', 'z′', 'GRU decoder', 'Teacher', 'FiLM bank']) expect(svgText).toContain(label);
    const cells = nodes.filter((n) => n.tagName === 'td' || n.tagName === 'th').map((n) => n.textContent);
    expect(cells).toContain('90.1 ± 0.5 %');
    // a hostile row name is text, not markup
    expect(nodes.some((n) => n.tagName === 'img')).toBe(false);
    expect(cells).toContain('<img src=x onerror=alert(1)>');
  });

  it('renders "not evaluated yet" without metrics, and flags a provisional model', () => {
    const manifest = { model: { trained: false, checkpoint_sha256: 'ab'.repeat(32), train_minutes: 5 }, metrics: null } as never;
    const root = buildAboutPanel(fakeDoc, { manifest }) as unknown as FakeNode;
    expect(root.all().some((n) => n.tagName === 'table')).toBe(false);
    expect(root.textContent).toContain('Not evaluated yet');
    expect(root.textContent).toContain('provisional model');
    expect(root.textContent).toContain('checkpoint sha256 abababababab');
    expect(root.all().some((n) => n.tagName === 'h2')).toBe(true);
  });

  it('leaves the title out inside a container that has one', () => {
    const root = buildAboutPanel(fakeDoc, { heading: false }) as unknown as FakeNode;
    expect(root.all().some((n) => n.tagName === 'h2')).toBe(false);
    expect(root.attributes.has('aria-labelledby')).toBe(false);
  });

  it('fetchMetrics gives null instead of throwing', async () => {
    expect(await fetchMetrics('http://127.0.0.1:1/metrics.json')).toBeNull();
  });
});
