/**
 * Shareable URL state: every control of the studio to and from a query string.
 *
 * The string is `URLSearchParams` syntax (`a=walk&seed=42&len=60...`) and may be read from
 * `location.search` or `location.hash` (a leading `?` or `#` is ignored); `shareUrl` writes it
 * into the hash so the link works from any static host and any sub-path.
 *
 * Actions and styles travel by NAME (stable across models), validated against the manifest's
 * lists. Anything unknown, malformed or out of range falls back to its default and yields a
 * `UrlNotice` that says which parameter was ignored and why. `parseState` never throws.
 *
 * Keys (all optional):
 *   a      action name                       st     style name or "any"
 *   len    length in frames (integer)        n      number of samples (integer)
 *   seed   uint32 seed                       fa/fb  FiLM source A/B: "auto", bank entry index, or action name
 *   ft     FiLM blend weight t in [0, 1]     zs     second seed for the z blend (uint32)
 *   zt     z blend weight in [0, 1]          cam    camera mode          view  view mode
 *   speed  playback speed                    loop   0/1                  show  overlays, e.g. "mesh.skel"
 *   lock   0/1: the foot lock after decoding (on by default)
 *   shape.<name>  body shape value           m      model id (first 12 hex of the checkpoint sha256)
 *   seq, tr, ease  an action sequence (see sequenceLink.ts)     pad  the latent pad's u,v (padLink.ts)
 */
import { MAX_SEQ_CHARS, parseSequence, readableSeparators, writeSequence, type SequenceState } from './sequenceLink';
import { PAD_CENTRE, parsePad, writePad, type PadPoint } from './padLink';
import { INT_RE, fail, ok, oneOf, readInt, readNum, type Read } from './linkValues';
import { echo, type UrlNotice } from './urlNotice';

export const CAMERA_MODES = ['orbit', 'follow'] as const;
export type CameraMode = (typeof CAMERA_MODES)[number];

/** samples: 1-6 samples of the chosen action side by side; review_actions: one sample of every
 * action in a grid; review_samples: N samples of the chosen action in a grid; teach: the samples
 * beside the "see inside" panel (web/teach). */
export const VIEW_MODES = ['samples', 'review_actions', 'review_samples', 'teach'] as const;
export type ViewMode = (typeof VIEW_MODES)[number];

/** Where the view's samples come from: the decoder, or real test-split clips (web/studio/realClips). */
export const SOURCES = ['generated', 'real'] as const;
export type MotionSource = (typeof SOURCES)[number];

export const OVERLAYS = ['mesh', 'skel', 'trails'] as const;
export type Overlay = (typeof OVERLAYS)[number];

/** Where a FiLM (gamma, beta) pair comes from. `auto`: a seeded random bank entry of the chosen
 * action (and style); `entry`: one specific bank row; `action`: a seeded random entry of another action. */
export type FilmSource =
  | { readonly kind: 'auto' }
  | { readonly kind: 'entry'; readonly index: number }
  | { readonly kind: 'action'; readonly action: string };

export interface StudioState {
  action: string;
  /** a style name from the manifest, or 'any' */
  style: string;
  lengthFrames: number;
  samples: number;
  seed: number;
  filmA: FilmSource;
  filmB: FilmSource;
  /** t in [0, 1]: (gamma, beta) = (1 - t) A + t B */
  filmBlend: number;
  /** the second seed of the z blend */
  zSeedB: number;
  /** in [0, 1]: z = slerp/lerp between z(seed) and z(zSeedB), as the engine defines it */
  zBlend: number;
  /** body shape value per shape name (names from the body asset) */
  shape: Record<string, number>;
  camera: CameraMode;
  speed: number;
  loop: boolean;
  /** the manifest's foot lock step after decoding (web/motion/footLock); off: the decoder's own root */
  footLock: boolean;
  view: ViewMode;
  overlays: Overlay[];
  /** an action sequence, shown instead of the view's samples; null = none */
  sequence: SequenceState | null;
  /** the latent pad's point (the teach view moves z with it) */
  pad: PadPoint;
  /** generated samples, or real clips of the same action (and style) */
  source: MotionSource;
}

export interface ShapeSpec {
  readonly name: string;
  readonly min: number;
  readonly max: number;
  readonly default: number;
}

