import { describe, expect, it } from 'vitest';
import { mulberry32 } from '../io/syntheticMotion';
import { randomSequence, sequenceViolations } from './sequenceHelpers';
import {
  CAMERA_MODES,
  OVERLAYS,
  VIEW_MODES,
  defaultState,
  parseLocation,
  parseState,
  serializeState,
  shareUrl,
  type FilmSource,
  type StudioState,
  type UrlStateContext,
} from '../../../web/ui/urlState';
import { formatNotice } from '../../../web/ui/urlNotice';

const ctx: UrlStateContext = {
  actions: ['walk', 'run', 'dance', 'wave-both', 'kick'],
  styles: ['active', 'elderly', 'normal'],
  bankCount: 37,
  shapes: [
    { name: 'height', min: -1, max: 1, default: 0 },
    { name: 'weight', min: -1, max: 1, default: 0 },
  ],
  modelId: '0123456789ab',
};

/** Every invariant a parsed state must satisfy, whatever the input: the list of violations (plain
 * checks, not expect(), so that thousands of fuzz cases stay fast on a busy machine). */
function violations(s: StudioState): string[] {
  const bad: string[] = [];
  const uint = (x: number): boolean => Number.isInteger(x) && x >= 0 && x <= 4294967295;
  const unit = (x: number): boolean => Number.isFinite(x) && x >= 0 && x <= 1;
  if (!ctx.actions.includes(s.action)) bad.push(`action ${s.action}`);
  if (!['any', ...ctx.styles].includes(s.style)) bad.push(`style ${s.style}`);
  if (!(Number.isInteger(s.lengthFrames) && s.lengthFrames >= 40 && s.lengthFrames <= 120)) bad.push(`length ${s.lengthFrames}`);
  if (!(Number.isInteger(s.samples) && s.samples >= 1 && s.samples <= 6)) bad.push(`samples ${s.samples}`);
  if (!uint(s.seed) || !uint(s.zSeedB)) bad.push(`seeds ${s.seed} ${s.zSeedB}`);
  for (const f of [s.filmA, s.filmB]) {
    const ok = f.kind === 'auto' || (f.kind === 'entry' && Number.isInteger(f.index) && f.index >= 0 && f.index < ctx.bankCount) || (f.kind === 'action' && ctx.actions.includes(f.action));
    if (!ok) bad.push(`film ${JSON.stringify(f)}`);
  }
  if (!unit(s.filmBlend) || !unit(s.zBlend)) bad.push(`blends ${s.filmBlend} ${s.zBlend}`);
  if (Object.getPrototypeOf(s.shape) !== Object.prototype) bad.push('shape prototype');
  if (Object.keys(s.shape).sort().join() !== 'height,weight') bad.push(`shape keys ${Object.keys(s.shape).join()}`);
  for (const v of Object.values(s.shape)) if (!(Number.isFinite(v) && v >= -1 && v <= 1)) bad.push(`shape ${v}`);
  if (!CAMERA_MODES.includes(s.camera)) bad.push(`camera ${s.camera}`);
  if (!VIEW_MODES.includes(s.view)) bad.push(`view ${s.view}`);
  if (!(Number.isFinite(s.speed) && s.speed >= 0.25 && s.speed <= 2)) bad.push(`speed ${s.speed}`);
  if (typeof s.loop !== 'boolean') bad.push(`loop ${String(s.loop)}`);
  if (typeof s.footLock !== 'boolean') bad.push(`footLock ${String(s.footLock)}`);
  for (const o of s.overlays) if (!OVERLAYS.includes(o)) bad.push(`overlay ${o}`);
  bad.push(...sequenceViolations(s.sequence, ctx));
  if (!(Math.abs(s.pad.u) <= 3 && Math.abs(s.pad.v) <= 3)) bad.push(`pad ${JSON.stringify(s.pad)}`);
  if (Object.keys(s).sort().join() !== STATE_KEYS) bad.push(`keys ${Object.keys(s).join()}`);
  return bad;
}
const STATE_KEYS = Object.keys(defaultState(ctx)).sort().join();

