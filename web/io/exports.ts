/**
 * One call per download button: the current motions in a format, as a named Blob (and saved).
 *
 *   bvh   one .bvh per sample; several samples come as one .zip of .bvh files
 *   glb   the skinned body with one animation clip per sample
 *   json  raw 6D poses + translation with layout and generation parameters
 *   npy   raw float32 [count, T, 147]
 *
 * The glTF exporter is imported on first use, so it is not part of the page's startup bundle.
 */
import type { Object3D } from 'three';
import type { GeneratedMotions } from '../generator/client';
import type { Manifest } from '../generator/manifest';
import { writeBvh } from './bvhWriter';
import { MIME, downloadBlob, motionFilename } from './download';
import { motionJson, motionNpy } from './rawExport';
import { zipStore } from './zip';

export const EXPORT_FORMATS = ['bvh', 'glb', 'json', 'npy'] as const;
export type ExportFormat = (typeof EXPORT_FORMATS)[number];

export const EXPORT_LABELS: Readonly<Record<ExportFormat, string>> = {
  bvh: 'BVH (Blender, MotionBuilder)',
  glb: 'glTF binary with the body (Blender, Unity, three.js)',
  json: 'Raw poses, JSON',
  npy: 'Raw poses, NumPy .npy',
};

export interface ExportInput {
  readonly motions: GeneratedMotions;
  readonly manifest: Manifest;
  /** the body's root object (its SkinnedMesh and bones); required for 'glb' */
  readonly body?: Object3D;
  /** rest joints to use in the BVH instead of the manifest's (e.g. of the reshaped body), metres [24][3] */
  readonly restJointsM?: readonly (readonly number[])[];
  /** written into the JSON so the file says how to regenerate it */
  readonly shareUrl?: string;
}

export interface ExportFile {
  readonly filename: string;
  readonly blob: Blob;
}

export async function buildExport(format: ExportFormat, input: ExportInput): Promise<ExportFile> {
  const { motions, manifest } = input;
  const [count, frames, channels] = motions.dims;
  const base = nameParts(input);
  const sampleMotion = (i: number): Float32Array => motions.data.subarray(i * frames * channels, (i + 1) * frames * channels);
  switch (format) {
    case 'bvh': {
      const skeleton = {
        names: manifest.skeleton.joints,
        parents: manifest.skeleton.parents,
        restJointsM: input.restJointsM ?? manifest.skeleton.rest_joints_m,
      };
      if (count === 1) {
        return { filename: motionFilename({ ...base, ext: 'bvh' }), blob: new Blob([writeBvh(sampleMotion(0), skeleton, manifest.fps)], { type: MIME.bvh }) };
      }
      const entries = Array.from({ length: count }, (_, i) => ({
        name: motionFilename({ ...base, ext: 'bvh', sample: i + 1 }),
        data: writeBvh(sampleMotion(i), skeleton, manifest.fps),
      }));
      return { filename: motionFilename({ ...base, ext: 'zip' }), blob: new Blob([zipStore(entries)], { type: 'application/zip' }) };
    }
    case 'glb': {
      if (!input.body) throw new Error('the glTF export needs the body');
      const { exportGlb, motionClip, restBonePosition } = await import('./gltfExport');
      const joints = manifest.skeleton.joints;
      const pelvis = restBonePosition(input.body, joints[0] as string);
      const clips = Array.from({ length: count }, (_, i) =>
        motionClip(motionFilename({ ...base, ext: 'x', sample: count > 1 ? i + 1 : undefined }).replace(/\.x$/, ''), sampleMotion(i), manifest.fps, joints, pelvis),
      );
      const glb = await exportGlb(input.body, clips);
      return { filename: motionFilename({ ...base, ext: 'glb' }), blob: new Blob([glb], { type: MIME.glb }) };
    }
    case 'json':
      return { filename: motionFilename({ ...base, ext: 'json' }), blob: new Blob([motionJson(motions, manifest, { shareUrl: input.shareUrl })], { type: MIME.json }) };
    case 'npy':
      return { filename: motionFilename({ ...base, ext: 'npy' }), blob: new Blob([motionNpy(motions)], { type: MIME.npy }) };
  }
}

/** Builds the file and starts the browser's download; resolves to the file name. */
export async function downloadMotions(format: ExportFormat, input: ExportInput): Promise<string> {
  const file = await buildExport(format, input);
  downloadBlob(file.blob, file.filename);
  return file.filename;
}

function nameParts(input: ExportInput): { action: string; seed: number; style?: string; lengthFrames: number } {
  const { motions, manifest } = input;
  const actions = new Set(motions.samples.map((s) => s.action));
  const first = motions.samples[0];
  const action = first?.sequence ? 'sequence' : actions.size === 1 && first ? (manifest.actions[first.action]?.name ?? 'motion') : 'review';
  const styles = new Set(motions.samples.map((s) => s.style));
  const style = styles.size === 1 && first && first.style !== null ? manifest.styles[first.style]?.name : undefined;
  return { action, seed: motions.request.seed, style, lengthFrames: motions.dims[1] };
}
