/**
 * Real test-split clips beside the generated ones (public/models/real_clips, written by
 * `python -m umcvae.data.real_clips`): clips.json describes them, clips.bin holds their poses as
 * float16 [frames, channels] one clip after the other, in the manifest's pose layout. They are
 * the Bandai Namco Research Motion Dataset's, under its licence (CC BY-NC 4.0), credited wherever
 * they are shown or exported. The set is fetched the first time the "Real clips" source is chosen.
 *
 * As a source, the view's samples become real clips of the same action (and style): one of each
 * action in "every action", up to the sample count otherwise, rotated by the seed so the dice
 * shows others. A batch has one length: the shortest chosen clip's (the others are cut to it).
 */
import type { GeneratedMotions } from '../generator/client';
import { downloadFile } from '../generator/download';
import { GenerationError } from '../generator/errors';
import { decodeFloat16 } from '../generator/float16';
import type { Manifest } from '../generator/manifest';
import { modelAssetFolder } from '../generator/modelUrl';
import type { SampleInfo } from '../generator/request';
import { REVIEW_SAMPLES } from '../ui/requests';
import type { StudioState } from '../ui/urlState';

export const REAL_CLIPS_SCHEMA = 'umcvae-real-clips/1';
export const REAL_CLIPS_FOLDER = 'real_clips';
const META = 'clips.json';
const BIN = 'clips.bin';

export interface RealClip {
  readonly name: string;
  readonly action: string;
  readonly style: string;
  /** first frame in clips.bin */
  readonly offset: number;
  readonly frames: number;
  /** the window's first frame in the source clip */
  readonly source_start: number;
}

export interface RealClipMeta {
  readonly fps: number;
  readonly channels: number;
  readonly license: string;
  readonly credit: string;
  readonly split: string;
  readonly clips: readonly RealClip[];
  readonly bin: { readonly bytes: number; readonly sha256: string };
}

export interface RealClipSet extends RealClipMeta {
  /** every clip's frames, float32, [sum of frames, channels] */
  readonly poses: Float32Array;
}

function fail(why: string): never {
  throw new GenerationError('real-clips-invalid', `${REAL_CLIPS_FOLDER}/${META}: ${why}`);
}

const isText = (v: unknown, max = 400): v is string => typeof v === 'string' && v.length > 0 && v.length <= max;
const isCount = (v: unknown): v is number => Number.isInteger(v) && (v as number) >= 0;

/** The parsed clips.json, checked against the model's pose layout and frame rate. */
export function validateRealClips(json: unknown, manifest: Manifest): RealClipMeta {
  if (typeof json !== 'object' || json === null || Array.isArray(json)) fail('must be a JSON object');
  const o = json as Record<string, unknown>;
  if (o.schema !== REAL_CLIPS_SCHEMA) fail(`schema must be "${REAL_CLIPS_SCHEMA}", got ${JSON.stringify(o.schema)}`);
  if (o.dtype !== 'float16') fail(`dtype must be "float16", got ${JSON.stringify(o.dtype)}`);
  if (o.channels !== manifest.pose.channels) fail(`channels is ${JSON.stringify(o.channels)}, the model's pose has ${manifest.pose.channels}`);
  if (o.fps !== manifest.fps) fail(`fps is ${JSON.stringify(o.fps)}, the model runs at ${manifest.fps}`);
  if (!isText(o.license) || !isText(o.credit)) fail('license and credit must be given');
  const files = o.files as Record<string, { bytes?: unknown; sha256?: unknown }> | undefined;
  const bin = files?.[BIN];
  if (!bin || !isCount(bin.bytes) || typeof bin.sha256 !== 'string' || !/^[0-9a-f]{64}$/.test(bin.sha256)) fail(`files["${BIN}"] must give bytes and a sha256`);
  if (!Array.isArray(o.clips) || o.clips.length === 0 || o.clips.length > 1000) fail('clips must be a list of 1 to 1000 clips');
  const total = (bin.bytes as number) / 2 / manifest.pose.channels;
  const clips = o.clips.map((raw, i): RealClip => {
    const c = (raw ?? {}) as Record<string, unknown>;
    if (!isText(c.name, 200) || !isText(c.action, 64) || typeof c.style !== 'string') fail(`clips[${i}] must have a name, an action and a style`);
    if (!isCount(c.offset) || !isCount(c.frames) || c.frames === 0 || !isCount(c.source_start)) fail(`clips[${i}] must have whole offset, frames (> 0) and source_start`);
    if ((c.offset as number) + (c.frames as number) > total) fail(`clips[${i}] ends at frame ${(c.offset as number) + (c.frames as number)}, ${BIN} holds ${total}`);
    return { name: c.name, action: c.action, style: c.style, offset: c.offset as number, frames: c.frames as number, source_start: c.source_start as number };
  });
  return { fps: o.fps as number, channels: o.channels as number, license: o.license, credit: o.credit, split: String(o.split ?? ''), clips, bin: { bytes: bin.bytes as number, sha256: bin.sha256 as string } };
}

