/**
 * The root continuation (web/generator/rootContinuation.ts): the same root as
 * umcvae.root_continuation on the parity golden decoded on a restarting clock, and what it does
 * to a walk the decoder sends back at each restart (the cases of tests/python/test_root_continuation.py).
 */
import { describe, expect, it } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { clipClock, restartClock } from '../../../web/generator/clock';
import { decodeFloat32LE } from '../../../web/generator/float16';
import { blendWindows, continueRoot } from '../../../web/generator/rootContinuation';

const J = 24;
const C = J * 6 + 3;
const Z = 6 * J + 2;

function walkThatRestarts(frames = 120, speed = 0.06): { data: Float32Array; clock: Float32Array } {
  const clock = restartClock(clipClock(frames), 40, 12);
  const data = new Float32Array(frames * C);
  for (let t = 0; t < frames; t++) {
    const w = clock[3 * t + 2] as number;
    const local = (clock[3 * t] as number) * (1 - w) + (clock[3 * t + 1] as number) * w;
    data.set([1, 0, 0, 0, 1, 0], t * C);
    data[t * C + Z] = speed * local;
    data[t * C + Z - 1] = 0.02 * Math.sin(local);
    for (let k = 6; k < 6 * J; k++) data[t * C + k] = Math.sin(t * 0.3 + k);
  }
  return { data, clock };
}

describe('continueRoot', () => {
  it('changes nothing without blends', () => {
    const { data } = walkThatRestarts();
    const copy = data.slice();
    continueRoot(copy, [1, 120, C], clipClock(120), J);
    expect(copy).toEqual(data);
  });

  it('walks a root on that the decoder sends back at each restart', () => {
    const { data, clock } = walkThatRestarts();
    expect(blendWindows(clock)).toEqual([[40, 52], [80, 92]]);
    const out = data.slice();
    continueRoot(out, [1, 120, C], clock, J);
    let least = Infinity;
    let most = 0;
    let own = 0;
    for (let t = 1; t < 120; t++) {
      least = Math.min(least, (out[t * C + Z] as number) - (out[(t - 1) * C + Z] as number));
      most = Math.max(most, (out[t * C + Z] as number) - (out[(t - 1) * C + Z] as number));
      if (t < 40) own = Math.max(own, (data[t * C + Z] as number) - (data[(t - 1) * C + Z] as number));
    }
    expect(least).toBeGreaterThan(0.03);
    expect(most).toBeLessThanOrEqual(1.05 * own); // no step beyond the walk's own: no lurch
    expect(Math.abs((out[119 * C + Z] as number) - 0.06 * 119)).toBeLessThan(0.2);
    for (let t = 0; t < 120; t++) {
      for (let k = 6; k < 6 * J; k++) expect(out[t * C + k]).toBe(data[t * C + k]);
      expect(out[t * C + Z - 1]).toBe(data[t * C + Z - 1]); // the height
    }
  });

  it('refuses a clock of another length', () => {
    const { data, clock } = walkThatRestarts();
    expect(() => continueRoot(data, [1, 120, C], clock.slice(0, 180), J)).toThrow(/the clock has 60 frames/);
  });
});

const fixtures = 'tests/fixtures/parity';
const present = existsSync(join(fixtures, 'index.json'));
const f32 = (file: string) => {
  const bytes = readFileSync(join(fixtures, file));
  return decodeFloat32LE(new Uint8Array(bytes), bytes.byteLength / 4);
};

describe.skipIf(!present)('root continuation parity with umcvae.root_continuation', () => {
  const cases = present ? (JSON.parse(readFileSync(join(fixtures, 'index.json'), 'utf8')) as
    { name: string; B: number; T: number; motion: string; clock?: string; root_continued?: string }[]) : [];
  const withClock = cases.filter((c) => c.clock && c.root_continued);

  it('has a golden decoded on a clock with a blend', () => {
    expect(withClock.length).toBeGreaterThan(0);
  });

  for (const c of withClock) {
    it(`${c.name}: the root within 1e-4 of the Python golden`, () => {
      const data = f32(c.motion);
      const channels = data.length / (c.B * c.T);
      continueRoot(data, [c.B, c.T, channels], f32(c.clock!), (channels - 3) / 6);
      const golden = f32(c.root_continued!);
      let max = 0;
      for (let i = 0; i < c.B * c.T; i++) {
        for (let k = 0; k < 9; k++) {
          const ch = k < 6 ? k : channels - 3 + (k - 6);
          max = Math.max(max, Math.abs((data[i * channels + ch] as number) - (golden[i * 9 + k] as number)));
        }
      }
      expect(max).toBeLessThanOrEqual(1e-4);
    });
  }
});
