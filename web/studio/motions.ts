/** The generated motions as the page shows them: one batch from a view's requests, and labels. */
import type { GeneratedMotions } from '../generator/client';
import { displayName, type Manifest } from '../generator/manifest';
import type { ViewerSample } from '../viewer/viewer';

/** Label of each sample: its action(s) and style, and the bank entries (with weights) it used. */
export function sampleLabels(manifest: Manifest, motions: GeneratedMotions): ViewerSample['label'][] {
  const name = (list: Manifest['actions'], i: number) => displayName(list[i] ?? { id: i, name: String(i) });
  return motions.samples.map((s) => {
    if (s.real) {
      const style = s.style !== null && manifest.styles.length > 0 ? name(manifest.styles, s.style) : '';
      return { title: `Real: ${name(manifest.actions, s.action)}`, style, detail: `${s.real.name} · ${s.real.license}` };
    }
    const entries = s.film.map((f) => ({ ...f, entry: manifest.film_bank.entries[f.index] }));
    if (entries.length === 1) {
      const e = entries[0]?.entry;
      const style = e && manifest.styles.length > 0 ? name(manifest.styles, e.style) : '';
      return { title: name(manifest.actions, e?.action ?? s.action), style, detail: `bank entry #${s.film[0]?.index}` };
    }
    const actions = [...new Set(entries.map((e) => e.entry?.action ?? s.action))].map((a) => name(manifest.actions, a));
    return { title: actions.join(' → '), style: '', detail: entries.map((e) => `#${e.index} ${Math.round(e.weight * 100)}%`).join(' · ') };
  });
}

/** The results of one view's requests as one [count, T, C] batch (decode times summed). */
export function concatMotions(list: readonly GeneratedMotions[]): GeneratedMotions | null {
  const first = list[0];
  if (!first) return null;
  if (list.length === 1) return first;
  const [, T, C] = first.dims;
  const count = list.reduce((n, m) => n + m.dims[0], 0);
  const data = new Float32Array(count * T * C);
  let o = 0;
  for (const m of list) {
    data.set(m.data, o);
    o += m.data.length;
  }
  const sum = (f: (m: GeneratedMotions) => number) => list.reduce((s, m) => s + f(m), 0);
  return {
    dims: [count, T, C],
    data,
    samples: list.flatMap((m) => m.samples),
    request: first.request,
    decodeMs: sum((m) => m.decodeMs),
    planMs: sum((m) => m.planMs),
    runMs: sum((m) => m.runMs),
  };
}
