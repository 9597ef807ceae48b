/**
 * The model manifest (docs/architecture.md, "Model manifest"): its TypeScript shape and a
 * validator that turns any malformed JSON into a GenerationError('manifest-invalid') naming the
 * field. Everything the page knows about the model comes from here.
 */
import { expandBankEntries } from './bankEntries';
import { validateBankMap, type BankMapSettings } from './bankMap';
import { GenerationError } from './errors';
import { arr, bounded, fail, int, isObject, obj, str } from './manifestFields';
import { htmlInsteadOf, looksLikeHtml } from './fileCheck';
import { isPlainFileName } from './modelUrl';
import { validateMotionSteps, type MotionStep } from '../motion/run';

export interface Labelled {
  readonly id: number;
  readonly name: string;
  readonly label?: string;
}

export interface BankEntry {
  readonly action: number;
  readonly style: number;
  readonly clip: string;
  readonly start?: number;
}

export interface FileInfo {
  readonly bytes: number;
  readonly sha256: string;
}

export interface Manifest {
  readonly schema: string;
  readonly fps: number;
  readonly actions: readonly Labelled[];
  readonly styles: readonly Labelled[];
  readonly skeleton: {
    readonly joints: readonly string[];
    readonly parents: readonly number[];
    readonly rest_joints_m: readonly (readonly number[])[];
  };
  readonly pose: {
    readonly channels: number;
    readonly rot6d: 'columns' | 'rows';
    readonly layout?: string;
    readonly rotation_frame?: string;
    readonly translation?: { readonly units?: string; readonly axes?: string; readonly origin?: string };
  };
  readonly decoder: {
    readonly file: string;
    readonly opset?: number;
    readonly inputs: Readonly<Record<string, { readonly dtype: string; readonly shape: readonly (string | number)[] }>>;
    readonly output: { readonly name: string; readonly dtype: string; readonly shape: readonly (string | number)[] };
    readonly latent_dim: number;
    readonly length_range: readonly [number, number];
    readonly train_length?: number;
    /** the shortest and longest windows it was trained to decode (frames) */
    readonly train_lengths?: readonly [number, number];
    /** how long its clips hold their action, as the long-clip evaluation measured it (frames; absent: not measured) */
    readonly held_frames?: number;
  };
  readonly film_bank: {
    readonly file: string;
    readonly dtype: 'float16' | 'float32';
    readonly count: number;
    readonly dim: number;
    readonly layout?: string;
    readonly entries: readonly BankEntry[];
  };
  readonly body: { readonly file: string; readonly license?: string; readonly credit?: string };
  /** the bank's entries as points in 2D for the "see inside" view (web/generator/bankMap); absent: no map */
  readonly bank_map?: BankMapSettings;
  /** what runs after the decoder, in order, with its settings (web/motion/run) */
  readonly motion_steps: readonly MotionStep[];
  readonly model?: { readonly trained?: boolean; readonly [key: string]: unknown };
  readonly data?: { readonly [key: string]: unknown };
  readonly metrics?: unknown;
  readonly files: Readonly<Record<string, FileInfo>>;
}

/** Input names the decoder graph must take (docs/architecture.md): z [B, D], gamma and beta [B, T, D]. */
export const DECODER_INPUTS = ['z', 'gamma', 'beta'] as const;
/** The per-frame FiLM schedules: [B, T, latent_dim] each. */
const SCHEDULES = ['gamma', 'beta'] as const;
/** What a manifest exported before every clip and sequence decoded on one clock in one pass has. */
const OLD_BLOCKS = {
  clock: 'the clock restarts', state_refresh: 'the GRU state refresh',
  foot_lock: 'a foot lock block, not motion_steps', seam_smoothing: 'a seam smoothing block, not motion_steps',
} as const;
/** Decoder inputs of such an export (the clock, the pre-clock length, the GRU state refresh's). */
export const OLD_DECODER_INPUTS: readonly string[] = ['clock', 'length', 'state', 'state_z', 'pull'];
/** What a card about an older export says after naming what it found. */
export const OLDER_EXPORT = 'comes from a model exported by an older version, whose decoder this page no longer runs: re-export it with `python -m umcvae.export`';

