import { describe, expect, it } from 'vitest';
import { parsePad, writePad } from '../../../web/ui/padLink';
import { parseState, serializeState } from '../../../web/ui/urlState';

const ctx = { actions: ['walk', 'run'], styles: [], bankCount: 4 };

describe('the pad in the link', () => {
  it('round-trips a point and leaves the centre out', () => {
    const p = new URLSearchParams();
    writePad(p, { u: 0, v: 0 });
    expect(p.toString()).toBe('');
    writePad(p, { u: 1.25, v: -0.5 });
    expect(p.get('pad')).toBe('1.25,-0.5');
    expect(parsePad('1.25,-0.5', () => undefined)).toEqual({ u: 1.25, v: -0.5 });
  });

  it.each([
    ['1', 'expected two numbers "u,v"'],
    ['1,2,3', 'expected two numbers "u,v"'],
    ['a,b', 'expected two numbers "u,v"'],
    ['1e3,0', 'expected two numbers "u,v"'],
    ['3.5,0', 'out of range -3 to 3'],
  ])('falls back to the centre for %s with a notice', (value, reason) => {
    const notes: string[] = [];
    expect(parsePad(value, (k, v, r) => notes.push(`${k}=${v}: ${r}`))).toEqual({ u: 0, v: 0 });
    expect(notes).toEqual([`pad=${value}: ${reason}`]);
  });

  it('travels with the teach view through the studio link', () => {
    const { state, notices } = parseState('view=teach&pad=-1,2.5', ctx);
    expect(notices).toEqual([]);
    expect(state.view).toBe('teach');
    expect(state.pad).toEqual({ u: -1, v: 2.5 });
    expect(serializeState(state, ctx)).toContain('view=teach&pad=-1,2.5');
    expect(parseState('pad=9,9', ctx).notices[0]?.reason).toBe('out of range -3 to 3');
  });
});
