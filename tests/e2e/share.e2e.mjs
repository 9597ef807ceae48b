#!/usr/bin/env node
// Browser end-to-end checks of issue 8 (sharing, downloads, CSP, offline, sub-path, phone) on the
// BUILT page, in headless Chromium (playwright-core, /usr/bin/chromium).
//
//   npx vite build && node tests/e2e/share.e2e.mjs        (E2E_DIST=dist by default)
//
// It serves the build itself with a small static server, at / and at /deep/sub/path/ (the page
// must work from any sub-path), and in every page blocks and counts every request that leaves the
// origin (must be zero) and records CSP violations, page errors and console errors (must be none).
// Checks: a share link sets the controls and reproduces the motion exactly, also after a reload
// and through the link the page writes itself; "Copy link" copies it; Tab reaches the controls; each download button
// saves a well-formed file with a good name; a hostile link falls back with a notice naming what
// was ignored; the sub-path works with no 404; at 390 x 844 every control is reachable (on screen,
// not covered), the closed panel leaves the 3D view free and a touch drag orbits the camera
// (screenshots); dist/index.html carries a CSP without 'unsafe-eval'. The budgets (JS size, first
// frame, dice latency) are measured and printed by tests/e2e/studio.e2e.mjs.
// Artifacts go to test-results/share/. Skips (exit 0) when the model is not exported yet.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { keepToOrigin, serveDist } from './distServer.mjs';
import { chromium } from 'playwright-core';

const DIST = resolve(process.env.E2E_DIST ?? 'dist');
const OUT = resolve(process.env.E2E_OUT ?? 'test-results/share');
const SUBPATH = '/deep/sub/path/';
// Generous: on a machine shared with a training run a cold start can take a minute or more.
const READY_TIMEOUT_MS = Number(process.env.E2E_READY_TIMEOUT_MS ?? 240000);
const STEP_TIMEOUT_MS = Number(process.env.E2E_STEP_TIMEOUT_MS ?? 120000);
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
mkdirSync(join(OUT, 'downloads'), { recursive: true });

if (!existsSync(join(DIST, 'index.html'))) {
  console.error(`share.e2e: ${DIST}/index.html not found: run \`npm run build\` first`);
  process.exit(2);
}
if (!existsSync(join(DIST, 'models', 'manifest.json'))) {
  console.log(`share.e2e skipped: ${DIST}/models/manifest.json does not exist yet (run python -m umcvae.export)`);
  process.exit(0);
}

// ---------------------------------------------------------------------------------------------
// static server: dist at / and at SUBPATH; counts error responses

const { server, origin: ORIGIN, notFound } = await serveDist(DIST, { subpath: SUBPATH });
const served = { notFound };

// ---------------------------------------------------------------------------------------------
// harness

const results = [];
const ONLY = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY, 'i') : null; // run a subset while developing
const VERBOSE = process.env.E2E_VERBOSE === '1';
let stepT0 = Date.now();
/** With E2E_VERBOSE=1: time since the previous step, to see where a slow check spends it. */
function step(what) {
  if (VERBOSE) console.log(`       ${what}: ${Date.now() - stepT0} ms`);
  stepT0 = Date.now();
}
async function check(name, fn) {
  if (ONLY && !ONLY.test(name)) return;
  const t0 = Date.now();
  stepT0 = t0;
  try {
    await fn();
    results.push({ name, ok: true });
    console.log(`  ok   ${name} (${Date.now() - t0} ms)`);
  } catch (err) {
    results.push({ name, ok: false, error: String(err?.stack ?? err) });
    console.log(`  FAIL ${name}: ${err?.message ?? err}`);
  }
}
function assert(cond, message) {
  if (!cond) throw new Error(message);
}

const browser = await chromium.launch({
  executablePath: CHROMIUM,
  headless: true,
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});

