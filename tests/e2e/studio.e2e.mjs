#!/usr/bin/env node
// Browser end-to-end tests of the built studio (issue 7 section 5, issue 8 section 4 budgets).
// Expects the built site served at E2E_URL (default http://127.0.0.1:4173/), as scripts/e2e.sh
// does. Headless Chromium from /usr/bin/chromium through playwright-core. Prints one line per
// test, the measured budgets, and a closing "N passed, M failed"; exits non-zero on failure.
// Artifacts (screenshots) go to test-results/ (git-ignored); UPDATE_SCREENSHOT=1 also copies
// the 4-sample comparison to docs/screenshot.png (also written when it does not exist yet).
// E2E_ONLY=<regex> runs only the matching tests (after the page-load test).
import { copyFileSync, existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import {
  BASE, DIST, OUT, READY_MS, STEP_MS, assert, consoleErrors, digest, external, measures, movement, newPage,
  openStudio, pixelChange, regenerate, runTests, shoot, test, waitReady,
} from './studioHarness.mjs';

let main; // one page shared by the functional tests (loading it costs seconds under SwiftShader)
let manifest;

/** Init script: every distinct total the loading bar's line shows ("file · 1.2 / 24.8 MB"). */
function recordLoadingTotals() {
  window.__loadingTotals = [];
  new MutationObserver(() => {
    const m = / \/ ([\d.]+) MB$/.exec(document.querySelector('.loading-detail')?.textContent ?? '');
    if (m && window.__loadingTotals.at(-1) !== m[1]) window.__loadingTotals.push(m[1]);
  }).observe(document, { subtree: true, childList: true, characterData: true });
}

test('the built page loads and shows the first animated frame', async () => {
  main = await newPage({ init: recordLoadingTotals });
  const wall = await openStudio(main.page);
  const totals = await main.page.evaluate(() => window.__loadingTotals);
  assert(totals.length === 1, `the loading bar's total changed during loading: ${totals.join(' -> ')} MB`);
  const first = await main.page.evaluate(() => window.__studio.firstFrameMs);
  measures.firstFrameMs = Math.round(first);
  measures.startup = await main.page.evaluate(() => Object.fromEntries(Object.entries(window.__studio.timings).map(([k, v]) => [k, Math.round(v)])));
  measures.loadWallMs = wall;
  manifest = await main.page.evaluate(async () => (await fetch('models/manifest.json')).json());
  const frames0 = await main.page.evaluate(() => window.__studio.framesRendered);
  await main.page.waitForTimeout(400);
  const c = await main.page.evaluate(() => window.__studio.clock());
  assert(c.playing, 'playback should start playing');
  assert((await main.page.evaluate(() => window.__studio.framesRendered)) > frames0, 'the render loop is not running');
  await shoot(main.page, 'default.png');
  return `first animated frame ${measures.firstFrameMs} ms after navigation`;
});

test('every action: the motion moves, walks and runs travel, pixels change between frames', async () => {
  const { page } = main;
  const trained = manifest.model?.trained !== false;
  const notes = [];
  const grounding = [];
  for (const a of manifest.actions) {
    const m = await regenerate(page, { action: a.name, samples: 1, view: 'samples', lengthFrames: 60, filmBlend: 0, zBlend: 0 });
    assert(m.dims[0] === 1 && m.dims[1] === 60 && m.dims[2] === manifest.pose.channels, `${a.name}: dims ${m.dims}`);
    const [mv] = movement(m);
    assert(mv.maxRange > 0.05, `${a.name}: joints barely move (largest 6D channel range ${mv.maxRange.toFixed(4)})`);
    if (/walk|run|jog|dash/i.test(a.name)) {
      if (trained) assert(mv.travel > 0.3, `${a.name}: the root travels only ${mv.travel.toFixed(2)} m`);
      else notes.push(`${a.name} travel not checked (untrained model)`);
    }
    const change = await pixelChange(page);
    assert(change > 0.002, `${a.name}: canvas pixels did not change between frames (${(change * 100).toFixed(2)}%)`);
    // Feet on the ground: the skinned surface's lowest point over the clip (three.js skinning,
    // every 4th vertex, 16 frames) touches the floor, neither floating nor sunk by over 4 cm.
    const [lowest] = (await page.evaluate(() => window.__studio.probe(16))).lowest;
    const deepest = Math.min(...lowest);
    assert(Math.abs(deepest) <= 0.04, `${a.name}: the body's lowest point over the clip is ${(deepest * 100).toFixed(1)} cm from the floor`);
    const sorted = [...lowest].sort((x, y) => x - y);
    grounding.push({ action: a.name, lowestCm: +(deepest * 100).toFixed(1), medianCm: +(sorted[sorted.length >> 1] * 100).toFixed(1) });
  }
  measures.grounding = grounding;
  const worst = grounding.reduce((w, g) => (Math.abs(g.lowestCm) > Math.abs(w.lowestCm) ? g : w));
  return `${manifest.actions.length} actions, lowest surface point within ${Math.abs(worst.lowestCm)} cm of the floor (${worst.action})${notes.length ? `; ${notes.join(', ')}` : ''}`;
});

test('changing the action, the length and the FiLM slider changes the motion', async () => {
  const { page } = main;
  const [a0, a1] = manifest.actions;
  const base = await regenerate(page, { action: a0.name, style: 'any', samples: 1, lengthFrames: 60, seed: 7, filmA: { kind: 'auto' }, filmB: { kind: 'action', action: (a1 ?? a0).name }, filmBlend: 0, zBlend: 0 });
  const other = await regenerate(page, () => page.selectOption('[data-control="action"]', (a1 ?? a0).name));
  if (a1) assert(digest(other) !== digest(base), 'changing the action did not change the motion');
  await regenerate(page, () => page.selectOption('[data-control="action"]', a0.name));
  // the slider's longest length (the longest window the decoder was trained on, at most 120)
  const longest = Number(await page.locator('[data-control="length"]').getAttribute('max'));
  assert(longest > 60, `length slider: its longest length is ${longest} frames`);
  const longer = await regenerate(page, () => page.locator('[data-control="length"]').fill(String(longest)));
  assert(longer.dims[1] === longest, `length slider: got ${longer.dims[1]} frames, wanted ${longest}`);
  await regenerate(page, () => page.locator('[data-control="length"]').fill('60'));
  const again = await page.evaluate(() => window.__studio.lastMotion());
  assert(digest(again) === digest(base), 'returning to the same controls did not give the same motion');
  const blended = await regenerate(page, () => page.locator('[data-control="film-t"]').fill('0.6'));
  assert(digest(blended) !== digest(base), 'the FiLM interpolation slider did not change the motion');
  const zb = await regenerate(page, () => page.locator('[data-control="z-t"]').fill('0.5'));
  assert(digest(zb) !== digest(blended), 'the z blend slider did not change the motion');
  await regenerate(page, { filmBlend: 0, zBlend: 0 });
});

test('the same seed gives the same pose data after a reload', async () => {
  const { page } = main;
  const before = await regenerate(page, async () => {
    await page.locator('[data-control="seed"]').fill('31337');
    await page.locator('[data-control="seed"]').press('Enter');
  });
  assert((await page.evaluate(() => window.__studio.state().seed)) === 31337, 'the seed field did not set the seed');
  await page.waitForTimeout(600); // the URL is written throttled
  await page.reload(); // keeps the URL, whose hash now holds the state
  await waitReady(page);
  const after = await page.evaluate(() => window.__studio.lastMotion());
  assert(digest(after) === digest(before), `reload changed the motion (${digest(before)} vs ${digest(after)})`);
});

test('the foot lock: on by default; its switch gives the decoder\'s own root, the same rotations', async () => {
  const { page } = main;
  if (!manifest.motion_steps.some((s) => s.name === 'foot_lock')) return 'skipped: the manifest\'s motion_steps have no foot lock';
  const locked = await regenerate(page, { action: 'walk', samples: 1, view: 'samples', lengthFrames: 60, seed: 11, filmBlend: 0, zBlend: 0 });
  assert(await page.evaluate(() => window.__studio.state().footLock), 'the foot lock should be on by default');
  const own = await regenerate(page, () => page.locator('[data-control="foot-lock"]').click());
  assert(!(await page.evaluate(() => window.__studio.state().footLock)), 'the switch did not turn the foot lock off');
  const [, T, C] = own.dims;
  let rotation = 0;
  let root = 0;
  for (let i = 0; i < own.data.length; i++) {
    const d = Math.abs(own.data[i] - locked.data[i]);
    if (i % C < C - 3) rotation = Math.max(rotation, d);
    else root = Math.max(root, d);
  }
  assert(rotation === 0, `the foot lock changed a joint rotation by ${rotation}`);
  assert(root > 0.05, `the lock moved the walk's root by only ${root.toFixed(3)} m over ${T} frames`);
  await page.waitForTimeout(600); // the URL is written throttled
  assert(page.url().includes('lock=0'), `the link does not keep the switch: ${page.url()}`);
  await regenerate(page, { footLock: true });
  return `root moved by up to ${root.toFixed(2)} m, rotations unchanged`;
});

test('dice, keyboard and playback controls', async () => {
  const { page } = main;
  await regenerate(page, { samples: 1, lengthFrames: 60 });
  const seed0 = await page.evaluate(() => window.__studio.state().seed);
  const t0 = Date.now();
  await regenerate(page, () => page.click('[data-control="dice"]'));
  measures.diceToMotionMs = Math.round(await page.evaluate(() => window.__studio.lastLatencyMs));
  measures.diceToMotionWallMs = Date.now() - t0;
  assert((await page.evaluate(() => window.__studio.state().seed)) !== seed0, 'the dice did not change the seed');
  await page.locator('canvas.stage-canvas').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Space');
  let c = await page.evaluate(() => window.__studio.clock());
  assert(!c.playing, 'space did not pause');
  const f0 = Math.round(c.frame);
  await page.keyboard.press('ArrowRight');
  c = await page.evaluate(() => window.__studio.clock());
  assert(Math.round(c.frame) === (f0 + 1) % c.frames, `right arrow: frame ${c.frame}, expected ${f0 + 1}`);
  await page.keyboard.press('ArrowLeft');
  c = await page.evaluate(() => window.__studio.clock());
  assert(Math.round(c.frame) === f0, 'left arrow did not step back');
  await page.locator('[data-control="timeline"]').fill('10');
  c = await page.evaluate(() => window.__studio.clock());
  assert(Math.round(c.frame) === 10, `scrubbing: frame ${c.frame}`);
  const seed1 = await page.evaluate(() => window.__studio.state().seed);
  await page.locator('canvas.stage-canvas').click({ position: { x: 5, y: 5 } });
  await regenerate(page, () => page.keyboard.press('r'));
  assert((await page.evaluate(() => window.__studio.state().seed)) !== seed1, 'R did not draw a new seed');
  await page.keyboard.press('Space');
  assert((await page.evaluate(() => window.__studio.clock())).playing, 'space did not resume');
  await page.selectOption('[data-control="speed"]', '2');
  assert((await page.evaluate(() => window.__studio.state().speed)) === 2, 'speed select');
  await page.selectOption('[data-control="speed"]', '1');
  return `dice to motion on screen ${measures.diceToMotionMs} ms`;
});

test('the follow camera rides along with a walk; orbit stays put', async () => {
  const { page } = main;
  const walk = manifest.actions.find((a) => /walk|run/i.test(a.name)) ?? manifest.actions[0];
  // the training length: past it the shipped decoder's root can stall and jump (docs/model-card.md,
  // limitations), which would test the model, not the camera
  await regenerate(page, { action: walk.name, samples: 1, lengthFrames: 64, seed: 5, view: 'samples', camera: 'orbit', filmBlend: 0, zBlend: 0 });
  // pause, then scrub: every probe sees the pose of a known frame
  if ((await page.evaluate(() => window.__studio.clock())).playing) {
    await page.locator('canvas.stage-canvas').click({ position: { x: 5, y: 5 } });
    await page.keyboard.press('Space');
  }
  const probeAt = async (frame) => {
    await page.locator('[data-control="timeline"]').fill(String(frame));
    const n = await page.evaluate(() => window.__studio.framesRendered);
    // the rig moves once per rendered frame
    await page.waitForFunction((k) => window.__studio.framesRendered >= k + 2, n, { timeout: STEP_MS, polling: 20 });
    return page.evaluate(() => window.__studio.probe());
  };
  const xz = (a, b) => Math.hypot(a[0] - b[0], a[2] - b[2]);
  const o0 = await probeAt(0);
  const o1 = await probeAt(60);
  assert(xz(o0.target, o1.target) < 0.01, `orbit: the target moved ${xz(o0.target, o1.target).toFixed(3)} m with the walk`);
  // Follow from frame 0 (a jump over 0.5 m, as at a loop restart, glides instead of following
  // at once): steps of 4 frames, about 0.3 m of walking each.
  await probeAt(0);
  await regenerate(page, { camera: 'follow' });
  const path = [];
  for (let f = 0; f <= 60; f += 4) path.push(await probeAt(f));
  const first = path[0];
  const last = path[path.length - 1];
  assert(first.mode === 'follow', `camera mode ${first.mode}`);
  const travel = xz(first.follow, last.follow);
  assert(travel > 0.3, `${walk.name}: the root moved only ${travel.toFixed(2)} m, too little to test following`);
  const lag = Math.max(...path.map((p) => xz([p.target[0] - first.target[0], 0, p.target[2] - first.target[2]], [p.follow[0] - first.follow[0], 0, p.follow[2] - first.follow[2]])));
  const steps = path.slice(1).map((p, i) => xz(p.follow, path[i].follow).toFixed(2)).join(' ');
  assert(lag < 0.1, `follow: the camera target drifted ${lag.toFixed(2)} m from the root's path (root steps between probes: ${steps} m)`);
  const offset = (p) => [p.camera[0] - p.target[0], p.camera[1] - p.target[1], p.camera[2] - p.target[2]];
  const turn = xz(offset(first), offset(last)) + Math.abs(offset(first)[1] - offset(last)[1]);
  assert(turn < 0.05, `follow: the viewing offset changed by ${turn.toFixed(3)} m`);
  await regenerate(page, { camera: 'orbit' });
  await page.locator('canvas.stage-canvas').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Space');
  assert((await page.evaluate(() => window.__studio.clock())).playing, 'space did not resume playback');
  return `${walk.name}: the camera followed ${travel.toFixed(2)} m of root travel within ${(lag * 100).toFixed(1)} cm`;
});

test('four samples side by side, and the review grid of every action', async () => {
  const { page } = main;
  const m = await regenerate(page, { samples: 4, seed: 42, action: manifest.actions[0].name, view: 'samples', overlays: ['mesh', 'trails'], filmBlend: 0, zBlend: 0 });
  assert(m.dims[0] === 4, `expected 4 samples, got ${m.dims[0]}`);
  const samples = [0, 1, 2, 3].map((i) => digest({ dims: [1], data: m.data.slice(i * m.dims[1] * m.dims[2], (i + 1) * m.dims[1] * m.dims[2]) }));
  assert(new Set(samples).size === 4, 'the 4 samples are not all different');
  assert((await page.locator('.label3d').count()) === 4, 'each sample should have a label');
  await page.waitForTimeout(800);
  await shoot(page, 'compare-4.png');
  if (process.env.UPDATE_SCREENSHOT === '1' || !existsSync('docs/screenshot.png')) copyFileSync(join(OUT, 'compare-4.png'), 'docs/screenshot.png');
  const grid = await regenerate(page, { view: 'review_actions', overlays: ['mesh'] });
  assert(grid.dims[0] === manifest.actions.length, `review grid: ${grid.dims[0]} samples for ${manifest.actions.length} actions`);
  await page.waitForTimeout(500);
  await shoot(page, 'review-actions.png');
  await regenerate(page, { view: 'samples', samples: 1 });
});

test('a phone viewport keeps every control reachable', async () => {
  await main.context.close(); // one rendering page at a time: SwiftShader renders on the CPU
  const { context, page } = await newPage({ viewport: { width: 390, height: 844 } });
  await openStudio(page);
  const toggleBtn = page.locator('.collapse-btn');
  assert(await toggleBtn.isVisible(), 'the panel toggle is not visible on a phone');
  assert((await toggleBtn.getAttribute('aria-expanded')) === 'false', 'on a phone the panel should start folded');
  await shoot(page, 'phone.png');
  await toggleBtn.click();
  assert(await page.locator('[data-control="action"]').isVisible(), 'unfolding the panel did not show the controls');
  await shoot(page, 'phone-panel.png');
  await page.locator('[data-control="dice"]').scrollIntoViewIfNeeded();
  assert(await page.locator('[data-control="dice"]').isVisible(), 'the dice is not reachable');
  await context.close();
});

/** Serves `file` (a name, or a RegExp of the path) through `serve(route)` instead, opens the
 * studio and returns the error panel's text. */
async function errorPanelWith(file, serve, screenshot) {
  const { context, page } = await newPage({
    expectErrors: true,
    route: async (r, url) => {
      if (typeof file === 'string' ? !url.pathname.endsWith(`/${file}`) : !file.test(url.pathname)) return false;
      await serve(r);
      return true;
    },
  });
  await page.goto(BASE);
  await page.waitForSelector('[data-testid="error-panel"]:not([hidden])', { timeout: READY_MS });
  const text = await page.locator('[data-testid="error-panel"]').innerText();
  if (screenshot) await shoot(page, screenshot);
  await context.close();
  return text;
}

/** Same size, wrong bytes: every 97th byte from `from` flipped. */
const damage = (from) => async (r) => {
  const res = await r.fetch();
  const body = Buffer.from(await res.body());
  for (let i = from; i < body.length; i += 97) body[i] ^= 0x5a;
  await r.fulfill({ response: res, body });
};
const indexHtml = (r) => r.fulfill({ status: 200, contentType: 'text/html', body: readFileSync(join(DIST, 'index.html')) });
const WASM = /\/ort-wasm-simd-threaded[^/]*\.wasm$/;

/** The error card for each damaged file a host might serve (tests/web/hostileInputs.test.ts has
 * the unit rows): [case, file, how it is served, what the card must say, what it must not say]. */
const ERROR_CARDS = [
  ['a corrupt decoder.onnx', 'decoder.onnx', damage(0), [/corrupt/i, /decoder\.onnx/], [], 'error-corrupt.png'],
  ['a damaged onnxruntime wasm', WASM, damage(97), [/ort-wasm-simd-threaded\.wasm is corrupt: its sha256/, /differs from this build's/], [/decoder\.onnx (is|could)/, /the manifest's/]],
  ['index.html served for a missing decoder.onnx', 'decoder.onnx', indexHtml, [/decoder\.onnx is missing on the server: it answered with a web page/], [/incomplete/i, /checksum/i]],
  ['a missing manifest', 'manifest.json', (r) => r.fulfill({ status: 404, body: 'not found' }), [/missing/i], []],
  ['a manifest that is not JSON', 'manifest.json', (r) => r.fulfill({ status: 200, contentType: 'application/json', body: '{"schema": "umcvae-manifest/1",}' }),
    [/manifest\.json is not valid JSON: .*position \d+/], []],
  ['a manifest from an older export (a clock block)', 'manifest.json', async (r) => {
    const res = await r.fetch();
    const m = JSON.parse(await res.text());
    m.clock = { restart_every: 48, crossfade: 8, cyclic_actions: ['walk'] };
    await r.fulfill({ response: res, body: JSON.stringify(m) });
  }, [/manifest\.json: clock \(the clock restarts\) comes from a model exported by an older version/, /python -m umcvae\.export/], []],
];
for (const [name, file, serve, must, mustNot, screenshot] of ERROR_CARDS) {
  test(`error card: ${name}`, async () => {
    const text = await errorPanelWith(file, serve, screenshot);
    for (const re of must) assert(re.test(text), `the card does not match ${re}: ${text}`);
    for (const re of mustNot) assert(!re.test(text), `the card matches ${re}: ${text}`);
  });
}

test('no WebGL and no WebAssembly each show the error panel', async () => {
  const cases = [
    [
      'no WebGL',
      () => {
        const get = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
          return /webgl/.test(type) ? null : get.call(this, type, ...rest);
        };
      },
      /3D graphics/,
    ],
    ['no WebAssembly', () => delete window.WebAssembly, /cannot run the model/],
  ];
  for (const [name, init, re] of cases) {
    const { context, page } = await newPage({ expectErrors: true, init });
    await page.goto(BASE);
    await page.waitForSelector('[data-testid="error-panel"]:not([hidden])');
    const text = await page.locator('[data-testid="error-panel"]').innerText();
    assert(re.test(text), `${name}: error panel text: ${text}`);
    await context.close();
  }
});