/** What the parser validates against; built from the manifest and the body asset. */
export interface UrlStateContext {
  /** manifest action names, in manifest order; the first is the default action */
  readonly actions: readonly string[];
  /** manifest style names (may be empty); 'any' is always accepted */
  readonly styles: readonly string[];
  /** number of FiLM bank rows */
  readonly bankCount: number;
  readonly shapes?: readonly ShapeSpec[];
  /** inclusive, frames; default [40, 120] */
  readonly lengthRange?: readonly [number, number];
  /** inclusive; default [1, 6] */
  readonly samplesRange?: readonly [number, number];
  /** inclusive; default [0.25, 2] */
  readonly speedRange?: readonly [number, number];
  /** short id of the loaded model (see `modelId`); a link made with another model gets a notice */
  readonly modelId?: string;
  /** overrides of the built-in defaults (validated like URL input) */
  readonly defaults?: Partial<StudioState>;
}

export interface ParseResult {
  readonly state: StudioState;
  readonly notices: UrlNotice[];
}

const MAX_INPUT_CHARS = 8192;
const MAX_VALUE_CHARS = 200;
const MAX_NOTICES = 20;
const UINT32_MAX = 4294967295;
const KNOWN_KEYS = new Set(['a', 'st', 'len', 'n', 'seed', 'fa', 'fb', 'ft', 'zs', 'zt', 'cam', 'speed', 'loop', 'lock', 'view', 'show', 'm', 'seq', 'tr', 'ease', 'pad', 'src']);
const SHAPE_PREFIX = 'shape.';

/** First 12 hex digits of a sha256: short enough for a URL, long enough to tell models apart. */
export function modelId(sha256: string): string {
  return sha256.slice(0, 12).toLowerCase();
}

/** The built-in defaults for a context (the manifest's first action, seed 42, 60 frames, one sample). */
export function defaultState(ctx: UrlStateContext): StudioState {
  const [lenMin, lenMax] = ctx.lengthRange ?? [40, 120];
  const base: StudioState = {
    action: ctx.actions[0] ?? '',
    style: 'any',
    lengthFrames: clampInt(60, lenMin, lenMax),
    samples: 1,
    seed: 42,
    filmA: { kind: 'auto' },
    filmB: { kind: 'auto' },
    filmBlend: 0,
    zSeedB: 43,
    zBlend: 0,
    shape: Object.fromEntries((ctx.shapes ?? []).map((s) => [s.name, s.default])),
    camera: 'orbit',
    speed: 1,
    loop: true,
    footLock: true,
    view: 'samples',
    overlays: ['mesh'],
    sequence: null,
    pad: PAD_CENTRE,
    source: 'generated',
  };
  if (!ctx.defaults) return base;
  // Overrides go through the same validation as URL input, so a bad override cannot poison the page.
  const { state } = parseWith(serializeState({ ...base, ...ctx.defaults, shape: { ...base.shape, ...ctx.defaults.shape } }, ctx), ctx, base);
  return state;
}

/** Parse a query string (`?a=walk&seed=1`, `#a=walk`, or bare). Never throws. */
export function parseState(input: string, ctx: UrlStateContext): ParseResult {
  let fallback: StudioState;
  try {
    fallback = defaultState(ctx);
  } catch {
    fallback = defaultState({ actions: ctx.actions ?? [], styles: [], bankCount: 0 });
  }
  try {
    return parseWith(String(input ?? ''), ctx, fallback);
  } catch (err) {
    return { state: fallback, notices: [{ key: '', value: '', reason: `the link could not be read (${String(err).slice(0, 80)}); using defaults` }] };
  }
}

/** Query and hash together, the hash winning (links we write use the hash). */
export function parseLocation(loc: { readonly search: string; readonly hash: string }, ctx: UrlStateContext): ParseResult {
  try {
    const hash = stripLead(String(loc.hash ?? ''));
    const search = stripLead(String(loc.search ?? ''));
    if (hash === '' || search === '') return parseState(hash || search, ctx);
    // Both: the hash is the link's state (shareUrl writes it there); the query is not mixed in.
    const r = parseState(hash, ctx);
    const ignored = [...new URLSearchParams(search)].slice(0, MAX_NOTICES).map(([k, v]): UrlNotice =>
      ({ key: echo(`?${k}`), value: echo(v), reason: 'the settings after "#" were used; the "?" part of the link was ignored' }));
    return { state: r.state, notices: [...ignored, ...r.notices].slice(0, MAX_NOTICES + 1) };
  } catch {
    return parseState('', ctx);
  }
}

/** Write a state as a query string without the leading `?`/`#`. Keys at their defaults are kept
 * for the controls that define the motion (so the link survives a change of defaults) and dropped
 * for the purely visual ones. */
