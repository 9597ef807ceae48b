#!/usr/bin/env node
// Page benchmark: where the studio's click-to-motion time and start-up go, in headless Chromium
// (/usr/bin/chromium, SwiftShader) on the built site served by `vite preview`.
//
//   npm run bench:page [-- --runs 10] [--rounds 2] [--drags] [--baseline <git ref>] [--target <git ref>] [--no-build] [--out docs/page-bench.md]
//
// Per site and round: a first visit and a reload in a fresh profile with a disk cache (start-up
// phases from __studio.timings, bytes downloaded); then, in a fresh browser context, a Chrome performance trace (Playwright's CDP
// tracing) of `runs` seed changes with 1 and with 4 samples, split into the page's stages
// (web/perf/stages.ts measures, read back from the trace by scripts/page-bench/trace.mjs), then
// a 2-second scripted mouse drag of each live slider and, where the site has the "see inside" view,
// of its latent pad and bank map (scripts/page-bench/teachDrags.mjs) (frames and motions per second,
// frame gaps, main-thread tasks); --drags measures the drags alone. With --baseline, that ref is built from a git worktree and measured in the
// same run (with --target, a ref instead of the working tree), site after site in every round, so both see the same machine load. Prints the tables
// and writes them to --out (Markdown); the raw numbers go to test-results/page-bench/.
import { chromium } from 'playwright-core';
import { execFileSync, spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { generationRows, percentile, threadEvents, unionMs } from './page-bench/trace.mjs';
import { dragTable, latencyTable, startupTable } from './page-bench/report.mjs';
import { hasTeach, TEACH_DRAGS } from './page-bench/teachDrags.mjs';

const ROOT = resolve(new URL('..', import.meta.url).pathname);
const OUT = join(ROOT, 'test-results', 'page-bench');
const argv = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = argv.indexOf(`--${name}`);
  return i >= 0 ? argv[i + 1] : fallback;
};
const RUNS = Number(opt('runs', 10));
const ROUNDS = Number(opt('rounds', 2));
const BASELINE = opt('baseline', null);
const TARGET = opt('target', null);
const REPORT = resolve(ROOT, opt('out', 'docs/page-bench.md'));
const BUILD = !argv.includes('--no-build');
const DRAGS_ONLY = argv.includes('--drags'); // the drags alone: no start-up visits, no seed-change traces
const STARTUP_ONLY = argv.includes('--startup'); // the start-up visits alone (first visit and reload)
const COUNTS = [1, 4];
const SLIDERS = [['FiLM blend', 'film-t'], ['z blend', 'z-t'], ['length', 'length']];
const DRAG_MS = 2000;
const READY_MS = 240_000;
const CATEGORIES = ['blink.user_timing', 'devtools.timeline', 'disabled-by-default-devtools.timeline'];
mkdirSync(OUT, { recursive: true });

const vite = (cwd, args, opts = {}) => spawn(process.execPath, [join(cwd, 'node_modules/vite/bin/vite.js'), ...args], { cwd, ...opts });

function build(cwd) {
  execFileSync(process.execPath, [join(cwd, 'node_modules/vite/bin/vite.js'), 'build', '--logLevel', 'warn'], { cwd, stdio: 'inherit' });
}

/** A checkout of `ref` in a git worktree under test-results/page-bench/<name> (node_modules linked), built. */
function checkout(ref, name) {
  const dir = join(OUT, name);
  if (existsSync(dir)) execFileSync('git', ['worktree', 'remove', '--force', dir], { cwd: ROOT, stdio: 'ignore' });
  rmSync(dir, { recursive: true, force: true });
  execFileSync('git', ['worktree', 'add', '--detach', dir, ref], { cwd: ROOT, stdio: 'ignore' });
  symlinkSync(join(ROOT, 'node_modules'), join(dir, 'node_modules'));
  build(dir);
  return dir;
}

