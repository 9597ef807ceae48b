#!/usr/bin/env node
// Browser end-to-end checks of the "see inside" teaching view (issue 35) on the built site
// (E2E_DIST, default dist/), served here on 127.0.0.1: the panel's button opens it and the link
// keeps it (view=teach); the pipeline shows the shapes of the sample on screen; a click on the
// bank map plays that entry; a drag from one point to another sets the FiLM blend's sources and
// value, and the handle on their segment its value; the latent pad moves z (the motion changes,
// the link keeps the point), from the pointer, the keyboard and a touch; the small multiples are
// decoded; at 390 x 844 the view sits under the stage. Screenshots go to test-results/teach/;
// UPDATE_SCREENSHOT=1 (or a missing docs/teach.png) copies the desktop one to docs/teach.png.
// Headless Chromium from /usr/bin/chromium through playwright-core; prints one line per check.
import { copyFileSync, existsSync, mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { assert, check, finish } from './checks.mjs';
import { keepToOrigin, serveDist } from './distServer.mjs';
import { chromium } from 'playwright-core';

const DIST = resolve(process.env.E2E_DIST ?? 'dist');
const OUT = resolve(process.env.E2E_OUT ?? 'test-results/teach');
const READY_MS = Number(process.env.E2E_READY_TIMEOUT_MS ?? 240000);
const STEP_MS = Number(process.env.E2E_STEP_TIMEOUT_MS ?? 120000);
mkdirSync(OUT, { recursive: true });
if (!existsSync(join(DIST, 'models', 'manifest.json'))) {
  console.log(`teach.e2e skipped: ${DIST}/models/manifest.json does not exist`);
  process.exit(0);
}

const { server, origin: ORIGIN } = await serveDist(DIST);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
const offOrigin = [];
const problems = [];
async function open(hash, options = {}) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, ...options });
  context.setDefaultTimeout(STEP_MS);
  context.setDefaultNavigationTimeout(READY_MS);
  await keepToOrigin(context, ORIGIN, offOrigin);
  await context.addInitScript((full) => {
    window.__studioTest = true;
    window.__studioTestFast = !full;
  }, process.env.UPDATE_SCREENSHOT === '1');
  const page = await context.newPage();
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => m.type() === 'error' && problems.push(`console error: ${m.text()}`));
  await page.goto(`${ORIGIN}/${hash}`);
  await page.waitForFunction(() => window.__studio?.ready || window.__studio?.error, null, { timeout: READY_MS });
  const err = await page.evaluate(() => window.__studio.error);
  if (err) throw new Error(`the studio failed to start: ${err.kind}: ${err.message}`);
  return { context, page };
}
const settled = (page) => page.waitForFunction(() => window.__studio.settled(), null, { timeout: STEP_MS, polling: 50 });
const state = (page) => page.evaluate(() => window.__studio.state());
const motion = (page) => page.evaluate(() => window.__studio.lastMotion());
const same = (a, b) => a.dims.join() === b.dims.join() && a.data.every((x, i) => x === b.data[i]);
const mapReady = (page) => page.waitForFunction(() => window.__studio.teach?.mapReady(), null, { timeout: STEP_MS });

/** Entries whose map point has no other point within `px` (a click there means that entry), but not those in `not`; the map scrolled into view. */
async function isolatedEntries(page, px, not) {
  await page.locator('[data-control="bank-map"]').scrollIntoViewIfNeeded();
  return page.evaluate(([radius, skip]) => {
    const t = window.__studio.teach;
    const pts = [];
    for (let i = 0; ; i++) {
      const p = t.mapPoint(i);
      if (!p) break;
      pts.push(p);
    }
    const out = [];
    pts.forEach((p, i) => {
      if (out.length >= 40 || skip.includes(i)) return;
      if (pts.every((q, j) => j === i || Math.hypot(p.x - q.x, p.y - q.y) > radius)) out.push(i);
    });
    return out;
  }, [px, not]);
}

const { page } = await open('');
await settled(page);

await check('the panel\u2019s button opens the view, the link keeps it, and a reload comes back to it', async () => {
  await page.click('[data-control="teach-open"]');
  await page.waitForFunction(() => window.__studio.teach.open() && !document.querySelector('.teach').hidden);
  assert((await state(page)).view === 'teach', 'view is not teach');
  await page.waitForFunction(() => location.hash.includes('view=teach'), null, { timeout: 5000 });
  await page.reload();
  await page.waitForFunction(() => window.__studio?.ready);
  assert(await page.evaluate(() => window.__studio.teach.open()), 'the reload left the view');
  await settled(page);
});

