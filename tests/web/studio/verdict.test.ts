import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import type { GeneratedMotions } from '../../../web/generator/client';
import { checkRecognizerActions, cutWindows, nearestRow, segmentsOf, validateRecognizerMeta, verdictText } from '../../../web/studio/verdict';

const metaJson = JSON.parse(readFileSync('public/models/recognizer/recognizer.json', 'utf8'));
const meta = validateRecognizerMeta(metaJson);

function motions(B: number, T: number, C = 5, sequence?: { start: number; frames: number }[]): GeneratedMotions {
  const data = new Float32Array(B * T * C).map((_, i) => i);
  const samples = Array.from({ length: B }, (_, i) => ({ action: 0, style: null, seed: 1, sampleIndex: i, film: [], ...(sequence ? { sequence: { segments: sequence.map((g) => ({ action: 0, style: null, entries: [], ...g })), seams: [], transition: 0, easing: 'linear' as const, frames: T } } : {}) }));
  return { dims: [B, T, C], data, samples, request: { action: 0, length: T, seed: 1, count: B }, decodeMs: 0, planMs: 0, runMs: 0 };
}

describe('the recogniser for the page', () => {
  it('reads the committed export: the shipped actions, one window per training clip, the real-to-real scale', () => {
    const manifest = JSON.parse(readFileSync('public/models/manifest.json', 'utf8'));
    expect(meta.classes).toEqual(manifest.actions.map((a: { name: string }) => a.name));
    expect(meta.featureDim).toBe(30);
    expect(meta.clips.length).toBe(meta.files.windows.bytes / 60);
    expect(meta.realToReal.median).toBeGreaterThan(0);
  });

  it('judges a model only in its own actions', () => {
    expect(() => checkRecognizerActions(meta, meta.classes, 'recognizer', '')).not.toThrow();
    const eighteen = [...meta.classes, 'bow', 'bye', 'byebye', 'dash', 'guide', 'walk-back', 'walk-left', 'walk-right'];
    expect(() => checkRecognizerActions(meta, eighteen, 'recognizer', 'bandai18')).toThrow(
      /recognizer: the recogniser's 10 actions are not this model's 18 \(in its order\); export the model's own with .*--out public\/models\/bandai18\/recognizer/);
    expect(() => checkRecognizerActions(meta, [...meta.classes].reverse(), 'recognizer', '')).toThrow(/10 actions are not this model's 10/);
  });

  it('refuses a damaged description, naming the field', () => {
    const bad = (patch: Record<string, unknown>) => () => validateRecognizerMeta({ ...metaJson, ...patch });
    expect(bad({ schema: 'x' })).toThrow(/recognizer\/recognizer\.json: schema must be "umcvae-recognizer\/1"/);
    expect(bad({ feature_dim: 31 })).toThrow(/windows\.bin must hold \d+ x 31 float16 values/);
    expect(bad({ real_to_real: { median: -1 } })).toThrow(/real_to_real must give median, p05 and p95/);
    expect(bad({ files: {} })).toThrow(/files\["recognizer\.onnx"\] must give bytes and a sha256/);
  });

  it('judges the whole clip, or each segment of a sequence with its X/Z from the segment\u2019s start', () => {
    expect(segmentsOf(motions(2, 10))).toEqual([[0, 10]]);
    const seq = motions(2, 10, 5, [{ start: 0, frames: 4 }, { start: 4, frames: 6 }]);
    expect(segmentsOf(seq)).toEqual([[0, 4], [4, 6]]);
    const w = cutWindows(seq, 4, 6);
    expect(w.length).toBe(2 * 6 * 5);
    // sample 1, first frame of the window: channels 0..1 as they are, X (C-3) and Z (C-1) zero, Y (C-2) kept
    const first = Array.from(w.subarray(30, 35));
    expect(first).toEqual([70, 71, 0, 73, 0]);
    expect(Array.from(cutWindows(seq, 0, 4).subarray(0, 5))).toEqual([0, 1, 2, 3, 4]);
  });

  it('finds the nearest window and writes one line per sample', () => {
    const table = new Float32Array([0, 0, 3, 4, 1, 1]);
    expect(nearestRow(new Float32Array([3, 3.5]), table, 2)).toEqual({ index: 1, distance: 0.5 });
    const text = verdictText([{ action: 'walk', confidence: 0.972, nearest: 'a', distance: 0.2 }, { action: 'run', confidence: 0.5, nearest: 'b', distance: 0.1 }], meta);
    expect(text).toBe(`recogniser: walk 97% → run 50% · nearest train clip b at 0.100 (real-to-real median ${meta.realToReal.median.toFixed(3)})`);
  });
});
