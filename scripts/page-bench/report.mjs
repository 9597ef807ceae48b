// The page benchmark's tables (Markdown), from the measurements of scripts/page-bench.mjs.
import { percentile } from './trace.mjs';

export const STAGES = [
  ['plan', 'request planning, page (state to posted requests)'],
  ['workerPlan', 'request planning, worker (latents, FiLM)'],
  ['decode', 'decode (onnxruntime session run)'],
  ['transit', 'worker round trip less the worker (messages, busy main thread)'],
  ['clips', 'clip building (6D to quaternions)'],
  ['setup', 'mesh / skeleton set-up (performers, paths, layout)'],
  ['wait', 'wait for the next animation frame'],
  ['render', 'first frame: script (pose, draw calls)'],
  ['total', '**change to first frame (`__studio.lastLatencyMs`)**'],
  ['present', 'first frame: layout, paint, GPU drawing (commit)'],
  ['screen', '**change to frame on screen (commit end)**'],
];

const ms = (v) => (Number.isFinite(v) ? v.toFixed(v < 10 ? 1 : 0) : '–');
const stat = (values) => `${ms(percentile(values, 50))} / ${ms(percentile(values, 95))}`;

/** sites: [{ label, latency: { [samples]: rows[] }, drags: [...], startup: [...], reload: [...] }] */
export function latencyTable(sites, counts) {
  const cols = sites.flatMap((s) => counts.map((c) => ({ site: s, count: c })));
  const head = `| stage (ms, median / p95) | ${cols.map((c) => `${c.site.label}, ${c.count} sample${c.count > 1 ? 's' : ''} (n=${c.site.latency[c.count]?.length ?? 0})`).join(' | ')} |`;
  const sep = `| --- | ${cols.map(() => '---:').join(' | ')} |`;
  const rows = STAGES.map(([key, label]) => `| ${label} | ${cols.map((c) => stat((c.site.latency[c.count] ?? []).map((r) => r[key]))).join(' | ')} |`);
  return [head, sep, ...rows].join('\n');
}

export function dragTable(sites) {
  const head = '| slider, 2 s drag | ' + sites.map((s) => `${s.label}: frames/s · motions/s · longest frame gap · longest main-thread task · main thread waiting for the GPU`).join(' | ') + ' |';
  const sep = `| --- | ${sites.map(() => '---').join(' | ')} |`;
  const sliders = [...new Set(sites.flatMap((s) => s.drags.map((d) => d.slider)))];
  const rows = sliders.map((name) => {
    const cells = sites.map((s) => {
      const d = s.drags.filter((x) => x.slider === name);
      const med = (k) => percentile(d.map((x) => x[k]), 50);
      return `${med('fps').toFixed(1)} · ${med('motionsPerS').toFixed(1)} · ${ms(med('maxGapMs'))} ms · ${ms(med('longestTaskMs'))} ms · ${(med('gpuWaitShare') * 100).toFixed(0)} %`;
    });
    return `| ${name} | ${cells.join(' | ')} |`;
  });
  return [head, sep, ...rows].join('\n');
}

const STARTUP = [
  ['dcl', 'DOMContentLoaded'],
  ['manifest', 'manifest read'],
  ['body', 'body downloaded and parsed'],
  ['modelDownload', 'model files downloaded (worker, span)'],
  ['modelSession', 'onnxruntime session created (span)'],
  ['model', 'model ready'],
  ['view', 'stage and controls built'],
  ['firstMotion', 'first motion back from the worker'],
  ['firstFrame', '**first animated frame**'],
  ['kbDownloaded', 'kB downloaded (response bodies)'],
  ['requests', 'requests (of which 304 Not Modified)'],
  ['threads', 'decoder threads (wasm; the runtime says what it started)'],
];

export function startupTable(sites) {
  const cols = sites.flatMap((s) => [{ s, kind: 'startup', label: `${s.label}, first visit` }, { s, kind: 'reload', label: `${s.label}, reload` }]);
  const head = `| ms after navigation (median) | ${cols.map((c) => `${c.label} (n=${c.s[c.kind].length})`).join(' | ')} |`;
  const sep = `| --- | ${cols.map(() => '---:').join(' | ')} |`;
  const rows = STARTUP.map(([key, label]) => {
    const cells = cols.map((c) => {
      const list = c.s[c.kind];
      if (key === 'threads') return list.length ? String(percentile(list.map((x) => x.threads), 50)) : '–';
      if (key === 'requests') return list.length ? `${percentile(list.map((x) => x.requests), 50)} (${percentile(list.map((x) => x.notModified), 50)})` : '–';
      return ms(percentile(list.map((x) => x[key]), 50));
    });
    return `| ${label} | ${cells.join(' | ')} |`;
  });
  return [head, sep, ...rows].join('\n');
}