const offOrigin = [];
const problems = [];
/** A context whose pages cannot reach anything but ORIGIN and report CSP violations and errors. */
async function newContext(options = {}) {
  const context = await browser.newContext({ acceptDownloads: true, ...options });
  context.setDefaultTimeout(STEP_TIMEOUT_MS);
  context.setDefaultNavigationTimeout(READY_TIMEOUT_MS);
  await keepToOrigin(context, ORIGIN, offOrigin);
  // Chromium also logs each CSP violation as a console error; this names the directive plainly.
  await context.addInitScript(() => {
    document.addEventListener('securitypolicyviolation', (e) => console.error(`CSP violation: ${e.violatedDirective} ${e.blockedURI}`));
  });
  return context;
}
function watch(page, label) {
  page.on('pageerror', (e) => problems.push(`${label}: page error: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`${label}: console error: ${m.text()}`);
  });
}
async function openStudio(context, path, label) {
  const page = await context.newPage();
  watch(page, label);
  await page.goto(ORIGIN + path);
  await page.waitForFunction(() => window.__studio?.ready === true || (window.__studio?.error ?? null) !== null, null, { timeout: READY_TIMEOUT_MS });
  const error = await page.evaluate(() => window.__studio.error);
  assert(error === null, `${label}: the page failed: ${JSON.stringify(error)}`);
  return page;
}
/** Hash of the motion data on screen (exact float32 values). */
async function motionHash(page) {
  const m = await page.evaluate(() => window.__studio.lastMotion());
  assert(m, 'no motion on screen');
  const h = createHash('sha256');
  h.update(JSON.stringify(m.dims));
  h.update(Buffer.from(new Float32Array(m.data).buffer));
  return h.digest('hex');
}
async function waitGeneration(page, after) {
  await page.waitForFunction((n) => window.__studio.generation > n, after, { timeout: STEP_TIMEOUT_MS });
}

const report = {};
const desktop = await newContext({ viewport: { width: 1280, height: 800 } });
await desktop.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: ORIGIN });
const manifest = JSON.parse(readFileSync(join(DIST, 'models', 'manifest.json'), 'utf8'));
const actions = manifest.actions.map((a) => a.name);
const otherAction = actions[Math.min(1, actions.length - 1)];

console.log(`share.e2e: ${DIST} served at ${ORIGIN} (and ${SUBPATH}); ${actions.length} actions`);

// One page (A) carries the link, reload, keyboard and download checks; a page load costs seconds
// under SwiftShader on a busy machine, so the suite opens as few as it can.
let pageA = null;
const shareLink = `a=${otherAction}&st=any&len=50&n=2&seed=1234&fa=auto&fb=auto&ft=0.3&zs=99&zt=0.25&speed=0.5&cam=follow`;
let shareMotion = null; // the motion data hash that shareLink gives on a fresh load
await check('a share link sets every control and reproduces the motion exactly, also after a reload', async () => {
  const link = `/#${shareLink}`;
  const page = await openStudio(desktop, link, 'share');
  pageA = page;
  const s = await page.evaluate(() => window.__studio.state());
  const want = { action: otherAction, style: 'any', lengthFrames: 50, samples: 2, seed: 1234, filmBlend: 0.3, zSeedB: 99, zBlend: 0.25, speed: 0.5, camera: 'follow' };
  for (const [k, v] of Object.entries(want)) assert(JSON.stringify(s[k]) === JSON.stringify(v), `state.${k} is ${JSON.stringify(s[k])}, the link says ${JSON.stringify(v)}`);
  const controls = await page.evaluate(() => {
    const v = (sel) => document.querySelector(sel)?.value ?? null;
    return { action: v('[data-control=action]'), length: v('[data-control=length]'), seed: v('[data-control=seed]'), filmT: v('[data-control=film-t]'), zSeed: v('[data-control=z-seed]') };
  });
  assert(controls.action === otherAction, `the action control shows ${controls.action}`);
  assert(controls.length === '50', `the length control shows ${controls.length}`);
  assert(controls.seed === '1234', `the seed control shows ${controls.seed}`);
  assert(controls.filmT === null || Number(controls.filmT) === 0.3, `the FiLM blend control shows ${controls.filmT}`);
  assert(controls.zSeed === null || controls.zSeed === '99', `the second seed control shows ${controls.zSeed}`);
  const m = await page.evaluate(() => window.__studio.lastMotion().dims);
  assert(m[0] === 2 && m[1] === 50, `motion dims ${JSON.stringify(m)}, expected [2, 50, ...]`);
  const first = await motionHash(page);
  shareMotion = first;
  await page.reload();
  await page.waitForFunction(() => window.__studio?.ready === true, null, { timeout: READY_TIMEOUT_MS });
  assert((await motionHash(page)) === first, 'the same link gave different motion data after a reload');
});

await check('keyboard: Tab reaches the main controls', async () => {
  assert(pageA, 'no page');
  const reached = new Set();
  for (let i = 0; i < 80 && !['action', 'seed', 'length'].every((c) => reached.has(c)); i++) {
    await pageA.keyboard.press('Tab');
    const c = await pageA.evaluate(() => document.activeElement?.getAttribute('data-control'));
    if (c) reached.add(c);
  }
  for (const c of ['action', 'seed', 'length']) assert(reached.has(c), `Tab never reached [data-control=${c}] (reached: ${[...reached].join(', ')})`);
});

await check('the link the page writes itself (after a change) reopens the same motion in a fresh tab', async () => {
  assert(pageA, 'no page');
  const gen = await pageA.evaluate(() => window.__studio.generation);
  await pageA.evaluate(() => window.__studio.set({ seed: 777, lengthFrames: 64, filmBlend: 0.5 }));
  await waitGeneration(pageA, gen);
  await pageA.waitForFunction(() => location.hash.includes('seed=777') && location.hash.includes('len=64'), null, { timeout: 10000 });
  const href = await pageA.evaluate(() => location.href);
  const hash = await motionHash(pageA);
  const other = await desktop.newPage();
  watch(other, 'self-link');
  await other.goto(href);
  await other.waitForFunction(() => window.__studio?.ready === true, null, { timeout: READY_TIMEOUT_MS });
  assert((await motionHash(other)) === hash, 'the written link reproduced a different motion');
  await other.close();
});

await check('"Copy link" ([data-control=copy-link]) puts the link of the current state on the clipboard', async () => {
  assert(pageA, 'no page');
  const button = pageA.locator('[data-control=copy-link]');
  assert((await button.count()) > 0, 'no Copy link button with data-control="copy-link"');
  await pageA.evaluate(() => navigator.clipboard.writeText(''));
  await button.first().scrollIntoViewIfNeeded();
  await button.first().click();
  await pageA.waitForFunction(async () => (await navigator.clipboard.readText()).length > 0, null, { timeout: 10000 });
  const text = await pageA.evaluate(() => navigator.clipboard.readText());
  const state = await pageA.evaluate(() => window.__studio.state());
  const url = new URL(text);
  assert(url.origin === ORIGIN, `the copied link points elsewhere: ${text}`);
  const p = new URLSearchParams(url.hash.slice(1));
  assert(p.get('seed') === String(state.seed) && p.get('a') === state.action && p.get('len') === String(state.lengthFrames), `the copied link does not describe the current state: ${text}`);
});

await check('every download button saves a well-formed file with a descriptive name', async () => {
  assert(pageA, 'no page');
  const page = pageA;
  const gen = await page.evaluate(() => window.__studio.generation);
  await page.evaluate((a) => window.__studio.set({ action: a, style: 'any', seed: 42, lengthFrames: 60, samples: 1, view: 'samples' }), actions[0]);
  await waitGeneration(page, gen);
  const checks = {
    bvh: (b) => b.subarray(0, 9).toString() === 'HIERARCHY' && b.toString().includes('Frame Time: 0.050000'),
    glb: (b) => b.subarray(0, 4).toString() === 'glTF' && b.readUInt32LE(4) === 2,
    json: (b) => JSON.parse(b.toString()).format === 'umcvae-motion/1',
    npy: (b) => b[0] === 0x93 && b.subarray(1, 6).toString() === 'NUMPY' && b.toString('latin1', 10, 128).includes("'shape': (1, 60, 147)"),
  };
  for (const [format, ok] of Object.entries(checks)) {
    const button = page.locator(`[data-export=${format}]`);
    await button.scrollIntoViewIfNeeded();
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), button.click()]);
    const name = download.suggestedFilename();
    assert(new RegExp(`^umcvae_${actions[0]}_seed42[a-z0-9_]*\\.${format}$`).test(name), `${format}: file name "${name}"`);
    const path = join(OUT, 'downloads', name);
    await download.saveAs(path);
    assert(ok(readFileSync(path)), `${format}: ${name} is not a well-formed ${format} file`);
  }
  await page.close();
  pageA = null;
});

