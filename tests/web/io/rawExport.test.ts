import { describe, expect, it } from 'vitest';
import { RAW_FORMAT, motionDocument, motionJson, motionNpy } from '../../../web/io/rawExport';
import { generated, manifest } from './fixtureManifest';

describe('rawExport', () => {
  it('JSON carries the layout, skeleton, parameters, model hashes and the exact float32 poses', () => {
    const motions = generated(2, 5);
    const text = motionJson(motions, manifest, { shareUrl: 'https://x.example/#a=walk&seed=42' });
    const doc = JSON.parse(text);
    expect(doc.format).toBe(RAW_FORMAT);
    expect(doc.dims).toEqual([2, 5, 147]);
    expect(doc.fps).toBe(20);
    expect(doc.pose.rot6d).toBe('columns');
    expect(doc.pose.translation.units).toBe('m');
    expect(doc.skeleton.parents).toEqual(manifest.skeleton.parents);
    expect(doc.request).toMatchObject({ action: 'walk', seed: 42, length: 5, count: 2 });
    expect(doc.model).toEqual({ checkpoint_sha256: 'c'.repeat(64), decoder_sha256: 'd'.repeat(64), film_bank_sha256: 'b'.repeat(64), trained: true });
    expect(doc.data.license).toBe('CC BY-NC 4.0');
    expect(doc.license).toMatch(/non-commercial/);
    expect(doc.share_url).toBe('https://x.example/#a=walk&seed=42');
    expect(doc.created_at).toBeUndefined();
    expect(doc.samples[1].film).toEqual([
      { index: 1, weight: 0.75, action: 'walk', style: 'elderly', clip: 'dataset-2_walk_elderly_001', start: 0 },
      { index: 2, weight: 0.25, action: 'run', style: 'active', clip: 'dataset-2_run_active_002', start: 4 },
    ]);
    expect(doc.samples[0]).toMatchObject({ index: 0, action: 'walk', style: null, seed: 42, sample_index: 0 });
    for (let i = 0; i < 2; i++) {
      const m: number[][] = doc.samples[i].motion;
      expect(m.length).toBe(5);
      for (let t = 0; t < 5; t++) {
        expect(m[t]!.length).toBe(147);
        for (let c = 0; c < 147; c++) expect(Math.fround(m[t]![c]!)).toBe(motions.data[(i * 5 + t) * 147 + c]);
      }
    }
    // one frame per line
    expect(text.split('\n').filter((l) => l.trim().startsWith('[')).length).toBeGreaterThanOrEqual(10);
    expect(motionDocument(motions, manifest)).not.toHaveProperty('share_url');
    // the decoder's own motion: no step recorded; a locked one records the steps and settings it used
    expect(doc.foot_lock).toBeNull();
    expect(doc.motion_steps).toEqual([]);
    const footLock = { name: 'foot_lock', joints: ['left_foot', 'right_foot'], height_m: 0.05, max_speed_ms: null, smooth_frames: 3 } as const;
    const locked = motionDocument({ ...motions, steps: [footLock] }, manifest) as Record<string, any>;
    expect(locked.foot_lock).toEqual(footLock);
    expect(locked.motion_steps).toEqual([footLock]);
  });

  it('.npy holds [count, T, 147] float32 in C order', () => {
    const motions = generated(3, 4);
    const npy = motionNpy(motions);
    const headerLen = npy[8]! | (npy[9]! << 8);
    const header = String.fromCharCode(...npy.slice(10, 10 + headerLen));
    expect(header).toContain("'shape': (3, 4, 147)");
    expect(header).toContain("'descr': '<f4'");
    expect(header).toContain("'fortran_order': False");
    const values = new Float32Array(npy.slice(10 + headerLen).buffer);
    expect(values).toEqual(motions.data);
  });

  it('refuses inconsistent input', () => {
    const m = generated(2, 3);
    expect(() => motionNpy({ ...m, dims: [2, 4, 147] })).toThrow(/do not match/);
    expect(() => motionJson({ ...m, samples: m.samples.slice(1) }, manifest)).toThrow(/sample records/);
  });
});
