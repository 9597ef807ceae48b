/**
 * UM-CVAE Motion Studio: wires the engine (web/generator), the viewer (web/viewer), the controls
 * (web/ui) and the exports (web/io) together. Start-up: check WebGL and WebAssembly, read the
 * manifest, download and verify the model and the body with one progress bar, then generate.
 */
import './styles.css';
import './ui/about.css';
import { MotionGenerator, type GeneratedMotions } from './generator/client';
import { downloadFile } from './generator/download';
import { GenerationError } from './generator/errors';
import { displayName, validateManifest, type Manifest } from './generator/manifest';
import { randomSeed } from './generator/prng';
import { h, ICONS } from './ui/dom';
import { ErrorPanel, type StudioErrorKind } from './ui/errorPanel';
import { bindKeyboard } from './ui/keyboard';
import { LoadingOverlay } from './ui/loading';
import { ControlPanel } from './ui/panel';
import { Playbar } from './ui/playbar';
import { MOTION_KEYS, requestsFor } from './ui/requests';
import { StateStore, type StateKey } from './ui/store';
import { throttle } from './ui/throttle';
import { formatNotice, modelId, parseLocation, serializeState, shareUrl, type ShapeSpec, type StudioState, type UrlStateContext } from './ui/urlState';
import { mountDownloads } from './ui/downloadsMenu';
import { AboutDialog } from './ui/aboutDialog';
import { BodyTemplate, BodyTemplateError } from './viewer/bodyTemplate';
import { clipFromMotion } from './viewer/motionClip';
import { webglAvailable } from './viewer/stage';
import { chooseBody } from './io/userBody';
import { Viewer, type ViewerSample } from './viewer/viewer';

const MANIFEST_URL = new URL('models/manifest.json', document.baseURI).href;
const UI_LENGTH: readonly [number, number] = [40, 120];
const MAX_SAMPLES = 6;
const REGENERATE_INTERVAL_MS = 90;

/** The test hook (and a handy console handle): window.__studio. */
interface StudioHook {
  ready: boolean;
  error: { kind: string; message: string } | null;
  framesRendered: number;
  /** ms from navigation start to the first frame that showed an animated motion */
  firstFrameMs: number | null;
  /** motions shown so far (increments each time a generation reaches the screen) */
  generation: number;
  /** ms from the control change that asked for the last shown motion to its first frame on screen */
  lastLatencyMs: number | null;
  lastDecodeMs: number | null;
  /** start-up phases, ms after navigation: manifest read, model ready (worker), body parsed */
  timings: Record<string, number>;
  /** true when the page shows the user's own SMPL body (public/models/user/body.glb) */
  userBody: boolean;
  /** true when no regeneration is scheduled or running and the latest motion is on screen */
  settled: () => boolean;
  state: () => StudioState;
  set: (patch: Partial<StudioState>) => void;
  lastMotion: () => { dims: number[]; data: number[] } | null;
  actions: () => string[];
  clock: () => { frame: number; playing: boolean; frames: number };
  /** camera, target, followed point; with groundFrames > 0 each body's lowest surface y per frame */
  probe: (groundFrames?: number) => ReturnType<Viewer['probe']> | null;
}

const hook: StudioHook = {
  ready: false,
  error: null,
  framesRendered: 0,
  firstFrameMs: null,
  generation: 0,
  lastLatencyMs: null,
  lastDecodeMs: null,
  timings: {},
  userBody: false,
  settled: () => false,
  state: () => {
    throw new Error('not ready');
  },
  set: () => undefined,
  lastMotion: () => null,
  actions: () => [],
  clock: () => ({ frame: 0, playing: false, frames: 0 }),
  probe: () => null,
};
(window as unknown as { __studio: StudioHook }).__studio = hook;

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
  else if (err instanceof StartupError) fail(err.kind, err.message);
  else if (err instanceof BodyTemplateError) fail('body-invalid', err.message);
  else fail(fallback, err instanceof Error ? err.message : String(err));
}

// Anything that slips through still reaches the visitor instead of failing silently.
window.addEventListener('unhandledrejection', (ev) => {
  ev.preventDefault();
  failWith(ev.reason, 'unexpected');
});

/** A start-up failure that is not the engine's (those are GenerationErrors). */
class StartupError extends Error {
  constructor(
    readonly kind: StudioErrorKind,
    message: string,
  ) {
    super(message);
  }
}

async function loadManifest(): Promise<Manifest> {
  let res: Response;
  try {
    res = await fetch(MANIFEST_URL, { cache: 'no-cache' });
  } catch (err) {
    throw new GenerationError('file-missing', `manifest.json could not be downloaded (${String(err)})`);
  }
  if (!res.ok) throw new StartupError('manifest-missing', `manifest.json: the server answered ${res.status} ${res.statusText}`.trim());
  let json: unknown;
  try {
    json = await res.json();
  } catch {
    throw new GenerationError('manifest-invalid', 'manifest.json is not valid JSON');
  }
  return validateManifest(json);
}

