// The harness of the studio's browser tests (tests/e2e/studio.e2e.mjs): headless Chromium through
// playwright-core, pages that record requests to other origins and console errors, helpers that
// open the studio, regenerate and measure motion, and the small test runner.
import { chromium } from 'playwright-core';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';

export const BASE = process.env.E2E_URL ?? 'http://127.0.0.1:4173/';
export const ORIGIN = new URL(BASE).origin;
export const OUT = 'test-results';
export const DIST = process.env.E2E_DIST ?? 'dist';
// Generous: on a machine shared with a training run a cold start can take a minute.
export const READY_MS = Number(process.env.E2E_READY_TIMEOUT_MS ?? 240_000);
export const STEP_MS = Number(process.env.E2E_STEP_TIMEOUT_MS ?? 120_000);
mkdirSync(OUT, { recursive: true });

export const browser = await chromium.launch({
  timeout: READY_MS,
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader'],
});

/** Every request to another origin, across all pages (must stay empty). */
export const external = [];
/** Console errors and uncaught exceptions of pages that should have none. */
export const consoleErrors = [];
export const measures = {};

export async function newPage({ viewport = { width: 1280, height: 800 }, expectErrors = false, route, init } = {}) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  if (init) await context.addInitScript(init);
  context.setDefaultTimeout(STEP_MS);
  context.setDefaultNavigationTimeout(READY_MS);
  // Full quality only when the run refreshes docs/screenshot.png; otherwise no MSAA (CPU rendering).
  await context.addInitScript((fast) => {
    window.__studioTest = true;
    window.__studioTestFast = fast;
  }, process.env.UPDATE_SCREENSHOT !== '1');
  await context.route('**/*', async (r) => {
    const url = new URL(r.request().url());
    if (url.origin !== ORIGIN) {
      external.push(url.href);
      return r.abort('blockedbyclient');
    }
    if (route && (await route(r, url))) return;
    return r.continue();
  });
  const page = await context.newPage();
  if (!expectErrors) {
    page.on('console', (m) => {
      if (m.type() === 'error') consoleErrors.push(`${m.text()} (${m.location().url})`);
    });
    page.on('pageerror', (e) => consoleErrors.push(`uncaught: ${e.message}`));
  }
  return { context, page };
}

/** Screenshots without a focus ring from the last control a test touched. */
export async function shoot(page, name) {
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  await page.screenshot({ path: join(OUT, name) });
}

export async function openStudio(page, hash = '') {
  const t0 = Date.now();
  await page.goto(BASE + (hash ? `#${hash}` : ''));
  await waitReady(page);
  return Date.now() - t0;
}

export async function waitReady(page) {
  await page.waitForFunction(() => window.__studio?.ready || window.__studio?.error, null, { timeout: READY_MS });
  const err = await page.evaluate(() => window.__studio.error);
  if (err) throw new Error(`the studio failed to start: ${err.kind}: ${err.message}`);
}

/** Applies a state patch (or runs `act`) and waits until the resulting motion is on screen. */
export async function regenerate(page, patchOrAct) {
  if (typeof patchOrAct === 'function') await patchOrAct();
  else await page.evaluate((p) => window.__studio.set(p), patchOrAct);
  await page.waitForFunction(() => window.__studio.settled(), null, { timeout: STEP_MS, polling: 50 });
  return page.evaluate(() => window.__studio.lastMotion());
}

export function digest(m) {
  let h = 2166136261;
  const bytes = new Uint8Array(new Float32Array(m.data).buffer);
  for (let i = 0; i < bytes.length; i++) h = Math.imul(h ^ bytes[i], 16777619) >>> 0;
  return `${m.dims.join('x')}:${h.toString(16)}`;
}

/** Per sample: largest range over time of any rotation channel, and the root's ground travel. */
export function movement(m) {
  const [B, T, C] = m.dims;
  const out = [];
  for (let b = 0; b < B; b++) {
    let maxRange = 0;
    for (let c = 0; c < C - 3; c++) {
      let lo = Infinity;
      let hi = -Infinity;
      for (let t = 0; t < T; t++) {
        const v = m.data[(b * T + t) * C + c];
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
      maxRange = Math.max(maxRange, hi - lo);
    }
    let travel = 0;
    for (let t = 1; t < T; t++) {
      const i = (b * T + t) * C + C - 3;
      const j = (b * T + t - 1) * C + C - 3;
      travel += Math.hypot(m.data[i] - m.data[j], m.data[i + 2] - m.data[j + 2]);
    }
    out.push({ maxRange, travel });
  }
  return out;
}

/** Fraction of sampled canvas pixels that differ between two moments `ms` apart, the largest of
 * `pairs` consecutive pairs: a slow action can sit near a turning point for one interval (a left-hand
 * wave once changed 0.18% of the pixels in 350 ms), a canvas that does not animate changes in none. */
export async function pixelChange(page, ms = 350, pairs = 3) {
  return page.evaluate(async ([wait, count]) => {
    const canvas = document.querySelector('canvas.stage-canvas');
    const w = 160;
    const h = Math.max(1, Math.round((canvas.height / canvas.width) * w));
    const grab = () => {
      const c = document.createElement('canvas');
      c.width = w;
      c.height = h;
      const ctx = c.getContext('2d');
      ctx.drawImage(canvas, 0, 0, w, h);
      return ctx.getImageData(0, 0, w, h).data;
    };
    let best = 0;
    let a = grab();
    for (let p = 0; p < count; p++) {
      await new Promise((r) => setTimeout(r, wait));
      const b = grab();
      let changed = 0;
      for (let i = 0; i < a.length; i += 4) if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 12) changed++;
      best = Math.max(best, changed / (w * h));
      a = b;
    }
    return best;
  }, [ms, pairs]);
}

export const tests = [];
export const test = (name, fn) => tests.push({ name, fn });
export function assert(cond, msg) {
  if (!cond) throw new Error(msg);
}

// ------------------------------------------------------------------------------------------

/** Runs the registered tests in order; `mainPage()` gives the page to capture when one fails. */
export async function runTests(mainPage) {
  let passed = 0;
  let failed = 0;
  const started = Date.now();
  // E2E_ONLY=regex runs the first test (it loads the page) and the tests whose names match.
  const only = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY, 'i') : null;
  for (const [i, t] of tests.entries()) {
    if (only && i > 0 && !only.test(t.name)) continue;
    const t0 = Date.now();
    try {
      const note = await t.fn();
      passed++;
      console.log(`  ✓ ${t.name} (${((Date.now() - t0) / 1000).toFixed(1)} s)${note ? ` — ${note}` : ''}`);
    } catch (err) {
      failed++;
      console.log(`  ✗ ${t.name} (${((Date.now() - t0) / 1000).toFixed(1)} s)\n      ${String(err?.message ?? err).split('\n').join('\n      ')}`);
      const page = mainPage();
      if (page) await page.screenshot({ path: join(OUT, `failure-${passed + failed}.png`) }).catch(() => {});
    }
  }
  await browser.close();
  console.log(`e2e budgets: ${JSON.stringify(measures)}`);
  console.log(`${passed} passed, ${failed} failed (${((Date.now() - started) / 1000).toFixed(0)} s)`);
  process.exit(failed === 0 ? 0 : 1);
}