function expectValid(s: StudioState): void {
  expect(violations(s)).toEqual([]);
}

function randomState(rand: () => number): StudioState {
  const pick = <T>(xs: readonly T[]): T => xs[Math.floor(rand() * xs.length)] as T;
  const film = (): FilmSource => {
    const k = rand();
    if (k < 0.33) return { kind: 'auto' };
    if (k < 0.66) return { kind: 'entry', index: Math.floor(rand() * ctx.bankCount) };
    return { kind: 'action', action: pick(ctx.actions) };
  };
  const unit = (): number => (rand() < 0.2 ? pick([0, 1]) : rand());
  return {
    action: pick(ctx.actions),
    style: pick(['any', ...ctx.styles]),
    lengthFrames: 40 + Math.floor(rand() * 81),
    samples: 1 + Math.floor(rand() * 6),
    seed: Math.floor(rand() * 4294967296),
    filmA: film(),
    filmB: film(),
    filmBlend: unit(),
    zSeedB: Math.floor(rand() * 4294967296),
    zBlend: unit(),
    shape: { height: rand() < 0.3 ? 0 : rand() * 2 - 1, weight: rand() * 2 - 1 },
    camera: pick(CAMERA_MODES),
    speed: rand() < 0.3 ? 1 : 0.25 + rand() * 1.75,
    loop: rand() < 0.5,
    footLock: rand() < 0.5,
    view: pick(VIEW_MODES),
    overlays: OVERLAYS.filter(() => rand() < 0.5),
    sequence: rand() < 0.5 ? null : randomSequence(rand, ctx),
    pad: rand() < 0.5 ? { u: 0, v: 0 } : { u: Math.round(rand() * 600 - 300) / 100 || 0, v: Math.round(rand() * 600 - 300) / 100 || 0 },
    source: rand() < 0.5 ? 'generated' : 'real',
  };
}

