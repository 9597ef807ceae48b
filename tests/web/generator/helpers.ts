/** A small synthetic manifest and bank for the engine's unit tests (latent_dim 4). */
import { createHash } from 'node:crypto';
import { FilmBank } from '../../../web/generator/bank';
import { GenerationError } from '../../../web/generator/errors';
import type { Manifest } from '../../../web/generator/manifest';

export const LATENT = 4;

export function bankValues(count: number): Float32Array {
  const v = new Float32Array(count * 2 * LATENT);
  for (let r = 0; r < count; r++) {
    for (let i = 0; i < LATENT; i++) {
      v[r * 2 * LATENT + i] = 1 + r; // gamma of row r = 1 + r
      v[r * 2 * LATENT + LATENT + i] = -r; // beta of row r = -r
    }
  }
  return v;
}

export function makeManifest(): Manifest {
  const joints = ['pelvis', 'left_hip', 'right_hip'];
  const entries = [
    { action: 0, style: 0, clip: 'walk_a' },
    { action: 0, style: 1, clip: 'walk_b' },
    { action: 1, style: 0, clip: 'run_a' },
    { action: 1, style: 0, clip: 'run_b' },
    { action: 2, style: 1, clip: 'wave_b' },
  ];
  const sha = createHash('sha256').update('x').digest('hex');
  return {
    schema: 'umcvae-manifest/1',
    fps: 20,
    motion_steps: [],
    actions: [
      { id: 0, name: 'walk', label: 'Walk' },
      { id: 1, name: 'run', label: 'Run' },
      { id: 2, name: 'wave_left_hand' },
    ],
    styles: [
      { id: 0, name: 'active', label: 'Active' },
      { id: 1, name: 'elderly', label: 'Elderly' },
    ],
    skeleton: { joints, parents: [-1, 0, 0], rest_joints_m: [[0, 0.9, 0], [0.1, 0.85, 0], [-0.1, 0.85, 0]] },
    pose: { channels: joints.length * 6 + 3, rot6d: 'columns' },
    decoder: {
      file: 'decoder.onnx',
      inputs: {
        z: { dtype: 'float32', shape: ['B', LATENT] },
        gamma: { dtype: 'float32', shape: ['B', 'T', LATENT] },
        beta: { dtype: 'float32', shape: ['B', 'T', LATENT] },
      },
      output: { name: 'motion', dtype: 'float32', shape: ['B', 'T', joints.length * 6 + 3] },
      latent_dim: LATENT,
      length_range: [16, 200],
    },
    film_bank: { file: 'film_bank.bin', dtype: 'float32', count: entries.length, dim: 2 * LATENT, entries },
    body: { file: 'body.glb' },
    model: { config: { decoder_gru_layers: 2, decoder_hidden: LATENT } },
    files: {
      'decoder.onnx': { bytes: 10, sha256: sha },
      'film_bank.bin': { bytes: entries.length * 2 * LATENT * 4, sha256: sha },
      'body.glb': { bytes: 10, sha256: sha },
    },
  };
}

export function makeBank(m: Manifest = makeManifest()): FilmBank {
  return new FilmBank(bankValues(m.film_bank.count), m.film_bank.count, LATENT, m.film_bank.entries);
}

/** Deep-copies a manifest as plain JSON so a test can break one field. */
export function mutable(m: Manifest): Record<string, any> {
  return JSON.parse(JSON.stringify(m)) as Record<string, any>;
}

/** "code: message" of the GenerationError a promise rejects with ("no error" when it resolves). */
export async function errorOf(p: Promise<unknown>): Promise<string> {
  try {
    await p;
  } catch (e) {
    if (!(e instanceof GenerationError)) throw e;
    return `${(e as GenerationError).code}: ${(e as GenerationError).message}`;
  }
  return 'no error';
}
