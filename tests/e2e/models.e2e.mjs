#!/usr/bin/env node
// Browser end-to-end checks of the model menu (issue 34) on a copy of the built site (E2E_DIST,
// default dist/) with fixture model folders: wo_in a complete export (the shipped files, as
// `python -m umcvae.export --row wo_in` lays them out), wo_lr the same with its decoder cut short,
// wo_film listed as built but absent. The first visit fetches the index and the shipped model only;
// the menu lists every model (an unbuilt one disabled, with its command); picking one opens the page
// on ?model=ID and runs that folder's files; the link keeps it; an absent, damaged or unknown model
// gets its precise error. Headless Chromium from /usr/bin/chromium through playwright-core.
import { cpSync, existsSync, mkdirSync, readFileSync, rmSync, truncateSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { assert, check, finish } from './checks.mjs';
import { keepToOrigin, serveDist } from './distServer.mjs';
import { chromium } from 'playwright-core';

const DIST = resolve(process.env.E2E_DIST ?? 'dist');
const SITE = resolve(process.env.E2E_OUT ?? 'test-results/models', 'site');
const READY_MS = Number(process.env.E2E_READY_TIMEOUT_MS ?? 240000);
const STEP_MS = Number(process.env.E2E_STEP_TIMEOUT_MS ?? 120000);
if (!existsSync(join(DIST, 'models', 'manifest.json'))) {
  console.log(`models.e2e skipped: ${DIST}/models/manifest.json does not exist`);
  process.exit(0);
}

// --- the fixture site -------------------------------------------------------------------------
rmSync(SITE, { recursive: true, force: true });
mkdirSync(SITE, { recursive: true });
cpSync(DIST, SITE, { recursive: true });
const MODELS = join(SITE, 'models');
const index = JSON.parse(readFileSync(join(MODELS, 'index.json'), 'utf8'));
// committed models (bandai18) stay as deployed; the git-ignored folders are replaced by the fixtures
for (const e of index.models) if (e.folder && !e.committed) rmSync(join(MODELS, e.folder), { recursive: true, force: true });
const B18 = index.models.find((e) => e.id === 'bandai18');
if (B18.committed) assert(existsSync(join(MODELS, 'bandai18', 'manifest.json')), 'bandai18 is listed as committed but dist/models/bandai18 is missing');
const SHIPPED_FILES = ['manifest.json', 'decoder.onnx', 'film_bank.bin', 'bank_map.bin', 'body.glb', 'metrics.json'];
for (const folder of ['wo_in', 'wo_lr']) {
  mkdirSync(join(MODELS, folder));
  for (const f of SHIPPED_FILES) if (existsSync(join(MODELS, f))) cpSync(join(MODELS, f), join(MODELS, folder, f));
}
truncateSync(join(MODELS, 'wo_lr', 'decoder.onnx'), 1000);
for (const e of index.models) e.built = e.folder === '' || e.committed || ['wo_in', 'wo_lr', 'wo_film'].includes(e.folder);
writeFileSync(join(MODELS, 'index.json'), JSON.stringify(index));

const { server, origin: ORIGIN } = await serveDist(SITE);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
const offOrigin = [];
const problems = [];
async function open(path, { expectError = false } = {}) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  context.setDefaultTimeout(STEP_MS);
  context.setDefaultNavigationTimeout(READY_MS);
  await keepToOrigin(context, ORIGIN, offOrigin);
  await context.addInitScript(() => {
    window.__studioTest = true;
    window.__studioTestFast = true;
  });
  const page = await context.newPage();
  const requests = [];
  page.on('request', (r) => requests.push(new URL(r.url()).pathname));
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  if (!expectError) page.on('console', (m) => m.type() === 'error' && problems.push(`console error: ${m.text()}`));
  await page.goto(`${ORIGIN}/${path}`);
  await page.waitForFunction(() => window.__studio?.ready || window.__studio?.error, null, { timeout: READY_MS });
  const err = await page.evaluate(() => window.__studio.error);
  if (err && !expectError) throw new Error(`the studio failed to start: ${err.kind}: ${err.message}`);
  return { context, page, requests };
}
const settled = (page) => page.waitForFunction(() => window.__studio.settled(), null, { timeout: STEP_MS, polling: 50 });
const modelRequests = (requests) => requests.filter((p) => p.startsWith('/models/'));

const first = await open('');
await settled(first.page);

