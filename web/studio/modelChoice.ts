/**
 * Which model the page shows: the link's `?model=ID` (no `model`: the index's default, the shipped
 * model) looked up in models/index.json, then that folder's manifest.json, checked like the
 * shipped one. The default's manifest is fetched beside the index, so the first visit waits on
 * no extra round trip; a broken index then only empties the menu. `?model=` (and `?compare=`, the
 * model decoded beside it: web/studio/compare) stay in the links the page writes; the settings
 * stay after "#".
 */
import { GenerationError } from '../generator/errors';
import { fetchManifest, type Manifest } from '../generator/manifest';
import { COMPARE_PARAM } from './compare';
import { LOCAL_MODEL_ID, openKeptFolder } from '../io/localModel';
import { absentModelMessage, chooseModel, fetchIndex, INDEX_FILE, modelFolderUrl, type ModelEntry, type ModelIndex } from '../generator/modelIndex';

export const MODEL_PARAM = 'model';

export interface ChosenModel {
  readonly manifest: Manifest;
  /** the model's folder URL (ending in "/"): its files are relative to it */
  readonly baseUrl: string;
  readonly entry: ModelEntry | null;
  /** null when index.json could not be read (the default model still runs) */
  readonly index: ModelIndex | null;
  readonly indexError: GenerationError | null;
  /** where the body comes from: the model's folder, or the shipped models folder for a chosen
   * folder without body.glb (then unchecked against its manifest) */
  readonly bodyBaseUrl: string;
  readonly bodyChecked: boolean;
}

/** The menu's entry of a folder chosen on this computer (web/io/localModel). */
export const LOCAL_ENTRY: ModelEntry = {
  id: LOCAL_MODEL_ID,
  label: 'Your own model (this browser only)',
  folder: LOCAL_MODEL_ID,
  committed: false,
  detail: 'read from the folder you chose; its files stay in this browser (never uploaded), and a link to it opens only here',
  build: 'python -m umcvae.export --out FOLDER',
};

/** The `?model=` of a query string, or null. */
export function modelParam(search: string): string | null {
  const v = new URLSearchParams(search).get(MODEL_PARAM);
  return v === null || v === '' ? null : v;
}

/** The query string without `model` and `compare` (what the settings parser reads). */
export function withoutModel(search: string): string {
  const q = new URLSearchParams(search);
  q.delete(MODEL_PARAM);
  q.delete(COMPARE_PARAM);
  const s = q.toString();
  return s ? `?${s}` : '';
}

/** A page URL naming `id` (null: the default, no `model`) and the compared model (null: none), its "#" settings kept. */
export function linkWithModel(href: string, id: string | null, compare: string | null = null): string {
  const url = new URL(href);
  const q = new URLSearchParams();
  if (id !== null) q.set(MODEL_PARAM, id);
  if (compare !== null) q.set(COMPARE_PARAM, compare);
  const s = q.toString();
  url.search = s ? `?${s}` : '';
  return url.href;
}

async function entryManifest(entry: ModelEntry, modelsUrl: string): Promise<{ manifest: Manifest; baseUrl: string }> {
  const baseUrl = modelFolderUrl(entry, modelsUrl);
  try {
    return { manifest: await fetchManifest(new URL('manifest.json', baseUrl).href), baseUrl };
  } catch (err) {
    if (err instanceof GenerationError && err.code === 'manifest-missing') throw new GenerationError('model-absent', absentModelMessage(entry, err.message));
    throw err;
  }
}

/** `modelsUrl`: the models folder ("…/models/"); `id`: the link's `?model=`. */
export async function chooseModelFrom(modelsUrl: string, id: string | null): Promise<ChosenModel> {
  const indexed = fetchIndex(new URL(INDEX_FILE, modelsUrl).href);
  const settled = indexed.then((index) => ({ index, error: null }), (error: unknown) => ({ index: null, error: GenerationError.wrap(error, 'index-invalid', INDEX_FILE) }));
  if (id === LOCAL_MODEL_ID) {
    const [local, idx] = await Promise.all([openKeptFolder(modelsUrl), settled]);
    const bodyBaseUrl = local.hasBody ? local.baseUrl : new URL('./', modelsUrl).href;
    return { manifest: local.manifest, baseUrl: local.baseUrl, entry: LOCAL_ENTRY, index: idx.index, indexError: idx.error, bodyBaseUrl, bodyChecked: local.hasBody };
  }
  if (id !== null) {
    const index = await indexed;
    const entry = chooseModel(index, id);
    const chosen = await entryManifest(entry, modelsUrl);
    return { ...chosen, entry, index, indexError: null, bodyBaseUrl: chosen.baseUrl, bodyChecked: true };
  }
  const [shipped, idx] = await Promise.all([fetchManifest(new URL('manifest.json', modelsUrl).href), settled]);
  const entry = idx.index?.models.find((m) => m.folder === '') ?? null;
  const baseUrl = new URL('./', modelsUrl).href;
  return { manifest: shipped, baseUrl, entry, index: idx.index, indexError: idx.error, bodyBaseUrl: baseUrl, bodyChecked: true };
}

/** The model `?compare=ID` names, loaded like the one on screen ('model-unknown', 'model-absent', a manifest error);
 * `index`: the index the first model was chosen from (null: fetched here). */
export async function chooseCompared(modelsUrl: string, id: string, index: ModelIndex | null = null): Promise<{ entry: ModelEntry; manifest: Manifest; baseUrl: string }> {
  const entry = chooseModel(index ?? (await fetchIndex(new URL(INDEX_FILE, modelsUrl).href)), id);
  return { entry, ...(await entryManifest(entry, modelsUrl)) };
}
