import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { GenerationError } from '../../../web/generator/errors';
import { absentModelMessage, chooseModel, modelFolderUrl, parseIndexText, validateIndex } from '../../../web/generator/modelIndex';

const committed = () => JSON.parse(readFileSync('public/models/index.json', 'utf8'));

function errorOf(fn: () => unknown): string {
  try {
    fn();
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    return `${(e as GenerationError).code}: ${(e as GenerationError).message}`;
  }
  return 'no error';
}

describe('validateIndex', () => {
  it('accepts the committed index: the shipped model first, bandai18 and the equal-budget rows after it', () => {
    const index = validateIndex(committed());
    expect(index.default).toBe('bandai10');
    expect(index.models.map((m) => m.id)).toEqual(['bandai10', 'bandai18', 'umcvae_equal_budget', 'shipped_equal_budget', 'wo_in', 'wo_film', 'wo_lr']);
    expect(index.models[0]).toMatchObject({ folder: '', committed: true, built: true });
    expect(index.models[1]).toMatchObject({ id: 'bandai18', folder: 'bandai18', committed: true, built: true });
    expect(index.models.slice(2).every((m) => !m.committed && m.build.startsWith('python -m umcvae.export'))).toBe(true);
  });

  const breakers: [string, (o: Record<string, any>) => void, RegExp][] = [
    ['another schema', (o) => (o.schema = 'umcvae-models/0'), /^index-invalid: index\.json: schema must be "umcvae-models\/1", got "umcvae-models\/0"$/],
    ['an entry that is not an object', (o) => (o.models[1] = ['bandai18']), /^index-invalid: index\.json: models\[1\] must be an object$/],
    ['no models', (o) => (o.models = []), /models must be a list of 1 to 64 entries/],
    ['an id with capitals', (o) => (o.models[1].id = 'Wo_IN'), /models\[1\]\.id must be lowercase letters, digits, "_" or "-", got "Wo_IN"/],
    ['the id of a folder chosen in the browser', (o) => (o.models[1].id = 'local'), /models\[1\]\.id "local" is the page's name for a folder chosen in the browser/],
    ['an id twice', (o) => (o.models[2].id = 'bandai10'), /models\[2\]\.id "bandai10" is listed twice/],
    ['a folder that climbs', (o) => (o.models[3].folder = '..'), /models\[3\]\.folder must be "" or a plain folder name in the models folder, got "\.\."/],
    ['a folder with a slash', (o) => (o.models[3].folder = 'a/b'), /models\[3\]\.folder must be/],
    ['committed not a boolean', (o) => (o.models[0].committed = 'yes'), /models\[0\]\.committed must be true or false/],
    ['built not a boolean', (o) => (o.models[0].built = 1), /models\[0\]\.built must be true or false when given/],
    ['a label too long', (o) => (o.models[0].label = 'x'.repeat(401)), /models\[0\]\.label must be a string of at most 400 characters/],
    ['a default not listed', (o) => (o.default = 'bandai99'), /default must be the id of a listed model, got "bandai99"/],
  ];
  for (const [what, breakIt, want] of breakers) {
    it(`refuses ${what}`, () => {
      const o = committed();
      breakIt(o);
      expect(errorOf(() => validateIndex(o))).toMatch(want);
    });
  }

  it('refuses a file that is not a JSON object, naming it', () => {
    expect(errorOf(() => validateIndex([committed()]))).toBe('index-invalid: index.json: the file must be an object');
  });

  it('names the JSON error of a broken file, and a web page in its place', () => {
    expect(errorOf(() => parseIndexText('{"schema": '))).toMatch(/^index-invalid: index\.json is not valid JSON: /);
    expect(errorOf(() => parseIndexText('<!doctype html><html></html>'))).toMatch(/^index-invalid: index\.json is not valid JSON/);
  });
});

describe('chooseModel and its folder', () => {
  const index = validateIndex(committed());
  it('gives the default without ?model= and the named entry with it', () => {
    expect(chooseModel(index, null).id).toBe('bandai10');
    expect(chooseModel(index, 'wo_in').folder).toBe('wo_in');
  });
  it('names the models it lists for an unknown id', () => {
    expect(errorOf(() => chooseModel(index, 'wo_everything'))).toMatch(/^model-unknown: the link names the model "wo_everything", which index\.json does not list \(it lists bandai10, bandai18, /);
  });
  it('resolves folders under the models folder only', () => {
    const models = 'https://example.org/studio/models/';
    expect(modelFolderUrl(chooseModel(index, 'bandai10'), models)).toBe(models);
    expect(modelFolderUrl(chooseModel(index, 'wo_lr'), models)).toBe(`${models}wo_lr/`);
  });
  it('says how to build a missing folder', () => {
    const msg = absentModelMessage(chooseModel(index, 'wo_film'), 'manifest.json: the server answered 404 Not Found');
    expect(msg).toContain('public/models/wo_film');
    expect(msg).toContain('build it with `python -m umcvae.export --row wo_film`');
  });
});
