import { describe, expect, it } from 'vitest';
import { checkFolder, folderName } from '../../../web/io/localModel';
import { errorOf, makeManifest } from '../generator/helpers';

const m = makeManifest();
/** The files of an export folder "mine/" as a picker gives them (sizes from the manifest). */
function folder(patch: (files: Record<string, number>) => void = () => {}, manifestText = JSON.stringify(m)): File[] {
  const sizes: Record<string, number> = Object.fromEntries(Object.entries(m.files).map(([k, v]) => [k, v.bytes]));
  patch(sizes);
  const files = Object.entries(sizes).map(([name, n]) => new File([new Uint8Array(n)], name));
  const all = [new File([manifestText], 'manifest.json'), ...files];
  for (const f of all) Object.defineProperty(f, 'webkitRelativePath', { value: `mine/${f.name}` });
  return all;
}

describe('checkFolder', () => {
  it('accepts an export folder: its manifest checked, the files it names kept', async () => {
    const got = await checkFolder(folder());
    expect(folderName(folder())).toBe('mine');
    expect(got.manifest.decoder.file).toBe('decoder.onnx');
    expect([...got.files.keys()].sort()).toEqual(['body.glb', 'decoder.onnx', 'film_bank.bin']);
  });

  it('takes a folder without a body (the page then draws the shipped one)', async () => {
    const got = await checkFolder(folder((f) => delete f['body.glb']));
    expect(got.files.has('body.glb')).toBe(false);
  });

  it('names the folder when it has no manifest.json', async () => {
    const files = folder().filter((f) => f.name !== 'manifest.json');
    expect(await errorOf(checkFolder(files))).toMatch(/^manifest-missing: mine has no manifest\.json: choose a folder written by python -m umcvae\.export/);
  });

  it('names the missing decoder or bank', async () => {
    expect(await errorOf(checkFolder(folder((f) => delete f['decoder.onnx'])))).toBe('file-missing: mine/decoder.onnx is missing: the manifest names it as the decoder');
    expect(await errorOf(checkFolder(folder((f) => delete f['film_bank.bin'])))).toBe('file-missing: mine/film_bank.bin is missing: the manifest names it as the FiLM bank');
  });

  it('refuses a file of another size than its manifest gives', async () => {
    expect(await errorOf(checkFolder(folder((f) => (f['decoder.onnx'] = 9))))).toBe('file-truncated: mine/decoder.onnx is 9 bytes; its manifest gives 10 (a partial copy, or a file of another export)');
  });

  it('gives the shipped validator\'s precise error for a bad manifest, naming the folder', async () => {
    const bad = JSON.parse(JSON.stringify(m));
    bad.fps = 0;
    expect(await errorOf(checkFolder(folder(() => {}, JSON.stringify(bad))))).toMatch(/^manifest-invalid: manifest\.json: fps must be/);
    expect(await errorOf(checkFolder(folder(() => {}, '{"schema": ')))).toMatch(/^manifest-invalid: mine\/manifest\.json is not valid JSON/);
  });
});
