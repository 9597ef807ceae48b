#!/usr/bin/env node
// Browser end-to-end checks of action sequences (issue 17) on the built site (E2E_DIST, default
// dist/), served here on 127.0.0.1: the link `#seq=walk:60,wave-right-hand:60,run:40&tr=12&seed=7`
// gives one 160-frame motion, its root moves continuously across the seams, the timeline shows
// the segments and the playing one, the bodies' label names it, a segment moves from the keyboard
// (Alt+arrows) and by dragging its block onto another, and every export (BVH, glTF,
// JSON, npy) holds the whole sequence as one clip that reads back to the motion on screen.
// Headless Chromium from /usr/bin/chromium through playwright-core; prints one line per check.
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { assert, check, finish } from './checks.mjs';
import { keepToOrigin, serveDist } from './distServer.mjs';
import { chromium } from 'playwright-core';

const DIST = resolve(process.env.E2E_DIST ?? 'dist');
const OUT = resolve(process.env.E2E_OUT ?? 'test-results/sequence');
const READY_MS = Number(process.env.E2E_READY_TIMEOUT_MS ?? 240000);
const STEP_MS = Number(process.env.E2E_STEP_TIMEOUT_MS ?? 120000);
const LINK = '#seq=walk:60,wave-right-hand:60,run:40&tr=12&seed=7';
const SEAMS = [60, 120];
/** A seam step may exceed the largest step inside the segments by this factor at most. */
const SEAM_MARGIN = 1.5;
mkdirSync(OUT, { recursive: true });
if (!existsSync(join(DIST, 'models', 'manifest.json'))) {
  console.log(`sequence.e2e skipped: ${DIST}/models/manifest.json does not exist`);
  process.exit(0);
}

const { server, origin: ORIGIN } = await serveDist(DIST);

const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
context.setDefaultTimeout(STEP_MS);
context.setDefaultNavigationTimeout(READY_MS);
const offOrigin = [];
const problems = [];
await keepToOrigin(context, ORIGIN, offOrigin);
await context.addInitScript(() => {
  window.__studioTest = true;
  window.__studioTestFast = true;
});
const page = await context.newPage();
page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
page.on('console', (m) => m.type() === 'error' && problems.push(`console error: ${m.text()}`));

let motion = null;
await check('the link opens one 160-frame sequence', async () => {
  await page.goto(ORIGIN + '/' + LINK);
  await page.waitForFunction(() => window.__studio?.ready === true || (window.__studio?.error ?? null) !== null, null, { timeout: READY_MS });
  assert((await page.evaluate(() => window.__studio.error)) === null, 'the page failed to start');
  await page.waitForFunction(() => window.__studio.settled(), null, { polling: 100 });
  motion = await page.evaluate(() => window.__studio.lastMotion());
  assert(motion && motion.dims[0] === 1 && motion.dims[1] === 160, `dims ${JSON.stringify(motion?.dims)}`);
  const clock = await page.evaluate(() => window.__studio.clock());
  assert(clock.frames === 160, `the clock has ${clock.frames} frames`);
  const notices = await page.evaluate(() => document.querySelector('.notice-pill')?.hidden !== false ? '' : document.querySelector('.notice-pill').textContent);
  assert(!notices, `the link gave notices: ${notices}`);
});

await check('the root moves continuously across the seams', async () => {
  assert(motion, 'no motion');
  const [, T, C] = motion.dims;
  const root = (t) => [motion.data[t * C + C - 3], motion.data[t * C + C - 2], motion.data[t * C + C - 1]];
  const step = (t) => Math.hypot(...root(t).map((v, i) => v - root(t - 1)[i]));
  let inside = 0;
  for (let t = 1; t < T; t++) if (!SEAMS.includes(t)) inside = Math.max(inside, step(t));
  const seam = Math.max(...SEAMS.map(step));
  console.log(`       root step: largest inside segments ${inside.toFixed(4)} m, largest at a seam ${seam.toFixed(4)} m`);
  assert(seam <= SEAM_MARGIN * inside, `a seam step of ${seam.toFixed(4)} m exceeds ${SEAM_MARGIN} x the largest step inside the segments (${inside.toFixed(4)} m)`);
});

