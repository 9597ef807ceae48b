/**
 * UM-CVAE Motion Studio: wires the engine (web/generator), the viewer (web/viewer), the controls
 * (web/ui) and the exports (web/io) together. Start-up: check WebGL and WebAssembly, read the
 * manifest, download and verify the model and the body with one progress bar, then generate.
 */
import './styles.css';
import './ui/about.css';
import { MotionGenerator } from './generator/client';
import { downloadFile } from './generator/download';
import { GenerationError } from './generator/errors';
import { clipLengths, type Manifest } from './generator/manifest';
import { QUALITY_LEVELS } from './viewer/renderQuality';
import { modelFileUrl } from './generator/modelUrl';
import { randomSeed } from './generator/prng';
import { copyText } from './ui/clipboard';
import { h, ICONS, section, toggle } from './ui/dom';
import { ErrorPanel, type StudioErrorKind } from './ui/errorPanel';
import { bindKeyboard } from './ui/keyboard';
import { LoadingOverlay } from './ui/loading';
import { ControlPanel } from './ui/panel';
import { Playbar } from './ui/playbar';
import { Timeline } from './ui/timeline';
import { MOTION_KEYS } from './ui/requests';
import { StateStore, type StateKey } from './ui/store';
import { throttle } from './ui/throttle';
import { modelId, parseLocation, serializeState, shareUrl, type ShapeSpec, type StudioState, type UrlStateContext } from './ui/urlState';
import { mountDownloads } from './ui/downloadsMenu';
import { AboutDialog } from './ui/aboutDialog';
import { LinkWatcher } from './ui/linkWatcher';
import { NoticeBox, type Notice } from './ui/notices';
import { BodyTemplate, BodyTemplateError } from './viewer/bodyTemplate';
import { webglAvailable } from './viewer/stage';
import { chooseBody } from './io/userBody';
import { ensureIsolation, pageIsolationEnv, SERVICE_WORKER_FILE } from './isolation/register';
import { Viewer } from './viewer/viewer';
import { Generations } from './studio/generation';
import { installHook } from './studio/hook';
import { chooseCompared, chooseModelFrom, linkWithModel, LOCAL_ENTRY, modelParam, withoutModel, type ChosenModel } from './studio/modelChoice';
import { droppedFiles } from './io/localModel';
import { compareParam } from './studio/compare';
import type { ComparedModel } from './studio/generation';
import type { ModelEntry } from './generator/modelIndex';
import { modelMenu } from './ui/modelMenu';
import { sourceMenu } from './ui/sourceMenu';
import { loadRealClips, realMotions, type RealClipSet } from './studio/realClips';
import { Recognizer, verdictText } from './studio/verdict';
import { TeachPanel } from './teach/teachPanel';
import './teach/teach.css';

const MODELS_URL = new URL('models/', document.baseURI).href;
const MAX_SAMPLES = 6;

const hook = installHook();

const app = document.getElementById('app') as HTMLElement;
const viewport = document.getElementById('viewport') as HTMLElement;
const errorPanel = new ErrorPanel();
document.body.append(errorPanel.el);

function fail(kind: StudioErrorKind, message: string): void {
  hook.error = { kind, message };
  errorPanel.show(kind, message);
  console.warn(`[studio] ${kind}: ${message}`);
}

function failWith(err: unknown, fallback: StudioErrorKind): void {
  if (err instanceof GenerationError) fail(err.code, err.message);
  else if (err instanceof BodyTemplateError) fail('body-invalid', err.message);
  else fail(fallback, err instanceof Error ? err.message : String(err));
}

// Anything that slips through still reaches the visitor instead of failing silently.
window.addEventListener('unhandledrejection', (ev) => {
  ev.preventDefault();
  failWith(ev.reason, 'unexpected');
});

function shapeSpecs(template: BodyTemplate): ShapeSpec[] {
  // The asset documents shapes in units where +-1 spans its parameter range (body.glb extras).
  return template.shapes.map((s) => ({ name: s.name, min: -1, max: 1, default: 0 }));
}

