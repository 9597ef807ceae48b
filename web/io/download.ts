/**
 * Saving a file from the page: a Blob becomes a download with a descriptive name.
 *
 * No network is involved: the Blob's object URL is clicked through a temporary <a download> and
 * revoked afterwards (CSP-friendly: no navigation to data: URLs, no window.open).
 */

export const MIME = {
  bvh: 'application/octet-stream', // no registered type; octet-stream makes every browser save it
  glb: 'model/gltf-binary',
  json: 'application/json',
  npy: 'application/octet-stream',
} as const;
export type ExportKind = keyof typeof MIME;

export interface FilenameParts {
  readonly action: string;
  readonly seed: number;
  readonly ext: ExportKind | string;
  /** e.g. 'elderly'; 'any' or empty is left out */
  readonly style?: string;
  /** 1-based sample number when one file per sample is saved */
  readonly sample?: number;
  /** frames, added as "_60f" when given */
  readonly lengthFrames?: number;
}

/** `umcvae_walk_seed42.bvh`, `umcvae_walk_elderly_seed42_s2.bvh`: lower case, [a-z0-9_-] only. */
export function motionFilename(p: FilenameParts): string {
  const parts = ['umcvae', slug(p.action) || 'motion'];
  const style = p.style && p.style !== 'any' ? slug(p.style) : '';
  if (style) parts.push(style);
  parts.push(`seed${Number.isSafeInteger(p.seed) && p.seed >= 0 ? p.seed : 0}`);
  if (p.lengthFrames !== undefined && Number.isSafeInteger(p.lengthFrames)) parts.push(`${p.lengthFrames}f`);
  if (p.sample !== undefined && Number.isSafeInteger(p.sample)) parts.push(`s${p.sample}`);
  const ext = slug(String(p.ext)).replace(/[-_]/g, '') || 'bin';
  return `${parts.join('_')}.${ext}`;
}

function slug(s: string): string {
  return s
    .normalize('NFKD')
    .replace(/[\u0300-\u036f]/g, '')
    .toLowerCase()
    .replace(/[^a-z0-9-]+/g, '-')
    .replace(/^-+|-+$/g, '')
    .slice(0, 40);
}

/** Start the browser's download of `data` under `filename`. */
export function downloadBlob(data: Blob | BlobPart, filename: string, type: string = MIME.json): void {
  const blob = data instanceof Blob ? data : new Blob([data], { type });
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  a.rel = 'noopener';
  a.style.display = 'none';
  document.body.append(a);
  a.click();
  a.remove();
  // Revoking at once can cancel the download in some browsers; a minute is plenty.
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
}