await check('the pipeline shows the shapes of the sample on screen, for one sample and for three', async () => {
  for (const n of [1, 3]) {
    await page.evaluate((k) => window.__studio.set({ samples: k, lengthFrames: 52 }), n);
    await settled(page);
    const m = await motion(page);
    await page.waitForFunction((dims) => document.querySelector('[data-shape="motion"]')?.textContent.includes(`[${dims.join(', ')}]`), m.dims, { timeout: 5000 });
    const shapes = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('[data-shape]')].map((e) => [e.dataset.shape, e.textContent])));
    const [B, T, C] = m.dims;
    assert(B === n && T === 52, `motion dims ${m.dims}`);
    assert(shapes.z === `z [${B}, 256]`, `z shape "${shapes.z}"`);
    assert(shapes.film === `\u03b3, \u03b2 [${B}, ${T}, 256]`, `film shape "${shapes.film}"`);
    assert(shapes.motion.endsWith(`motion [${B}, ${T}, ${C}]`), `motion shape "${shapes.motion}"`);
    assert(shapes.body.startsWith(`${T} frames`), `body "${shapes.body}"`);
    assert(n > 1 ? (await page.locator('.teach-picker button').count()) === n : await page.isHidden('.teach-picker'), 'the sample picker');
  }
  await page.evaluate(() => window.__studio.set({ samples: 1, lengthFrames: 60 }));
  await settled(page);
  // the strips are drawn (the bank arrived): the gamma strip is not blank
  await page.waitForFunction(() => {
    const c = document.querySelector('[data-strip="gamma"]');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    return d.some((x, i) => i % 4 === 3 && x > 0);
  }, null, { timeout: STEP_MS });
});

await check('a click on the bank map plays that entry', async () => {
  await mapReady(page);
  const before = await motion(page);
  const s0 = await state(page);
  const [i] = await isolatedEntries(page, 4, []);
  assert(i !== undefined, 'no isolated map point');
  const p = await page.evaluate((k) => window.__studio.teach.mapPoint(k), i);
  await page.mouse.click(p.x, p.y);
  await page.waitForFunction((k) => window.__studio.state().filmA.index === k, i, { timeout: 5000 });
  await settled(page);
  const s = await state(page);
  assert(s.filmA.kind === 'entry' && s.filmA.index === i && s.filmBlend === 0, `filmA ${JSON.stringify(s.filmA)} t ${s.filmBlend}`);
  assert(!same(before, await motion(page)), 'the motion did not change');
  const source = await page.textContent('.teach-source');
  assert(source.includes(`#${i} `), `the pipeline names "${source}", not entry ${i}`);
  assert(s0.filmA.kind !== 'entry' || s0.filmA.index !== i, 'the entry was already playing');
});

await check('a drag from one point to another sets the blend\u2019s two sources and its value; the handle moves the value', async () => {
  // two points a click tells apart from their neighbours, far enough apart for the handle
  const candidates = await isolatedEntries(page, 4, []);
  const at = await page.evaluate((ks) => ks.map((k) => window.__studio.teach.mapPoint(k)), candidates);
  const a = candidates[0];
  const pa = at[0];
  const j = at.findIndex((p) => Math.hypot(p.x - pa.x, p.y - pa.y) > 120);
  assert(a !== undefined && j > 0, 'no two separate map points');
  const b = candidates[j];
  const pb = at[j];
  await page.mouse.move(pa.x, pa.y);
  await page.mouse.down();
  for (let k = 1; k <= 12; k++) await page.mouse.move(pa.x + ((pb.x - pa.x) * k) / 12, pa.y + ((pb.y - pa.y) * k) / 12);
  await page.mouse.up();
  await settled(page);
  let s = await state(page);
  assert(s.filmA.kind === 'entry' && s.filmA.index === a && s.filmB.kind === 'entry' && s.filmB.index === b && s.filmBlend === 0.5, `blend ${JSON.stringify([s.filmA, s.filmB, s.filmBlend])}`);
  assert(await page.isVisible('[data-control="teach-blend"]'), 'the blend slider is not shown');
  const mid = { x: (pa.x + pb.x) / 2, y: (pa.y + pb.y) / 2 };
  await page.mouse.move(mid.x, mid.y);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) await page.mouse.move(mid.x + ((pb.x - mid.x) * 0.6 * k) / 8, mid.y + ((pb.y - mid.y) * 0.6 * k) / 8);
  await page.mouse.up();
  await settled(page);
  s = await state(page);
  assert(s.filmBlend > 0.7 && s.filmBlend < 0.9 && s.filmB.index === b, `handle gave t = ${s.filmBlend}`);
  assert((await page.inputValue('[data-control="film-t"]')) === String(s.filmBlend), 'the panel\u2019s Blend FiLM slider does not show the value');
});

