/**
 * An action sequence in the link: `seq=walk:60,wave-right-hand:60,run:40&tr=12&seed=7`.
 *
 *   seq   comma-separated segments `action:frames[:style[:entry]]`; style is a style name or
 *         "any", entry a bank row (omitted = a seeded random entry of the action and style);
 *         at most MAX_SEGMENTS segments and MAX_SEQUENCE_FRAMES frames in all
 *   tr    transition length in frames (TRANSITION_FRAMES, default DEFAULT_TRANSITION)
 *   ease  "linear" (default) or "smooth"
 *
 * A bad segment falls back and yields a notice naming it: an unknown action leaves the segment
 * out, a bad length becomes DEFAULT_SEGMENT_FRAMES, a bad style "any", a bad entry a random one;
 * segments past the limits are left out. Never throws.
 */
import {
  DEFAULT_EASING,
  DEFAULT_TRANSITION,
  EASINGS,
  MAX_SEGMENTS,
  MAX_SEQUENCE_FRAMES,
  SEGMENT_FRAMES,
  TRANSITION_FRAMES,
  type Easing,
} from '../generator/sequenceSpec';

export const DEFAULT_SEGMENT_FRAMES = 60;
/** Longest `seq` value read (12 long segments fit several times over). */
export const MAX_SEQ_CHARS = 1200;

export interface SegmentState {
  /** an action name of the model */
  action: string;
  frames: number;
  /** a style name of the model, or 'any' */
  style: string;
  /** a bank row, or null for a seeded random entry */
  entry: number | null;
}

export interface SequenceState {
  segments: SegmentState[];
  transition: number;
  easing: Easing;
}

export interface SequenceLinkContext {
  readonly actions: readonly string[];
  readonly styles: readonly string[];
  readonly bankCount: number;
}

/** (key, value, reason): how the parser reports what it ignored. */
export type Note = (key: string, value: string, reason: string) => void;

const INT_RE = /^\d{1,6}$/;

function readWhole(v: string, lo: number, hi: number): number | null {
  if (!INT_RE.test(v)) return null;
  const x = Number(v);
  return x >= lo && x <= hi ? x : null;
}

/** One segment's text, or null (with a notice) when it cannot be used at all. */
function readSegment(text: string, k: number, ctx: SequenceLinkContext, note: Note): SegmentState | null {
  const [action = '', frames, style, entry, ...rest] = text.split(':');
  const say = (reason: string) => note('seq', text, `segment ${k + 1}: ${reason}`);
  const i = ctx.actions.indexOf(action);
  if (i < 0) {
    say('not an action of this model; the segment was left out');
    return null;
  }
  const seg: SegmentState = { action: ctx.actions[i] as string, frames: DEFAULT_SEGMENT_FRAMES, style: 'any', entry: null };
  if (rest.length > 0) say('expected action:frames[:style[:entry]]; the extra fields were ignored');
  const f = frames === undefined ? null : readWhole(frames, SEGMENT_FRAMES[0], SEGMENT_FRAMES[1]);
  if (f === null) say(`frames must be ${SEGMENT_FRAMES[0]}-${SEGMENT_FRAMES[1]}; ${DEFAULT_SEGMENT_FRAMES} were used`);
  else seg.frames = f;
  if (style !== undefined && style !== '' && style !== 'any') {
    const s = ctx.styles.indexOf(style);
    if (s < 0) say('not a style of this model; any style was used');
    else seg.style = ctx.styles[s] as string;
  }
  if (entry !== undefined && entry !== '') {
    const e = ctx.bankCount > 0 ? readWhole(entry, 0, ctx.bankCount - 1) : null;
    if (e === null) say(`bank entry out of range 0-${ctx.bankCount - 1}; a random entry was used`);
    else seg.entry = e;
  }
  return seg;
}

/** The sequence of a link (null when it has no usable `seq`), every problem reported to `note`. */
export function parseSequence(seq: string | undefined, tr: string | undefined, ease: string | undefined, ctx: SequenceLinkContext, note: Note): SequenceState | null {
  if (seq === undefined) {
    if (tr !== undefined) note('tr', tr, 'only used with seq');
    if (ease !== undefined) note('ease', ease, 'only used with seq');
    return null;
  }
  const parts = seq.split(',');
  const segments: SegmentState[] = [];
  let total = 0;
  parts.forEach((text, k) => {
    if (text === '' && parts.length > 1) return;
    if (segments.length >= MAX_SEGMENTS) {
      note('seq', text, `segment ${k + 1}: at most ${MAX_SEGMENTS} segments; it was left out`);
      return;
    }
    const s = readSegment(text, k, ctx, note);
    if (!s) return;
    if (total + s.frames > MAX_SEQUENCE_FRAMES) {
      note('seq', text, `segment ${k + 1}: at most ${MAX_SEQUENCE_FRAMES} frames in all; it was left out`);
      return;
    }
    total += s.frames;
    segments.push(s);
  });
  if (segments.length === 0) {
    if (parts.every((text) => text === '')) note('seq', seq, 'no segments (expected action:frames,action:frames,...); no sequence was made');
    if (tr !== undefined) note('tr', tr, 'only used with a sequence, and the link made none');
    if (ease !== undefined) note('ease', ease, 'only used with a sequence, and the link made none');
    return null;
  }
  let transition = DEFAULT_TRANSITION;
  if (tr !== undefined) {
    const t = readWhole(tr, TRANSITION_FRAMES[0], TRANSITION_FRAMES[1]);
    if (t === null) note('tr', tr, `out of range ${TRANSITION_FRAMES[0]}-${TRANSITION_FRAMES[1]} frames`);
    else transition = t;
  }
  let easing: Easing = DEFAULT_EASING;
  if (ease !== undefined) {
    const e = EASINGS.indexOf(ease as Easing);
    if (e < 0) note('ease', ease, `not one of ${EASINGS.join(', ')}`);
    else easing = EASINGS[e] as Easing;
  }
  return { segments, transition, easing };
}

export function segmentText(s: SegmentState): string {
  const tail = s.entry !== null ? `:${s.style}:${s.entry}` : s.style !== 'any' ? `:${s.style}` : '';
  return `${s.action}:${s.frames}${tail}`;
}

/** Writes `seq`, `tr` (and `ease` when not the default); nothing for no sequence. */
export function writeSequence(p: URLSearchParams, s: SequenceState | null): void {
  if (!s || s.segments.length === 0) return;
  p.set('seq', s.segments.map(segmentText).join(','));
  p.set('tr', String(s.transition));
  if (s.easing !== DEFAULT_EASING) p.set('ease', s.easing);
}

/** URLSearchParams escapes ':' and ','; both are safe in a query or fragment, so the link shows them. */
export function readableSeparators(query: string): string {
  return query.replace(/%3A/g, ':').replace(/%2C/g, ',');
}
