import { afterEach, describe, expect, it, vi } from 'vitest';
import { readFileSync } from 'node:fs';
import { chooseModelFrom, linkWithModel, modelParam, withoutModel } from '../../../web/studio/modelChoice';
import { errorOf, makeManifest } from '../generator/helpers';

const MODELS = 'http://127.0.0.1:9/models/';
const indexText = readFileSync('public/models/index.json', 'utf8');
const manifestText = JSON.stringify(makeManifest());

/** A site of files (path -> text); anything else answers 404. Records what was fetched. */
function site(files: Record<string, string>): string[] {
  const asked: string[] = [];
  vi.stubGlobal('fetch', async (url: string) => {
    const path = new URL(url).pathname;
    asked.push(path);
    const body = files[path];
    return body === undefined ? new Response('not found', { status: 404, statusText: 'Not Found' }) : new Response(body, { status: 200 });
  });
  return asked;
}

afterEach(() => vi.unstubAllGlobals());

describe('the link and the model', () => {
  it('reads and keeps ?model= apart from the settings', () => {
    expect(modelParam('?model=wo_in')).toBe('wo_in');
    expect(modelParam('?seed=3')).toBeNull();
    expect(withoutModel('?model=wo_in&seed=3')).toBe('?seed=3');
    expect(withoutModel('?model=wo_in')).toBe('');
    expect(linkWithModel('http://h/p/?x=1#seed=3', 'wo_lr')).toBe('http://h/p/?model=wo_lr#seed=3');
    expect(linkWithModel('http://h/p/?model=wo_lr#seed=3', null)).toBe('http://h/p/#seed=3');
  });
});

describe('chooseModelFrom', () => {
  it('loads the shipped manifest beside the index on a first visit', async () => {
    const asked = site({ '/models/index.json': indexText, '/models/manifest.json': manifestText });
    const chosen = await chooseModelFrom(MODELS, null);
    expect(chosen.entry?.id).toBe('bandai10');
    expect(chosen.baseUrl).toBe(MODELS);
    expect(asked.sort()).toEqual(['/models/index.json', '/models/manifest.json']);
  });

  it('still runs the shipped model when the index is broken, and says why the menu is empty', async () => {
    site({ '/models/index.json': '{', '/models/manifest.json': manifestText });
    const chosen = await chooseModelFrom(MODELS, null);
    expect(chosen.index).toBeNull();
    expect(chosen.indexError?.code).toBe('index-invalid');
  });

  it('loads a row from its folder, validated like the shipped one', async () => {
    const asked = site({ '/models/index.json': indexText, '/models/wo_in/manifest.json': manifestText });
    const chosen = await chooseModelFrom(MODELS, 'wo_in');
    expect(chosen.baseUrl).toBe(`${MODELS}wo_in/`);
    expect(chosen.entry?.id).toBe('wo_in');
    expect(asked).not.toContain('/models/manifest.json');
  });

  it('gives the same precise manifest errors for a row', async () => {
    const bad = JSON.parse(manifestText);
    bad.decoder.file = '../secret.onnx';
    site({ '/models/index.json': indexText, '/models/wo_lr/manifest.json': JSON.stringify(bad) });
    expect(await errorOf(chooseModelFrom(MODELS, 'wo_lr'))).toMatch(/^manifest-invalid: manifest\.json: decoder\.file must be a plain file name in the models folder/);
  });

  it('names the command that builds a row that is not on the site', async () => {
    site({ '/models/index.json': indexText });
    expect(await errorOf(chooseModelFrom(MODELS, 'wo_film'))).toMatch(/^model-absent: the model ".*w\/o FiLM.*" \(public\/models\/wo_film\) is not on this site \(manifest\.json: the server answered 404 Not Found\); it is not committed: build it with `python -m umcvae\.export --row wo_film`$/);
  });

  it('refuses a model the index does not list', async () => {
    site({ '/models/index.json': indexText });
    expect(await errorOf(chooseModelFrom(MODELS, 'nope'))).toMatch(/^model-unknown: /);
  });
});