await check('the timeline shows the segments, the playhead and the playing segment on the label', async () => {
  const blocks = await page.locator('.seq-block').count();
  assert(blocks === 3, `${blocks} segment blocks`);
  // pause on a frame of the second segment (space pauses, the arrow keys step one frame)
  if (await page.evaluate(() => window.__studio.clock().playing)) await page.keyboard.press('Space');
  const seek = async (target) => {
    for (let i = 0; i < 400; i++) {
      const c = await page.evaluate(() => window.__studio.clock());
      const f = Math.round(c.frame);
      if (f === target) return;
      await page.keyboard.press(f < target ? 'ArrowRight' : 'ArrowLeft');
    }
  };
  await seek(90);
  await page.waitForFunction(() => document.querySelector('.sequence')?.dataset.playing === '1', null, { timeout: 10000 });
  const label = await page.evaluate(() => document.querySelector('.label3d b')?.textContent);
  assert(label === 'Wave right hand', `the label says "${label}" in the second segment`);
  const playing = await page.evaluate(() => [...document.querySelectorAll('.seq-block')].map((b) => b.dataset.playing));
  assert(JSON.stringify(playing) === '["false","true","false"]', `playing flags ${playing}`);
  await page.screenshot({ path: join(OUT, 'sequence.png') });
});

await check('reordering from the keyboard moves the segment and regenerates the sequence', async () => {
  const gen = await page.evaluate(() => window.__studio.generation);
  await page.locator('.seq-block').nth(2).focus();
  await page.keyboard.press('Alt+ArrowLeft');
  await page.waitForFunction((n) => window.__studio.generation > n && window.__studio.settled(), gen, { polling: 100 });
  const seq = await page.evaluate(() => window.__studio.state().sequence.segments.map((s) => s.action).join(','));
  assert(seq === 'walk,run,wave-right-hand', `order ${seq}`);
  const hash = await page.evaluate(() => new Promise((r) => setTimeout(() => r(location.hash), 600)));
  assert(hash.includes('seq=walk:60,run:40,wave-right-hand:60'), `the link was not updated: ${hash}`);
});

await check('dragging a block onto another moves it there and regenerates the sequence', async () => {
  const gen = await page.evaluate(() => window.__studio.generation);
  // by the block's number (its selects and fields take the mouse for themselves), a real mouse drag
  await page.locator('.seq-block .seq-index').nth(2).dragTo(page.locator('.seq-block .seq-index').nth(1));
  await page.waitForFunction((n) => window.__studio.generation > n && window.__studio.settled(), gen, { polling: 100 });
  const seq = await page.evaluate(() => window.__studio.state().sequence.segments.map((s) => s.action).join(','));
  assert(seq === 'walk,wave-right-hand,run', `order after the drag ${seq}`);
  const frames = await page.evaluate(() => window.__studio.lastMotion()?.dims?.[1]);
  assert(frames === 160, `the regenerated sequence has ${frames} frames`);
  await page.goto(ORIGIN + '/' + LINK);
  await page.waitForFunction(() => window.__studio?.ready === true && window.__studio.settled(), null, { timeout: READY_MS, polling: 100 });
  motion = await page.evaluate(() => window.__studio.lastMotion());
});

async function download(format) {
  const [d] = await Promise.all([page.waitForEvent('download', { timeout: 60000 }), page.locator(`[data-export=${format}]`).click()]);
  const path = join(OUT, d.suggestedFilename());
  await d.saveAs(path);
  return { name: d.suggestedFilename(), bytes: readFileSync(path) };
}