async function start(): Promise<void> {
  if (!webglAvailable()) {
    fail('webgl-unsupported', 'WebGL 2 could not be started in this browser.');
    return;
  }
  if (typeof WebAssembly !== 'object' || typeof WebAssembly.instantiate !== 'function') {
    fail('wasm-unsupported', 'WebAssembly is not available in this browser.');
    return;
  }
  // A static host without COOP/COEP: the page's service worker isolates it after one reload
  // (web/isolation); the dev and preview servers send the headers themselves.
  if (import.meta.env.PROD && (await ensureIsolation(pageIsolationEnv(), new URL(SERVICE_WORKER_FILE, document.baseURI).href)) === 'reloading') return;
  MotionGenerator.prestart(); // its runtime download overlaps the manifest's
  const loading = new LoadingOverlay();
  viewport.append(loading.el);

  // the model the link names (?model=ID), else the shipped one (models/index.json: the menu)
  const linkModel = modelParam(location.search);
  let chosen: ChosenModel;
  try {
    chosen = await chooseModelFrom(MODELS_URL, linkModel);
  } catch (err) {
    failWith(err, 'manifest-invalid');
    return;
  }
  const { manifest, baseUrl: base } = chosen;
  hook.timings.manifest = performance.now();
  hook.model = chosen.entry?.id ?? null;
  // the user's own SMPL body lives beside the shipped model (models/user/body.glb)
  const body = chooseBody(manifest.body.file, manifest.files, chosen.entry?.folder ? null : __USER_BODY__);
  hook.userBody = body.user;
  for (const f of [manifest.decoder.file, manifest.film_bank.file]) loading.expect(f, manifest.files[f]?.bytes ?? 0);
  loading.expect(body.file, body.info?.bytes ?? 0);
  loading.expect(__ORT_WASM__.file, __ORT_WASM__.bytes);
  const onProgress = (p: { file: string; loaded: number; total: number }) => loading.progress(p.file, p.loaded, p.total);
  // The browser tests ask for a thread count (the parity checks at 1 and 2) with an init script.
  const testThreads = (window as unknown as { __studioTestThreads?: number }).__studioTestThreads ?? null;

  // the model decoded beside it (?compare=ID) loads beside the first: a failure leaves the page on the first model alone
  const compareId = compareParam(location.search);
  const loadCompared = async (id: string): Promise<ComparedModel> => {
    const c = await chooseCompared(MODELS_URL, id, chosen.index);
    const g = await MotionGenerator.load({ manifest: c.manifest, baseUrl: c.baseUrl, threads: testThreads });
    return { id: c.entry.id, manifest: c.manifest, generator: g, labels: [chosen.entry?.id ?? 'shown', c.entry.id] };
  };
  const comparing: Promise<{ compared?: ComparedModel; compareNotice: Notice[] }> =
    compareId === null
      ? Promise.resolve({ compareNotice: [] })
      : loadCompared(compareId).then(
          (compared) => ({ compared, compareNotice: [] }),
          (err: unknown) => ({ compareNotice: [`Compare: ${err instanceof Error ? err.message : String(err)}; showing one model.`] }),
        );

  // The view is built once the model is ready: building it (the WebGL context, the stage) while
  // the worker loads competes with it for the CPU and made the first frame later (bench:page).
  let generator: MotionGenerator;
  let template: BodyTemplate;
  try {
    const bodyFile = body.file;
    [generator, template] = await Promise.all([
      MotionGenerator.load({ manifest, baseUrl: base, onProgress, threads: testThreads }).then((g) => {
        hook.timings.model = performance.now();
        hook.timings.modelDownload = g.timings.downloadMs;
        hook.timings.modelSession = g.timings.sessionMs;
        return g;
      }),
      downloadFile(modelFileUrl(bodyFile, chosen.bodyBaseUrl), bodyFile, chosen.bodyChecked ? body.info : null, onProgress)
        .then((bytes) => BodyTemplate.parse(bytes, manifest.skeleton.joints, manifest.skeleton.parents))
        .then((t) => {
          hook.timings.body = performance.now();
          return t;
        }),
    ]);
  } catch (err) {
    failWith(err, 'unexpected');
    return;
  }
  const { compared, compareNotice } = await comparing;
  loading.setMessage('Generating the first motion…');

  // --- state -----------------------------------------------------------------------------
  const lengthRange = clipLengths(manifest);
  const shapes = shapeSpecs(template);
  const ctx: UrlStateContext = {
    actions: manifest.actions.map((a) => a.name),
    styles: manifest.styles.map((s) => s.name),
    bankCount: manifest.film_bank.count,
    shapes,
    lengthRange,
    samplesRange: [1, MAX_SAMPLES],
    modelId: modelId(manifest.files[manifest.decoder.file]?.sha256 ?? ''),
  };
  const settingsOf = () => ({ search: withoutModel(location.search), hash: location.hash });
  const linkOf = () => linkWithModel(shareUrl(location.href, store.get(), ctx), linkModel, compared?.id ?? null);
  const parsed = parseLocation(settingsOf(), ctx);
  const store = new StateStore(parsed.state);

  // --- view and controls ------------------------------------------------------------------
  // Tests read pixels back; they set this flag with an init script before the page loads.
  // __studioTestFast also drops MSAA: SwiftShader renders on the CPU the tests share.
  // __studioTestQuality (a QUALITY_LEVELS index) forces that render quality: downloads must not depend on it.
  const flags = window as unknown as { __studioTest?: boolean; __studioTestFast?: boolean; __studioTestQuality?: number };
  const testing = flags.__studioTest === true;
  // Tests also keep the resolution fixed (their pixels and screenshots are compared).
  const viewer = new Viewer(viewport, testing ? { preserveDrawingBuffer: true, maxPixelRatio: 1, shadowMapSize: 1024, antialias: flags.__studioTestFast !== true, adaptiveResolution: false } : {});
  viewer.setTemplate(template);
  const forced = testing && flags.__studioTestQuality !== undefined ? QUALITY_LEVELS[flags.__studioTestQuality] : undefined;
  if (forced) viewer.applyQuality(forced);
  const dice = () => store.set({ seed: randomSeed() });
  const about = new AboutDialog(manifest);
  document.body.append(about.el);
  const panel = new ControlPanel({
    store,
    manifest,
    shapes,
    lengthRange,
    maxSamples: MAX_SAMPLES,
    onDice: dice,
    onDiceB: () => store.set({ zSeedB: randomSeed() }),
    onResetCamera: () => viewer.resetCamera(),
    onAbout: () => about.open(),
  });
  app.prepend(panel.el);
  const modelLink = (e: ModelEntry | null) => (e === null || e.id === chosen.index?.default ? null : e.id);
  const menu = modelMenu({
    ...chosen,
    current: chosen.entry,
    open: (e) => location.assign(linkWithModel(location.href, modelLink(e), compared?.id ?? null)),
    compared: compared?.id ?? null,
    compare: (e) => location.assign(linkWithModel(location.href, linkModel, e?.id ?? null)),
    local: LOCAL_ENTRY,
  });
  // a model folder dropped anywhere on the view opens like one chosen in the menu
  viewport.addEventListener('dragover', (ev) => ev.preventDefault());
  viewport.addEventListener('drop', (ev) => {
    ev.preventDefault();
    if (ev.dataTransfer) void droppedFiles(ev.dataTransfer).then((files) => menu.openFolder(files));
  });
  // the recogniser's verdict on every label (web/studio/verdict): loaded when first switched on
  let verdictOn = false;
  let recognizer: Promise<Recognizer> | null = null;
  const verdictSwitch = toggle("Recogniser's verdict", (on) => {
    verdictOn = on;
    generations.schedule();
  });
  verdictSwitch.input.dataset.control = 'verdict';
  panel.el.querySelector('.panel-body')?.prepend(section('Model', menu.el, sourceMenu(store), verdictSwitch.el));
  const playbar = new Playbar(viewer.clock, store, manifest.fps);
  const spinner = h('span', { class: 'spinner', 'aria-hidden': 'true' });
  const generating = h('div', { class: 'pill generating', 'data-on': 'false', role: 'status' }, spinner, 'Generating');
  // the user's SMPL body is under SMPL's licence, not ours: say so where the visitor looks
  const bodyNotice: Notice[] = body.user ? [`Body: your own SMPL model (public/models/${body.file}), SMPL licence terms apply.`] : [];
  const notices = new NoticeBox();
  notices.show([...parsed.notices, ...bodyNotice, ...compareNotice]);
  viewport.append(h('div', { class: 'hud' }, notices.el, generating), playbar.el);
  const timeline = new Timeline({ store, manifest, clock: viewer.clock, labels: () => viewport.querySelectorAll<HTMLElement>('.label3d') });
  app.append(timeline.el);
  panel.downloads.closest('.panel-section')?.before(section('Action sequence', timeline.toggle));
  timeline.start();

  // the real test clips (models/real_clips), fetched when first chosen as the source
  let realSet: Promise<RealClipSet> | null = null;
  const generations = new Generations({
    store,
    manifest,
    generator,
    viewer,
    hook,
    busy: generating,
    setStatus: (text) => panel.setStatus(text),
    fail: (err) => failWith(err, 'unexpected'),
    ...(compared ? { compare: compared } : {}),
    real: (s) => {
      realSet ??= loadRealClips(MODELS_URL, manifest, chosen.entry?.folder ?? '').catch((err: unknown) => {
        realSet = null; // the next change tries again
        throw err;
      });
      return realSet.then((set) => realMotions(set, s, manifest));
    },
    verdict: async (m) => {
      hook.verdict = null;
      if (!verdictOn) return null;
      try {
        recognizer ??= Recognizer.load(MODELS_URL, chosen.entry?.folder ?? '', manifest.actions.map((a) => a.name)).catch((err: unknown) => {
          recognizer = null; // the next motion tries again
          throw err;
        });
        const r = await recognizer;
        const v = await r.judge(m);
        hook.verdict = v;
        return v.map((segments) => verdictText(segments, r.meta));
      } catch (err) {
        return m.samples.map(() => `recogniser unavailable: ${err instanceof Error ? err.message : String(err)}`);
      }
    },
  });
  const copyLink = h('button', { type: 'button', class: 'button', 'data-control': 'copy-link', title: 'Copy a link that reopens exactly these motions' });
  copyLink.innerHTML = ICONS.link;
  copyLink.append('Copy link');
  copyLink.addEventListener('click', async () => {
    const url = linkOf();
    const done = await copyText(url);
    copyLink.lastChild!.textContent = done ? 'Copied' : 'Copy failed';
    setTimeout(() => (copyLink.lastChild!.textContent = 'Copy link'), 1600);
  });
  // the teaching view (view=teach): its own column, opened from the panel's View section
  const teach = new TeachPanel({ app, store, manifest, generator, baseUrl: base, current: () => generations.current, busy: () => !generations.settled() });
  app.append(teach.el);
  panel.el.querySelector('[data-control="view"]')?.after(teach.entry);
  hook.teach = teach.probe;
  panel.downloads.append(copyLink);
  mountDownloads(panel.downloads, {
    current: () => generations.current,
    manifest,
    body: () => viewer.firstBody(),
    shareUrl: linkOf,
  });

  // A link edited in the open tab, or back / forward: applied as a fresh load would, with its notices.
  const link = new LinkWatcher(window, () => {
    const next = parseLocation(settingsOf(), ctx);
    notices.show([...next.notices, ...bodyNotice]);
    store.set(next.state);
  });
  const writeUrl = throttle(() => {
    history.replaceState(null, '', `${location.pathname}${location.search}#${serializeState(store.get(), ctx)}`);
    link.wrote();
  }, 400);

  const apply = (s: Readonly<StudioState>, changed: ReadonlySet<StateKey> | null) => {
    const has = (k: StateKey) => changed === null || changed.has(k);
    if (has('shape')) viewer.setShape(s.shape);
    if (has('overlays')) viewer.setOverlays(s.overlays.includes('mesh'), s.overlays.includes('skel'), s.overlays.includes('trails'));
    if (has('camera')) viewer.setCameraMode(s.camera);
    if (has('speed')) viewer.clock.speed = s.speed;
    if (has('loop')) viewer.clock.loop = s.loop;
  };
  store.subscribe((s, changed) => {
    apply(s, changed);
    if (MOTION_KEYS.some((k) => changed.has(k))) generations.schedule();
    writeUrl();
  });
  apply(store.get(), null);

  bindKeyboard(window, {
    togglePlay: () => viewer.clock.toggle(),
    step: (d) => viewer.clock.step(d),
    newSeed: dice,
  });

  hook.settled = () => generations.settled();
  hook.state = () => structuredClone(store.get()) as StudioState;
  hook.set = (patch) => store.set(patch);
  hook.lastMotion = () => {
    const m = generations.current;
    return m ? { dims: [...m.dims], data: Array.from(m.data) } : null;
  };
  hook.actions = () => manifest.actions.map((a) => a.name);
  hook.clock = () => ({ frame: viewer.clock.frame, playing: viewer.clock.playing, frames: viewer.clock.frames });
  hook.probe = (groundFrames = 0) => viewer.probe(groundFrames);
  hook.runtime = generator.runtime;
  hook.decode = (inputs) => generator.decode(inputs);

  // --- render loop --------------------------------------------------------------------------
  let last = performance.now();
  let lastDrawn = NaN;
  let loadingHidden = false;
  const frame = (now: number) => {
    if (generations.holdFrame(now)) {
      lastDrawn = NaN; // the next interval includes the hold: not a frame time
      requestAnimationFrame(frame);
      return;
    }
    if (Number.isFinite(lastDrawn)) {
      generations.frameInterval(now - lastDrawn);
      viewer.frameInterval(now - lastDrawn);
    }
    lastDrawn = now;
    const started = performance.now();
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    viewer.clock.advance(dt);
    viewer.update();
    viewer.render();
    playbar.update();
    teach.frame(viewer.clock.frame);
    hook.framesRendered += 1;
    if (generations.frameDrawn(started)) {
      if (hook.firstFrameMs === null) {
        hook.firstFrameMs = performance.now();
        hook.ready = true;
        const t = Object.entries(hook.timings).map(([k, v]) => `${k} ${v.toFixed(0)}`).join(', ');
        console.info(`[studio] first animated frame ${hook.firstFrameMs.toFixed(0)} ms after navigation (${t} ms)`);
      }
      if (!loadingHidden) {
        loadingHidden = true;
        loading.hide();
      }
    }
    requestAnimationFrame(frame);
  };
  hook.timings.view = performance.now();
  requestAnimationFrame(frame);
  await generations.regenerate();
}

start().catch((err: unknown) => failWith(err, 'unexpected'));