/**
 * Downloads and checks the set of the shown model (size and sha256 of clips.bin too): its own
 * folder's (`models/FOLDER/real_clips/`, a model of other actions), else the models folder's.
 */
export async function loadRealClips(modelsUrl: string, manifest: Manifest, modelFolder = ''): Promise<RealClipSet> {
  const { where, url: folder, first } = await modelAssetFolder(modelsUrl, modelFolder, REAL_CLIPS_FOLDER, META);
  const res = first ?? await fetch(new URL(META, folder).href).catch((err: unknown) => {
    throw GenerationError.wrap(err, 'real-clips-invalid', `${where}/${META} could not be downloaded`);
  });
  if (!res.ok) throw new GenerationError('real-clips-invalid', `${where}/${META}: the server answered ${res.status}; build it with \`python -m umcvae.data.real_clips\``);
  let json: unknown;
  try {
    json = await res.json();
  } catch {
    fail('is not valid JSON');
  }
  const meta = validateRealClips(json, manifest);
  const bytes = await downloadFile(new URL(BIN, folder).href, `${where}/${BIN}`, meta.bin);
  return { ...meta, poses: decodeFloat16(bytes, bytes.byteLength / 2) };
}

/** The clips the state's view shows, in order (see the module's note). */
export function chooseRealClips(set: RealClipMeta, state: Readonly<StudioState>, manifest: Manifest): RealClip[] {
  const of = (action: string, style: string) => set.clips.filter((c) => c.action === action && (style === 'any' || c.style === style));
  const rotate = <T>(list: T[], n: number): T[] => (list.length === 0 ? [] : Array.from({ length: Math.min(n, list.length) }, (_, i) => list[(state.seed + i) % list.length] as T));
  if (state.view === 'review_actions') return manifest.actions.flatMap((a) => rotate(of(a.name, 'any'), 1));
  return rotate(of(state.action, state.style), state.view === 'review_samples' ? REVIEW_SAMPLES : state.samples);
}

/** The chosen clips as a batch like the engine's answer; throws 'unknown-action' when there are none. */
export function realMotions(set: RealClipSet, state: Readonly<StudioState>, manifest: Manifest): GeneratedMotions {
  const clips = chooseRealClips(set, state, manifest);
  if (clips.length === 0) {
    const style = state.style === 'any' ? '' : ` in the style "${state.style}"`;
    throw new GenerationError('unknown-action', `no real clip of "${state.action}"${style} in ${REAL_CLIPS_FOLDER} (its clips are of the shipped model's actions)`);
  }
  const C = set.channels;
  const T = Math.min(...clips.map((c) => c.frames));
  const data = new Float32Array(clips.length * T * C);
  clips.forEach((c, i) => data.set(set.poses.subarray(c.offset * C, (c.offset + T) * C), i * T * C));
  const styleIndex = (name: string) => {
    const i = manifest.styles.findIndex((s) => s.name === name);
    return i < 0 ? null : i;
  };
  const samples: SampleInfo[] = clips.map((c, i) => ({
    action: manifest.actions.findIndex((a) => a.name === c.action),
    style: styleIndex(c.style),
    seed: state.seed,
    sampleIndex: i,
    film: [],
    real: { name: c.name, source_start: c.source_start, frames: T, split: set.split, license: set.license, credit: set.credit },
  }));
  const first = clips[0] as RealClip;
  return { dims: [clips.length, T, C], data, samples, request: { action: first.action, style: null, length: T, seed: state.seed, count: clips.length }, decodeMs: 0, planMs: 0, runMs: 0 };
}
