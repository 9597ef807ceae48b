import { describe, expect, it } from 'vitest';
import { echo, formatNotice, noticeParts } from '../../../web/ui/urlNotice';

describe('urlNotice', () => {
  it('echoes at most 40 characters and no character that could reorder the notice', () => {
    expect(echo('walk')).toBe('walk');
    expect(echo('a\u202Eb\nc')).toBe('a\uFFFDb\uFFFDc');
    expect(echo('x'.repeat(50))).toBe(`${'x'.repeat(40)}…`);
  });

  it('names the parameter, its value and the reason; a notice without a key is its reason', () => {
    const n = { key: 'a', value: 'fly', reason: 'not an action of this model' };
    expect(noticeParts(n)).toEqual(['Ignored ', '"a=fly"', ': not an action of this model.']);
    expect(formatNotice(n)).toBe('Ignored "a=fly": not an action of this model.');
    expect(formatNotice({ key: '', value: '', reason: 'and 3 more parameters were ignored' })).toBe('and 3 more parameters were ignored.');
  });
});