/** The notice box: its text, whether it fits the viewport, scrolls, and shows a count. */
async function notices(page) {
  return page.evaluate(() => {
    const box = document.querySelector('.notice-pill');
    const list = box?.querySelector('.notice-list');
    const r = box?.getBoundingClientRect();
    return {
      shown: !!box && !box.hidden, text: box?.textContent ?? '', count: box?.querySelector('.notice-count')?.textContent ?? '',
      inViewport: !!r && r.top >= 0 && r.bottom <= innerHeight && r.left >= 0 && r.right <= innerWidth,
      scrolls: !!list && list.scrollHeight > list.clientHeight && getComputedStyle(list).overflowY === 'auto',
    };
  });
}

await check('a hostile link falls back to defaults, names what it ignored, and never breaks the page', async () => {
  // a right-to-left override in a key, and many parameters: the notices must neither reverse nor overflow
  const many = Array.from({ length: 40 }, (_, i) => `p${i}=${i}`).join('&');
  const link = '/#a=__proto__&len=99999&seed=NaN&n=-1&ft=1e999&zz=%3Cimg%20src%3Dx%20onerror%3Dalert(1)%3E&cam=%F0%9F%8F%83&%E2%80%AEevil=1&' + many + '&' + 'x'.repeat(3000) + '=1';
  const page = await openStudio(desktop, link, 'hostile');
  const s = await page.evaluate(() => window.__studio.state());
  assert(actions.includes(s.action) && s.lengthFrames >= 40 && s.lengthFrames <= 120 && s.samples >= 1 && Number.isInteger(s.seed), `state not valid: ${JSON.stringify(s)}`);
  const n = await notices(page);
  for (const key of ['a=__proto__', 'len=99999', 'seed=NaN', '\uFFFDevil=1']) assert(n.text.includes(key), `the notice does not mention ${key}: "${n.text.slice(0, 300)}"`);
  assert(!/[\u202A-\u202E\u2066-\u2069]/.test(n.text), 'a bidirectional control character from the link reached the notice');
  assert(n.inViewport && n.scrolls && /^\d+ notices$/.test(n.count), `the notices overflow or do not scroll: ${JSON.stringify({ ...n, text: undefined })}`);
  assert((await page.locator('img[src=x]').count()) === 0, 'markup from the link was injected');

  // the visitor edits the link in the open tab: the page follows, as a fresh load of it would
  let gen = await page.evaluate(() => window.__studio.generation);
  await page.evaluate((h) => (location.hash = h), shareLink);
  await waitGeneration(page, gen);
  const edited = await page.evaluate(() => window.__studio.state());
  assert(edited.action === otherAction && edited.seed === 1234 && edited.lengthFrames === 50 && edited.samples === 2, `an edited link was not applied: ${JSON.stringify(edited)}`);
  if (shareMotion) assert((await motionHash(page)) === shareMotion, 'the edited link shows another motion than a fresh load of it');
  assert(!(await notices(page)).shown, 'the notices of the old link stay after an edit to a clean link');
  // back: the hostile link again, with its notices
  gen = await page.evaluate(() => window.__studio.generation);
  await page.goBack();
  await waitGeneration(page, gen);
  const back = await page.evaluate(() => window.__studio.state());
  assert(back.seed === s.seed && back.action === s.action, `back did not return to the earlier link: ${JSON.stringify(back)}`);
  assert((await notices(page)).text.includes('a=__proto__'), 'back to the hostile link did not show its notices again');
  await page.close();
});

