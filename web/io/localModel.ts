/**
 * Your own model, from a folder on this computer: a folder written by `python -m umcvae.export`
 * (manifest.json, decoder.onnx, film_bank.bin; body.glb, bank_map.bin and metrics.json when it has
 * them) chosen with the file picker or dropped on the page. Its manifest is checked like the
 * shipped one and every file it names against its size at once (their sha256 when they load); the
 * files go into this browser's Cache Storage, never to a server, and the page reopens on
 * `?model=local`, which reads them back as blob: URLs (web/generator/modelUrl). A link to
 * `?model=local` opens the model only in this browser.
 */
import { GenerationError } from '../generator/errors';
import { parseManifestText, type Manifest } from '../generator/manifest';
import { isPlainFileName, registerLocalFiles } from '../generator/modelUrl';

export const LOCAL_MODEL_ID = 'local';
const CACHE = 'umcvae-local-model';
const KEY = (file: string) => `/__local_model__/${file}`;

/** The folder's name as the picker or the drop gives it ("" when the files came alone). */
export function folderName(files: readonly File[]): string {
  const rel = (files[0] as File & { webkitRelativePath?: string } | undefined)?.webkitRelativePath ?? '';
  return rel.includes('/') ? rel.split('/')[0]! : '';
}

/**
 * The chosen files -> the checked manifest and the files it names (name -> File). Errors name the
 * folder and the file: no manifest.json, a manifest the page refuses, a named file missing or of
 * another size than the manifest gives.
 */
export async function checkFolder(files: readonly File[]): Promise<{ manifest: Manifest; files: Map<string, File> }> {
  const where = folderName(files) || 'the chosen files';
  const byName = new Map(files.map((f) => [f.name, f]));
  const manifestFile = byName.get('manifest.json');
  if (!manifestFile) {
    throw new GenerationError('manifest-missing', `${where} has no manifest.json: choose a folder written by python -m umcvae.export (manifest.json, decoder.onnx, film_bank.bin)`);
  }
  const manifest = parseManifestText(await manifestFile.text(), null, `${where}/manifest.json`);
  const named = new Map<string, File>();
  for (const [name, info] of Object.entries(manifest.files)) {
    const f = byName.get(name);
    const required = name === manifest.decoder.file || name === manifest.film_bank.file;
    if (!f) {
      if (required) throw new GenerationError('file-missing', `${where}/${name} is missing: the manifest names it as the ${name === manifest.decoder.file ? 'decoder' : 'FiLM bank'}`);
      continue;
    }
    if (!isPlainFileName(name)) throw new GenerationError('manifest-invalid', `${where}/manifest.json: files["${name}"] is not a plain file name`);
    if (f.size !== info.bytes) {
      throw new GenerationError('file-truncated', `${where}/${name} is ${f.size} bytes; its manifest gives ${info.bytes} (a partial copy, or a file of another export)`);
    }
    named.set(name, f);
  }
  return { manifest, files: named };
}

/** Checks the folder and keeps it in this browser for `?model=local` (replacing the one kept before). */
export async function keepFolder(files: readonly File[]): Promise<Manifest> {
  const checked = await checkFolder(files);
  if (typeof caches === 'undefined') throw new GenerationError('model-absent', 'this browser keeps no files for the page (Cache Storage needs https or localhost)');
  await caches.delete(CACHE);
  const cache = await caches.open(CACHE);
  const manifestFile = files.find((f) => f.name === 'manifest.json')!;
  await cache.put(KEY('manifest.json'), new Response(manifestFile));
  for (const [name, f] of checked.files) await cache.put(KEY(name), new Response(f));
  return checked.manifest;
}

/** The kept folder: its manifest and base URL, its files registered as blob: URLs; 'model-absent' when none is kept. */
export async function openKeptFolder(pageUrl: string): Promise<{ manifest: Manifest; baseUrl: string; hasBody: boolean }> {
  const none = () => new GenerationError('model-absent', 'the link opens your own model folder, but none is kept in this browser: choose one with "Your own model folder…" (a link to it opens only where it was chosen)');
  if (typeof caches === 'undefined') throw none();
  const cache = await caches.open(CACHE);
  const kept = await cache.match(KEY('manifest.json'));
  if (!kept) throw none();
  const manifest = parseManifestText(await kept.text(), null, 'your model folder/manifest.json');
  const urls: Record<string, string> = {};
  for (const name of Object.keys(manifest.files)) {
    const r = await cache.match(KEY(name));
    if (r) urls[name] = URL.createObjectURL(await r.blob());
  }
  const baseUrl = new URL('__local_model__/', pageUrl).href;
  registerLocalFiles(baseUrl, urls);
  return { manifest, baseUrl, hasBody: urls[manifest.body.file] !== undefined };
}

/** The files of a drop: a dropped folder's files (read recursively one level deep), or the files themselves. */
export async function droppedFiles(data: DataTransfer): Promise<File[]> {
  const entries = [...data.items].map((i) => i.webkitGetAsEntry?.()).filter((e): e is FileSystemEntry => !!e);
  const dir = entries.length === 1 && entries[0]!.isDirectory ? (entries[0] as FileSystemDirectoryEntry) : null;
  if (!dir) return [...data.files];
  const children = await new Promise<FileSystemEntry[]>((resolve, reject) => dir.createReader().readEntries(resolve, reject));
  const files = children.filter((c): c is FileSystemFileEntry => c.isFile);
  return Promise.all(files.map((f) => new Promise<File>((resolve, reject) => f.file(resolve, reject))));
}
