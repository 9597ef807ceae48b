import { describe, expect, it } from 'vitest';
import type { SequenceRecord } from '../../../web/generator/sequenceSpec';
import { buildExport } from '../../../web/io/exports';
import { motionDocument } from '../../../web/io/rawExport';
import { generated, manifest } from './fixtureManifest';

const record: SequenceRecord = {
  segments: [
    { action: 0, style: null, start: 0, frames: 3, entries: [0, 1] },
    { action: 1, style: 0, start: 3, frames: 4, entries: [2, 2] },
  ],
  seams: [{ frame: 3, width: 3 }],
  transition: 12,
  easing: 'smooth',
  frames: 7,
};

function sequenceMotions() {
  const m = generated(2, 7);
  return { ...m, samples: m.samples.map((s) => ({ ...s, film: [{ index: record.segments[0]!.entries[s.sampleIndex]!, weight: 1 }], sequence: record })) };
}

describe('sequence exports', () => {
  it('JSON records the segments, their frame ranges and the schedule', () => {
    const doc = motionDocument(sequenceMotions(), manifest) as Record<string, any>;
    expect(doc.dims).toEqual([2, 7, 147]);
    expect(doc.sequence.frames).toBe(7);
    expect(doc.sequence.segments.map((s: any) => [s.action, s.style, s.start, s.end])).toEqual([[manifest.actions[0]!.name, null, 0, 3], [manifest.actions[1]!.name, manifest.styles[0]!.name, 3, 7]]);
    expect(doc.sequence.segments[1].entries[0]).toEqual({ index: 2, clip: manifest.film_bank.entries[2]!.clip });
    expect(doc.sequence.schedule).toMatchObject({ transition: 12, easing: 'smooth', seams: [{ frame: 3, transition: 3 }] });
    expect(doc.sequence.schedule).not.toHaveProperty('state_refresh');
    expect(doc.sequence.schedule.seam_smoothing).toBeNull();
    const smoothed = motionDocument(sequenceMotions(), { ...manifest, motion_steps: [{ name: 'seam_smoothing', sigma: 2, half: 12 }] }) as Record<string, any>;
    expect(smoothed.sequence.schedule.seam_smoothing).toEqual({ sigma: 2, half: 12 });
    expect(doc.samples.map((s: any) => s.sequence_entries)).toEqual([[0, 2], [1, 2]]);
    expect(doc.samples[0].motion.length).toBe(7); // the whole sequence as one clip
  });

  it('files are named after the sequence, one clip each', async () => {
    const motions = sequenceMotions();
    const json = await buildExport('json', { motions, manifest });
    expect(json.filename).toMatch(/sequence/);
    const npy = await buildExport('npy', { motions, manifest });
    expect(npy.filename).toMatch(/sequence/);
  });
});