await check(`the build works from a sub-path (${SUBPATH}) with no missing file`, async () => {
  const before = served.notFound.length;
  const page = await openStudio(desktop, `${SUBPATH}#a=${actions[0]}&seed=42`, 'subpath');
  assert((await motionHash(page)).length === 64, 'no motion');
  const missing = served.notFound.slice(before);
  assert(missing.length === 0, `404s: ${missing.join(', ')}`);
  await page.close();
});

await check('phone (390 x 844): every control reachable, canvas usable, touch orbit works, screenshot', async () => {
  const phone = await newContext({ viewport: { width: 390, height: 844 }, deviceScaleFactor: 1, isMobile: true, hasTouch: true });
  const page = await openStudio(phone, `/#a=${actions[0]}&seed=42`, 'phone');
  step('load');
  await page.screenshot({ path: join(OUT, 'phone.png') });
  const canvas = await page.locator('canvas').first().boundingBox();
  assert(canvas && canvas.width >= 300 && canvas.height >= 250, `canvas too small on a phone: ${JSON.stringify(canvas)}`);
  // open the panel if it is collapsed, then every control must be visible once scrolled to
  const collapsed = page.locator('[aria-expanded=false]');
  if ((await collapsed.count()) > 0 && (await collapsed.first().isVisible())) await collapsed.first().click();
  // each control, scrolled into view, must be on screen and not covered by anything else
  const report = await page.evaluate(async () => {
    const out = { total: 0, unreachable: [] };
    for (const control of document.querySelectorAll('[data-control]')) {
      if (control.closest('[hidden]')) continue; // e.g. the style row when the bank has no styles
      out.total += 1;
      // a visually hidden input (custom switch) is operated through its label
      const box0 = control.getBoundingClientRect();
      const proxy = (box0.width <= 1 || box0.height <= 1 || getComputedStyle(control).opacity === '0') ? (control.labels?.[0] ?? control.closest('label')) : null;
      const el = proxy ?? control;
      el.scrollIntoView({ block: 'center', inline: 'center' });
      const r = el.getBoundingClientRect();
      const cx = r.left + r.width / 2, cy = r.top + r.height / 2;
      const hit = document.elementFromPoint(cx, cy);
      const onScreen = r.width > 0 && r.height > 0 && cx >= 0 && cy >= 0 && cx <= innerWidth && cy <= innerHeight;
      if (!onScreen || !hit || !(el === hit || el.contains(hit) || hit.contains(el) || (hit.tagName === 'LABEL' && hit.control === el))) {
        out.unreachable.push(`${control.getAttribute('data-control')} (${hit ? hit.tagName.toLowerCase() + '.' + hit.className : 'nothing'} on top)`);
      }
    }
    return out;
  });
  assert(report.total >= 8, `only ${report.total} controls found`);
  step('controls');
  assert(report.unreachable.length === 0, `not reachable on a phone: ${report.unreachable.join(', ')}`);
  await page.screenshot({ path: join(OUT, 'phone-panel.png') });
  // close the panel again if there is a toggle, pause, and drag a finger across the canvas
  const open = page.locator('[aria-expanded=true]');
  if ((await open.count()) > 0 && (await open.first().isVisible())) await open.first().click();
  // pause (space bar, focus on the page) so that only the finger can change the picture
  const centreFree = await page.evaluate(() => {
    const c = document.querySelector('canvas').getBoundingClientRect();
    const hit = document.elementFromPoint(c.left + c.width / 2, Math.min(c.top + c.height / 2, innerHeight / 2));
    return hit?.tagName === 'CANVAS' || !!hit?.closest('.viewport');
  });
  assert(centreFree, 'with the panel closed, the middle of the 3D view is still covered');
  await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
  if (await page.evaluate(() => window.__studio.clock().playing)) await page.keyboard.press('Space');
  assert(!(await page.evaluate(() => window.__studio.clock().playing)), 'space did not pause the playback');
  const box = await page.locator('canvas').first().boundingBox();
  const shot = async () => createHash('sha256').update(await page.locator('canvas').first().screenshot()).digest('hex');
  step('screenshots and pause');
  const beforeTouch = await shot();
  const cdp = await phone.newCDPSession(page);
  const x0 = box.x + box.width * 0.3, y0 = box.y + box.height * 0.5;
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: x0, y: y0 }] });
  // few, large moves: every touch event waits for a rendered frame, and SwiftShader frames are slow
  for (let k = 1; k <= 4; k++) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: x0 + k * 40, y: y0 }] });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await page.waitForTimeout(300);
  assert((await shot()) !== beforeTouch, 'a touch drag did not change the view');
  step('touch orbit');
  await page.screenshot({ path: join(OUT, 'phone-orbited.png') });
  await page.close();
  await phone.close();
});

