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
}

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
  if (id !== null) {
    const index = await indexed;
    const entry = chooseModel(index, id);
    return { ...(await entryManifest(entry, modelsUrl)), entry, index, indexError: null };
  }
  const [shipped, idx] = await Promise.all([
    fetchManifest(new URL('manifest.json', modelsUrl).href),
    indexed.then((index) => ({ index, error: null }), (error: unknown) => ({ index: null, error: GenerationError.wrap(error, 'index-invalid', INDEX_FILE) })),
  ]);
  const entry = idx.index?.models.find((m) => m.folder === '') ?? null;
  return { manifest: shipped, baseUrl: new URL('./', modelsUrl).href, entry, index: idx.index, indexError: idx.error };
}

/** The model `?compare=ID` names, loaded like the one on screen ('model-unknown', 'model-absent', a manifest error). */
export async function chooseCompared(modelsUrl: string, id: string): Promise<{ entry: ModelEntry; manifest: Manifest; baseUrl: string }> {
  const entry = chooseModel(await fetchIndex(new URL(INDEX_FILE, modelsUrl).href), id);
  return { entry, ...(await entryManifest(entry, modelsUrl)) };
}
