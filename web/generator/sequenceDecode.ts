/**
 * Decoding a sequence request: the per-frame schedules (schedule.ts) decoded in pieces with the
 * state refresh over the transitions when the manifest asks for it (stateRefresh.ts), else in one
 * decoder run, then smoothed at the seams when the manifest asks for it (seamSmoothing.ts); a
 * decoder that takes no schedules decodes each segment alone and the parts are
 * joined (stitch.ts).
 */
import type { FilmBank } from './bank';
import type { MotionTensor } from './decoder';
import type { Manifest } from './manifest';
import { latentFromSeed } from './prng';
import type { DecoderBatch, GenerateRequest, SampleInfo } from './request';
import { planSequence, segmentEntries, sequenceRecord, validateSequenceRequest } from './schedule';
import { smoothSeams } from './seamSmoothing';
import { decodeRefreshed, type PieceDecoder } from './stateRefresh';
import { stitchSegments } from './stitch';

export interface SequenceDecoder extends Partial<PieceDecoder> {
  readonly takesSchedules: boolean;
  run(batch: DecoderBatch): Promise<MotionTensor>;
}

export interface DecodedSequence {
  readonly motion: MotionTensor;
  readonly samples: readonly SampleInfo[];
  /** ms spent planning (the rest of the time is the decoder) */
  readonly planMs: number;
  /** 'schedule': one pass; 'segments': decoded one by one and joined */
  readonly mode: 'schedule' | 'segments';
}

export async function decodeSequence(decoder: SequenceDecoder, manifest: Manifest, bank: FilmBank, req: GenerateRequest): Promise<DecodedSequence> {
  const t0 = performance.now();
  if (decoder.takesSchedules) {
    const batch = planSequence(manifest, bank, req);
    const planMs = performance.now() - t0;
    const fraction = manifest.state_refresh?.fraction ?? 0;
    const motion = fraction > 0 && decoder.runPiece && decoder.stateShape
      ? await decodeRefreshed(decoder as PieceDecoder, manifest, bank, batch, fraction)
      : await decoder.run(batch);
    if (manifest.seam_smoothing) smoothSeams(motion, batch.sequence.segments.map((s) => s.frames), manifest.seam_smoothing);
    return { motion, samples: batch.samples, planMs, mode: 'schedule' };
  }
  const seq = validateSequenceRequest(manifest, req);
  const entries = segmentEntries(manifest, req, seq);
  const record = sequenceRecord(manifest, seq, entries);
  const d = manifest.decoder.latent_dim;
  const B = req.count;
  const z = new Float32Array(B * d);
  for (let i = 0; i < B; i++) z.set(latentFromSeed(req.seed, i, d), i * d);
  const samples: SampleInfo[] = record.segments[0]
    ? Array.from({ length: B }, (_, i) => ({ action: record.segments[0]!.action, style: record.segments[0]!.style, seed: req.seed, sampleIndex: i, film: [{ index: entries[i]![0]!, weight: 1 }], sequence: record }))
    : [];
  let planMs = performance.now() - t0;
  const parts: Float32Array[] = [];
  for (let k = 0; k < record.segments.length; k++) {
    const p0 = performance.now();
    const gamma = new Float32Array(B * d);
    const beta = new Float32Array(B * d);
    for (let i = 0; i < B; i++) {
      const f = bank.film(entries[i]![k]!);
      gamma.set(f.gamma, i * d);
      beta.set(f.beta, i * d);
    }
    planMs += performance.now() - p0;
    const part = await decoder.run({ batch: B, length: record.segments[k]!.frames, z, gamma, beta, samples });
    parts.push(part.data);
  }
  const channels = manifest.pose.channels;
  const data = stitchSegments(parts, record.segments.map((s) => s.frames), B, channels, record.seams, record.easing);
  return { motion: { dims: [B, record.frames, channels], data }, samples, planMs, mode: 'segments' };
}