/** The card of a manifest from an older export: what it has, and the command that makes a current one. */
function olderExport(field: string, what: string): never {
  fail(field, `(${what}) ${OLDER_EXPORT}`);
}

function labelled(v: unknown, field: string): Labelled[] {
  return arr(v, field).map((item, i) => {
    const o = obj(item, `${field}[${i}]`);
    if (int(o.id, `${field}[${i}].id`) !== i) fail(`${field}[${i}].id`, `must equal its position ${i}`);
    str(o.name, `${field}[${i}].name`);
    if (o.label !== undefined) str(o.label, `${field}[${i}].label`);
    return o as unknown as Labelled;
  });
}

/** The clip lengths the page offers (frames): a decoder's length_range must reach into them. */
export const PAGE_LENGTHS: readonly [number, number] = [40, 120];

/**
 * The clip lengths the page offers for this decoder: PAGE_LENGTHS inside its length_range, and no
 * longer than the longest window it was trained to decode or, where longer, the length its clips
 * were measured to hold (held_frames: a decoder can lose its course past its windows), but never
 * below the page's shortest length.
 */
export function clipLengths(m: Manifest): [number, number] {
  const [lo, hi] = m.decoder.length_range;
  const trained = Math.max(m.decoder.train_lengths?.[1] ?? m.decoder.train_length ?? hi, m.decoder.held_frames ?? 0);
  const min = Math.max(lo, PAGE_LENGTHS[0]);
  return [min, Math.max(min, Math.min(hi, PAGE_LENGTHS[1], trained))];
}
/** Ranges of the manifest's numbers: beyond them a value is a damaged or hostile manifest. */
export const LIMITS = {
  fps: [1, 240], restJointM: 10, latentDim: [1, 4096],
  frames: [1, 1200], bankCount: [1, 100_000], fileBytes: [1, 2 ** 31],
} as const;

/** A manifest file must be a plain file name in the models folder: letters, digits, ".", "_", "-"
 * (no "/", "\\", "..", scheme, "%" or leading dot); the fetch checks where it resolves again (modelUrl.ts). */
function relativeFile(v: unknown, field: string): string {
  const s = str(v, field);
  if (!isPlainFileName(s)) {
    fail(field, `must be a plain file name in the models folder (letters, digits, ".", "_", "-"), got ${JSON.stringify(s)}`);
  }
  return s;
}