export function serializeState(state: StudioState, ctx: UrlStateContext): string {
  const p = new URLSearchParams();
  p.set('a', state.action);
  p.set('st', state.style);
  p.set('len', String(state.lengthFrames));
  p.set('n', String(state.samples));
  p.set('seed', String(state.seed));
  p.set('fa', filmToString(state.filmA));
  p.set('fb', filmToString(state.filmB));
  p.set('ft', numToString(state.filmBlend));
  p.set('zs', String(state.zSeedB));
  p.set('zt', numToString(state.zBlend));
  for (const spec of ctx.shapes ?? []) {
    const v = state.shape[spec.name];
    if (v !== undefined && v !== spec.default) p.set(SHAPE_PREFIX + spec.name, numToString(v));
  }
  if (state.camera !== 'orbit') p.set('cam', state.camera);
  if (state.speed !== 1) p.set('speed', numToString(state.speed));
  if (!state.loop) p.set('loop', '0');
  if (!state.footLock) p.set('lock', '0');
  if (state.view !== 'samples') p.set('view', state.view);
  if (state.overlays.length !== 1 || state.overlays[0] !== 'mesh') p.set('show', state.overlays.join('.') || 'none');
  writeSequence(p, state.sequence);
  writePad(p, state.pad);
  if (state.source !== 'generated') p.set('src', state.source);
  if (ctx.modelId) p.set('m', ctx.modelId);
  return readableSeparators(p.toString());
}

/** A link to this page with the state in the hash (any existing query and hash are replaced). */
export function shareUrl(pageHref: string, state: StudioState, ctx: UrlStateContext): string {
  const url = new URL(pageHref);
  url.search = '';
  url.hash = serializeState(state, ctx);
  return url.href;
}

// ---------------------------------------------------------------------------------------------

function parseWith(raw: string, ctx: UrlStateContext, defaults: StudioState): ParseResult {
  // Notices are reported in the order their parameters appear in the link.
  const pending: { order: number; notice: UrlNotice }[] = [];
  const note = (key: string, value: string, reason: string, order = -1): void => {
    if (pending.length <= MAX_INPUT_CHARS) pending.push({ order, notice: { key: echo(key), value: echo(value), reason } });
  };

  let text = stripLead(raw);
  if (text.length > MAX_INPUT_CHARS) {
    note('', '', `the link is longer than ${MAX_INPUT_CHARS} characters; the rest was ignored`);
    text = text.slice(0, MAX_INPUT_CHARS);
  }

  // A Map, never a plain object: keys like __proto__ stay ordinary strings.
  const values = new Map<string, string>();
  const orderOf = new Map<string, number>();
  let order = 0;
  for (const [key, value] of new URLSearchParams(text)) {
    order++;
    if (key === '' && value === '') continue;
    if (!KNOWN_KEYS.has(key) && !isShapeKey(key, ctx)) {
      note(key, value, key.startsWith(SHAPE_PREFIX) ? 'not a shape of this body' : 'unknown parameter', order);
      continue;
    }
    if (values.has(key)) {
      note(key, value, 'repeated; the first value was used', order);
      continue;
    }
    if (value.length > (key === 'seq' ? MAX_SEQ_CHARS : MAX_VALUE_CHARS)) {
      note(key, value, 'value too long', order);
      continue;
    }
    values.set(key, value);
    orderOf.set(key, order);
  }

  const s: StudioState = { ...defaults, shape: { ...defaults.shape }, overlays: [...defaults.overlays], sequence: structuredClone(defaults.sequence) };
  const take = <T>(key: string, read: (v: string) => Read<T>, apply: (v: T) => void): void => {
    const v = values.get(key);
    if (v === undefined) return;
    const r = read(v);
    if ('error' in r) note(key, v, r.error, orderOf.get(key));
    else apply(r.ok);
  };
  const [lenMin, lenMax] = ctx.lengthRange ?? [40, 120];
  const [nMin, nMax] = ctx.samplesRange ?? [1, 6];
  const [spMin, spMax] = ctx.speedRange ?? [0.25, 2];

  take('a', (v) => oneOf(v, ctx.actions, 'not an action of this model'), (v) => (s.action = v));
  take('st', (v) => (v === 'any' ? ok('any') : oneOf(v, ctx.styles, 'not a style of this model')), (v) => (s.style = v));
  take('len', (v) => readInt(v, lenMin, lenMax), (v) => (s.lengthFrames = v));
  take('n', (v) => readInt(v, nMin, nMax), (v) => (s.samples = v));
  take('seed', (v) => readInt(v, 0, UINT32_MAX), (v) => (s.seed = v));
  take('fa', (v) => readFilm(v, ctx), (v) => (s.filmA = v));
  take('fb', (v) => readFilm(v, ctx), (v) => (s.filmB = v));
  take('ft', (v) => readNum(v, 0, 1), (v) => (s.filmBlend = v));
  take('zs', (v) => readInt(v, 0, UINT32_MAX), (v) => (s.zSeedB = v));
  take('zt', (v) => readNum(v, 0, 1), (v) => (s.zBlend = v));
  for (const spec of ctx.shapes ?? []) {
    take(SHAPE_PREFIX + spec.name, (v) => readNum(v, spec.min, spec.max), (v) => (s.shape[spec.name] = v));
  }
  take('cam', (v) => oneOf(v, CAMERA_MODES, 'not a camera mode'), (v) => (s.camera = v));
  take('speed', (v) => readNum(v, spMin, spMax), (v) => (s.speed = v));
  const zeroOne = (v: string): Read<boolean> => (v === '1' ? ok(true) : v === '0' ? ok(false) : fail('expected 0 or 1'));
  take('loop', zeroOne, (v) => (s.loop = v));
  take('lock', zeroOne, (v) => (s.footLock = v));
  take('view', (v) => oneOf(v, VIEW_MODES, 'not a view mode'), (v) => (s.view = v));
  take('show', readOverlays, (v) => (s.overlays = v));
  take('src', (v) => oneOf(v, SOURCES, 'not a source (generated or real)'), (v) => (s.source = v));
  s.sequence = parseSequence(values.get('seq'), values.get('tr'), values.get('ease'), ctx, (k, v, reason) => note(k, v, reason, orderOf.get(k)));
  s.pad = parsePad(values.get('pad'), (k, v, reason) => note(k, v, reason, orderOf.get(k)));
  const m = values.get('m');
  if (m !== undefined && ctx.modelId && m.toLowerCase() !== ctx.modelId) {
    note('m', m, 'the link was made with another model, so the motions may differ', orderOf.get('m'));
  }
  pending.sort((x, y) => x.order - y.order);
  const notices = pending.slice(0, MAX_NOTICES).map((p) => p.notice);
  const dropped = pending.length - notices.length;
  if (dropped > 0) notices.push({ key: '', value: '', reason: `and ${dropped} more parameters were ignored` });
  return { state: s, notices };
}


