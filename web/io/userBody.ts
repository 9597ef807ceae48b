/**
 * "Bring your own SMPL" (body issue, section 4): `python -m umcvae.body.from_smpl` writes the
 * converted body to the git-ignored public/models/user/body.glb, and the page uses it instead of
 * the default body when it is there.
 *
 * The page must not probe for the file (a missing file would log a 404 in the console), so the
 * build looks instead: vite.config.ts calls `describeUserBody` when the dev server starts or the
 * site is built and hands the answer to the page as the compile-time constant __USER_BODY__.
 * This module has no Node imports: the file system is passed in, so the browser bundle and the
 * unit tests can import it too.
 */
import type { FileInfo } from '../generator/manifest.ts';

/** Relative to the models folder (next to manifest.json). */
export const USER_BODY_FILE = 'user/body.glb';

export interface UserBody extends FileInfo {
  file: string;
}

export interface FileSystemLike {
  existsSync(path: string): boolean;
  readFileSync(path: string): Uint8Array;
}

/** `models/user/body.glb` under `publicDir` -> its name, bytes and sha256, or null when absent. */
export function describeUserBody(publicDir: string, fs: FileSystemLike, sha256: (data: Uint8Array) => string): UserBody | null {
  const path = `${publicDir.replace(/\/+$/, '')}/models/${USER_BODY_FILE}`;
  if (!fs.existsSync(path)) return null;
  const data = fs.readFileSync(path);
  if (data.byteLength === 0) throw new Error(`${path}: the user body file is empty; re-run python -m umcvae.body.from_smpl`);
  return { file: USER_BODY_FILE, bytes: data.byteLength, sha256: sha256(data) };
}

/** The body the page loads: the user's when the build found one, else the manifest's. */
export function chooseBody(manifestBody: string, files: Readonly<Record<string, FileInfo>>, user: UserBody | null): { file: string; info: FileInfo | null; user: boolean } {
  if (user) return { file: user.file, info: { bytes: user.bytes, sha256: user.sha256 }, user: true };
  return { file: manifestBody, info: files[manifestBody] ?? null, user: false };
}