/** Checks everything the engine and the page rely on; returns the same object, typed. */
export function validateManifest(json: unknown): Manifest {
  const m = obj(json, '(root)');
  str(m.schema, 'schema');
  if (!String(m.schema).startsWith('umcvae-manifest/')) fail('schema', `is "${String(m.schema)}", expected umcvae-manifest/<n>`);
  for (const [block, what] of Object.entries(OLD_BLOCKS)) if (m[block] !== undefined) olderExport(block, what);
  bounded(m.fps, 'fps', ...LIMITS.fps);
  const actions = labelled(m.actions, 'actions');
  if (actions.length === 0) fail('actions', 'must not be empty');
  const styles = labelled(m.styles ?? [], 'styles');

  const sk = obj(m.skeleton, 'skeleton');
  const joints = arr(sk.joints, 'skeleton.joints');
  joints.forEach((j, i) => str(j, `skeleton.joints[${i}]`));
  const parents = arr(sk.parents, 'skeleton.parents');
  if (parents.length !== joints.length) fail('skeleton.parents', 'must have one entry per joint');
  parents.forEach((p, i) => {
    if (typeof p !== 'number' || !Number.isInteger(p) || p >= i || p < (i === 0 ? -1 : 0)) {
      fail(`skeleton.parents[${i}]`, 'must be -1 for the root and an earlier joint otherwise');
    }
  });
  const rest = arr(sk.rest_joints_m, 'skeleton.rest_joints_m');
  if (rest.length !== joints.length) fail('skeleton.rest_joints_m', 'must have one row per joint');
  rest.forEach((r, i) => {
    const row = arr(r, `skeleton.rest_joints_m[${i}]`);
    if (row.length !== 3 || !row.every((x) => typeof x === 'number' && Math.abs(x) <= LIMITS.restJointM)) {
      fail(`skeleton.rest_joints_m[${i}]`, `must be 3 numbers from -${LIMITS.restJointM} to ${LIMITS.restJointM} (metres)`);
    }
  });

  const pose = obj(m.pose, 'pose');
  const channels = int(pose.channels, 'pose.channels', 1);
  if (channels !== joints.length * 6 + 3) fail('pose.channels', `is ${channels}, expected 6 x ${joints.length} joints + 3`);
  if (pose.rot6d !== 'columns' && pose.rot6d !== 'rows') fail('pose.rot6d', 'must be "columns" or "rows"');

  const dec = obj(m.decoder, 'decoder');
  relativeFile(dec.file, 'decoder.file');
  const inputs = obj(dec.inputs, 'decoder.inputs');
  const old = OLD_DECODER_INPUTS.find((name) => inputs[name] !== undefined);
  if (old !== undefined) olderExport(`decoder.inputs.${old}`, 'a decoder input besides z, gamma and beta');
  if (dec.state_output !== undefined) olderExport('decoder.state_output', "the GRUs' state after the last frame");
  for (const name of DECODER_INPUTS) obj(inputs[name], `decoder.inputs.${name}`);
  const extra = Object.keys(inputs).filter((name) => !(DECODER_INPUTS as readonly string[]).includes(name));
  if (extra.length > 0) fail('decoder.inputs', `must be ${DECODER_INPUTS.join(', ')} only, got also ${extra.join(', ')}`);
  for (const name of SCHEDULES) {
    const shape = arr(obj(inputs[name], `decoder.inputs.${name}`).shape, `decoder.inputs.${name}.shape`);
    if (shape.length === 2) olderExport(`decoder.inputs.${name}.shape`, 'one row per sample, not a per-frame schedule');
    if (shape.length !== 3) fail(`decoder.inputs.${name}.shape`, `must be ["B", "T", latent_dim] (a per-frame schedule), got ${JSON.stringify(shape)}`);
  }
  const output = obj(dec.output, 'decoder.output');
  str(output.name, 'decoder.output.name');
  const latentDim = bounded(dec.latent_dim, 'decoder.latent_dim', ...LIMITS.latentDim, true);
  const range = arr(dec.length_range, 'decoder.length_range');
  if (range.length !== 2) fail('decoder.length_range', 'must be [min, max]');
  const lo = bounded(range[0], 'decoder.length_range[0]', ...LIMITS.frames, true);
  const hi = bounded(range[1], 'decoder.length_range[1]', ...LIMITS.frames, true);
  if (hi < lo) fail('decoder.length_range', `must have min <= max, got [${lo}, ${hi}]`);
  if (lo > PAGE_LENGTHS[1] || hi < PAGE_LENGTHS[0]) {
    fail('decoder.length_range', `[${lo}, ${hi}] must overlap the clip lengths the page offers, ${PAGE_LENGTHS[0]} to ${PAGE_LENGTHS[1]} frames`);
  }
  if (dec.train_length !== undefined) bounded(dec.train_length, 'decoder.train_length', ...LIMITS.frames, true);
  if (dec.train_lengths !== undefined) {
    const t = arr(dec.train_lengths, 'decoder.train_lengths');
    if (t.length !== 2) fail('decoder.train_lengths', 'must be [shortest, longest]');
    const a = bounded(t[0], 'decoder.train_lengths[0]', ...LIMITS.frames, true);
    const b = bounded(t[1], 'decoder.train_lengths[1]', ...LIMITS.frames, true);
    if (b < a) fail('decoder.train_lengths', `must have shortest <= longest, got [${a}, ${b}]`);
  }
  if (dec.held_frames !== undefined) bounded(dec.held_frames, 'decoder.held_frames', ...LIMITS.frames, true);

  const bank = obj(m.film_bank, 'film_bank');
  relativeFile(bank.file, 'film_bank.file');
  if (bank.dtype !== 'float16' && bank.dtype !== 'float32') fail('film_bank.dtype', 'must be "float16" or "float32"');
  const count = bounded(bank.count, 'film_bank.count', ...LIMITS.bankCount, true);
  const dim = int(bank.dim, 'film_bank.dim', 2);
  if (dim !== 2 * latentDim) fail('film_bank.dim', `is ${dim}, expected 2 x latent_dim = ${2 * latentDim}`);
  // shipped as columns (bankEntries.ts); the rows replace them, so the page reads one entry a row
  const entries = arr((bank.entries = expandBankEntries(bank.entries, count)), 'film_bank.entries');
  if (entries.length !== count) fail('film_bank.entries', `has ${entries.length} rows, count says ${count}`);
  entries.forEach((e, i) => {
    const o = obj(e, `film_bank.entries[${i}]`);
    const a = int(o.action, `film_bank.entries[${i}].action`);
    if (a >= actions.length) fail(`film_bank.entries[${i}].action`, `is ${a}, only ${actions.length} actions`);
    const s = int(o.style, `film_bank.entries[${i}].style`);
    if (styles.length > 0 && s >= styles.length) fail(`film_bank.entries[${i}].style`, `is ${s}, only ${styles.length} styles`);
    if (typeof o.clip !== 'string') fail(`film_bank.entries[${i}].clip`, 'must be a string');
  });

  const body = obj(m.body, 'body');
  relativeFile(body.file, 'body.file');
  if (m.bank_map !== undefined) relativeFile(obj(m.bank_map, 'bank_map').file, 'bank_map.file');

  validateMotionSteps(m.motion_steps, joints);

  const files = obj(m.files, 'files');
  for (const f of [dec.file, bank.file, body.file] as string[]) {
    const info = obj(files[f], `files["${f}"]`);
    bounded(info.bytes, `files["${f}"].bytes`, ...LIMITS.fileBytes, true);
    if (typeof info.sha256 !== 'string' || !/^[0-9a-f]{64}$/.test(info.sha256)) {
      fail(`files["${f}"].sha256`, 'must be 64 lowercase hex digits');
    }
  }
  if (m.bank_map !== undefined) validateBankMap(m.bank_map as Record<string, unknown>, count, files);
  const bankBytes = count * dim * (bank.dtype === 'float16' ? 2 : 4);
  const bankInfo = files[bank.file as string] as Record<string, unknown>;
  if (bankInfo.bytes !== bankBytes) {
    fail(`files["${String(bank.file)}"].bytes`, `is ${String(bankInfo.bytes)}, count x dim x dtype gives ${bankBytes}`);
  }
  return m as unknown as Manifest;
}

