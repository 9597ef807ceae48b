/**
 * The Export section's buttons: one per format of web/io/exports.ts (BVH, glTF, JSON, .npy),
 * each building the file from the motions on screen and saving it.
 */
import type { Object3D } from 'three';
import type { GeneratedMotions } from '../generator/client';
import type { Manifest } from '../generator/manifest';
import { buildExport, EXPORT_FORMATS, EXPORT_LABELS, type ExportFormat } from '../io/exports';
import { downloadBlob } from '../io/download';
import { h, ICONS } from './dom';

export interface DownloadSources {
  readonly current: () => GeneratedMotions | null;
  readonly manifest: Manifest;
  readonly body: () => Object3D | null;
  readonly shareUrl: () => string;
}

const SHORT: Readonly<Record<ExportFormat, string>> = { bvh: 'BVH', glb: 'glTF', json: 'JSON', npy: '.npy' };

export function mountDownloads(container: HTMLElement, src: DownloadSources): void {
  for (const format of EXPORT_FORMATS) {
    const b = h('button', { type: 'button', class: 'button', title: EXPORT_LABELS[format], 'data-export': format });
    b.innerHTML = ICONS.download;
    b.append(SHORT[format]);
    b.addEventListener('click', async () => {
      const motions = src.current();
      if (!motions) return;
      b.disabled = true;
      try {
        const file = await buildExport(format, { motions, manifest: src.manifest, body: src.body() ?? undefined, shareUrl: src.shareUrl() });
        downloadBlob(file.blob, file.filename, file.blob.type);
      } catch (err) {
        console.warn(`[studio] export ${format} failed:`, err);
        b.title = `Export failed: ${err instanceof Error ? err.message : String(err)}`;
      } finally {
        b.disabled = false;
      }
    });
    container.append(b);
  }
}
