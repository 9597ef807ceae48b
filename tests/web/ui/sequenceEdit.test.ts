import { describe, expect, it } from 'vitest';
import { addSegment, canAdd, moveSegment, removeSegment, segmentAt, setTransition, totalFrames, typeEntry, typeLength, updateSegment } from '../../../web/ui/sequenceEdit';
import type { SegmentState, SequenceState } from '../../../web/ui/sequenceLink';

const seg = (action: string, frames: number): SegmentState => ({ action, frames, style: 'any', entry: null });
const seq: SequenceState = { segments: [seg('walk', 60), seg('wave', 60), seg('run', 40)], transition: 12, easing: 'smooth' };
const names = (s: SequenceState) => s.segments.map((g) => g.action);

describe('sequence edits', () => {
  it('adds, cutting the length to what fits, up to 12 segments and 1,200 frames', () => {
    expect(names(addSegment(seq, seg('kick', 60)))).toEqual(['walk', 'wave', 'run', 'kick']);
    const full: SequenceState = { ...seq, segments: Array.from({ length: 6 }, () => seg('walk', 195)) };
    expect(totalFrames(full)).toBe(1170);
    expect(addSegment(full, seg('run', 200)).segments.at(-1)!.frames).toBe(30);
    const twelve: SequenceState = { ...seq, segments: Array.from({ length: 12 }, () => seg('walk', 20)) };
    expect(canAdd(twelve)).toBe(false);
    expect(addSegment(twelve, seg('run', 20))).toBe(twelve);
  });

  it('removes any segment but the last one left', () => {
    expect(names(removeSegment(seq, 1))).toEqual(['walk', 'run']);
    const one = { ...seq, segments: [seg('walk', 60)] };
    expect(removeSegment(one, 0)).toBe(one);
    expect(removeSegment(seq, 7)).toBe(seq);
  });

  it('moves segments (drag or keyboard), clamped to the ends', () => {
    expect(names(moveSegment(seq, 0, 2))).toEqual(['wave', 'run', 'walk']);
    expect(names(moveSegment(seq, 2, 0))).toEqual(['run', 'walk', 'wave']);
    expect(names(moveSegment(seq, 1, 9))).toEqual(['walk', 'run', 'wave']);
    expect(moveSegment(seq, 0, -1)).toBe(seq);
    expect(seq.segments.map((g) => g.action)).toEqual(['walk', 'wave', 'run']); // never in place
  });

  it('updates one segment with its length clamped', () => {
    expect(updateSegment(seq, 1, { frames: 500 }).segments[1]!.frames).toBe(200);
    expect(updateSegment(seq, 1, { frames: 3 }).segments[1]!.frames).toBe(20);
    expect(updateSegment(seq, 1, { frames: Number.NaN }).segments[1]!.frames).toBe(60);
    expect(updateSegment(seq, 0, { action: 'kick', style: 'elderly', entry: 4 }).segments[0]).toEqual({ action: 'kick', frames: 60, style: 'elderly', entry: 4 });
    expect(setTransition(seq, 99).transition).toBe(30);
    expect(setTransition(seq, -3).transition).toBe(0);
  });

  it('finds the segment playing at a frame', () => {
    expect([0, 59.9, 60, 119, 120, 159, 500].map((f) => segmentAt(seq, f))).toEqual([0, 0, 1, 1, 2, 2, 2]);
  });
});

describe('typed fields show what is used and say why', () => {
  const short: SequenceState = { ...seq, segments: [seg('walk', 20), seg('run', 40)] };
  it('a length below the limit shows the length used', () => {
    const r = typeLength(short, 0, '10');
    expect([r.seq.segments[0]!.frames, r.shown, r.why]).toEqual([20, '20', 'Segment 1 length: 10 is not possible (a segment has 20-200 whole frames); 20 frames are used']);
  });
  it('a cleared or non-numeric length keeps the length, and says so', () => {
    for (const text of ['', '  ', 'abc']) {
      const r = typeLength(short, 1, text);
      expect([r.seq, r.shown, r.why]).toEqual([short, '40', 'Segment 2 length: a number of frames is needed; it stays 40']);
    }
  });
  it('a length past the sequence total names the total', () => {
    const full: SequenceState = { ...seq, segments: [...Array.from({ length: 5 }, () => seg('walk', 200)), seg('run', 60), seg('kick', 40)] };
    expect(typeLength(full, 6, '200').why).toBe('Segment 7 length: 200 is not possible (the sequence holds 1200 frames in all); 140 frames are used');
  });
  it('a length that fits is used as typed, without a reason', () => {
    expect(typeLength(short, 0, '75')).toEqual({ seq: updateSegment(short, 0, { frames: 75 }), shown: '75', why: null });
  });
  it('a bank entry that does not exist shows empty (a random entry) and says why', () => {
    const r = typeEntry(short, 0, '5000', 37);
    expect([r.seq.segments[0]!.entry, r.shown, r.why]).toEqual([null, '', 'Segment 1 bank entry: 5000 is not an entry of the bank (0-36); a random entry is used']);
    expect(typeEntry(short, 0, '7', 37)).toMatchObject({ shown: '7', why: null });
    expect(typeEntry(short, 0, '', 37)).toMatchObject({ shown: '', why: null });
  });
});
