/**
 * Decoding a sequence request: its per-frame schedules (schedule.ts) decoded in ONE decoder run on
 * one clock t = 0..T-1. The motion steps (the seam smoothing among them) run on the page's side
 * (web/motion/run).
 */
import type { FilmBank } from './bank';
import type { MotionTensor } from './decoder';
import type { Manifest } from './manifest';
import type { DecoderBatch, GenerateRequest, SampleInfo } from './request';
import { planSequence } from './schedule';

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
  return { motion, samples: batch.samples, planMs };
}
