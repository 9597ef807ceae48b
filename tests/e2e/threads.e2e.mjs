#!/usr/bin/env node
// Browser checks of the decoder's threads (issue 36) on the built site, headless Chromium:
//  - served by `vite preview` (E2E_URL, COOP/COEP headers): the page is cross-origin isolated;
//    asked for 1 and for 2 threads, the worker reports that count, the footer says it, and the
//    torch parity goldens (tests/fixtures/parity) decode within 1e-4 at both;
//  - served with no headers at all (a static host, E2E_DIST): the page's service worker isolates
//    it with one reload, and the page's default thread count (threads.ts) is what the footer shows;
//  - with service workers blocked: the page stays unisolated and runs on one thread, no error.
import { existsSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { chromium } from 'playwright-core';
import { assert, check, finish } from './checks.mjs';
import { keepToOrigin, serveDist } from './distServer.mjs';

const DIST = resolve(process.env.E2E_DIST ?? 'dist');
const PREVIEW = process.env.E2E_URL ?? 'http://127.0.0.1:4173/';
const FIXTURES = resolve(process.env.UMCVAE_PARITY_DIR ?? 'tests/fixtures/parity');
const READY_MS = Number(process.env.E2E_READY_TIMEOUT_MS ?? 240000);
const TOLERANCE = 1e-4;
if (!existsSync(join(DIST, 'models', 'manifest.json'))) {
  console.log(`threads.e2e skipped: ${DIST}/models/manifest.json does not exist`);
  process.exit(0);
}

const { server, origin: STATIC } = await serveDist(DIST);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader'] });
const problems = [];

/** A fresh context on `origin`'s page; `threads` asks the worker for that count; resolves once ready. */
async function open(url, { threads = null, serviceWorkers = 'allow' } = {}) {
  const context = await browser.newContext({ viewport: { width: 960, height: 600 }, deviceScaleFactor: 1, serviceWorkers });
  context.setDefaultNavigationTimeout(READY_MS);
  const offOrigin = [];
  await keepToOrigin(context, new URL(url).origin, offOrigin);
  await context.addInitScript((n) => {
    window.__studioTest = true;
    window.__studioTestFast = true;
    if (n !== null) window.__studioTestThreads = n;
  }, threads);
  const page = await context.newPage();
  const navigations = [];
  page.on('framenavigated', (f) => f === page.mainFrame() && navigations.push(f.url()));
  page.on('pageerror', (e) => problems.push(`${url}: page error: ${e.message}`));
  page.on('console', (m) => m.type() === 'error' && problems.push(`${url}: console error: ${m.text()}`));
  await page.goto(url);
  await page.waitForFunction(() => window.__studio?.ready === true || (window.__studio?.error ?? null) !== null, null, { timeout: READY_MS });
  const error = await page.evaluate(() => window.__studio.error);
  assert(error === null, `the page failed to start: ${JSON.stringify(error)}`);
  const state = await page.evaluate(() => ({
    isolated: self.crossOriginIsolated,
    runtime: window.__studio.runtime,
    cores: navigator.hardwareConcurrency,
    footer: document.querySelector('.panel-status')?.textContent ?? '',
  }));
  return { context, page, navigations, offOrigin, ...state };
}

const label = (n) => `wasm, ${n} thread${n === 1 ? '' : 's'}`;
// web/generator/threads.ts pageThreads: the runtime's default min(4, ceil(cores / 2)), at least 2 where there are 2
const pageThreads = (cores) => Math.min(cores, Math.max(2, Math.min(4, Math.ceil(Math.max(1, cores) / 2))));

/** The goldens' inputs and motions as plain arrays (index.json: [{name, B, T, z, gamma, beta, motion}]). */
function goldens() {
  const f32 = (file) => Array.from(new Float32Array(new Uint8Array(readFileSync(join(FIXTURES, file))).buffer));
  return JSON.parse(readFileSync(join(FIXTURES, 'index.json'), 'utf8')).map((c) => ({
    name: c.name, B: c.B, T: c.T, z: f32(c.z), gamma: f32(c.gamma), beta: f32(c.beta), motion: f32(c.motion),
  }));
}

/** Decodes every golden in the page; returns the largest |page - torch| of each. */
function parity(page, cases) {
  return page.evaluate(async (all) => {
    const out = [];
    for (const c of all) {
      const m = await window.__studio.decode({ batch: c.B, length: c.T, z: new Float32Array(c.z), gamma: new Float32Array(c.gamma), beta: new Float32Array(c.beta) });
      let max = m.data.length === c.motion.length ? 0 : Infinity;
      for (let i = 0; i < c.motion.length && max !== Infinity; i++) max = Math.max(max, Math.abs(m.data[i] - c.motion[i]));
      out.push({ name: c.name, max });
    }
    return out;
  }, cases);
}

const cases = existsSync(join(FIXTURES, 'index.json')) ? goldens() : [];
if (cases.length === 0) console.log(`  (no parity goldens in ${FIXTURES}: the parity checks are skipped)`);

for (const threads of [1, 2]) {
  await check(`preview (COOP/COEP headers), ${label(threads)}: isolated, the footer says so, parity with torch <= ${TOLERANCE}`, async () => {
    const s = await open(PREVIEW, { threads });
    try {
      assert(s.isolated === true, 'the preview page is not cross-origin isolated');
      assert(s.runtime?.isolated === true && s.runtime.threads === threads, `the worker runs ${JSON.stringify(s.runtime)}, asked for ${threads} threads`);
      assert(s.footer.includes(label(threads)), `the footer says "${s.footer}"`);
      for (const r of await parity(s.page, cases)) assert(r.max <= TOLERANCE, `${r.name}: max |web - torch| ${r.max} at ${threads} threads`);
      assert(s.offOrigin.length === 0, `requests off the origin: ${s.offOrigin.join(', ')}`);
    } finally {
      await s.context.close();
    }
  });
}

await check("a static host (no headers): the service worker isolates the page with one reload; the page's default threads", async () => {
  const s = await open(`${STATIC}/`);
  try {
    assert(s.isolated === true, 'the page is not isolated after the service worker');
    const reloads = s.navigations.length - 1;
    assert(reloads === 1, `the page loaded ${s.navigations.length} times, expected 2 (one reload)`);
    const want = pageThreads(s.cores);
    assert(s.runtime?.threads === want, `the worker runs ${JSON.stringify(s.runtime)}, the default for ${s.cores} cores is ${want}`);
    assert(s.footer.includes(label(want)), `the footer says "${s.footer}"`);
    // a second visit in the same profile is isolated from the start: no reload
    const again = [];
    s.page.on('framenavigated', (f) => f === s.page.mainFrame() && again.push(f.url()));
    await s.page.goto(`${STATIC}/`);
    await s.page.waitForFunction(() => window.__studio?.ready === true, null, { timeout: READY_MS });
    assert(again.length === 1 && (await s.page.evaluate(() => self.crossOriginIsolated)), `the second visit navigated ${again.length} times`);
    assert(s.offOrigin.length === 0, `requests off the origin: ${s.offOrigin.join(', ')}`);
  } finally {
    await s.context.close();
  }
});

await check('a static host with service workers blocked: not isolated, one thread, no error', async () => {
  const s = await open(`${STATIC}/`, { serviceWorkers: 'block', threads: 2 });
  try {
    assert(s.isolated === false, 'the page is isolated without headers or service worker');
    assert(s.runtime?.threads === 1 && s.runtime.isolated === false, `the worker runs ${JSON.stringify(s.runtime)}`);
    assert(s.footer.includes(label(1)), `the footer says "${s.footer}"`);
    assert(s.navigations.length === 1, `the page loaded ${s.navigations.length} times`);
  } finally {
    await s.context.close();
  }
});

await check('no page errors or console errors', async () => {
  assert(problems.length === 0, problems.slice(0, 5).join('; '));
});

await browser.close();
server.close();
finish('threads.e2e');
