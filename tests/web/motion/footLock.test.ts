/**
 * The foot lock (web/motion/footLock.ts): the same root as umcvae.motion.foot_lock on the decoder's parity
 * goldens (tests/fixtures/parity, written by `python -m umcvae.parity`), and what it does on a
 * gliding foot.
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { footLockOffsets, lockFeet } from '../../../web/motion/footLock';
import { stepSettings } from '../../../web/motion/run';
import { decodeFloat32LE } from '../../../web/generator/float16';
import { validateManifest } from '../../../web/generator/manifest';

const fixtures = 'tests/fixtures/parity';
const manifestPath = 'public/models/manifest.json';
const present = existsSync(join(fixtures, 'index.json')) && existsSync(manifestPath);

function f32(file: string): Float32Array {
  const bytes = readFileSync(join(fixtures, file));
  return decodeFloat32LE(new Uint8Array(bytes), bytes.byteLength / 4);
}

describe.skipIf(!present)('foot lock parity with umcvae.motion.foot_lock', () => {
  const manifest = present ? validateManifest(JSON.parse(readFileSync(manifestPath, 'utf8'))) : null;
  const cases = present ? (JSON.parse(readFileSync(join(fixtures, 'index.json'), 'utf8')) as
    { name: string; B: number; T: number; motion: string; foot_lock_root: string }[]) : [];

  it('the committed manifest has a foot lock', () => {
    expect(stepSettings(manifest!.motion_steps, 'foot_lock')?.joints).toEqual(['left_foot', 'right_foot']);
  });

  for (const c of cases) {
    it(`${c.name}: the locked root within 1e-4 m of the Python golden`, () => {
      const m = manifest!;
      const data = f32(c.motion);
      const before = data.slice();
      const C = m.pose.channels;
      const skeleton = { joints: m.skeleton.joints, parents: m.skeleton.parents, restJoints: m.skeleton.rest_joints_m.flat(), rot6d: m.pose.rot6d };
      const largest = lockFeet(data, [c.B, c.T, C], skeleton, stepSettings(m.motion_steps, 'foot_lock')!, m.fps);
      const golden = f32(c.foot_lock_root);
      let err = 0;
      let changedRotations = 0;
      for (let i = 0; i < c.B * c.T; i++) {
        for (let k = 0; k < 3; k++) err = Math.max(err, Math.abs((data[i * C + C - 3 + k] as number) - (golden[3 * i + k] as number)));
        for (let k = 0; k < C - 3; k++) if (data[i * C + k] !== before[i * C + k]) changedRotations++;
      }
      expect(err).toBeLessThan(1e-4);
      expect(changedRotations).toBe(0);
      expect(largest).toBeGreaterThan(0.1); // the lock does engage on these motions
    });
  }
});

describe('footLockOffsets', () => {
  // two joints, both feet; the body glides along Z at 6 cm a frame; foot 0 is down for 20 frames, then foot 1
  function glide(frames = 40): Float64Array {
    const p = new Float64Array(frames * 2 * 3);
    for (let t = 0; t < frames; t++) {
      for (let f = 0; f < 2; f++) {
        p[(t * 2 + f) * 3 + 2] = 0.06 * t;
        p[(t * 2 + f) * 3 + 1] = (f === 0) === (t < 20) ? 0.02 : 0.2;
      }
    }
    return p;
  }
  const exact = { height_m: 0.05, max_speed_ms: null, smooth_frames: 1 };

  it('pins the planted foot exactly with no smoothing', () => {
    const off = footLockOffsets(glide(), 40, 2, [0, 1], exact, 20);
    expect(off[0]).toBe(0);
    expect(off[2 * 19 + 1]).toBeCloseTo(-0.06 * 19, 12); // foot 0 held for its 20 frames
    expect(off[2 * 20 + 1]).toBeCloseTo(-0.06 * 19, 12); // the change-over pair: no foot down in both frames
    expect(off[2 * 39 + 1]).toBeCloseTo(-0.06 * 38, 12);
  });

  it('leaves the root alone when the feet are up or faster than the limit', () => {
    const up = glide().map((v, i) => (i % 3 === 1 ? v + 0.5 : v));
    expect(footLockOffsets(up, 40, 2, [0, 1], exact, 20).every((v) => v === 0)).toBe(true);
    expect(footLockOffsets(glide(), 40, 2, [0, 1], { ...exact, max_speed_ms: 1 }, 20).every((v) => v === 0)).toBe(true);
  });

  it('smooths the correction with a centred moving average', () => {
    const e = footLockOffsets(glide(), 40, 2, [0, 1], exact, 20);
    const s = footLockOffsets(glide(), 40, 2, [0, 1], { ...exact, smooth_frames: 3 }, 20);
    const step = (o: Float64Array, t: number) => (o[2 * (t + 1) + 1] as number) - (o[2 * t + 1] as number);
    expect(step(s, 19)).toBeCloseTo((step(e, 18) + step(e, 19) + step(e, 20)) / 3, 12);
    expect(step(s, 0)).toBeCloseTo((2 * step(e, 0) + step(e, 1)) / 3, 12); // the edge repeated
  });
});
