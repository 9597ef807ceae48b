import { describe, expect, it } from 'vitest';
import { mulberry32 } from '../io/syntheticMotion';
import { parseSequence, writeSequence, type SequenceState } from '../../../web/ui/sequenceLink';
import { defaultState, parseState, serializeState, shareUrl, type UrlStateContext } from '../../../web/ui/urlState';
import { formatNotice } from '../../../web/ui/urlNotice';
import { randomSequence, sequenceViolations } from './sequenceHelpers';

const ctx: UrlStateContext = {
  actions: ['walk', 'run', 'wave-right-hand', 'kick'],
  styles: ['active', 'elderly'],
  bankCount: 37,
};

describe('sequence link', () => {
  it('reads the issue example', () => {
    const r = parseState('#seq=walk:60,wave-right-hand:60,run:40&tr=12&seed=7', ctx);
    expect(r.notices).toEqual([]);
    expect(r.state.seed).toBe(7);
    expect(r.state.sequence).toEqual({
      segments: [
        { action: 'walk', frames: 60, style: 'any', entry: null },
        { action: 'wave-right-hand', frames: 60, style: 'any', entry: null },
        { action: 'run', frames: 40, style: 'any', entry: null },
      ],
      transition: 12,
      easing: 'linear',
    });
  });

  it('reads styles, entries, the easing and percent-escaped separators', () => {
    const r = parseState('seq=walk%3A60%3Aelderly%2Crun:40:any:36&tr=0&ease=smooth', ctx);
    expect(r.notices).toEqual([]);
    expect(r.state.sequence!.segments.map((s) => [s.style, s.entry])).toEqual([['elderly', null], ['any', 36]]);
    expect(r.state.sequence!.transition).toBe(0);
    expect(r.state.sequence!.easing).toBe('smooth');
  });

  it('writes readable links that read back', () => {
    const s = { ...defaultState(ctx), seed: 7, sequence: parseState('seq=walk:60,wave-right-hand:60:active,run:40:any:3&tr=12', ctx).state.sequence };
    const q = serializeState(s, ctx);
    expect(q).toContain('seq=walk:60,wave-right-hand:60:active,run:40:any:3&tr=12');
    const u = new URL(shareUrl('https://example.org/studio/', s, ctx));
    expect(parseState(u.hash, ctx)).toEqual({ state: s, notices: [] });
  });

  it('a bad segment falls back with a notice naming it', () => {
    const r = parseState('seq=walk:60,fly:60,run:500,kick:30:sleepy,walk:30:active:99,run:20:any:1:x&tr=99&ease=bouncy', ctx);
    expect(r.state.sequence!.segments).toEqual([
      { action: 'walk', frames: 60, style: 'any', entry: null },
      { action: 'run', frames: 60, style: 'any', entry: null },
      { action: 'kick', frames: 30, style: 'any', entry: null },
      { action: 'walk', frames: 30, style: 'active', entry: null },
      { action: 'run', frames: 20, style: 'any', entry: 1 },
    ]);
    expect(r.state.sequence!.transition).toBe(12);
    expect(r.state.sequence!.easing).toBe('linear');
    const lines = r.notices.map(formatNotice);
    expect(lines).toEqual([
      'Ignored "seq=fly:60": segment 2: not an action of this model; the segment was left out.',
      'Ignored "seq=run:500": segment 3: frames must be 20-200; 60 were used.',
      'Ignored "seq=kick:30:sleepy": segment 4: not a style of this model; any style was used.',
      'Ignored "seq=walk:30:active:99": segment 5: bank entry out of range 0-36; a random entry was used.',
      'Ignored "seq=run:20:any:1:x": segment 6: expected action:frames[:style[:entry]]; the extra fields were ignored.',
      'Ignored "tr=99": out of range 0-30 frames.',
      'Ignored "ease=bouncy": not one of smooth, linear.',
    ]);
  });

  it('keeps at most 12 segments and 1,200 frames', () => {
    const thirteen = parseState(`seq=${Array(13).fill('walk:20').join(',')}`, ctx);
    expect(thirteen.state.sequence!.segments.length).toBe(12);
    expect(thirteen.notices.map((n) => n.reason)).toEqual(['segment 13: at most 12 segments; it was left out']);
    const long = parseState(`seq=${Array(7).fill('walk:200').join(',')}`, ctx);
    expect(long.state.sequence!.segments.length).toBe(6);
    expect(long.notices[0]!.reason).toMatch(/segment 7: at most 1200 frames/);
  });

  it('no usable segment means no sequence; tr alone is reported', () => {
    expect(parseState('seq=fly:60', ctx).state.sequence).toBeNull();
    expect(parseState('seq=', ctx).state.sequence).toBeNull();
    expect(parseState('tr=12', ctx).notices.map((n) => n.reason)).toEqual(['only used with seq']);
  });

  it('writes nothing for no sequence', () => {
    const p = new URLSearchParams();
    writeSequence(p, null);
    expect(p.toString()).toBe('');
  });

  it('round-trips random valid sequences exactly (property test, 1000 cases)', () => {
    const rand = mulberry32(1717);
    for (let i = 0; i < 1000; i++) {
      const s = { ...defaultState(ctx), sequence: randomSequence(rand, ctx) };
      const r = parseState(serializeState(s, ctx), ctx);
      expect(r.notices).toEqual([]);
      expect(r.state).toEqual(s);
    }
  });

  it('never throws on seeded random sequence text and keeps it valid (fuzz, 3000 cases)', () => {
    const rand = mulberry32(99);
    const alphabet = ['walk', 'run', 'kick', 'wave-right-hand', 'active', 'any', ':', ',', ',', '20', '60', '200', '201', '19', '36', '37', '-1', '1e2', '', '%3A', '%2C', '&', '=', 'tr', '__proto__', '🏃', '\u202e', ' ', '0'];
    const failures: string[] = [];
    for (let i = 0; i < 3000; i++) {
      let text = '';
      const len = Math.floor(rand() * 60);
      for (let j = 0; j < len; j++) text += rand() < 0.1 ? String.fromCharCode(Math.floor(rand() * 0x10000)) : alphabet[Math.floor(rand() * alphabet.length)];
      const tr = rand() < 0.5 ? undefined : String(Math.floor(rand() * 40) - 5);
      const notes: string[] = [];
      let seq: SequenceState | null = null;
      try {
        seq = parseSequence(text, tr, undefined, ctx, (k, v, reason) => notes.push(`${k}=${v}: ${reason}`));
      } catch (e) {
        failures.push(`${JSON.stringify(text)} threw ${String(e)}`);
        continue;
      }
      const bad = sequenceViolations(seq, ctx);
      const state = { ...defaultState(ctx), sequence: seq };
      const again = parseState(serializeState(state, ctx), ctx);
      if (again.notices.length > 0) bad.push(`re-parse notices ${JSON.stringify(again.notices)}`);
      if (JSON.stringify(again.state) !== JSON.stringify(state)) bad.push('re-parse changed the state');
      if (bad.length > 0 && failures.length < 5) failures.push(`${JSON.stringify(text)}: ${bad.join('; ')}`);
    }
    expect(failures).toEqual([]);
  });
});
