import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { GenerationError } from '../../../web/generator/errors';
import { clipLengths, displayName, validateManifest } from '../../../web/generator/manifest';
import { makeManifest, mutable } from './helpers';

function codeOf(fn: () => unknown): string {
  try {
    fn();
  } catch (e) {
    expect(e).toBeInstanceOf(GenerationError);
    return (e as GenerationError).code + ': ' + (e as GenerationError).message;
  }
  return 'no error';
}

const footLock = { name: 'foot_lock', joints: ['left_hip'], height_m: 0.05, max_speed_ms: null, smooth_frames: 3 };
const seams = { name: 'seam_smoothing', sigma: 2, half: 12 };

describe('validateManifest', () => {
  it('accepts motion steps in any order, a foot lock on skeleton joints', () => {
    const m = { ...makeManifest(), motion_steps: [footLock, seams] };
    expect(validateManifest(JSON.parse(JSON.stringify(m))).motion_steps).toEqual([footLock, seams]);
  });

  it('sends a manifest with the old foot lock or seam smoothing blocks to re-export', () => {
    for (const block of ['foot_lock', 'seam_smoothing']) {
      const m: Record<string, unknown> = { ...makeManifest(), [block]: { sigma: 2, half: 12 } };
      delete m.motion_steps;
      expect(() => validateManifest(m)).toThrow(new RegExp(`^manifest\\.json: ${block} \\(.*\\) comes from a model exported by an older version`));
    }
  });

  it('accepts a well-formed manifest', () => {
    const m = makeManifest();
    expect(validateManifest(JSON.parse(JSON.stringify(m)))).toEqual(m);
  });

  const breakers: [string, (m: Record<string, any>) => void, RegExp][] = [
    ['not an object', (m) => Object.keys(m).forEach((k) => delete m[k]), /schema/],
    ['wrong schema', (m) => (m.schema = 'other/1'), /schema/],
    ['no actions', (m) => (m.actions = []), /actions/],
    ['ids out of order', (m) => (m.actions[1].id = 5), /actions\[1\]\.id/],
    ['channels mismatch', (m) => (m.pose.channels = 147), /pose\.channels/],
    ['bad rot6d', (m) => (m.pose.rot6d = 'diag'), /rot6d/],
    ['parent after child', (m) => (m.skeleton.parents = [-1, 2, 0]), /parents\[1\]/],
    ['missing decoder input', (m) => delete m.decoder.inputs.beta, /decoder\.inputs\.beta must be an object/],
    ['an input the page does not feed', (m) => (m.decoder.inputs.speed = { dtype: 'float32', shape: [1] }), /decoder\.inputs must be z, gamma, beta only, got also speed$/],
    ['FiLM rows, not schedules', (m) => (m.decoder.inputs.gamma.shape = ['B', 4]), /decoder\.inputs\.gamma\.shape \(one row per sample, not a per-frame schedule\) comes from a model exported by an older version/],
    ['a schedule of another rank', (m) => (m.decoder.inputs.beta.shape = ['B', 'T', 4, 1]), /decoder\.inputs\.beta\.shape must be \["B", "T", latent_dim\] \(a per-frame schedule\), got \["B","T",4,1\]/],
    ['seam smoothing without a sigma', (m) => (m.motion_steps = [{ name: 'seam_smoothing', half: 12 }]), /motion_steps\[0\]\.sigma must be a number of frames in \(0, 10\]/],
    ['seam smoothing half not whole', (m) => (m.motion_steps = [{ ...seams, half: 1.5 }]), /motion_steps\[0\]\.half/],
    ['entry count', (m) => m.film_bank.entries.pop(), /film_bank\.entries/],
    ['entry action out of range', (m) => (m.film_bank.entries[0].action = 9), /entries\[0\]\.action/],
    ['bank dim', (m) => (m.film_bank.dim = 7), /film_bank\.dim/],
    ['bank bytes', (m) => (m.files['film_bank.bin'].bytes = 3), /film_bank\.bin.*bytes/],
    ['bad sha', (m) => (m.files['decoder.onnx'].sha256 = 'xyz'), /sha256/],
    ['escaping path', (m) => (m.decoder.file = '../secret.onnx'), /decoder\.file must be a plain file name in the models folder/],
    ['other origin', (m) => (m.body.file = 'https://example.com/b.glb'), /body\.file must be a plain file name/],
    ['a backslash host', (m) => (m.decoder.file = '\\\\evil.example:8080\\models\\decoder.onnx'), /decoder\.file must be a plain file name .*got "\\\\\\\\evil/],
    ['a backslash parent', (m) => (m.film_bank.file = '..\\models\\film_bank.bin'), /film_bank\.file must be a plain file name/],
    ['length range', (m) => (m.decoder.length_range = [100, 10]), /length_range must have min <= max, got \[100, 10\]/],
    ['length range beyond the page', (m) => (m.decoder.length_range = [300, 400]), /decoder\.length_range \[300, 400\] must overlap the clip lengths the page offers, 40 to 120 frames/],
    ['length range too long', (m) => (m.decoder.length_range = [16, 1e9]), /decoder\.length_range\[1\] must be a whole number from 1 to 1200, got 1000000000/],
    ['fps out of range', (m) => (m.fps = 1e300), /fps must be a number from 1 to 240, got 1e\+300/],
    ['latent dim out of range', (m) => (m.decoder.latent_dim = 1e6), /decoder\.latent_dim must be a whole number from 1 to 4096/],
    ['rest joint far away', (m) => (m.skeleton.rest_joints_m[0] = [0, 1e9, 0]), /skeleton\.rest_joints_m\[0\] must be 3 numbers from -10 to 10/],
    ['foot lock smoothing of a billion frames', (m) => (m.motion_steps = [seams, { ...footLock, smooth_frames: 1_000_000_001 }]), /motion_steps\[1\]\.smooth_frames must be a whole number from 1 to 61, got 1000000001/],
    ['foot lock height of a kilometre', (m) => (m.motion_steps = [seams, { ...footLock, height_m: 1000 }]), /motion_steps\[1\]\.height_m must be a number from 0.001 to 1/],
    ['seam smoothing over a whole sequence', (m) => (m.motion_steps = [{ ...seams, half: 1e300 }]), /motion_steps\[0\]\.half must be a whole number from 1 to 60, got 1e\+300/],
    ['a file of terabytes', (m) => (m.files['decoder.onnx'].bytes = 2 ** 45), /files\["decoder\.onnx"\]\.bytes must be a whole number from 1 to 2147483648/],
    ['foot lock on an unknown joint', (m) => (m.motion_steps = [seams, { ...footLock, joints: ['left_toe'] }]), /motion_steps\[1\]\.joints\[0\] "left_toe" is not a skeleton joint/],
    ['foot lock height', (m) => (m.motion_steps = [seams, { ...footLock, height_m: -1 }]), /motion_steps\[1\]\.height_m/],
    ['foot lock speed', (m) => (m.motion_steps = [seams, { ...footLock, max_speed_ms: 'fast' }]), /motion_steps\[1\]\.max_speed_ms must be a positive number or null/],
    ['foot lock smoothing', (m) => (m.motion_steps = [seams, { ...footLock, smooth_frames: 2 }]), /motion_steps\[1\]\.smooth_frames must be odd/],
    ['no motion steps', (m) => delete m.motion_steps, /motion_steps must be a list/],
    ['a step the page does not run', (m) => (m.motion_steps = [{ name: 'grounding' }]), /motion_steps\[0\]\.name "grounding" is not a motion step this page runs \(seam_smoothing, foot_lock\)/],
    ['a step listed twice', (m) => (m.motion_steps = [seams, seams]), /motion_steps\[1\]\.name "seam_smoothing" is listed twice/],
  ];
  for (const [name, mutate, re] of breakers) {
    it(`rejects: ${name}`, () => {
      const m = mutable(makeManifest());
      mutate(m);
      const msg = codeOf(() => validateManifest(m));
      expect(msg).toMatch(/^manifest-invalid: manifest\.json: /);
      expect(msg).toMatch(re);
    });
  }

  // a manifest exported before every clip and sequence decoded on one clock in one pass
  const OLDER = / comes from a model exported by an older version, whose decoder this page no longer runs: re-export it with `python -m umcvae\.export`$/;
  const older: [string, (m: Record<string, any>) => void, string][] = [
    ['the clock restarts', (m) => (m.clock = { restart_every: 48, crossfade: 8, cyclic_actions: ['walk'] }), 'clock (the clock restarts)'],
    ['the state refresh', (m) => (m.state_refresh = { fraction: 0.5 }), 'state_refresh (the GRU state refresh)'],
    ['a clock input', (m) => (m.decoder.inputs.clock = { dtype: 'float32', shape: ['T', 3] }), 'decoder.inputs.clock (a decoder input besides z, gamma and beta)'],
    ['a GRU state input', (m) => (m.decoder.inputs.state = { dtype: 'float32', shape: [2, 'B', 4] }), 'decoder.inputs.state (a decoder input besides z, gamma and beta)'],
    ['a GRU state output', (m) => (m.decoder.state_output = { name: 'state_out', dtype: 'float32', shape: [2, 'B', 4] }), "decoder.state_output (the GRUs' state after the last frame)"],
  ];
  for (const [name, mutate, field] of older) {
    it(`rejects an older export: ${name}`, () => {
      const m = mutable(makeManifest());
      mutate(m);
      const msg = codeOf(() => validateManifest(m));
      expect(msg.startsWith(`manifest-invalid: manifest.json: ${field} comes from`)).toBe(true);
      expect(msg).toMatch(OLDER);
    });
  }

  it('rejects non-objects', () => {
    expect(codeOf(() => validateManifest(null))).toMatch(/manifest-invalid/);
    expect(codeOf(() => validateManifest([1]))).toMatch(/manifest-invalid/);
  });

  it('validates the committed manifest when it exists', () => {
    const path = 'public/models/manifest.json';
    if (!existsSync(path)) {
      console.log(`skipped: ${path} does not exist yet`);
      return;
    }
    const m = validateManifest(JSON.parse(readFileSync(path, 'utf8')));
    expect(m.actions.length).toBeGreaterThan(0);
  });
});

describe('displayName', () => {
  it('prefers the label and makes names readable', () => {
    expect(displayName({ id: 0, name: 'walk', label: 'Walking' })).toBe('Walking');
    expect(displayName({ id: 0, name: 'wave_left-hand' })).toBe('Wave left hand');
  });
});

describe('clipLengths', () => {
  const withDecoder = (d: Record<string, unknown>) => {
    const m = makeManifest();
    return validateManifest(JSON.parse(JSON.stringify({ ...m, decoder: { ...m.decoder, ...d } })));
  };
  it('offers the page lengths up to the longest window the decoder was trained on', () => {
    expect(clipLengths(withDecoder({ length_range: [16, 200], train_lengths: [64, 64] }))).toEqual([40, 64]);
    expect(clipLengths(withDecoder({ length_range: [16, 200], train_lengths: [32, 160] }))).toEqual([40, 120]);
    expect(clipLengths(withDecoder({ length_range: [16, 200], train_length: 64 }))).toEqual([40, 64]);
    expect(clipLengths(withDecoder({ length_range: [16, 90] }))).toEqual([40, 90]);
    // a decoder trained on short windows still gets the page's shortest length
    expect(clipLengths(withDecoder({ length_range: [16, 200], train_lengths: [16, 32] }))).toEqual([40, 40]);
  });
  it('offers up to the length its clips were measured to hold, where that is longer than its windows', () => {
    expect(clipLengths(withDecoder({ length_range: [16, 200], train_lengths: [64, 64], held_frames: 300 }))).toEqual([40, 120]);
    expect(clipLengths(withDecoder({ length_range: [16, 200], train_lengths: [64, 64], held_frames: 100 }))).toEqual([40, 100]);
    expect(clipLengths(withDecoder({ length_range: [16, 200], train_lengths: [64, 64], held_frames: 64 }))).toEqual([40, 64]);
    expect(() => withDecoder({ held_frames: 0 })).toThrow(/decoder\.held_frames must be a whole number from 1 to 1200, got 0/);
  });
  it('refuses training lengths that are not [shortest, longest]', () => {
    expect(() => withDecoder({ train_lengths: [64] })).toThrow(/decoder\.train_lengths must be \[shortest, longest\]/);
    expect(() => withDecoder({ train_lengths: [160, 32] })).toThrow(/decoder\.train_lengths must have shortest <= longest, got \[160, 32\]/);
  });
});