/**
 * manifest.json's text -> the validated manifest: 'manifest-missing' when a web page came in its
 * place (a host's index.html fallback), 'manifest-invalid' with the parser's own words (they give
 * the position) when it is not JSON, else what validateManifest says.
 */
export function parseManifestText(text: string, contentType: string | null = null, file = 'manifest.json'): Manifest {
  if (looksLikeHtml(null, text)) throw htmlInsteadOf(file, 'manifest-missing', contentType, new TextEncoder().encode(text).byteLength);
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (err) {
    throw new GenerationError('manifest-invalid', `${file} is not valid JSON: ${err instanceof Error ? err.message : String(err)}`);
  }
  return validateManifest(json);
}

/** Downloads and checks manifest.json (a failed request: 'file-missing'; an error status: 'manifest-missing'). */
export async function fetchManifest(url: string, file = 'manifest.json'): Promise<Manifest> {
  let res: Response;
  try {
    res = await fetch(url, { cache: 'no-cache' });
  } catch (err) {
    throw GenerationError.wrap(err, 'file-missing', `${file} could not be downloaded`);
  }
  if (!res.ok) throw new GenerationError('manifest-missing', `${file}: the server answered ${res.status} ${res.statusText}`.trim());
  return parseManifestText(await res.text(), res.headers.get('content-type'), file);
}

/** The human-readable name of an action or style: its label, else its name made readable. */
export function displayName(item: Labelled): string {
  if (item.label) return item.label;
  const words = item.name.replace(/[_-]+/g, ' ').trim();
  return words.charAt(0).toUpperCase() + words.slice(1);
}