/** `vite preview` of cwd's dist on a free port; resolves with its URL once it answers. */
async function preview(cwd, port) {
  const server = vite(cwd, ['preview', '--strictPort', '--bypass-lock', '--host', '127.0.0.1', '--port', String(port)], { stdio: 'ignore' });
  const url = `http://127.0.0.1:${port}/`;
  for (let i = 0; i < 100; i++) {
    if (server.exitCode !== null) throw new Error(`vite preview in ${cwd} exited (${server.exitCode}); is port ${port} free?`);
    if (await fetch(url).then((r) => r.ok, () => false)) return { url, server };
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error(`vite preview in ${cwd} did not answer on ${url}`);
}

const LAUNCH = {
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader'],
};
const VIEWPORT = { viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 };
const browser = await chromium.launch(LAUNCH);

/** Records every animation frame's time (the studio draws once per frame), for gaps and rates. */
function frameRecorder() {
  const times = [];
  window.__benchFrames = times;
  const tick = (t) => {
    if (times.length > 5000) times.splice(0, 2500);
    times.push(t);
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

/** Counts the context's requests, 304s, response body bytes and requests to other origins. */
function watchNetwork(context, url) {
  const origin = new URL(url).origin;
  const net = { requests: 0, notModified: 0, bytes: 0, external: 0 };
  // counted, not routed: Playwright turns the HTTP cache off in a context with routes, and the
  // reload is measured with it (the browser tests block other origins; here none may appear)
  context.on('request', (req) => {
    const u = new URL(req.url());
    if (/^(https?|wss?):$/.test(u.protocol) && u.origin !== origin) net.external += 1;
  });
  context.on('requestfinished', async (req) => {
    const res = await req.response().catch(() => null);
    const sizes = await req.sizes().catch(() => null);
    net.requests += 1;
    if (res?.status() === 304) net.notModified += 1;
    net.bytes += sizes?.responseBodySize ?? 0;
  });
  return net;
}

async function openSite(url) {
  const context = await browser.newContext(VIEWPORT);
  context.setDefaultTimeout(READY_MS);
  await context.addInitScript(frameRecorder);
  const net = watchNetwork(context, url);
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  return { context, page, net, errors };
}

/** A first visit and a reload in a fresh profile with a disk cache, as a visitor's browser has. */
async function visits(site) {
  const profile = mkdtempSync(join(tmpdir(), 'page-bench-profile-'));
  const context = await chromium.launchPersistentContext(profile, { ...LAUNCH, ...VIEWPORT });
  try {
    context.setDefaultTimeout(READY_MS);
    const net = watchNetwork(context, site.url);
    const page = context.pages()[0] ?? (await context.newPage());
    await page.goto(site.url);
    await waitReady(page);
    site.startup.push(await startupNumbers(page, net));
    Object.assign(net, { requests: 0, notModified: 0, bytes: 0 });
    await page.reload();
    await waitReady(page);
    site.reload.push(await startupNumbers(page, net));
    site.external += net.external;
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  }
}

async function waitReady(page) {
  await page.waitForFunction(() => window.__studio?.ready || window.__studio?.error, null, { timeout: READY_MS });
  const err = await page.evaluate(() => window.__studio.error);
  if (err) throw new Error(`the studio failed to start: ${err.kind}: ${err.message}`);
}

const settle = (page) => page.waitForFunction(() => window.__studio.settled(), null, { timeout: READY_MS, polling: 20 });

async function startupNumbers(page, net) {
  await page.waitForTimeout(1500); // let the last requests finish and be counted
  const t = await page.evaluate(() => {
    const nav = performance.getEntriesByType('navigation')[0];
    return { ...window.__studio.timings, firstFrame: window.__studio.firstFrameMs, dcl: nav?.domContentLoadedEventEnd ?? NaN, threads: window.__studio.runtime?.threads ?? NaN };
  });
  return { ...t, kbDownloaded: net.bytes / 1024, requests: net.requests, notModified: net.notModified };
}

/** `runs` seed changes under a trace; one row of stages per change, plus the hook's numbers. */
async function latency(page, count, round) {
  await page.evaluate((n) => window.__studio.set({ samples: n, view: 'samples', lengthFrames: 60, filmBlend: 0, zBlend: 0 }), count);
  await settle(page);
  await page.waitForTimeout(500);
  await browser.startTracing(page, { categories: CATEGORIES });
  const hook = [];
  for (let i = 0; i < RUNS; i++) {
    await page.evaluate((s) => window.__studio.set({ seed: s }), 7000 + round * 1000 + count * 100 + i);
    await settle(page);
    hook.push(await page.evaluate(() => window.__studio.lastLatencyMs));
    await page.waitForTimeout(150 + ((i * 97) % 200)); // changes land at different points of the frame cycle
  }
  const events = JSON.parse((await browser.stopTracing()).toString('utf8')).traceEvents;
  const rows = generationRows(events);
  if (rows.length !== RUNS) console.warn(`  trace holds ${rows.length} generations for ${RUNS} changes`);
  return rows.map((r, i) => ({ ...r, hook: hook[i] }));
}

/** A slider's drag path: the thumb swept back and forth over its track. */
async function sliderPath(page, control) {
  await page.evaluate(() => window.__studio.set({ samples: 1, view: 'samples', lengthFrames: 60 }));
  await settle(page);
  const input = page.locator(`[data-control="${control}"]`);
  await input.scrollIntoViewIfNeeded();
  const box = await input.boundingBox();
  const y = box.y + box.height / 2;
  return (phase) => ({ x: box.x + 6 + (box.width - 12) * (phase < 0.5 ? 2 * phase : 2 - 2 * phase), y });
}

/** A 2-second mouse drag along `at(phase)` (phase: seconds into the drag, mod 1), pressed at at(0). */
async function drag(page, slider, at) {
  const start = at(0);
  await page.mouse.move(start.x, start.y);
  await page.mouse.down();
  await browser.startTracing(page, { categories: CATEGORIES });
  const before = await page.evaluate(() => ({ frames: window.__studio.framesRendered, motions: window.__studio.generation, t: performance.now(), n: window.__benchFrames.length }));
  const t0 = Date.now();
  let moves = 0;
  while (Date.now() - t0 < DRAG_MS) {
    const p = at(((Date.now() - t0) / 1000) % 1);
    await page.mouse.move(p.x, p.y);
    moves += 1;
    await page.waitForTimeout(16);
  }
  const after = await page.evaluate((n) => ({ frames: window.__studio.framesRendered, motions: window.__studio.generation, t: performance.now(), stamps: window.__benchFrames.slice(n) }), before.n);
  const events = JSON.parse((await browser.stopTracing()).toString('utf8')).traceEvents;
  await page.mouse.up();
  await settle(page);
  const seconds = (after.t - before.t) / 1000;
  const gaps = after.stamps.slice(1).map((t, i) => t - after.stamps[i]);
  const pid = events.find((e) => e.name === 'thread_name' && e.args?.name === 'CrRendererMain' && events.some((f) => f.pid === e.pid && f.name === 'FireAnimationFrame'))?.pid;
  const tasks = pid === undefined ? [] : threadEvents(events, 'RunTask', 'CrRendererMain', pid);
  const span = tasks.length ? [Math.min(...tasks.map((t) => t.start)), Math.max(...tasks.map((t) => t.end))] : [0, 0];
  // commits cut to the tasks' span: one that began before the trace would count time outside it
  const clip = (c) => ({ start: Math.max(c.start, span[0]), end: Math.min(c.end, span[1]) });
  const commits = pid === undefined ? 0 : unionMs(threadEvents(events, 'Commit', 'CrRendererMain', pid).map(clip).filter((c) => c.end > c.start));
  return {
    slider,
    moves,
    fps: (after.frames - before.frames) / seconds,
    motionsPerS: (after.motions - before.motions) / seconds,
    maxGapMs: Math.max(0, ...gaps),
    p95GapMs: percentile(gaps, 95),
    longestTaskMs: Math.max(0, ...tasks.map((t) => t.end - t.start)),
    gpuWaitShare: span[1] > span[0] ? commits / (span[1] - span[0]) : NaN,
  };
}

/** Starts the site's preview server again if it is gone (on a crowded machine it may be killed). */
async function ensureServer(site) {
  if (site.server.exitCode === null && site.server.signalCode === null && (await fetch(site.url).then((r) => r.ok, () => false))) return;
  console.warn(`  ${site.label}: vite preview had stopped; starting it again`);
  const { server } = await preview(site.cwd, site.port);
  servers.push(server);
  site.server = server;
}

async function measureSite(site, round) {
  await ensureServer(site);
  if (!DRAGS_ONLY) await visits(site);
  if (STARTUP_ONLY) return;
  const { context, page, net, errors } = await openSite(site.url);
  await page.goto(site.url);
  await waitReady(page);
  for (const count of DRAGS_ONLY ? [] : COUNTS) {
    const rows = await latency(page, count, round);
    (site.latency[count] ??= []).push(...rows);
    const med = (k) => percentile(rows.map((r) => r[k]), 50).toFixed(0);
    console.log(`  ${site.label}, ${count} sample(s): change to first frame ${med('total')} ms, to screen ${med('screen')} ms (decode ${med('decode')} ms)`);
  }
  const paths = [...SLIDERS.map(([slider, control]) => [slider, () => sliderPath(page, control)]), ...(await hasTeach(page) ? TEACH_DRAGS.map(([name, path]) => [name, () => path(page, settle)]) : [])];
  for (const [slider, path] of paths) {
    const d = await drag(page, slider, await path());
    site.drags.push(d);
    console.log(`  ${site.label}, drag ${slider}: ${d.fps.toFixed(1)} frames/s, ${d.motionsPerS.toFixed(1)} motions/s, longest gap ${d.maxGapMs.toFixed(0)} ms`);
  }
  await page.evaluate(() => window.__studio.set({ view: 'samples' }));
  site.external += net.external;
  site.errors.push(...errors);
  await context.close();
}

/** What docs/page-bench.md says above the tables: what is measured and how to regenerate it. */
const REPORT_HEADER = `# Page benchmark

\`npm run bench:page\` builds the site, serves it with \`vite preview\` and measures it in headless
Chromium (SwiftShader, 1280 x 800): the stages from a control change to the first frame on screen
(1 and 4 samples, 10 seed changes each per round), the frames per second while a slider, the latent
pad or the bank map is dragged for 2 s, and the start-up of a first visit and of a reload.
\`-- --baseline REF\` measures another commit's site in the same run, alternating the two;
\`-- --rounds N\`, \`-- --drags\` (the drags only), \`-- --startup\` (the start-up visits only), \`-- --out FILE\` (default: this file). Measure on
an idle CPU: a training run or the browser tests beside it move every figure by 1.5-3x. The runs
before this one are in this file's history (\`git log -p docs/page-bench.md\`).

`;

/** Writes the tables (to --out) and the raw numbers; after every round, so a cut-short run leaves them. */
function writeReport(roundsDone) {
  const load1 = loadavg();
  const md = [
    `Page benchmark (\`npm run bench:page${argv.length ? ` -- ${argv.join(' ')}` : ''}\`): built site under \`vite preview\`, headless Chromium ${chromiumVersion} with SwiftShader (software WebGL), 1280 × 800, ` +
      `${cpus().length} cores, load average ${load0[0].toFixed(1)} at the start and ${load1[0].toFixed(1)} at the end; ${roundsDone} of ${ROUNDS} rounds, sites alternating; ${RUNS} seed changes per sample count and round, 60 frames each.`,
    '',
    latencyTable(sites, COUNTS),
    '',
    dragTable(sites),
    '',
    startupTable(sites),
    '',
  ].join('\n');
  writeFileSync(join(OUT, 'result.json'), JSON.stringify({ sites: sites.map(({ cwd, server, ...s }) => s), load: [load0, load1] }, null, 1));
  mkdirSync(dirname(REPORT), { recursive: true });
  writeFileSync(REPORT, `${REPORT_HEADER}${md}\n`);
  return md;
}

// ---------------------------------------------------------------------------------------------
const load0 = loadavg();
const chromiumVersion = browser.version();
const servers = [];
// stopped early: the preview servers go too (Playwright closes its browsers itself)
for (const signal of ['SIGINT', 'SIGTERM']) process.on(signal, () => process.exit(130));
process.on('exit', () => servers.forEach((s) => s.kill()));
const sites = [];
try {
  const short = (ref) => execFileSync('git', ['rev-parse', '--short', ref], { cwd: ROOT }).toString().trim();
  const roots = [];
  if (BASELINE) roots.push({ label: `baseline ${short(BASELINE)}`, cwd: checkout(BASELINE, 'baseline-src') });
  if (TARGET) roots.push({ label: `${BASELINE ? 'this change ' : ''}${short(TARGET)}`, cwd: checkout(TARGET, 'target-src') });
  else {
    if (BUILD || !existsSync(join(ROOT, 'dist', 'index.html'))) build(ROOT);
    const dirty = execFileSync('git', ['status', '--porcelain', '--', 'web', 'index.html', 'vite.config.ts'], { cwd: ROOT }).toString().trim() !== '';
    roots.push({ label: `${BASELINE ? 'this change ' : ''}${short('HEAD')}${dirty ? '+' : ''}`, cwd: ROOT });
  }
  for (const [i, r] of roots.entries()) {
    const port = Number(process.env.BENCH_PORT ?? 4290) + i;
    const { url, server } = await preview(r.cwd, port);
    servers.push(server);
    sites.push({ ...r, url, port, server, latency: {}, drags: [], startup: [], reload: [], external: 0, errors: [] });
  }
  for (let round = 0; round < ROUNDS; round++) {
    for (const site of round % 2 === 0 ? sites : [...sites].reverse()) {
      console.log(`round ${round + 1}/${ROUNDS}: ${site.label}`);
      await measureSite(site, round);
    }
    if (round + 1 < ROUNDS) writeReport(round + 1);
  }
} finally {
  await browser.close();
  for (const s of servers) s.kill();
  for (const name of ['baseline-src', 'target-src']) {
    if (existsSync(join(OUT, name))) execFileSync('git', ['worktree', 'remove', '--force', join(OUT, name)], { cwd: ROOT, stdio: 'ignore' });
  }
}

console.log(`\n${writeReport(ROUNDS)}`);
const problems = sites.flatMap((s) => [...(s.external ? [`${s.label}: ${s.external} requests to other origins`] : []), ...s.errors.map((e) => `${s.label}: page error ${e}`)]);
if (problems.length) {
  console.error(problems.join('\n'));
  process.exit(1);
}
