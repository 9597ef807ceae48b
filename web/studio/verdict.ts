/**
 * The recogniser's verdict on each sample (public/models/recognizer, written by
 * `python -m umcvae.evaluate.export_recognizer`): its top action and confidence (the softmax of
 * the evaluation's recognizer; each segment's in a sequence), and the nearest training clip in
 * the recogniser's 30-d feature space with its distance, read against the typical real-to-real
 * distance (a test clip to its nearest training clip), so a sample that copies the data shows.
 * Loaded the first time the verdict is asked for (the first visit downloads nothing more).
 */
import type { GeneratedMotions } from '../generator/client';
import { downloadFile } from '../generator/download';
import { GenerationError } from '../generator/errors';
import { decodeFloat16 } from '../generator/float16';
import { modelAssetFolder } from '../generator/modelUrl';
import type { FromVerdictWorker, ToVerdictWorker } from './verdictWorker';

export const RECOGNIZER_SCHEMA = 'umcvae-recognizer/1';
export const RECOGNIZER_FOLDER = 'recognizer';
type FileInfo = { readonly bytes: number; readonly sha256: string };

export interface RecognizerMeta {
  readonly classes: readonly string[];
  readonly featureDim: number;
  readonly channels: number;
  readonly clips: readonly string[];
  readonly realToReal: { readonly median: number; readonly p05: number; readonly p95: number };
  readonly files: { readonly onnx: FileInfo; readonly windows: FileInfo };
}

export interface SegmentVerdict {
  readonly action: string;
  readonly confidence: number;
  readonly nearest: string;
  readonly distance: number;
}

function fail(why: string): never {
  throw new GenerationError('recognizer-invalid', `${RECOGNIZER_FOLDER}/recognizer.json: ${why}`);
}

const fileInfo = (v: unknown, name: string): FileInfo => {
  const f = v as { bytes?: unknown; sha256?: unknown } | undefined;
  if (!f || !Number.isInteger(f.bytes) || typeof f.sha256 !== 'string' || !/^[0-9a-f]{64}$/.test(f.sha256)) fail(`files["${name}"] must give bytes and a sha256`);
  return { bytes: f.bytes as number, sha256: f.sha256 };
};

/** The parsed recognizer.json, checked (the windows' table must hold count x feature_dim values). */
export function validateRecognizerMeta(json: unknown): RecognizerMeta {
  const o = (typeof json === 'object' && json !== null ? json : fail('must be a JSON object')) as Record<string, unknown>;
  if (o.schema !== RECOGNIZER_SCHEMA) fail(`schema must be "${RECOGNIZER_SCHEMA}", got ${JSON.stringify(o.schema)}`);
  const classes = o.classes;
  if (!Array.isArray(classes) || classes.length === 0 || !classes.every((c) => typeof c === 'string')) fail('classes must be a list of action names');
  const dim = o.feature_dim;
  if (!Number.isInteger(dim) || (dim as number) < 1) fail('feature_dim must be a positive whole number');
  const w = o.windows as { clips?: unknown; count?: unknown } | undefined;
  if (!w || !Array.isArray(w.clips) || w.clips.length !== w.count || !w.clips.every((c) => typeof c === 'string')) fail('windows.clips must name windows.count clips');
  const rr = o.real_to_real as Record<string, unknown> | undefined;
  if (!rr || ![rr.median, rr.p05, rr.p95].every((v) => typeof v === 'number' && Number.isFinite(v) && v >= 0)) fail('real_to_real must give median, p05 and p95');
  const files = (o.files ?? {}) as Record<string, unknown>;
  const onnx = fileInfo(files['recognizer.onnx'], 'recognizer.onnx');
  const windows = fileInfo(files['windows.bin'], 'windows.bin');
  if (windows.bytes !== (w.clips as string[]).length * (dim as number) * 2) fail(`windows.bin must hold ${(w.clips as string[]).length} x ${dim} float16 values`);
  return { classes: classes as string[], featureDim: dim as number, channels: Number(o.channels), clips: w.clips as string[], realToReal: rr as RecognizerMeta['realToReal'], files: { onnx, windows } };
}

/** A recogniser judges a model only in the model's own actions, in its order (else a clear error). */
export function checkRecognizerActions(meta: RecognizerMeta, actions: readonly string[], where: string, modelFolder: string): void {
  if (meta.classes.length === actions.length && meta.classes.every((c, i) => c === actions[i])) return;
  throw new GenerationError('recognizer-invalid', `${where}: the recogniser's ${meta.classes.length} actions are not this model's ${actions.length} (in its order); export the model's own with \`python -m umcvae.evaluate.export_recognizer --recognizer R --data D --out public/models/${modelFolder || 'FOLDER'}/recognizer\``);
}

/** The frames each verdict covers: [start, frames] per segment of a sequence, else the whole clip. */
export function segmentsOf(motions: GeneratedMotions): [number, number][] {
  const seq = motions.samples[0]?.sequence;
  return seq ? seq.segments.map((g) => [g.start, g.frames] as [number, number]) : [[0, motions.dims[1]]];
}