test('no request leaves the origin and no console error was logged', async () => {
  assert(external.length === 0, `requests to other origins: ${external.slice(0, 5).join(', ')}`);
  assert(consoleErrors.length === 0, `console errors: ${consoleErrors.slice(0, 5).join(' | ')}`);
  return `0 external requests, 0 console errors`;
});

test('the preview server sends the CSP as a header, to the page and to the inference worker', async () => {
  const worker = readdirSync(join(DIST, 'assets')).find((f) => /^worker-.*\.js$/.test(f));
  assert(worker, `no worker script in ${DIST}/assets`);
  for (const path of ['', `assets/${worker}`]) {
    const res = await fetch(new URL(path, BASE));
    const csp = res.headers.get('content-security-policy');
    assert(csp && /default-src 'self'/.test(csp) && /connect-src 'self' blob:;/.test(csp) && !/unsafe-inline/.test(csp), `${path || 'index.html'}: Content-Security-Policy header ${csp}`);
    assert(res.headers.get('x-content-type-options') === 'nosniff', `${path || 'index.html'}: no X-Content-Type-Options`);
  }
  return `index.html and assets/${worker} carry the policy`;
});

test('JavaScript budget: <= 700 kB gzipped without the wasm', async () => {
  const dir = join(DIST, 'assets');
  let gz = 0;
  for (const f of readdirSync(dir)) {
    if (!/\.(m?js)$/.test(f)) continue;
    gz += gzipSync(readFileSync(join(dir, f)), { level: 9 }).length;
  }
  measures.jsGzipKB = Math.round(gz / 1024);
  assert(gz <= 700 * 1024, `JS is ${measures.jsGzipKB} kB gzipped`);
  return `${measures.jsGzipKB} kB gzipped (all .js/.mjs in ${dir}, wasm excluded)`;
});
await runTests(() => main?.page);
