// Reading a Chrome performance trace of the studio: the page's own 'studio:*' user-timing spans
// (web/perf/stages.ts, and the worker's 'studio:worker-plan' / 'studio:decode'), grouped into one
// row per generation, with the commit that put the frame on screen (the main thread waits there
// while the GPU process draws it). Pure functions, unit-tested in tests/web/perf/trace.test.ts.

const PREFIX = 'studio:';

/** The 'studio:*' user-timing spans, in ms on the trace clock, sorted by start. */
export function userSpans(events) {
  const open = new Map();
  const out = [];
  for (const e of events) {
    if (typeof e.name !== 'string' || !e.name.startsWith(PREFIX) || !String(e.cat).includes('blink.user_timing')) continue;
    const name = e.name.slice(PREFIX.length);
    if (e.ph === 'X') {
      out.push({ name, start: e.ts / 1000, end: (e.ts + (e.dur ?? 0)) / 1000, pid: e.pid, tid: e.tid });
      continue;
    }
    const id = e.id ?? e.id2?.local ?? e.id2?.global ?? '';
    const key = `${e.pid}|${e.tid}|${name}|${id}`;
    if (e.ph === 'b' || e.ph === 'B') open.set(key, e.ts);
    else if (e.ph === 'e' || e.ph === 'E') {
      const start = open.get(key);
      if (start === undefined) continue;
      open.delete(key);
      out.push({ name, start: start / 1000, end: e.ts / 1000, pid: e.pid, tid: e.tid });
    }
  }
  return out.sort((a, b) => a.start - b.start);
}

/** Complete ('X') events called `name` on threads called `thread` of process `pid`, in ms. */
export function threadEvents(events, name, thread, pid) {
  const tids = new Set(events.filter((e) => e.ph === 'M' && e.name === 'thread_name' && e.args?.name === thread && e.pid === pid).map((e) => e.tid));
  return events
    .filter((e) => e.ph === 'X' && e.name === name && e.pid === pid && tids.has(e.tid))
    .map((e) => ({ start: e.ts / 1000, end: (e.ts + (e.dur ?? 0)) / 1000 }))
    .sort((a, b) => a.start - b.start);
}

const dur = (s) => (s ? s.end - s.start : 0);

/**
 * One row per generation that reached the screen: the stages of web/perf/stages.ts taken from
 * the trace, plus `present` (end of the first frame's script to the end of the commit after it:
 * layout, paint and the GPU's drawing, which the main thread waits for) and `screen` (control
 * change to that commit's end).
 */
export function generationRows(events) {
  const spans = userSpans(events);
  const gens = spans.filter((s) => s.name === 'generation');
  const pid = gens[0]?.pid;
  const commits = pid === undefined ? [] : threadEvents(events, 'Commit', 'CrRendererMain', pid);
  const eps = 0.05;
  return gens.map((g) => {
    const inside = spans.filter((s) => s !== g && s.start >= g.start - eps && s.end <= g.end + eps);
    const one = (name) => inside.find((s) => s.name === name);
    const sum = (name) => inside.filter((s) => s.name === name).reduce((t, s) => t + dur(s), 0);
    const render = one('render');
    const workerPlan = sum('worker-plan');
    const decode = sum('decode');
    const commit = render ? commits.find((c) => c.start >= render.end - eps) : undefined;
    const present = commit && render ? commit.end - render.end : NaN;
    return {
      start: g.start,
      plan: dur(one('plan')),
      workerPlan,
      decode,
      transit: Math.max(0, dur(one('roundtrip')) - workerPlan - decode),
      clips: dur(one('clips')),
      setup: dur(one('setup')),
      wait: dur(one('wait')),
      render: dur(render),
      total: dur(g),
      present,
      screen: commit ? commit.end - g.start : NaN,
    };
  });
}

/** Total length of the union of intervals (nested or overlapping ones counted once). */
export function unionMs(intervals) {
  let total = 0;
  let end = -Infinity;
  for (const iv of [...intervals].sort((a, b) => a.start - b.start)) {
    if (iv.end <= end) continue;
    total += iv.end - Math.max(iv.start, end);
    end = iv.end;
  }
  return total;
}

/** Nearest-rank percentile (p in [0, 100]) of the finite values; NaN when there are none. */
export function percentile(values, p) {
  const v = values.filter(Number.isFinite).sort((a, b) => a - b);
  if (v.length === 0) return NaN;
  const rank = Math.ceil((p / 100) * v.length);
  return v[Math.min(v.length - 1, Math.max(0, rank - 1))];
}

/** Median and 95th percentile of each key over the rows. */
export function summarize(rows, keys) {
  return Object.fromEntries(keys.map((k) => [k, { median: percentile(rows.map((r) => r[k]), 50), p95: percentile(rows.map((r) => r[k]), 95), n: rows.length }]));
}
