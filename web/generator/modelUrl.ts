/**
 * Where a model file may be fetched from: only a plain file name inside the models folder.
 * The manifest's names are checked when it loads (manifest.ts); every fetch of a model file (the
 * worker's decoder and bank, the page's body) resolves its name here, then checks that the URL is
 * on the page's origin and under the models folder, so neither a backslash (which browsers read
 * as "/") nor a "..", a scheme or a host in a name can take a download elsewhere.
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
export function modelFileUrl(file: string, baseUrl: string): string {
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