await check('the first visit fetches the index and the shipped model only, and the menu lists every model', async () => {
  const asked = modelRequests(first.requests);
  assert(asked.includes('/models/index.json'), `index.json was not fetched: ${asked.join(', ')}`);
  const sub = asked.filter((p) => p.split('/').length > 3);
  assert(sub.length === 0, `the first visit fetched files of other models: ${sub.join(', ')}`);
  const extra = asked.filter((p) => !['/models/index.json', '/models/manifest.json', '/models/decoder.onnx', '/models/film_bank.bin', '/models/body.glb'].includes(p));
  assert(extra.length === 0, `the first visit fetched more model files than before the menu: ${extra.join(', ')}`);
  const options = await first.page.$$eval('[data-control="model"] option', (os) => os.map((o) => ({ value: o.value, disabled: o.disabled, text: o.textContent })));
  assert(options.map((o) => o.value).join() === index.models.map((m) => m.id).join(), `menu: ${options.map((o) => o.value).join()}`);
  assert((await first.page.$eval('[data-control="model"]', (s) => s.value)) === 'bandai10', 'the shipped model is not the one selected');
  const b18 = options.find((o) => o.value === 'bandai18');
  if (B18.committed) assert(!b18.disabled, `bandai18 is committed but disabled in the menu: ${JSON.stringify(b18)}`);
  else assert(b18.disabled && b18.text.includes('python -m umcvae.export'), `bandai18 (not built) should be disabled with its command: ${JSON.stringify(b18)}`);
  assert((await first.page.evaluate(() => window.__studio.model)) === 'bandai10', 'hook.model is not bandai10');
});

await check('real clips as the source: fetched when chosen, drawn with their names, credited, exported like a sample', async () => {
  const clips = JSON.parse(readFileSync(join(MODELS, 'real_clips', 'clips.json'), 'utf8'));
  assert(!first.requests.some((p) => p.startsWith('/models/real_clips/')), 'the real clips were fetched before they were chosen');
  const gen = await first.page.evaluate(() => window.__studio.generation);
  await first.page.selectOption('[data-control="source"]', 'real');
  await first.page.waitForFunction((g) => window.__studio.generation > g && window.__studio.settled(), gen, { timeout: STEP_MS, polling: 50 });
  const walk = clips.clips.filter((c) => c.action === 'walk');
  const clip = walk[42 % walk.length];
  const m = await first.page.evaluate(() => window.__studio.lastMotion());
  assert(m.dims.join() === `1,${clip.frames},147`, `real clip dims ${m.dims} (expected ${clip.frames} frames of ${clip.name})`);
  const label = await first.page.evaluate(() => document.querySelector('.label3d')?.textContent ?? '');
  assert(label.includes('Real') && label.includes(clip.name) && label.includes('CC BY-NC 4.0'), `label: ${label}`);
  assert(await first.page.isVisible('[data-testid="real-credit"]'), 'the dataset credit is not shown');
  await first.page.waitForFunction(() => location.hash.includes('src=real'), null, { timeout: STEP_MS });
  const button = first.page.locator('[data-export=json]');
  await button.scrollIntoViewIfNeeded();
  const [download] = await Promise.all([first.page.waitForEvent('download', { timeout: 60000 }), button.click()]);
  const doc = JSON.parse(readFileSync(await download.path(), 'utf8'));
  assert(doc.samples[0].real_clip.name === clip.name && /CC BY-NC 4\.0/.test(doc.license), `exported JSON: ${JSON.stringify(doc.samples[0].real_clip)} ${doc.license}`);
  const gen2 = await first.page.evaluate(() => window.__studio.generation);
  await first.page.selectOption('[data-control="source"]', 'generated');
  await first.page.waitForFunction((g) => window.__studio.generation > g && window.__studio.settled(), gen2, { timeout: STEP_MS, polling: 50 });
  assert(!(await first.page.isVisible('[data-testid="real-credit"]')), 'the credit stays after going back to generated samples');
});

const newMotion = async (page, act) => {
  const gen = await page.evaluate(() => window.__studio.generation);
  await act();
  await page.waitForFunction((g) => window.__studio.generation > g && window.__studio.settled(), gen, { timeout: STEP_MS, polling: 50 });
};