await check('the latent pad moves z and the motion; the link keeps the point; arrows move it', async () => {
  const centre = await motion(page);
  await page.locator('[data-control="latent-pad"]').scrollIntoViewIfNeeded();
  const from = await page.evaluate(() => window.__studio.teach.padPoint(0, 0));
  const to = await page.evaluate(() => window.__studio.teach.padPoint(2, 1));
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  let changes = 0;
  let last = centre;
  for (let k = 1; k <= 10; k++) {
    await page.mouse.move(from.x + ((to.x - from.x) * k) / 10, from.y + ((to.y - from.y) * k) / 10);
    await page.waitForTimeout(60);
    const m = await motion(page);
    if (!same(m, last)) changes++;
    last = m;
  }
  await page.mouse.up();
  await settled(page);
  const s = await state(page);
  assert(Math.abs(s.pad.u - 2) < 0.1 && Math.abs(s.pad.v - 1) < 0.1, `pad ${JSON.stringify(s.pad)}`);
  assert(changes >= 2, `the motion changed ${changes} times while dragging`);
  assert(!same(centre, await motion(page)), 'the motion is the centre\u2019s');
  await page.waitForFunction(() => /pad=2(\.\d+)?,1/.test(location.hash), null, { timeout: 5000 });
  const frame = await page.evaluate(() => window.__studio.clock().frame);
  await page.focus('[data-control="latent-pad"]');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowUp');
  const k = await state(page);
  assert(Math.abs(k.pad.u - s.pad.u - 0.1) < 1e-9 && Math.abs(k.pad.v - s.pad.v - 0.1) < 1e-9, `arrows gave ${JSON.stringify(k.pad)} from ${JSON.stringify(s.pad)}`);
  const playing = await page.evaluate(() => window.__studio.clock().playing);
  assert(playing, `the arrows stepped the clock (frame ${frame})`);
  await page.keyboard.press('Home');
  assert((await state(page)).pad.u === 0, 'Home did not bring z back');
  await settled(page);
});

await check('the small multiples decode the same z under every action and one entry under several z', async () => {
  const n0 = await page.evaluate(() => window.__studio.teach.multiplesDecoded());
  await page.evaluate(() => window.__studio.set({ pad: { u: -1.5, v: 0.5 } }));
  await page.waitForFunction((n) => window.__studio.teach.multiplesDecoded() > n, n0, { timeout: STEP_MS });
  for (const control of ['every-action', 'several-z']) {
    const inked = await page.evaluate((c) => {
      const el = document.querySelector(`[data-control="${c}"]`);
      const d = el.getContext('2d').getImageData(0, 0, el.width, el.height).data;
      let n = 0;
      for (let i = 3; i < d.length; i += 4) if (d[i] > 0) n++;
      return n / (el.width * el.height);
    }, control);
    assert(inked > 0.01, `${control} is blank (${inked})`);
  }
  // the picture in the README: two samples, the pipeline from FiLM to the decoder's curves in view
  await page.evaluate(() => window.__studio.set({ samples: 2, pad: { u: 0, v: 0 }, action: 'walk', style: 'any', filmA: { kind: 'auto' }, filmBlend: 0 }));
  await settled(page);
  await page.evaluate(() => {
    const body = document.querySelector('.teach-body');
    body.scrollTop += document.querySelector('[data-stage="film"]').getBoundingClientRect().top - body.getBoundingClientRect().top - 12;
  });
  await page.waitForTimeout(800);
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  await page.screenshot({ path: join(OUT, 'teach-desktop.png') });
  if (process.env.UPDATE_SCREENSHOT === '1' || !existsSync('docs/teach.png')) copyFileSync(join(OUT, 'teach-desktop.png'), 'docs/teach.png');
});

await check('a phone: the view under the stage, the map and the pad reachable, a tap moves the pad', async () => {
  const { context, page: phone } = await open('#view=teach&seed=7', { viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
  await settled(phone);
  const stage = await phone.locator('#viewport').boundingBox();
  const teach = await phone.locator('.teach').boundingBox();
  assert(stage.height > 200 && teach.y >= stage.y + stage.height - 1, `stage ${JSON.stringify(stage)} teach ${JSON.stringify(teach)}`);
  await phone.screenshot({ path: join(OUT, 'teach-phone.png') });
  const pad = phone.locator('[data-control="latent-pad"]');
  await pad.scrollIntoViewIfNeeded();
  const box = await pad.boundingBox();
  assert(box.width >= 200 && box.x >= 0 && box.x + box.width <= 390, `pad ${JSON.stringify(box)}`);
  await phone.touchscreen.tap(box.x + box.width * 0.75, box.y + box.height * 0.5);
  await phone.waitForFunction(() => window.__studio.state().pad.u > 0.5, null, { timeout: 5000 });
  await phone.screenshot({ path: join(OUT, 'teach-phone-pad.png') });
  const map = phone.locator('[data-control="bank-map"]');
  await map.scrollIntoViewIfNeeded();
  const mb = await map.boundingBox();
  assert(mb.width >= 300 && mb.x + mb.width <= 390, `map ${JSON.stringify(mb)}`);
  await phone.screenshot({ path: join(OUT, 'teach-phone-map.png') });
  await context.close();
});

await check('no request left the origin, no page or console error', async () => {
  assert(offOrigin.length === 0, `off-origin requests: ${offOrigin.slice(0, 3).join(', ')}`);
  assert(problems.length === 0, problems.slice(0, 5).join('\n'));
});

await browser.close();
server.close();
finish('teach.e2e');
