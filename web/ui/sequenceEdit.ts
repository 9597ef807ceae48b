/**
 * The timeline's edits of a sequence, as pure functions returning a new SequenceState (the
 * store compares and clones): add, remove, move, change one segment; and which segment plays at
 * a frame. Limits are the engine's (generator/schedule.ts).
 */
import { MAX_SEGMENTS, MAX_SEQUENCE_FRAMES, SEGMENT_FRAMES, TRANSITION_FRAMES } from '../generator/sequenceSpec';
import { DEFAULT_SEGMENT_FRAMES, type SegmentState, type SequenceState } from './sequenceLink';

export function totalFrames(seq: SequenceState): number {
  return seq.segments.reduce((n, s) => n + s.frames, 0);
}

/** Whether one more segment of the shortest length fits. */
export function canAdd(seq: SequenceState): boolean {
  return seq.segments.length < MAX_SEGMENTS && totalFrames(seq) + SEGMENT_FRAMES[0] <= MAX_SEQUENCE_FRAMES;
}

function clampFrames(frames: number, room: number): number {
  return Math.max(SEGMENT_FRAMES[0], Math.min(SEGMENT_FRAMES[1], room, Math.round(Number.isFinite(frames) ? frames : DEFAULT_SEGMENT_FRAMES)));
}

/** Appends `segment` (its length cut to what still fits); unchanged when nothing fits. */
export function addSegment(seq: SequenceState, segment: SegmentState): SequenceState {
  if (!canAdd(seq)) return seq;
  const frames = clampFrames(segment.frames, MAX_SEQUENCE_FRAMES - totalFrames(seq));
  return { ...seq, segments: [...seq.segments, { ...segment, frames }] };
}

/** Removes segment k; the last segment stays (a sequence has at least one). */
export function removeSegment(seq: SequenceState, k: number): SequenceState {
  if (seq.segments.length <= 1 || k < 0 || k >= seq.segments.length) return seq;
  return { ...seq, segments: seq.segments.filter((_, i) => i !== k) };
}

/** Moves segment `from` to index `to` (clamped). */
export function moveSegment(seq: SequenceState, from: number, to: number): SequenceState {
  const n = seq.segments.length;
  if (from < 0 || from >= n) return seq;
  const dest = Math.max(0, Math.min(n - 1, to));
  if (dest === from) return seq;
  const segments = [...seq.segments];
  const [moved] = segments.splice(from, 1);
  segments.splice(dest, 0, moved as SegmentState);
  return { ...seq, segments };
}

/** Changes fields of segment k; its length is clamped to 20-200 and to the 1,200-frame total. */
export function updateSegment(seq: SequenceState, k: number, patch: Partial<SegmentState>): SequenceState {
  const old = seq.segments[k];
  if (!old) return seq;
  const next = { ...old, ...patch };
  next.frames = clampFrames(next.frames, MAX_SEQUENCE_FRAMES - (totalFrames(seq) - old.frames));
  return { ...seq, segments: seq.segments.map((s, i) => (i === k ? next : s)) };
}

export function setTransition(seq: SequenceState, frames: number): SequenceState {
  const t = Math.max(TRANSITION_FRAMES[0], Math.min(TRANSITION_FRAMES[1], Math.round(Number.isFinite(frames) ? frames : 0)));
  return { ...seq, transition: t };
}

/** The segment that plays at `frame` (fractional frames round down; past the end: the last). */
export function segmentAt(seq: SequenceState, frame: number): number {
  let end = 0;
  for (let k = 0; k < seq.segments.length; k++) {
    end += (seq.segments[k] as SegmentState).frames;
    if (frame < end) return k;
  }
  return Math.max(0, seq.segments.length - 1);
}

/** What a typed field of segment k becomes: the new sequence, the text the field must show (the
 * value used) and why it differs from what was typed (null when it does not). */
export interface TypedEdit {
  readonly seq: SequenceState;
  readonly shown: string;
  readonly why: string | null;
}

/** A typed length: a cleared or non-numeric field keeps the length; one outside the limits is clamped, and said. */
export function typeLength(seq: SequenceState, k: number, text: string): TypedEdit {
  const old = seq.segments[k];
  if (!old) return { seq, shown: text, why: null };
  const name = `Segment ${k + 1} length`;
  const typed = text.trim() === '' ? NaN : Number(text);
  if (!Number.isFinite(typed)) return { seq, shown: String(old.frames), why: `${name}: a number of frames is needed; it stays ${old.frames}` };
  const next = updateSegment(seq, k, { frames: typed });
  const used = (next.segments[k] as SegmentState).frames;
  if (used === typed) return { seq: next, shown: String(used), why: null };
  const room = MAX_SEQUENCE_FRAMES - (totalFrames(seq) - old.frames);
  const limit = typed > room && room < SEGMENT_FRAMES[1] ? `the sequence holds ${MAX_SEQUENCE_FRAMES} frames in all` : `a segment has ${SEGMENT_FRAMES[0]}-${SEGMENT_FRAMES[1]} whole frames`;
  return { seq: next, shown: String(used), why: `${name}: ${text.trim()} is not possible (${limit}); ${used} frames are used` };
}

/** A typed bank entry: empty means a random one; one that is not an entry of the bank is said, and a random one used. */
export function typeEntry(seq: SequenceState, k: number, text: string, bankCount: number): TypedEdit {
  const t = text.trim();
  const v = t === '' ? null : Number(t);
  const ok = v === null || (Number.isInteger(v) && v >= 0 && v < bankCount);
  const next = updateSegment(seq, k, { entry: ok ? v : null });
  if (ok) return { seq: next, shown: t, why: null };
  return { seq: next, shown: '', why: `Segment ${k + 1} bank entry: ${t} is not an entry of the bank (0-${bankCount - 1}); a random entry is used` };
}