await check('the recogniser\u2019s verdict: loaded when switched on, top action, confidence and nearest training clip on the label', async () => {
  assert(!first.requests.some((p) => p.startsWith('/models/recognizer/')), 'the recogniser was fetched before it was asked for');
  await newMotion(first.page, () => first.page.evaluate(() => window.__studio.set({ source: 'real', action: 'run', samples: 2 })));
  await newMotion(first.page, () => first.page.$eval('[data-control="verdict"]', (el) => el.click()));
  const meta = JSON.parse(readFileSync(join(MODELS, 'recognizer', 'recognizer.json'), 'utf8'));
  const real = await first.page.evaluate(() => window.__studio.verdict);
  assert(real && real.length === 2 && real.every((s) => s.length === 1), `verdict: ${JSON.stringify(real)}`);
  for (const [v] of real) {
    assert(meta.classes.includes(v.action) && v.confidence > 0 && v.confidence <= 1, `verdict ${JSON.stringify(v)}`);
    assert(meta.windows.clips.includes(v.nearest) && Number.isFinite(v.distance), `nearest ${JSON.stringify(v)}`);
  }
  assert(real.filter(([v]) => v.action === 'run').length >= 1, `real runs not read as runs: ${JSON.stringify(real)}`);
  const label = await first.page.evaluate(() => document.querySelector('.label3d')?.textContent ?? '');
  assert(/recogniser: [a-z-]+ \d+% · nearest train clip \S+ at \d\.\d{3} \(real-to-real median \d\.\d{3}\)/.test(label), `label: ${label}`);
  await newMotion(first.page, () => first.page.evaluate(() => window.__studio.set({ source: 'generated', action: 'walk', samples: 1 })));
  const gen = await first.page.evaluate(() => window.__studio.verdict);
  assert(gen && gen.length === 1 && gen[0][0].confidence > 0, `generated: ${JSON.stringify(gen)}`);
  console.log(`  (generated walk read as ${gen[0][0].action} ${(gen[0][0].confidence * 100).toFixed(0)}%, nearest ${gen[0][0].nearest} at ${gen[0][0].distance.toFixed(3)}; real-to-real median ${meta.real_to_real.median})`);
  await newMotion(first.page, () => first.page.$eval('[data-control="verdict"]', (el) => el.click()));
  assert((await first.page.evaluate(() => window.__studio.verdict)) === null, 'the verdict stays after switching it off');
});

await check('the verdict of a sequence is one per segment', async () => {
  const { context, page } = await open('#seq=walk:60,run:40&tr=12&seed=7');
  await settled(page);
  await newMotion(page, () => page.$eval('[data-control="verdict"]', (el) => el.click()));
  const v = await page.evaluate(() => window.__studio.verdict);
  assert(v && v.length === 1 && v[0].length === 2, `sequence verdict: ${JSON.stringify(v)}`);
  const label = await page.evaluate(() => document.querySelector('.label3d')?.textContent ?? '');
  assert(/recogniser: [a-z-]+ \d+% → [a-z-]+ \d+%/.test(label), `label: ${label}`);
  await context.close();
});

await check('bandai18: its 18 actions, the verdict from its own recogniser, its own real clips', async () => {
  if (!B18.committed) return console.log('  (bandai18 is not committed: nothing to open)');
  const meta = JSON.parse(readFileSync(join(MODELS, 'bandai18', 'recognizer', 'recognizer.json'), 'utf8'));
  assert(meta.classes.length === 18, `bandai18's recogniser knows ${meta.classes.length} actions`);
  const { context, page, requests } = await open('?model=bandai18#a=bow&n=1&seed=3');
  await settled(page);
  const actions = await page.$$eval('[data-control="action"] option', (os) => os.map((o) => o.value));
  assert(actions.length === 18 && actions.includes('bow'), `bandai18's actions: ${actions.join()}`);
  await newMotion(page, () => page.$eval('[data-control="verdict"]', (el) => el.click()));
  const v = await page.evaluate(() => window.__studio.verdict);
  assert(v && v.length === 1 && meta.classes.includes(v[0][0].action), `verdict: ${JSON.stringify(v)}`);
  const asked = modelRequests(requests);
  assert(asked.includes('/models/bandai18/recognizer/recognizer.onnx') && !asked.includes('/models/recognizer/recognizer.onnx'),
    `the verdict did not use bandai18's own recogniser: ${asked.filter((p) => p.includes('recogn')).join(', ')}`);
  console.log(`  (bandai18's bow read as ${v[0][0].action} ${(v[0][0].confidence * 100).toFixed(0)}%)`);
  // its own real clips: a real bow (an action the shipped set does not have)
  await newMotion(page, () => page.selectOption('[data-control="source"]', 'real'));
  const label = await page.evaluate(() => document.querySelector('.label3d')?.textContent ?? '');
  assert(label.includes('Real') && /bow/i.test(label), `bandai18's real bow: ${label}`);
  assert(modelRequests(requests).includes('/models/bandai18/real_clips/clips.bin'), 'bandai18 did not use its own real clips');
  await context.close();
});

