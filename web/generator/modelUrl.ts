/**
 * Where a model file may be fetched from: only a plain file name inside the models folder.
 * The manifest's names are checked when it loads (manifest.ts); every fetch of a model file (the
 * worker's decoder and bank, the page's body) resolves its name here, then checks that the URL is
 * on the page's origin and under the models folder, so neither a backslash (which browsers read
 * as "/") nor a "..", a scheme or a host in a name can take a download elsewhere. A model folder
 * chosen on the visitor's computer (web/io/localModel) has its files registered under its own base
 * URL: its names resolve to their blob: URLs only, never to the server.
 */
import { GenerationError } from './errors';

const PLAIN_NAME = /^[A-Za-z0-9_][A-Za-z0-9._-]*$/;

/** "decoder.onnx": letters, digits, ".", "_", "-", not starting with a dot (so never ".."). */
export function isPlainFileName(name: string): boolean {
  return name.length <= 255 && PLAIN_NAME.test(name);
}

/**
 * The URL of `file` in the folder `baseUrl` (ending in "/"). `file` is a plain name or plain names
 * joined by "/" (the build's own user/body.glb); anything else, or a URL that resolves off the
 * folder, throws GenerationError 'manifest-invalid' naming the file.
 */
const localFolders = new Map<string, ReadonlyMap<string, string>>();

/** The files of a folder chosen on this computer: name -> blob: URL of this origin, under `baseUrl`. */
export function registerLocalFiles(baseUrl: string, urls: Readonly<Record<string, string>>): void {
  const origin = new URL(baseUrl).origin;
  for (const [name, url] of Object.entries(urls)) {
    if (!isPlainFileName(name) || !url.startsWith(`blob:${origin}/`)) throw new GenerationError('manifest-invalid', `${JSON.stringify(name)}: a chosen folder's file must be a plain name read in this page`);
  }
  localFolders.set(baseUrl, new Map(Object.entries(urls)));
}

/** The registered files under `baseUrl` (what the worker is given), or null. */
export function localFilesOf(baseUrl: string): Record<string, string> | null {
  const files = localFolders.get(baseUrl);
  return files ? Object.fromEntries(files) : null;
}

export function modelFileUrl(file: string, baseUrl: string): string {
  const local = localFolders.get(baseUrl);
  if (local) {
    const url = local.get(file);
    if (url === undefined) throw new GenerationError('file-missing', `${file} is not in the model folder you chose`);
    return url;
  }
  const base = new URL(baseUrl);
  const folder = base.pathname.endsWith('/') ? base.pathname : base.pathname.replace(/[^/]*$/, '');
  const refuse = (why: string): never => {
    throw new GenerationError('manifest-invalid', `${JSON.stringify(file)} ${why}: a model file must be a plain file name in the models folder ${base.origin}${folder}`);
  };
  if (!file.split('/').every(isPlainFileName)) refuse('is not a plain file name');
  const url = new URL(file, base.origin + folder);
  if (url.origin !== base.origin || !url.pathname.startsWith(folder) || url.search || url.hash) refuse(`resolves to ${url.href}`);
  return url.href;
}

/**
 * The folder of a shared asset (the recogniser, the real clips) for the shown model: the one in the
 * model's own folder (`FOLDER/asset/`, a model of other actions) when its `file` is there, else the
 * models folder's. -> its name for messages, its URL, and `file`'s response where already fetched.
 */
export async function modelAssetFolder(modelsUrl: string, modelFolder: string, asset: string, file: string): Promise<{ where: string; url: string; first: Response | null }> {
  if (modelFolder) {
    const where = `${modelFolder}/${asset}`;
    const url = `${modelFileUrl(where, modelsUrl)}/`;
    const own = await fetch(new URL(file, url).href).catch(() => null);
    if (own?.ok) return { where, url, first: own };
  }
  return { where: asset, url: `${modelFileUrl(asset, modelsUrl)}/`, first: null };
}