await check('the built page carries a Content-Security-Policy without unsafe-eval', async () => {
  const html = readFileSync(join(DIST, 'index.html'), 'utf8');
  const tag = html.match(/<meta[^>]*http-equiv=["']?Content-Security-Policy["']?[^>]*>/i)?.[0] ?? '';
  const m = tag.match(/content="([^"]*)"/i) ?? tag.match(/content='([^']*)'/i);
  assert(m, 'dist/index.html has no <meta http-equiv="Content-Security-Policy"> (see web/io/csp.ts)');
  report.csp = m[1];
  assert(!/'unsafe-eval'/.test(m[1]), `the CSP allows 'unsafe-eval': ${m[1]}`);
  assert(/default-src 'self'/.test(m[1]) && !/https?:|\*/.test(m[1]), `the CSP allows other origins: ${m[1]}`);
});

await check('no request left the origin, no CSP violation, no page or console error', async () => {
  assert(offOrigin.length === 0, `${offOrigin.length} off-origin requests: ${offOrigin.slice(0, 5).join(', ')}`);
  assert(problems.length === 0, problems.slice(0, 8).join('\n'));
});

await desktop.close();
await browser.close();
server.close();

report.off_origin_requests = offOrigin.length;
console.log(JSON.stringify({ e2e: 'share', ...report }));
const failed = results.filter((r) => !r.ok);
writeFileSync(join(OUT, 'results.json'), JSON.stringify(results, null, 2));
console.log(`share.e2e: ${results.length - failed.length} passed, ${failed.length} failed`);
process.exit(failed.length === 0 ? 0 : 1);