await check('picking a model in the menu opens its folder, keeps the settings, and the link names it', async () => {
  await first.page.evaluate(() => window.__studio.set({ seed: 777 }));
  await settled(first.page);
  await first.page.waitForFunction(() => location.hash.includes('seed=777'), null, { timeout: STEP_MS });
  first.requests.length = 0;
  await Promise.all([first.page.waitForURL(/\?model=wo_in/), first.page.selectOption('[data-control="model"]', 'wo_in')]);
  await first.page.waitForFunction(() => window.__studio?.ready || window.__studio?.error, null, { timeout: READY_MS });
  const err = await first.page.evaluate(() => window.__studio.error);
  assert(!err, `wo_in failed: ${JSON.stringify(err)}`);
  await settled(first.page);
  const asked = modelRequests(first.requests);
  for (const f of ['manifest.json', 'decoder.onnx', 'film_bank.bin', 'body.glb']) assert(asked.includes(`/models/wo_in/${f}`), `wo_in/${f} not fetched: ${asked.join(', ')}`);
  assert(!asked.includes('/models/decoder.onnx'), 'the shipped decoder was fetched for wo_in');
  assert((await first.page.evaluate(() => window.__studio.model)) === 'wo_in', 'hook.model is not wo_in');
  assert((await first.page.evaluate(() => window.__studio.state().seed)) === 777, 'the seed did not carry over');
  assert(new URL(first.page.url()).search === '?model=wo_in', `the page's link: ${first.page.url()}`);
  const m = await first.page.evaluate(() => window.__studio.lastMotion());
  assert(m && m.data.every(Number.isFinite), 'no finite motion from wo_in');
  await Promise.all([first.page.waitForURL((u) => !u.search.includes('model=')), first.page.selectOption('[data-control="model"]', 'bandai10')]);
  await first.page.waitForFunction(() => window.__studio?.ready, null, { timeout: READY_MS });
  assert((await first.page.evaluate(() => window.__studio.model)) === 'bandai10', 'back to the shipped model');
});
await first.context.close();

await check('compare: a second model beside the first, the same seeds and z, one row each, the link keeps it', async () => {
  const { context, page } = await open('?compare=wo_in#a=walk&n=2&seed=5&len=50');
  await settled(page);
  const cmp = await page.evaluate(() => window.__studio.compare);
  assert(cmp && cmp.model === 'wo_in' && cmp.samples === 2 && cmp.sameZ && cmp.missing.length === 0, `hook.compare: ${JSON.stringify(cmp)}`);
  const m = await page.evaluate(() => window.__studio.lastMotion());
  assert(m.dims.join() === '4,50,147', `dims ${m.dims}`);
  // wo_in here is a copy of the shipped files: the same seed, z and bank entry give the same motion
  const per = 50 * 147;
  let worst = 0;
  for (let i = 0; i < 2 * per; i++) worst = Math.max(worst, Math.abs(m.data[i] - m.data[i + 2 * per]));
  assert(worst < 1e-5, `the compared samples differ from the first model's by up to ${worst}`);
  const labels = await page.$$eval('.label3d', (els) => els.map((e) => e.textContent ?? ''));
  assert(labels.filter((l) => l.startsWith('bandai10 · ')).length === 2 && labels.filter((l) => l.startsWith('wo_in · ')).length === 2, `labels: ${labels.join(' | ')}`);
  assert((await page.$eval('[data-control="compare"]', (sel) => sel.value)) === 'wo_in', 'the menu does not show the comparison');
  const status = await page.evaluate(() => document.querySelector('.panel-status')?.textContent ?? '');
  assert(status.includes('wo_in: 2 sample(s), the same z'), `status: ${status.slice(0, 300)}`);
  await page.screenshot({ path: resolve(SITE, '..', 'compare.png') });
  await page.evaluate(() => window.__studio.set({ seed: 9 }));
  await settled(page);
  await page.waitForFunction(() => location.hash.includes('seed=9'), null, { timeout: STEP_MS });
  assert(new URL(page.url()).search === '?compare=wo_in', `the page's link: ${page.url()}`);
  await Promise.all([page.waitForURL((u) => !u.search.includes('compare=')), page.selectOption('[data-control="compare"]', '')]);
  await page.waitForFunction(() => window.__studio?.ready, null, { timeout: READY_MS });
  await settled(page);
  assert((await page.evaluate(() => window.__studio.compare)) === null && (await page.evaluate(() => window.__studio.lastMotion().dims[0])) === 2, 'comparison still on after choosing nothing');
  await context.close();
});

await check('a compared model that is not on the site leaves the first model running, with a notice', async () => {
  const { context, page } = await open('?compare=wo_film', { expectError: true }); // its 404 is expected
  await settled(page);
  assert((await page.evaluate(() => window.__studio.error)) === null, 'the page failed');
  assert((await page.evaluate(() => window.__studio.compare)) === null, 'a comparison without a model');
  const text = await page.evaluate(() => document.body.textContent ?? '');
  assert(/Compare: the model .*wo_film.* is not on this site.*showing one model/.test(text), 'no notice naming the absent compared model');
  await context.close();
});

