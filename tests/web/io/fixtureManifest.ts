/** A small, valid-looking manifest and a GeneratedMotions result for the export tests. */
import type { GeneratedMotions } from '../../../web/generator/client';
import type { Manifest } from '../../../web/generator/manifest';
import { REST_JOINTS_M, SMPL_JOINTS, SMPL_PARENTS, randomMotion } from './syntheticMotion';

const SHA = (c: string): string => c.repeat(64);

export const manifest: Manifest = {
  schema: 'umcvae-manifest/1',
  fps: 20,
  motion_steps: [],
  actions: [
    { id: 0, name: 'walk', label: 'Walk' },
    { id: 1, name: 'run', label: 'Run' },
  ],
  styles: [
    { id: 0, name: 'active', label: 'Active' },
    { id: 1, name: 'elderly', label: 'Elderly' },
  ],
  skeleton: { joints: SMPL_JOINTS, parents: SMPL_PARENTS, rest_joints_m: REST_JOINTS_M },
  pose: {
    channels: 147,
    layout: '24 x 6D rotation then root translation (3)',
    rot6d: 'columns',
    rotation_frame: 'local, T-pose rest with world-aligned joint frames',
    translation: { units: 'm', axes: "Y up, +Z forward, +X body's left", origin: 'X/Z relative to frame 0; Y relative to the rest pelvis height' },
  },
  decoder: {
    file: 'decoder.onnx',
    opset: 17,
    inputs: {},
    output: { name: 'motion', dtype: 'float32', shape: ['B', 'T', 147] },
    latent_dim: 4,
    length_range: [16, 200],
  },
  film_bank: {
    file: 'film_bank.bin',
    dtype: 'float16',
    count: 3,
    dim: 8,
    entries: [
      { action: 0, style: 0, clip: 'dataset-2_walk_active_001', start: 12 },
      { action: 0, style: 1, clip: 'dataset-2_walk_elderly_001', start: 0 },
      { action: 1, style: 0, clip: 'dataset-2_run_active_002', start: 4 },
    ],
  },
  body: { file: 'body.glb', license: 'CC0-1.0' },
  model: { checkpoint_sha256: SHA('c'), trained: true },
  data: { name: 'bandai10', license: 'CC BY-NC 4.0', non_commercial: true },
  files: {
    'decoder.onnx': { bytes: 10, sha256: SHA('d') },
    'film_bank.bin': { bytes: 48, sha256: SHA('b') },
    'body.glb': { bytes: 10, sha256: SHA('e') },
  },
};

export function generated(count: number, frames: number): GeneratedMotions {
  const data = new Float32Array(count * frames * 147);
  for (let i = 0; i < count; i++) data.set(randomMotion(frames, 100 + i), i * frames * 147);
  return {
    dims: [count, frames, 147],
    data,
    samples: Array.from({ length: count }, (_, i) => ({
      action: 0,
      style: null,
      seed: 42,
      sampleIndex: i,
      film: i === 0 ? [{ index: 0, weight: 1 }] : [{ index: 1, weight: 0.75 }, { index: 2, weight: 0.25 }],
    })),
    request: { action: 'walk', style: null, length: frames, seed: 42, count, film: { kind: 'random' } },
    decodeMs: 1,
    planMs: 0,
    runMs: 1,
  };
}