function shapeSpecs(template: BodyTemplate): ShapeSpec[] {
  // The asset documents shapes in units where +-1 spans its parameter range (body.glb extras).
  return template.shapes.map((s) => ({ name: s.name, min: -1, max: 1, default: 0 }));
}

/** Label of each sample: its action(s) and style, and the bank entries (with weights) it used. */
function sampleLabels(manifest: Manifest, motions: GeneratedMotions): ViewerSample['label'][] {
  const name = (list: Manifest['actions'], i: number) => displayName(list[i] ?? { id: i, name: String(i) });
  return motions.samples.map((s) => {
    const entries = s.film.map((f) => ({ ...f, entry: manifest.film_bank.entries[f.index] }));
    if (entries.length === 1) {
      const e = entries[0]?.entry;
      const style = e && manifest.styles.length > 0 ? name(manifest.styles, e.style) : '';
      return { title: name(manifest.actions, e?.action ?? s.action), style, detail: `bank entry #${s.film[0]?.index}` };
    }
    const actions = [...new Set(entries.map((e) => e.entry?.action ?? s.action))].map((a) => name(manifest.actions, a));
    return { title: actions.join(' → '), style: '', detail: entries.map((e) => `#${e.index} ${Math.round(e.weight * 100)}%`).join(' · ') };
  });
}

/** Clipboard write with the old execCommand fallback (older Safari, insecure origins). */
async function copyText(text: string): Promise<boolean> {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    const area = h('textarea', { class: 'offscreen', readonly: true });
    area.value = text;
    document.body.append(area);
    area.select();
    const ok = document.execCommand('copy');
    area.remove();
    return ok;
  }
}