await check('your own model folder: checked, kept in the browser, opened on ?model=local with no upload; a damaged one is named', async () => {
  const { context, page, requests } = await open('#a=walk&seed=11');
  await settled(page);
  // a damaged folder: its precise error in the menu, the page stays as it was
  await page.setInputFiles('[data-testid="model-folder-input"]', join(MODELS, 'wo_lr'));
  await page.waitForFunction(() => document.querySelector('[data-testid="model-detail"]')?.dataset.error === 'true', null, { timeout: STEP_MS });
  const said = await page.$eval('[data-testid="model-detail"]', (el) => el.textContent);
  assert(/^wo_lr\/decoder\.onnx is 1000 bytes; its manifest gives \d+ \(a partial copy/.test(said), `damaged folder: ${said}`);
  assert(new URL(page.url()).search === '', `the page moved on a damaged folder: ${page.url()}`);
  requests.length = 0;
  await Promise.all([page.waitForURL(/\?model=local/), page.setInputFiles('[data-testid="model-folder-input"]', join(MODELS, 'wo_in'))]);
  await page.waitForFunction(() => window.__studio?.ready || window.__studio?.error, null, { timeout: READY_MS });
  const err = await page.evaluate(() => window.__studio.error);
  assert(!err, `the chosen folder failed: ${JSON.stringify(err)}`);
  await settled(page);
  assert((await page.evaluate(() => window.__studio.model)) === 'local', 'hook.model is not local');
  assert((await page.evaluate(() => window.__studio.state().seed)) === 11, 'the settings did not carry over');
  const m = await page.evaluate(() => window.__studio.lastMotion());
  assert(m && m.dims[0] === 1 && m.data.every(Number.isFinite), 'no finite motion from the chosen folder');
  const fetched = requests.filter((p) => p.startsWith('/models/wo_in/') || p.includes('__local_model__'));
  assert(fetched.length === 0, `the chosen folder's files were fetched from the server: ${fetched.join(', ')}`);
  assert((await page.$eval('[data-control="model"]', (sel) => sel.value)) === 'local', 'the menu does not show the chosen folder');
  const detail = await page.$eval('[data-testid="model-detail"]', (el) => el.textContent);
  assert(detail.includes('never uploaded') && detail.includes('opens only here'), `detail: ${detail}`);
  await page.reload();
  await page.waitForFunction(() => window.__studio?.ready || window.__studio?.error, null, { timeout: READY_MS });
  assert((await page.evaluate(() => window.__studio.model)) === 'local' && !(await page.evaluate(() => window.__studio.error)), 'the kept folder did not reopen after a reload');
  await context.close();
  // another browser (a fresh context) has no folder kept: the link says so
  const other = await open('?model=local', { expectError: true });
  const e2 = await other.page.evaluate(() => window.__studio.error);
  assert(e2 && e2.kind === 'model-absent' && /none is kept in this browser/.test(e2.message), `?model=local elsewhere: ${JSON.stringify(e2)}`);
  await other.context.close();
});

const failures = [
  ['an absent model names the command that builds it', '?model=wo_film', 'model-absent', /public\/models\/wo_film.*python -m umcvae\.export --row wo_film/],
  ['a damaged model gets the shipped model\u2019s precise error', '?model=wo_lr', 'file-truncated', /decoder\.onnx is shorter than the manifest's size \(1000 of \d+ bytes\)/],
  ['an unknown model is named with the ones the index lists', '?model=wo_everything', 'model-unknown', /"wo_everything".*it lists bandai10, bandai18/],
];
for (const [name, path, kind, message] of failures) {
  await check(name, async () => {
    const { context, page } = await open(path, { expectError: true });
    const err = await page.evaluate(() => window.__studio.error);
    assert(err && err.kind === kind, `expected ${kind}, got ${JSON.stringify(err)}`);
    assert(message.test(err.message), `message: ${err.message}`);
    assert(await page.isVisible('[data-testid="error-panel"]'), 'the error panel is not shown');
    await context.close();
  });
}

await check('no request left the page\u2019s origin and no page errors', async () => {
  assert(offOrigin.length === 0, `off-origin requests: ${offOrigin.join(', ')}`);
  assert(problems.length === 0, problems.slice(0, 5).join('; '));
});

await browser.close();
server.close();
rmSync(SITE, { recursive: true, force: true });
finish('models.e2e');