/** Frames [start, start + frames) of every sample, X/Z translation from the window's first frame. */
export function cutWindows(motions: GeneratedMotions, start: number, frames: number): Float32Array {
  const [B, T, C] = motions.dims;
  const out = new Float32Array(B * frames * C);
  for (let b = 0; b < B; b++) {
    const src = motions.data.subarray((b * T + start) * C, (b * T + start + frames) * C);
    const dst = out.subarray(b * frames * C, (b + 1) * frames * C);
    dst.set(src);
    const x0 = src[C - 3] as number;
    const z0 = src[C - 1] as number;
    if (start > 0) for (let t = 0; t < frames; t++) {
      dst[t * C + C - 3] = (dst[t * C + C - 3] as number) - x0;
      dst[t * C + C - 1] = (dst[t * C + C - 1] as number) - z0;
    }
  }
  return out;
}

/** The row of `table` [N, dim] nearest to `f` and its Euclidean distance. */
export function nearestRow(f: Float32Array, table: Float32Array, dim: number): { index: number; distance: number } {
  let best = -1;
  let bestD = Infinity;
  for (let n = 0; n * dim < table.length; n++) {
    let d = 0;
    for (let k = 0; k < dim; k++) {
      const e = (f[k] as number) - (table[n * dim + k] as number);
      d += e * e;
    }
    if (d < bestD) [best, bestD] = [n, d];
  }
  return { index: best, distance: Math.sqrt(bestD) };
}

/** One line for a sample's label. */
export function verdictText(segments: readonly SegmentVerdict[], meta: RecognizerMeta): string {
  const top = segments.map((s) => `${s.action} ${Math.round(s.confidence * 100)}%`).join(' → ');
  const near = segments.reduce((a, b) => (b.distance < a.distance ? b : a));
  return `recogniser: ${top} · nearest train clip ${near.nearest} at ${near.distance.toFixed(3)} (real-to-real median ${meta.realToReal.median.toFixed(3)})`;
}

export class Recognizer {
  private readonly pending = new Map<number, { resolve: (r: { probs: Float32Array; features: Float32Array }) => void; reject: (e: Error) => void }>();
  private nextId = 1;

  private constructor(private readonly worker: Worker, readonly meta: RecognizerMeta, private readonly windows: Float32Array) {
    worker.onmessage = (ev: MessageEvent<FromVerdictWorker>) => {
      const m = ev.data;
      if (m.type !== 'result' && m.type !== 'error') return;
      const p = m.id === null ? null : this.pending.get(m.id);
      if (!p) return;
      this.pending.delete(m.id as number);
      if (m.type === 'result') p.resolve(m);
      else p.reject(new GenerationError('inference-failed', m.message));
    };
  }

  /**
   * Downloads and checks the recogniser of the shown model, and starts its worker: the one in the
   * model's own folder (`models/FOLDER/recognizer/`, a model of other actions), else the models
   * folder's, which must know exactly the model's actions (a verdict in another action set would
   * name actions the model does not have).
   */
  static async load(modelsUrl: string, modelFolder = '', actions?: readonly string[]): Promise<Recognizer> {
    const { where, url: folder, first } = await modelAssetFolder(modelsUrl, modelFolder, RECOGNIZER_FOLDER, 'recognizer.json');
    const res = first ?? (await fetch(new URL('recognizer.json', folder).href));
    if (!res.ok) throw new GenerationError('recognizer-invalid', `${where}/recognizer.json: the server answered ${res.status}; build it with \`python -m umcvae.evaluate.export_recognizer\``);
    const meta = validateRecognizerMeta(await res.json().catch(() => fail('is not valid JSON')));
    if (actions) checkRecognizerActions(meta, actions, where, modelFolder);
    const [model, table] = await Promise.all([
      downloadFile(new URL('recognizer.onnx', folder).href, `${where}/recognizer.onnx`, meta.files.onnx),
      downloadFile(new URL('windows.bin', folder).href, `${where}/windows.bin`, meta.files.windows),
    ]);
    const worker = new Worker(new URL('./verdictWorker.ts', import.meta.url), { type: 'module', name: 'umcvae-recognizer' });
    await new Promise<void>((resolve, reject) => {
      worker.onmessage = (ev: MessageEvent<FromVerdictWorker>) => (ev.data.type === 'ready' ? resolve() : ev.data.type === 'error' ? reject(new GenerationError('file-unreadable', ev.data.message)) : undefined);
      worker.postMessage({ type: 'init', model } satisfies ToVerdictWorker);
    });
    return new Recognizer(worker, meta, decodeFloat16(table, table.byteLength / 2));
  }

  private run(dims: [number, number, number], data: Float32Array): Promise<{ probs: Float32Array; features: Float32Array }> {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ type: 'run', id, dims, data } satisfies ToVerdictWorker, [data.buffer]);
    });
  }

  /** Each sample's verdict, one per segment (the whole clip outside a sequence). */
  async judge(motions: GeneratedMotions): Promise<SegmentVerdict[][]> {
    const [B, , C] = motions.dims;
    const dim = this.meta.featureDim;
    const K = this.meta.classes.length;
    const out: SegmentVerdict[][] = Array.from({ length: B }, () => []);
    for (const [start, frames] of segmentsOf(motions)) {
      const { probs, features } = await this.run([B, frames, C], cutWindows(motions, start, frames));
      for (let b = 0; b < B; b++) {
        const p = probs.subarray(b * K, (b + 1) * K);
        let top = 0;
        for (let k = 1; k < K; k++) if ((p[k] as number) > (p[top] as number)) top = k;
        const near = nearestRow(features.subarray(b * dim, (b + 1) * dim), this.windows, dim);
        out[b]!.push({ action: this.meta.classes[top] as string, confidence: p[top] as number, nearest: this.meta.clips[near.index] ?? '?', distance: near.distance });
      }
    }
    return out;
  }
}
