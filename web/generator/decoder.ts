/**
 * The temporal decoder as an onnxruntime InferenceSession: inputs z [B, latent_dim] and gamma,
 * beta as per-frame FiLM schedules [B, T, latent_dim], float32 (a clip repeats its one row on every
 * frame, a sequence's schedule moves from segment to segment: schedule.ts); one output
 * [B, T, channels] float32 (its name from the manifest). T is the schedules' second axis: every
 * clip batch and every sequence decodes on one plain clock t = 0..T-1 in one session run.
 * The runtime module is passed in, so the same code runs in the worker (onnxruntime-web, wasm)
 * and in Node tests.
 */
import type * as OrtModule from 'onnxruntime-web';
import { GenerationError } from './errors';
import { checkGraph } from './graphCheck';
import type { Manifest } from './manifest';
import type { DecoderBatch } from './request';

const RUNTIME_WASM = 'ort-wasm-simd-threaded.wasm';

export type Ort = Pick<typeof OrtModule, 'InferenceSession' | 'Tensor'>;

export interface MotionTensor {
  /** [count, T, channels] */
  readonly dims: readonly [number, number, number];
  readonly data: Float32Array;
}

/**
 * Which file a failed InferenceSession.create blames: onnxruntime's own WebAssembly runtime when
 * no backend would start, else the model (whose size and sha256 were checked on download: the
 * runtime rejected an intact file).
 */
function openFailure(err: unknown, modelFile: string): GenerationError {
  const detail = err instanceof Error ? err.message : String(err);
  if (/no available backend/i.test(detail)) {
    return new GenerationError('wasm-unsupported', `onnxruntime's WebAssembly runtime (${RUNTIME_WASM}) could not start in this browser: ${detail}`);
  }
  return new GenerationError('file-unreadable', `${modelFile} could not be opened by onnxruntime: ${detail}`);
}

/** [B, D] rows -> [B, T, D]: each sample's row on every frame. */
export function repeatOverFrames(rows: Float32Array, batch: number, frames: number, d: number): Float32Array {
  const out = new Float32Array(batch * frames * d);
  for (let b = 0; b < batch; b++) {
    const row = rows.subarray(b * d, (b + 1) * d);
    for (let t = 0; t < frames; t++) out.set(row, (b * frames + t) * d);
  }
  return out;
}

export class Decoder {
  private constructor(
    private readonly ort: Ort,
    private readonly session: OrtModule.InferenceSession,
    private readonly manifest: Manifest,
  ) {}

  static async create(ort: Ort, modelBytes: Uint8Array, manifest: Manifest): Promise<Decoder> {
    let session: OrtModule.InferenceSession;
    try {
      session = await ort.InferenceSession.create(modelBytes, {
        executionProviders: ['wasm'],
        graphOptimizationLevel: 'all',
      });
    } catch (err) {
      throw openFailure(err, manifest.decoder.file);
    }
    try {
      checkGraph(session, manifest);
    } catch (err) {
      await session.release();
      throw err;
    }
    return new Decoder(ort, session, manifest);
  }

  /**
   * Decodes one batch in a single session run: gamma and beta one row per sample [B, D] (repeated
   * over the frames) or per-frame schedules [B, T, D].
   */
  async run(batch: DecoderBatch): Promise<MotionTensor> {
    const d = this.manifest.decoder.latent_dim;
    const { Tensor } = this.ort;
    const rows = batch.batch * d;
    const frames = batch.batch * batch.length * d;
    const film = (name: string, v: Float32Array) => {
      if (v.length !== rows && v.length !== frames) {
        throw new GenerationError('bad-request', `${name} has ${v.length} values: one row per sample [${batch.batch}, ${d}] or one per frame [${batch.batch}, ${batch.length}, ${d}] gives ${rows} or ${frames}`);
      }
      return new Tensor('float32', v.length === frames ? v : repeatOverFrames(v, batch.batch, batch.length, d), [batch.batch, batch.length, d]);
    };
    if (batch.z.length !== rows) throw new GenerationError('bad-request', `z has ${batch.z.length} values, [${batch.batch}, ${d}] gives ${rows}`);
    const feeds = {
      z: new Tensor('float32', batch.z, [batch.batch, d]),
      gamma: film('gamma', batch.gamma),
      beta: film('beta', batch.beta),
    };
    let out: OrtModule.InferenceSession.OnnxValueMapType;
    try {
      out = await this.session.run(feeds);
    } catch (err) {
      throw GenerationError.wrap(err, 'inference-failed', 'the decoder failed');
    }
    const tensor = out[this.manifest.decoder.output.name];
    const channels = this.manifest.pose.channels;
    const dims = tensor?.dims ?? [];
    if (!tensor || tensor.type !== 'float32' || dims.length !== 3 || dims[0] !== batch.batch || dims[1] !== batch.length || dims[2] !== channels) {
      throw new GenerationError(
        'inference-failed',
        `the decoder returned ${tensor?.type ?? 'nothing'} [${dims.join(', ')}], expected float32 [${batch.batch}, ${batch.length}, ${channels}]`,
      );
    }
    const data = tensor.data as Float32Array;
    for (let i = 0; i < data.length; i++) {
      if (!Number.isFinite(data[i] as number)) throw new GenerationError('inference-failed', 'the decoder produced a non-finite value');
    }
    // The page gets the buffer by transfer: a view into the runtime's memory is copied out first,
    // an output that owns its whole buffer (onnxruntime-web's usual) goes as it is.
    const owned = data.byteOffset === 0 && data.byteLength === data.buffer.byteLength && data.buffer instanceof ArrayBuffer;
    return { dims: [batch.batch, batch.length, channels], data: owned ? data : new Float32Array(data) };
  }

  async release(): Promise<void> {
    await this.session.release();
  }
}
