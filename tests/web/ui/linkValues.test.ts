import { describe, expect, it } from 'vitest';
import { oneOf, readInt, readNum } from '../../../web/ui/linkValues';

describe('linkValues', () => {
  it('reads whole numbers and numbers within a range, or says why not', () => {
    expect(readInt('42', 0, 100)).toEqual({ ok: 42 });
    expect(readInt('4.2', 0, 100)).toEqual({ error: 'not a whole number' });
    expect(readInt('101', 0, 100)).toEqual({ error: 'out of range 0-100' });
    expect(readNum('-0', -1, 1)).toEqual({ ok: 0 });
    expect(readNum('1e400', 0, 1)).toEqual({ error: 'not a finite number' });
    expect(readNum('abc', 0, 1)).toEqual({ error: 'not a number' });
  });

  it('takes the list\'s own string', () => {
    const list = ['walk', 'run'] as const;
    expect(oneOf('run', list, 'no')).toEqual({ ok: 'run' });
    expect(oneOf('fly', list, 'no')).toEqual({ error: 'no' });
  });
});
