#!/usr/bin/env node
// The README's animation of the studio (docs/studio.webp): opens the built site (dist/, build it
// first: `npm run animation` does both) in headless Chromium, shows a walk, a wave and a composed
// sequence, pauses each and steps it frame by frame with the arrow key (as a visitor can), saves one
// screenshot per step to test-results/animation/, then assembles them with Pillow
// (scripts/frames_to_webp.py) into an animated WebP of at most 2 MB. Deterministic: fixed seeds,
// no wall-clock sampling.
import { mkdirSync, rmSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { spawnSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { keepToOrigin, serveDist } from '../tests/e2e/distServer.mjs';

const DIST = resolve(process.env.E2E_DIST ?? 'dist');
const OUT = resolve('test-results/animation');
const TARGET = resolve(process.argv[2] ?? 'docs/studio.webp');
const STEP = 2; // frames of the motion per frame of the animation: 10 per second at 20 fps
const SCENES = [
  { caption: 'walk', patch: { action: 'walk', seed: 3, samples: 1, lengthFrames: 64, camera: 'follow', view: 'samples', sequence: null }, frames: 64 },
  { caption: 'wave-right-hand', patch: { action: 'wave-right-hand', seed: 5, samples: 1, lengthFrames: 64, camera: 'orbit', view: 'samples', sequence: null }, frames: 64 },
  { caption: 'sequence', hash: '#seq=walk:60,wave-right-hand:60,run:40&tr=12&seed=7', frames: 160 },
];

rmSync(OUT, { recursive: true, force: true });
mkdirSync(OUT, { recursive: true });
const { server, origin } = await serveDist(DIST);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});
const offOrigin = [];
const context = await browser.newContext({ viewport: { width: 960, height: 600 }, deviceScaleFactor: 1 });
context.setDefaultTimeout(240000);
context.setDefaultNavigationTimeout(240000);
await keepToOrigin(context, origin, offOrigin);
await context.addInitScript(() => {
  window.__studioTest = true;
});
const page = await context.newPage();
let shot = 0;
try {
  for (const scene of SCENES) {
    await page.goto(`${origin}/${scene.hash ?? ''}`);
    await page.waitForFunction(() => window.__studio?.ready === true || (window.__studio?.error ?? null) !== null);
    const error = await page.evaluate(() => window.__studio.error);
    if (error) throw new Error(`the page failed to start: ${error.message}`);
    if (scene.patch) await page.evaluate((p) => window.__studio.set(p), scene.patch);
    await page.waitForFunction(() => window.__studio.settled(), null, { polling: 100 });
    await page.locator('canvas.stage-canvas').click({ position: { x: 5, y: 5 } });
    if ((await page.evaluate(() => window.__studio.clock())).playing) await page.keyboard.press('Space');
    const frames = (await page.evaluate(() => window.__studio.clock())).frames;
    while ((await page.evaluate(() => window.__studio.clock())).frame !== 0) await page.keyboard.press('ArrowLeft');
    for (let f = 0; f < Math.min(frames, scene.frames); f += STEP) {
      await page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());
      await page.waitForTimeout(60);
      await page.screenshot({ path: join(OUT, `${String(shot++).padStart(4, '0')}.png`) });
      for (let k = 0; k < STEP; k++) await page.keyboard.press('ArrowRight');
    }
    console.log(`${scene.caption}: ${Math.ceil(Math.min(frames, scene.frames) / STEP)} frames`);
  }
} finally {
  await browser.close();
  server.close();
}
if (offOrigin.length) throw new Error(`requests to other origins: ${offOrigin.join(', ')}`);
const py = spawnSync(resolve('.venv/bin/python'), [resolve('scripts/frames_to_webp.py'), OUT, TARGET, String(1000 / (20 / STEP))], { stdio: 'inherit' });
process.exit(py.status ?? 1);
