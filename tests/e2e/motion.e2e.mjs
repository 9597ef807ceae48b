#!/usr/bin/env node
// Browser end-to-end checks of the root's path as the page gives it (issue 31): the JSON download
// (the motion as shown: the root after the foot lock when it is on) of 6 samples of every action, at
// the default length and at the longest length the page offers, on the built site (E2E_DIST, default dist/) in headless
// Chromium. Per action, against the real clips (tests/fixtures/real_root_steps.json, written by
// `python -m umcvae.evaluate.root_steps`): no one-frame step of the root beyond 1.5x the real 99th
// percentile or 2.5 cm, where that is more (a lurch), and for the walks and runs no slide back (a move against the body's heading
// over 4 frames beyond 2 cm); walks and runs also with the foot lock off.
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { assert, check, finish } from './checks.mjs';
import { keepToOrigin, serveDist } from './distServer.mjs';
import { chromium } from 'playwright-core';

const DIST = resolve(process.env.E2E_DIST ?? 'dist');
const OUT = resolve(process.env.E2E_OUT ?? 'test-results/motion');
const READY_MS = Number(process.env.E2E_READY_TIMEOUT_MS ?? 240000);
const STEP_MS = Number(process.env.E2E_STEP_TIMEOUT_MS ?? 120000);
const REAL = JSON.parse(readFileSync('tests/fixtures/real_root_steps.json', 'utf8'));
const FORWARD = new Set(['walk', 'run']);
mkdirSync(OUT, { recursive: true });
if (!existsSync(join(DIST, 'models', 'manifest.json'))) {
  console.log(`motion.e2e skipped: ${DIST}/models/manifest.json does not exist`);
  process.exit(0);
}

const { server, origin: ORIGIN } = await serveDist(DIST);

/** samples [n][T][147] -> the root's largest one-frame horizontal step (m) and where. */
export function largestStep(samples) {
  let best = { step: 0, sample: -1, frame: -1 };
  samples.forEach((m, n) => {
    for (let t = 1; t < m.length; t++) {
      const s = Math.hypot(m[t][144] - m[t - 1][144], m[t][146] - m[t - 1][146]);
      if (s > best.step) best = { step: s, sample: n, frame: t };
    }
  });
  return best;
}

/** samples -> the least move of the root along the body's heading over `span` frames (m), and where. */
export function leastHeadingMove(samples, span) {
  let best = { move: Infinity, sample: -1, frame: -1 };
  samples.forEach((m, n) => {
    for (let t = 0; t + span < m.length; t++) {
      const r = m[t];
      // the root's +Z image: the cross product of its two stored rotation columns, flattened
      const [ax, ay, az] = normalize(r.slice(0, 3));
      const d = ax * r[3] + ay * r[4] + az * r[5];
      const [bx, by, bz] = normalize([r[3] - d * ax, r[4] - d * ay, r[5] - d * az]);
      const [fx, fz] = normalize([ay * bz - az * by, ax * by - ay * bx]);
      const move = (m[t + span][144] - r[144]) * fx + (m[t + span][146] - r[146]) * fz;
      if (move < best.move) best = { move, sample: n, frame: t };
    }
  });
  return best;
}
function normalize(v) {
  const n = Math.hypot(...v);
  return v.map((x) => x / n);
}

const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
context.setDefaultTimeout(STEP_MS);
context.setDefaultNavigationTimeout(READY_MS);
const offOrigin = [];
await keepToOrigin(context, ORIGIN, offOrigin);
await context.addInitScript(() => {
  window.__studioTest = true;
  window.__studioTestFast = true;
});
const page = await context.newPage();
await page.goto(ORIGIN + '/#seed=21');
await page.waitForFunction(() => window.__studio?.ready === true || (window.__studio?.error ?? null) !== null, null, { timeout: READY_MS });
const defaultLength = await page.evaluate(() => window.__studio.state().lengthFrames);
const manifest = JSON.parse(readFileSync(join(DIST, 'models', 'manifest.json'), 'utf8'));

/** The JSON download of `count` samples of `action` -> samples[n][T][147] as shown. */
async function shown(action, frames, footLock) {
  const gen = await page.evaluate(() => window.__studio.generation);
  await page.evaluate((s) => window.__studio.set(s), { action, style: 'any', seed: 21, lengthFrames: frames, samples: 6, view: 'samples', footLock });
  await page.waitForFunction((n) => window.__studio.generation > n && window.__studio.settled(), gen, { polling: 100, timeout: STEP_MS });
  const button = page.locator('[data-export=json]');
  await button.scrollIntoViewIfNeeded();
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), button.click()]);
  const path = join(OUT, `${action}_${frames}_${footLock ? 'lock' : 'nolock'}.json`);
  await download.saveAs(path);
  const doc = JSON.parse(readFileSync(path, 'utf8'));
  assert(doc.dims[0] === 6 && doc.dims[1] === frames, `${action}: dims ${JSON.stringify(doc.dims)}`);
  assert((doc.foot_lock !== null) === footLock, `${action}: foot_lock ${JSON.stringify(doc.foot_lock)} with the lock ${footLock ? 'on' : 'off'}`);
  return doc.samples.map((s) => s.motion);
}

const longest = await page.evaluate(() => Number(document.querySelector('[data-control=length]').max));
for (const frames of [defaultLength, longest]) {
  for (const { name } of manifest.actions) {
    for (const footLock of FORWARD.has(name) ? [true, false] : [true]) {
      await check(`${name}, ${frames} frames, foot lock ${footLock ? 'on' : 'off'}: no lurch${FORWARD.has(name) ? ', no slide back' : ''}`, async () => {
        const real = REAL.actions[name];
        assert(real, `tests/fixtures/real_root_steps.json has no row for ${name}`);
        const samples = await shown(name, frames, footLock);
        const big = largestStep(samples);
        const limit = Math.max(REAL.lurch_factor * real.step_p99_cm, REAL.lurch_floor_cm) / 100;
        console.log(`       largest step ${(100 * big.step).toFixed(1)} cm (sample ${big.sample}, frame ${big.frame}); real p99 ${real.step_p99_cm} cm`);
        assert(big.step <= limit, `a ${(100 * big.step).toFixed(1)} cm step at frame ${big.frame} of sample ${big.sample}: over ${REAL.lurch_factor} x the real p99 or ${REAL.lurch_floor_cm} cm (${(100 * limit).toFixed(1)} cm)`);
        if (FORWARD.has(name)) {
          const back = leastHeadingMove(samples, REAL.span_frames);
          assert(back.move >= -REAL.slide_back_cm / 100, `sample ${back.sample} slides back ${(-100 * back.move).toFixed(1)} cm over frames ${back.frame}-${back.frame + REAL.span_frames}`);
        }
      });
    }
  }
}

await check('no request leaves the origin', () => {
  assert(offOrigin.length === 0, `requests left the origin: ${offOrigin.join(', ')}`);
});
await browser.close();
server.close();
finish('motion.e2e');