describe('urlState', () => {
  it('gives the defaults for an empty link, with no notices', () => {
    for (const input of ['', '?', '#', '&&&']) {
      const r = parseState(input, ctx);
      expect(r.notices).toEqual([]);
      expect(r.state).toEqual(defaultState(ctx));
    }
    expect(defaultState(ctx).action).toBe('walk');
  });

  it('reads every control', () => {
    const r = parseState(
      '#a=run&st=elderly&len=80&n=4&seed=7&fa=12&fb=dance&ft=0.25&zs=99&zt=0.5&shape.height=0.3&cam=follow&speed=0.5&loop=0&lock=0&view=review_actions&show=mesh.skel&m=0123456789ab',
      ctx,
    );
    expect(r.notices).toEqual([]);
    expect(r.state).toEqual({
      ...defaultState(ctx),
      action: 'run',
      style: 'elderly',
      lengthFrames: 80,
      samples: 4,
      seed: 7,
      filmA: { kind: 'entry', index: 12 },
      filmB: { kind: 'action', action: 'dance' },
      filmBlend: 0.25,
      zSeedB: 99,
      zBlend: 0.5,
      shape: { height: 0.3, weight: 0 },
      camera: 'follow',
      speed: 0.5,
      loop: false,
      footLock: false,
      view: 'review_actions',
      overlays: ['mesh', 'skel'],
    });
    expect(parseState('#lock=1', ctx).state.footLock).toBe(true);
    expect(defaultState(ctx).footLock).toBe(true);
  });

  it('falls back per parameter and says why', () => {
    const r = parseState('a=fly&len=500&seed=-3&ft=NaN&speed=1e9&fa=37&cam=drone&zz=1&seed=5&shape.arms=1&lock=yes', ctx);
    const d = defaultState(ctx);
    expect(r.state).toEqual(d);
    const byKey = new Map(r.notices.map((n) => [n.key, n.reason]));
    expect(byKey.get('a')).toMatch(/not an action/);
    expect(byKey.get('lock')).toMatch(/expected 0 or 1/);
    expect(byKey.get('len')).toMatch(/out of range 40-120/);
    expect(byKey.get('ft')).toMatch(/not a number/);
    expect(byKey.get('speed')).toMatch(/out of range/);
    expect(byKey.get('fa')).toMatch(/bank entry out of range 0-36/);
    expect(byKey.get('cam')).toMatch(/camera/);
    expect(byKey.get('zz')).toMatch(/unknown/);
    expect(byKey.get('shape.arms')).toMatch(/not a shape/);
    // seed appears twice: the first (-3) is rejected, the repeat is reported as a repeat
    expect(r.notices.filter((n) => n.key === 'seed').map((n) => n.reason)).toEqual(['not a whole number', 'repeated; the first value was used']);
    expect(formatNotice(r.notices[0]!)).toMatch(/^Ignored "a=fly": not an action/);
  });

  it('warns when the link was made with another model', () => {
    const r = parseState('a=run&m=ffffffffffff', ctx);
    expect(r.state.action).toBe('run');
    expect(r.notices.map((n) => n.key)).toEqual(['m']);
  });

  it('reads the query or the hash; with both, the hash alone and a notice for each query parameter', () => {
    expect(parseLocation({ search: '?a=run&len=50', hash: '' }, ctx).state.lengthFrames).toBe(50);
    const r = parseLocation({ search: '?a=run&len=50', hash: '#a=kick' }, ctx);
    expect(r.state.action).toBe('kick');
    expect(r.state.lengthFrames).toBe(defaultState(ctx).lengthFrames);
    expect(r.notices.map(formatNotice)).toEqual([
      'Ignored "?a=run": the settings after "#" were used; the "?" part of the link was ignored.',
      'Ignored "?len=50": the settings after "#" were used; the "?" part of the link was ignored.',
    ]);
  });

  it('writes a share link into the hash of the page address, keeping the sub-path', () => {
    const s = { ...defaultState(ctx), action: 'dance', seed: 1234 };
    const href = shareUrl('https://example.org/some/sub/path/index.html?old=1#x', s, ctx);
    expect(href.startsWith('https://example.org/some/sub/path/index.html#a=dance&')).toBe(true);
    const u = new URL(href);
    expect(parseLocation({ search: u.search, hash: u.hash }, ctx)).toEqual({ state: s, notices: [] });
  });

  it('round-trips random valid states exactly (property test, 2000 cases)', () => {
    const rand = mulberry32(20261213);
    for (let i = 0; i < 2000; i++) {
      const s = randomState(rand);
      const r = parseState(serializeState(s, ctx), ctx);
      expect(r.notices).toEqual([]);
      expect(r.state).toEqual(s);
    }
  });

  const hostile = [
    '__proto__=1&constructor=2&prototype=3&a=__proto__&shape.__proto__=1&shape.constructor=0',
    'a=walk&a=run&a=kick',
    `seed=${'9'.repeat(400)}`,
    'seed=4294967296&zs=1e3&len=6e1&n=0x3&ft=Infinity&zt=-0&speed=.5',
    'ft=1.0000000000000002&zt=0.99999999999999999999&len=40.0',
    'a=%E0%A4%A&st=%FF&fa=%00&seed=%20%2042',
    'a=wälk&a=🏃&st=aktív&cam=orbit\u0000',
    'show=mesh.mesh.skel.trails&show=x',
    'show=&view=&loop=true&cam=',
    `${'x'.repeat(20000)}=1`,
    `a=${'walk'.repeat(5000)}`,
    Array.from({ length: 500 }, (_, i) => `k${i}=${i}`).join('&'),
    '?#?#a=walk',
    '=&=&==&&a==walk',
    'fa=-1&fb=1.5&fa=auto&fb=Walk',
    'shape.height=-1&shape.weight=1&shape.height=2',
    'len=40&len=120&n=6&seed=0&zs=4294967295',
    'toString=1&valueOf=2&hasOwnProperty=3',
  ];

  it('survives hostile inputs and still gives a valid state', () => {
    for (const input of hostile) {
      const r = parseState(input, ctx);
      expectValid(r.state);
      expect(r.notices.length).toBeLessThanOrEqual(21);
      for (const n of r.notices) {
        expect(Array.from(n.key).length).toBeLessThanOrEqual(41);
        expect(Array.from(n.value).length).toBeLessThanOrEqual(41);
      }
    }
    expect(parseState('a=__proto__', ctx).notices[0]?.reason).toMatch(/not an action/);
    expect(parseState('zt=-0', ctx).state.zBlend).toBe(0);
    expect(Object.is(parseState('zt=-0', ctx).state.zBlend, -0)).toBe(false);
    expect(parseState(`${'x'.repeat(20000)}=1`, ctx).notices[0]?.reason).toMatch(/longer than/);
    expect(parseState(Array.from({ length: 500 }, (_, i) => `k${i}=${i}`).join('&'), ctx).notices.at(-1)?.reason).toMatch(/and 480 more/);
  });

  it('never throws on seeded random strings and keeps every state valid (fuzz, 3000 cases)', () => {
    const rand = mulberry32(7);
    const alphabet = ['seq', 'tr', 'ease', ':', ',', '60', '200', 'walk:60', 'run:40:elderly', 'kick:20:any:36', 'linear', 'a', 'st', 'len', 'n', 'seed', 'fa', 'fb', 'ft', 'zs', 'zt', 'cam', 'speed', 'loop', 'view', 'show', 'm', 'shape.height', '=', '&', '#', '?', '%', '%2', '%E2%82', '+', '.', '-', 'e', '1', '0', '9', 'walk', 'run', 'auto', 'any', 'NaN', 'Infinity', '__proto__', '\u0000', '\uD800', '🏃', 'ä', ' ', '\n', '1e308', '-1e-308', '0x1f', '36', '37'];
    const failures: string[] = [];
    for (let i = 0; i < 3000; i++) {
      const len = Math.floor(rand() * 40);
      let text = '';
      for (let j = 0; j < len; j++) {
        text += rand() < 0.15 ? String.fromCharCode(Math.floor(rand() * 0x10000)) : alphabet[Math.floor(rand() * alphabet.length)];
      }
      const r = parseState(text, ctx);
      const bad = violations(r.state);
      // whatever was accepted writes back and reads again to the same state, silently
      const again = parseState(serializeState(r.state, ctx), ctx);
      if (again.notices.length > 0) bad.push(`re-parse notices ${JSON.stringify(again.notices)}`);
      if (JSON.stringify(again.state) !== JSON.stringify(r.state)) bad.push('re-parse changed the state');
      if (bad.length > 0 && failures.length < 5) failures.push(`${JSON.stringify(text)}: ${bad.join('; ')}`);
    }
    expect(failures).toEqual([]);
  });

  it('never throws even for non-string input or a degenerate context', () => {
    expect(() => parseState(undefined as unknown as string, ctx)).not.toThrow();
    expect(() => parseState(null as unknown as string, ctx)).not.toThrow();
    const empty: UrlStateContext = { actions: [], styles: [], bankCount: 0 };
    const r = parseState('a=walk&fa=0&len=60', empty);
    expect(r.state.filmA).toEqual({ kind: 'auto' });
    expect(r.notices.map((n) => n.key)).toEqual(['a', 'fa']);
  });

  it('validates context defaults like URL input', () => {
    const d = defaultState({ ...ctx, defaults: { action: 'kick', lengthFrames: 999, speed: 2 } });
    expect(d.action).toBe('kick');
    expect(d.lengthFrames).toBe(60);
    expect(d.speed).toBe(2);
  });
});
