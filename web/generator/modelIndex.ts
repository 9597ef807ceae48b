/**
 * public/models/index.json: the models the page's menu lists (written by `python -m umcvae.export`,
 * umcvae.model_index). Each entry is a folder of the models folder holding one export (manifest,
 * decoder, bank, body, metrics); the shipped model is the models folder itself (folder "").
 * The page's link names a model with `?model=ID`; no `model` is the index's default. Loading a
 * model is loading its folder's manifest.json, checked like the shipped one (manifest.ts).
 */
import { GenerationError } from './errors';
import { fieldChecks, type FieldChecks } from './manifestFields';
import { isPlainFileName, modelFileUrl } from './modelUrl';

export const INDEX_SCHEMA = 'umcvae-models/1';
export const INDEX_FILE = 'index.json';
const MAX_MODELS = 64;
const ID = /^[a-z0-9][a-z0-9_-]{0,63}$/;
/** `?model=local`: a folder chosen on this computer (web/io/localModel), never an index entry */
const RESERVED_ID = 'local';

export interface ModelEntry {
  /** what `?model=` names: lowercase letters, digits, "_" and "-" */
  readonly id: string;
  readonly label: string;
  /** the entry's folder inside the models folder; "" is the models folder itself */
  readonly folder: string;
  /** true: its files are committed and deployed; false: built by `build` (git-ignored) */
  readonly committed: boolean;
  readonly detail: string;
  /** the command that (re)makes the folder */
  readonly build: string;
  /** whether the folder's manifest.json was there when the index was written (absent: unknown) */
  readonly built?: boolean;
}

export interface ModelIndex {
  readonly schema: string;
  readonly default: string;
  readonly models: readonly ModelEntry[];
}

const checks = fieldChecks('index-invalid', INDEX_FILE);
const fail: FieldChecks['fail'] = checks.fail;
const obj: FieldChecks['obj'] = checks.obj;

function text(e: Record<string, unknown>, key: string, where: string, max = 400): string {
  const v = e[key];
  if (typeof v !== 'string' || v.length > max) fail(`${where}.${key}`, `must be a string of at most ${max} characters`);
  return v;
}

/** The parsed index.json -> the checked index; anything off throws 'index-invalid' naming the field. */
export function validateIndex(json: unknown): ModelIndex {
  const o = obj(json, 'the file');
  if (o.schema !== INDEX_SCHEMA) fail('schema', `must be "${INDEX_SCHEMA}", got ${JSON.stringify(o.schema)}`);
  if (!Array.isArray(o.models) || o.models.length === 0 || o.models.length > MAX_MODELS) fail('models', `must be a list of 1 to ${MAX_MODELS} entries`);
  const ids = new Set<string>();
  const models = o.models.map((raw, i): ModelEntry => {
    const where = `models[${i}]`;
    const e = obj(raw, where);
    const id = text(e, 'id', where, 64);
    if (!ID.test(id)) fail(`${where}.id`, `must be lowercase letters, digits, "_" or "-", got ${JSON.stringify(id)}`);
    if (ids.has(id)) fail(`${where}.id`, `"${id}" is listed twice`);
    if (id === RESERVED_ID) fail(`${where}.id`, `"${RESERVED_ID}" is the page's name for a folder chosen in the browser`);
    ids.add(id);
    const folder = text(e, 'folder', where, 64);
    if (folder !== '' && !isPlainFileName(folder)) fail(`${where}.folder`, `must be "" or a plain folder name in the models folder, got ${JSON.stringify(folder)}`);
    if (typeof e.committed !== 'boolean') fail(`${where}.committed`, 'must be true or false');
    if (e.built !== undefined && typeof e.built !== 'boolean') fail(`${where}.built`, 'must be true or false when given');
    const built = e.built === undefined ? {} : { built: e.built as boolean };
    return { id, label: text(e, 'label', where), folder, committed: e.committed, detail: text(e, 'detail', where), build: text(e, 'build', where), ...built };
  });
  const def = o.default;
  if (typeof def !== 'string' || !ids.has(def)) fail('default', `must be the id of a listed model, got ${JSON.stringify(def)}`);
  return { schema: INDEX_SCHEMA, default: def, models };
}

/** The text of index.json -> the checked index ('index-invalid' for a web page or not JSON). */
export function parseIndexText(textIn: string): ModelIndex {
  let json: unknown;
  try {
    json = JSON.parse(textIn);
  } catch (err) {
    throw new GenerationError('index-invalid', `${INDEX_FILE} is not valid JSON: ${err instanceof Error ? err.message : String(err)}`);
  }
  return validateIndex(json);
}

/** The entry `?model=` names (null: the default); an id not in the index throws 'model-unknown'. */
export function chooseModel(index: ModelIndex, id: string | null): ModelEntry {
  const want = id ?? index.default;
  const entry = index.models.find((m) => m.id === want);
  if (!entry) {
    const ids = index.models.map((m) => m.id).join(', ');
    throw new GenerationError('model-unknown', `the link names the model "${want.slice(0, 64)}", which ${INDEX_FILE} does not list (it lists ${ids})`);
  }
  return entry;
}

/** The URL of the entry's folder (ending in "/") under the models folder `modelsUrl`. */
export function modelFolderUrl(entry: ModelEntry, modelsUrl: string): string {
  return entry.folder === '' ? new URL('./', modelsUrl).href : `${modelFileUrl(entry.folder, modelsUrl)}/`;
}

/** What the page says when the entry's manifest.json is missing: where it is and how to build it. */
export function absentModelMessage(entry: ModelEntry, detail: string): string {
  const folder = entry.folder === '' ? 'public/models' : `public/models/${entry.folder}`;
  const how = entry.committed ? 'it is committed: deploy the whole public/models folder' : `it is not committed: build it with \`${entry.build}\``;
  return `the model "${entry.label}" (${folder}) is not on this site (${detail}); ${how}`;
}

/** Downloads and checks index.json at `url`. */
export async function fetchIndex(url: string): Promise<ModelIndex> {
  let res: Response;
  try {
    res = await fetch(url, { cache: 'no-cache' });
  } catch (err) {
    throw GenerationError.wrap(err, 'file-missing', `${INDEX_FILE} could not be downloaded`);
  }
  if (!res.ok) throw new GenerationError('index-invalid', `${INDEX_FILE}: the server answered ${res.status} ${res.statusText}`.trim());
  return parseIndexText(await res.text());
}