function readFilm(v: string, ctx: UrlStateContext): Read<FilmSource> {
  if (v === 'auto') return ok({ kind: 'auto' });
  if (INT_RE.test(v)) {
    if (ctx.bankCount <= 0) return fail('the bank is empty');
    const r = readInt(v, 0, ctx.bankCount - 1);
    return 'error' in r ? fail(`bank entry out of range 0-${ctx.bankCount - 1}`) : ok({ kind: 'entry', index: r.ok });
  }
  const a = oneOf(v, ctx.actions, 'not "auto", a bank entry or an action of this model');
  return 'error' in a ? a : ok({ kind: 'action', action: a.ok });
}

function readOverlays(v: string): Read<Overlay[]> {
  if (v === 'none') return ok([]);
  const out: Overlay[] = [];
  for (const part of v.split('.')) {
    const o = oneOf(part, OVERLAYS, '');
    if ('error' in o) return fail(`"${echo(part)}" is not one of ${OVERLAYS.join(', ')}`);
    if (!out.includes(o.ok)) out.push(o.ok);
  }
  return ok(out);
}

function filmToString(f: FilmSource): string {
  switch (f.kind) {
    case 'auto':
      return 'auto';
    case 'entry':
      return String(f.index);
    case 'action':
      return f.action;
  }
}

function numToString(x: number): string {
  // String() gives the shortest text that reads back to the same double: exact round trips.
  return String(x);
}

function isShapeKey(key: string, ctx: UrlStateContext): boolean {
  return key.startsWith(SHAPE_PREFIX) && (ctx.shapes ?? []).some((s) => SHAPE_PREFIX + s.name === key);
}

function stripLead(s: string): string {
  return s.startsWith('?') || s.startsWith('#') ? s.slice(1) : s;
}

function clampInt(x: number, lo: number, hi: number): number {
  return Math.min(hi, Math.max(lo, Math.round(x)));
}
