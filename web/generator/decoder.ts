/**
 * The temporal decoder as an onnxruntime InferenceSession: inputs z [B, latent_dim], gamma and beta
 * as per-frame schedules [B, T, latent_dim] (a decoder exported before schedules existed takes
 * [B, latent_dim]; the manifest says which) float32, and clock [T, 3] float32 (each frame's time
 * encoding as (t, t_next, w): (1 - w) TE(t) + w TE(t_next); a clip is (t, t, 0), a sequence's
 * comes from schedule.ts's segmentClock), and where the GRUs start: state [L, B, H], state_z [B, latent_dim],
 * pull [1] ((1 - pull) state + pull start_state(state_z); a clip: zeros, its first frame's z', 1);
 * outputs [B, T, channels] and the GRUs' last state [L, B, H] float32 (names from the manifest). A
 * batch with one (gamma, beta) row per sample is repeated over its frames when the decoder takes schedules.
 * The runtime module is passed in, so the same code runs in the worker (onnxruntime-web, wasm)
 * and in Node tests.
 */
import type * as OrtModule from 'onnxruntime-web';
import { clipClock } from './clock';
import { GenerationError } from './errors';
import { checkGraph } from './graphCheck';
import type { Manifest } from './manifest';
import type { DecoderBatch } from './request';
import { continueRoot } from './rootContinuation';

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

/** Where a piece's GRUs start: (1 - pull) state + pull start_state(stateZ). */
export interface PieceStart {
  /** [layers, B, hidden] */
  readonly state: Float32Array;
  /** the modulated latent z' [B, latent_dim] whose start state the GRUs are pulled toward */
  readonly stateZ: Float32Array;
  readonly pull: number;
}

/** z' = gamma * z + beta for d channels: gamma from g, beta from b, z from z0, written at out[o..o+d). */
export function modulateInto(out: Float32Array, o: number, gamma: ArrayLike<number>, g: number, beta: ArrayLike<number>, b: number,
  z: ArrayLike<number>, z0: number, d: number): void {
  for (let j = 0; j < d; j++) out[o + j] = (gamma[g + j] as number) * (z[z0 + j] as number) + (beta[b + j] as number);
}

/** A clip's start: zeros, pulled all the way to the start state of its first frame's z'. */
function clipStart(batch: DecoderBatch, d: number, perFrame: boolean, layers: number, hidden: number): PieceStart {
  const stateZ = new Float32Array(batch.batch * d);
  for (let b = 0; b < batch.batch; b++) {
    const o = perFrame ? b * batch.length * d : b * d;
    modulateInto(stateZ, b * d, batch.gamma, o, batch.beta, o, batch.z, b * d, d);
  }
  return { state: new Float32Array(layers * batch.batch * hidden), stateZ, pull: 1 };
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

  /** Whether the decoder's gamma and beta are per-frame schedules [B, T, D] (the manifest says). */
  get takesSchedules(): boolean {
    return this.manifest.decoder.inputs.gamma?.shape.length === 3;
  }

  /** The GRU state's [layers, hidden] (the state input is [layers, B, hidden]). */
  get stateShape(): readonly [number, number] {
    const shape = this.manifest.decoder.inputs.state?.shape ?? [];
    return [shape[0] as number, shape[2] as number];
  }

  /** Decodes one batch in a single session run, the root carried across the clock's blends. */
  async run(batch: DecoderBatch): Promise<MotionTensor> {
    const { motion } = await this.runPiece(batch);
    // the root carried across the clock's blends (a sequence's transitions, a cyclic clip's restarts)
    if (this.manifest.pose.rot6d === 'columns') continueRoot(motion.data, motion.dims, batch.clock ?? clipClock(batch.length), this.manifest.skeleton.joints.length);
    return motion;
  }

  /**
   * One session run, the motion as decoded (no root continuation) and the GRUs' state after its
   * last frame. The GRUs start from (1 - pull) state + pull start_state(stateZ); without `start`,
   * a clip's start: zeros, the first frame's z' = gamma * z + beta, pull 1.
   */
  async runPiece(batch: DecoderBatch, start?: PieceStart): Promise<{ motion: MotionTensor; state: Float32Array }> {
    const d = this.manifest.decoder.latent_dim;
    const { Tensor } = this.ort;
    const perFrame = batch.gamma.length === batch.batch * batch.length * d;
    if (perFrame && !this.takesSchedules) {
      throw new GenerationError('bad-request', `${this.manifest.decoder.file} takes one (gamma, beta) row per sample, not a per-frame schedule`);
    }
    const film = (rows: Float32Array) =>
      this.takesSchedules
        ? new Tensor('float32', perFrame ? rows : repeatOverFrames(rows, batch.batch, batch.length, d), [batch.batch, batch.length, d])
        : new Tensor('float32', rows, [batch.batch, d]);
    const clock = batch.clock ?? clipClock(batch.length);
    if (clock.length !== batch.length * 3) throw new GenerationError('bad-request', `the clock has ${clock.length / 3} frames, the batch ${batch.length}`);
    const [layers, hidden] = this.stateShape;
    const from = start ?? clipStart(batch, d, perFrame, layers, hidden);
    if (from.state.length !== layers * batch.batch * hidden || from.stateZ.length !== batch.batch * d) {
      throw new GenerationError('bad-request', `the GRU state must be [${layers}, ${batch.batch}, ${hidden}] and state_z [${batch.batch}, ${d}]`);
    }
    const feeds = {
      z: new Tensor('float32', batch.z, [batch.batch, d]),
      gamma: film(batch.gamma),
      beta: film(batch.beta),
      clock: new Tensor('float32', clock, [batch.length, 3]),
      state: new Tensor('float32', from.state, [layers, batch.batch, hidden]),
      state_z: new Tensor('float32', from.stateZ, [batch.batch, d]),
      pull: new Tensor('float32', new Float32Array([from.pull]), [1]),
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
    const stateOut = out[this.manifest.decoder.state_output.name];
    if (!stateOut || stateOut.type !== 'float32' || (stateOut.data as Float32Array).length !== layers * batch.batch * hidden) {
      throw new GenerationError('inference-failed', `the decoder returned no GRU state ${this.manifest.decoder.state_output.name} [${layers}, ${batch.batch}, ${hidden}]`);
    }
    const data = tensor.data as Float32Array;
    for (let i = 0; i < data.length; i++) {
      if (!Number.isFinite(data[i] as number)) throw new GenerationError('inference-failed', 'the decoder produced a non-finite value');
    }
    // The page gets the buffer by transfer: a view into the runtime's memory is copied out first,
    // an output that owns its whole buffer (onnxruntime-web's usual) goes as it is.
    const owned = data.byteOffset === 0 && data.byteLength === data.buffer.byteLength && data.buffer instanceof ArrayBuffer;
    const motion: MotionTensor = { dims: [batch.batch, batch.length, channels], data: owned ? data : new Float32Array(data) };
    return { motion, state: new Float32Array(stateOut.data as Float32Array) };
  }

  async release(): Promise<void> {
    await this.session.release();
  }
}
