/**
 * Decoding a sequence request: its per-frame schedules (schedule.ts) decoded in ONE decoder run on
 * one clock t = 0..T-1, then smoothed at the seams when the manifest asks for it (seamSmoothing.ts).
 */
import type { FilmBank } from './bank';
import type { MotionTensor } from './decoder';
import type { Manifest } from './manifest';
import type { DecoderBatch, GenerateRequest, SampleInfo } from './request';
import { planSequence } from './schedule';
import { smoothSeams } from './seamSmoothing';

export interface SequenceDecoder {
  run(batch: DecoderBatch): Promise<MotionTensor>;
}

export interface DecodedSequence {
  readonly motion: MotionTensor;
  readonly samples: readonly SampleInfo[];
  /** ms spent planning (the rest of the time is the decoder) */
  readonly planMs: number;
}

export async function decodeSequence(decoder: SequenceDecoder, manifest: Manifest, bank: FilmBank, req: GenerateRequest): Promise<DecodedSequence> {
  const t0 = performance.now();
  const batch = planSequence(manifest, bank, req);
  const planMs = performance.now() - t0;
  const motion = await decoder.run(batch);
  if (manifest.seam_smoothing) smoothSeams(motion, batch.sequence.segments.map((s) => s.frames), manifest.seam_smoothing);
  return { motion, samples: batch.samples, planMs };
}