function concatMotions(list: readonly GeneratedMotions[]): GeneratedMotions | null {
  const first = list[0];
  if (!first) return null;
  if (list.length === 1) return first;
  const [, T, C] = first.dims;
  const count = list.reduce((n, m) => n + m.dims[0], 0);
  const data = new Float32Array(count * T * C);
  let o = 0;
  for (const m of list) {
    data.set(m.data, o);
    o += m.data.length;
  }
  return { dims: [count, T, C], data, samples: list.flatMap((m) => m.samples), request: first.request, decodeMs: list.reduce((s, m) => s + m.decodeMs, 0) };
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
  const loading = new LoadingOverlay();
  viewport.append(loading.el);

  let manifest: Manifest;
  try {
    manifest = await loadManifest();
  } catch (err) {
    failWith(err, 'manifest-invalid');
    return;
  }
  hook.timings.manifest = performance.now();
  const base = new URL('./', MANIFEST_URL).href;
  const body = chooseBody(manifest.body.file, manifest.files, __USER_BODY__);
  hook.userBody = body.user;
  for (const f of [manifest.decoder.file, manifest.film_bank.file]) loading.expect(f, manifest.files[f]?.bytes ?? 0);
  loading.expect(body.file, body.info?.bytes ?? 0);
  const onProgress = (p: { file: string; loaded: number; total: number }) => loading.progress(p.file, p.loaded, p.total);

  let generator: MotionGenerator;
  let template: BodyTemplate;
  try {
    const bodyFile = body.file;
    [generator, template] = await Promise.all([
      MotionGenerator.load({ manifest, baseUrl: base, onProgress }).then((g) => {
        hook.timings.model = performance.now();
        hook.timings.modelDownload = g.timings.downloadMs;
        hook.timings.modelSession = g.timings.sessionMs;
        return g;
      }),
      downloadFile(new URL(bodyFile, base).href, bodyFile, body.info, onProgress)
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
  loading.setMessage('Generating the first motion…');

  // --- state -----------------------------------------------------------------------------
  const [lo, hi] = manifest.decoder.length_range;
  const lengthRange: [number, number] = [Math.max(lo, UI_LENGTH[0]), Math.min(hi, UI_LENGTH[1])];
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
  const parsed = parseLocation(location, ctx);
  const store = new StateStore(parsed.state);

  // --- view and controls ------------------------------------------------------------------
  // Tests read pixels back; they set this flag with an init script before the page loads.
  // __studioTestFast also drops MSAA: SwiftShader renders on the CPU the tests share.
  const flags = window as unknown as { __studioTest?: boolean; __studioTestFast?: boolean };
  const testing = flags.__studioTest === true;
  const viewer = new Viewer(viewport, testing ? { preserveDrawingBuffer: true, maxPixelRatio: 1, shadowMapSize: 1024, antialias: flags.__studioTestFast !== true } : {});
  viewer.setTemplate(template);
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
  const playbar = new Playbar(viewer.clock, store, manifest.fps);
  const spinner = h('span', { class: 'spinner', 'aria-hidden': 'true' });
  const generating = h('div', { class: 'pill generating', 'data-on': 'false', role: 'status' }, spinner, 'Generating');
  const noticeText = parsed.notices.map(formatNotice);
  // the user's SMPL body is under SMPL's licence, not ours: say so where the visitor looks
  if (body.user) noticeText.push(`Body: your own SMPL model (public/models/${body.file}), SMPL licence terms apply.`);
  const notices = h('div', { class: 'pill notice-pill', hidden: noticeText.length === 0 }, noticeText.join(' '));
  viewport.append(h('div', { class: 'hud' }, notices, generating), playbar.el);
  if (noticeText.length > 0) setTimeout(() => (notices.hidden = true), 9000);

  let current: GeneratedMotions | null = null;
  const copyLink = h('button', { type: 'button', class: 'button', 'data-control': 'copy-link', title: 'Copy a link that reopens exactly these motions' });
  copyLink.innerHTML = ICONS.link;
  copyLink.append('Copy link');
  copyLink.addEventListener('click', async () => {
    const url = shareUrl(location.href, store.get(), ctx);
    const done = await copyText(url);
    copyLink.lastChild!.textContent = done ? 'Copied' : 'Copy failed';
    setTimeout(() => (copyLink.lastChild!.textContent = 'Copy link'), 1600);
  });
  panel.downloads.append(copyLink);
  mountDownloads(panel.downloads, {
    current: () => current,
    manifest,
    body: () => viewer.firstBody(),
    shareUrl: () => shareUrl(location.href, store.get(), ctx),
  });

  // --- generation ---------------------------------------------------------------------------
  let seq = 0;
  let shownSeq = 0;
  let requestedAt = new Map<number, number>();
  let awaitingFirstFrame: number | null = null;
  let inFlight = 0;
  const regenerate = async () => {
    const id = ++seq;
    inFlight += 1;
    requestedAt.set(id, performance.now());
    generating.dataset.on = 'true';
    const state = store.get();
    try {
      const requests = requestsFor(state, manifest);
      const results: GeneratedMotions[] = [];
      for (const r of requests) results.push(await generator.generate(r));
      if (id < shownSeq) return; // a newer result is already on screen
      const motions = concatMotions(results);
      if (!motions) return;
      shownSeq = id;
      current = motions;
      const labels = sampleLabels(manifest, motions);
      const samples: ViewerSample[] = labels.map((label, i) => ({ clip: clipFromMotion(motions.data, motions.dims, i, manifest.pose.rot6d), label }));
      viewer.setSamples(samples, manifest.fps, state.view === 'samples' ? 'row' : 'grid');
      hook.lastDecodeMs = motions.decodeMs;
      awaitingFirstFrame = id;
      panel.setStatus(`${motions.dims[0]} × ${motions.dims[1]} frames decoded in ${motions.decodeMs.toFixed(0)} ms · wasm, 1 thread`);
    } catch (err) {
      if (err instanceof GenerationError && ['worker-crashed', 'not-loaded', 'file-corrupt', 'inference-failed'].includes(err.code)) failWith(err, 'unexpected');
      else panel.setStatus(err instanceof Error ? err.message : String(err));
    } finally {
      inFlight -= 1;
      if (id === seq) generating.dataset.on = 'false';
    }
  };
  const scheduleRegenerate = throttle(() => void regenerate(), REGENERATE_INTERVAL_MS);

  const writeUrl = throttle(() => {
    history.replaceState(null, '', `${location.pathname}${location.search}#${serializeState(store.get(), ctx)}`);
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
    if (MOTION_KEYS.some((k) => changed.has(k))) scheduleRegenerate();
    writeUrl();
  });
  apply(store.get(), null);

  bindKeyboard(window, {
    togglePlay: () => viewer.clock.toggle(),
    step: (d) => viewer.clock.step(d),
    newSeed: dice,
  });

  hook.settled = () => !scheduleRegenerate.pending() && inFlight === 0 && awaitingFirstFrame === null;
  hook.state = () => structuredClone(store.get()) as StudioState;
  hook.set = (patch) => store.set(patch);
  hook.lastMotion = () => (current ? { dims: [...current.dims], data: Array.from(current.data) } : null);
  hook.actions = () => manifest.actions.map((a) => a.name);
  hook.clock = () => ({ frame: viewer.clock.frame, playing: viewer.clock.playing, frames: viewer.clock.frames });
  hook.probe = (groundFrames = 0) => viewer.probe(groundFrames);

  // --- render loop --------------------------------------------------------------------------
  let last = performance.now();
  let loadingHidden = false;
  const frame = (now: number) => {
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    viewer.clock.advance(dt);
    viewer.update();
    viewer.render();
    playbar.update();
    hook.framesRendered += 1;
    if (awaitingFirstFrame !== null && viewer.sampleCount > 0) {
      const asked = requestedAt.get(awaitingFirstFrame);
      if (asked !== undefined) hook.lastLatencyMs = performance.now() - asked;
      requestedAt = new Map([...requestedAt].filter(([k]) => k > awaitingFirstFrame!));
      awaitingFirstFrame = null;
      hook.generation += 1;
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
  requestAnimationFrame(frame);
  await regenerate();
}

start().catch((err: unknown) => failWith(err, 'unexpected'));
