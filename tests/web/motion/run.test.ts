/**
 * web/motion/run.ts: the steps in the manifest's order, each only where it acts; and the end-to-end
 * golden (tests/fixtures/parity/motion_run.json, written by `python -m umcvae.parity` with
 * umcvae.motion.run): a clip and a sequence through every step of the committed manifest.
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { decodeFloat32LE } from '../../../web/generator/float16';
import { validateManifest } from '../../../web/generator/manifest';
import { run, stepSettings, validateMotionSteps, type MotionStep } from '../../../web/motion/run';
import type { MotionBody } from '../../../web/motion/step';

const fixtures = process.env.UMCVAE_PARITY_DIR ?? 'tests/fixtures/parity';
const manifestPath = 'public/models/manifest.json';
const golden = join(fixtures, 'motion_run.json');
const present = existsSync(golden) && existsSync(manifestPath);

function f32(file: string, n: number): Float32Array {
  return decodeFloat32LE(new Uint8Array(readFileSync(join(fixtures, file))), n);
}

const seams = { name: 'seam_smoothing', sigma: 2, half: 12 } as const;
const noBody: MotionBody = { skeleton: { joints: [], parents: [], restJoints: [], rot6d: 'columns' }, fps: 20 };

describe('run', () => {
  it('applies nothing without steps, and a clip has no seams to smooth', () => {
    const data = new Float32Array(2 * 30 * 9).map((_, i) => Math.sin(i));
    const before = data.slice();
    expect(run({ dims: [2, 30, 9], data }, { segments: null, footLock: true }, [], noBody)).toEqual([]);
    expect(run({ dims: [2, 30, 9], data }, { segments: null, footLock: false }, [seams], noBody)).toEqual([]);
    expect(run({ dims: [2, 30, 9], data }, { segments: [30], footLock: false }, [seams], noBody)).toEqual([]);
    expect(Array.from(data)).toEqual(Array.from(before));
    expect(run({ dims: [2, 30, 9], data }, { segments: [15, 15], footLock: false }, [seams], noBody)).toEqual([seams]);
    expect(data[15 * 9]).not.toBe(before[15 * 9]);
  });

  it('checks the manifest\'s list and finds a step by name', () => {
    const steps = validateMotionSteps([seams], ['pelvis']);
    expect(stepSettings(steps, 'seam_smoothing')).toEqual(seams);
    expect(stepSettings(steps, 'foot_lock')).toBeUndefined();
  });
});

describe.skipIf(!present)('run against umcvae.motion.run (motion_run.json)', () => {
  const manifest = present ? validateManifest(JSON.parse(readFileSync(manifestPath, 'utf8'))) : (null as never);
  const c = present ? (JSON.parse(readFileSync(golden, 'utf8')) as {
    motion_steps: MotionStep[]; fps: number;
    clip: Case; sequence: Case;
  }) : (null as never);
  interface Case { motion: string; B: number; T: number; segments: number[] | null; out: string }

  it('the golden was written with the committed manifest\'s steps', () => {
    expect(c.motion_steps).toEqual(manifest.motion_steps);
    expect(manifest.motion_steps.map((s) => s.name)).toEqual(['seam_smoothing', 'foot_lock']);
  });

  for (const key of ['clip', 'sequence'] as const) {
    it(`${key}: every step on, within 1e-4 of Python's run`, () => {
      const e = c[key];
      const C = manifest.pose.channels;
      const data = f32(e.motion, e.B * e.T * C);
      const decoded = data.slice();
      const body: MotionBody = {
        fps: c.fps,
        skeleton: { joints: manifest.skeleton.joints, parents: manifest.skeleton.parents, restJoints: manifest.skeleton.rest_joints_m.flat(), rot6d: manifest.pose.rot6d },
      };
      const applied = run({ dims: [e.B, e.T, C], data }, { segments: e.segments, footLock: true }, manifest.motion_steps, body);
      expect(applied.map((s) => s.name)).toEqual(key === 'clip' ? ['foot_lock'] : ['seam_smoothing', 'foot_lock']);
      const want = f32(e.out, e.B * e.T * C);
      let max = 0;
      let moved = 0;
      for (let i = 0; i < data.length; i++) {
        max = Math.max(max, Math.abs(data[i]! - want[i]!));
        moved = Math.max(moved, Math.abs(decoded[i]! - want[i]!));
      }
      console.log(`motion run ${key}: max abs diff ${max.toExponential(2)}`);
      expect(max).toBeLessThanOrEqual(1e-4);
      expect(moved).toBeGreaterThan(1e-3); // the steps did act
    });
  }
});