await check('every export holds the whole sequence as one clip and reads back', async () => {
  assert(motion, 'no motion');
  const [, T, C] = motion.dims;
  const json = await download('json');
  const doc = JSON.parse(json.bytes.toString());
  assert(/sequence/.test(json.name), `json name ${json.name}`);
  assert(JSON.stringify(doc.dims) === JSON.stringify([1, 160, C]), `json dims ${doc.dims}`);
  const ranges = doc.sequence.segments.map((s) => `${s.action}:${s.start}-${s.end}`).join(',');
  assert(ranges === 'walk:0-60,wave-right-hand:60-120,run:120-160', `json segments ${ranges}`);
  assert(doc.sequence.schedule.transition === 12 && typeof doc.sequence.schedule.easing === 'string', 'json schedule');
  assert(!('state_refresh' in doc.sequence.schedule), `json state refresh ${doc.sequence.schedule.state_refresh} (one pass on one clock has none)`);
  for (let t = 0; t < T; t++) for (let c = 0; c < C; c++) assert(Math.fround(doc.samples[0].motion[t][c]) === Math.fround(motion.data[t * C + c]), `json value ${t},${c}`);
  const npy = await download('npy');
  const headerLen = npy.bytes.readUInt16LE(8);
  assert(npy.bytes.toString('latin1', 10, 10 + headerLen).includes(`'shape': (1, 160, ${C})`), 'npy shape');
  const values = new Float32Array(npy.bytes.buffer.slice(npy.bytes.byteOffset + 10 + headerLen, npy.bytes.byteOffset + npy.bytes.length));
  for (let i = 0; i < values.length; i++) assert(values[i] === Math.fround(motion.data[i]), `npy value ${i}`);
  const bvh = (await download('bvh')).bytes.toString();
  assert(/Frames: 160\n/.test(bvh), 'bvh frame count');
  const rows = bvh.split('Frame Time:')[1].trim().split('\n').slice(1).map((l) => l.trim().split(/\s+/).map(Number));
  assert(rows.length === 160, `bvh has ${rows.length} frame rows`);
  for (let t = 1; t < T; t++) {
    const d = (rows[t][0] - rows[t - 1][0]) / 100 - (motion.data[t * C + C - 3] - motion.data[(t - 1) * C + C - 3]);
    assert(Math.abs(d) < 1e-3, `bvh root path differs at frame ${t}`);
  }
  const glb = (await download('glb')).bytes;
  assert(glb.toString('latin1', 0, 4) === 'glTF', 'glb magic');
  const gltf = JSON.parse(glb.toString('utf8', 20, 20 + glb.readUInt32LE(12)));
  assert(gltf.animations?.length === 1, `glb has ${gltf.animations?.length} animations`);
  const input = gltf.accessors[gltf.animations[0].samplers[0].input];
  assert(input.count === 160, `glb clip has ${input.count} keys`);
});

/** Triangle indices of a .glb's first mesh primitive. */
function glbIndexCount(bytes) {
  const gltf = JSON.parse(bytes.toString('utf8', 20, 20 + bytes.readUInt32LE(12)));
  return gltf.accessors[gltf.meshes[0].primitives[0].indices].count;
}

await check('a typed length or bank entry that is not used shows the value used and says why', async () => {
  const frames = page.locator('[data-control=segment-frames]').first();
  const why = page.locator('[data-role=sequence-why]');
  for (const _ of [0, 1]) await frames.fill('10').then(() => frames.dispatchEvent('change')); // the second: the sequence is unchanged
  assert((await frames.inputValue()) === '20', `the length field shows ${await frames.inputValue()}`);
  assert(/Segment 1 length: 10 is not possible .*; 20 frames are used/.test(await why.textContent()), `the timeline says ${await why.textContent()}`);
  const entry = page.locator('[data-control=segment-entry]').first();
  await entry.fill('5000');
  await entry.dispatchEvent('change');
  assert((await entry.inputValue()) === '', `the entry field shows ${await entry.inputValue()}`);
  assert(/Segment 1 bank entry: 5000 is not an entry of the bank .*; a random entry is used/.test(await why.textContent()), `the timeline says ${await why.textContent()}`);
  await frames.fill('');
  await frames.dispatchEvent('change');
  assert((await frames.inputValue()) === '20' && /a number of frames is needed; it stays 20/.test(await why.textContent()), 'a cleared length');
});

await check('the glTF download carries the full body while the page draws the simplified one', async () => {
  const low = await context.newPage();
  await low.addInitScript(() => (window.__studioTestQuality = 6)); // the lowest render quality: the simplified body
  await low.goto(ORIGIN + '/' + LINK);
  await low.waitForFunction(() => window.__studio?.ready === true && window.__studio.settled() && window.__studio.probe()?.lowDetail === true, null, { timeout: READY_MS, polling: 100 });
  const [d] = await Promise.all([low.waitForEvent('download', { timeout: 60000 }), low.locator('[data-export=glb]').click()]);
  const path = join(OUT, `low-quality-${d.suggestedFilename()}`);
  await d.saveAs(path);
  const full = glbIndexCount(readFileSync(join(DIST, 'models', 'body.glb')));
  const got = glbIndexCount(readFileSync(path));
  assert(got === full, `the download has ${got / 3} triangles, the full body ${full / 3}`);
  await low.close();
});

await check('no request left the origin, no page or console error', async () => {
  assert(offOrigin.length === 0, `off-origin requests: ${offOrigin.slice(0, 3).join(', ')}`);
  assert(problems.length === 0, problems.slice(0, 5).join('\n'));
});

await browser.close();
server.close();
finish('sequence.e2e');
