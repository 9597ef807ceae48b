/**
 * What the "see inside" view downloads when it first opens, from the model's folder and checked
 * against the manifest like every model file: the bank map (bank_map.bin) and the FiLM bank
 * itself (film_bank.bin, for the gamma and beta strips of the sample on screen; the browser's
 * cache usually has it from the worker's download).
 */
import { FilmBank } from '../generator/bank';
import { parseBankMap, type BankMap } from '../generator/bankMap';
import { downloadFile } from '../generator/download';
import { GenerationError } from '../generator/errors';
import type { Manifest } from '../generator/manifest';
import { modelFileUrl } from '../generator/modelUrl';

export interface TeachSources {
  readonly map: Promise<BankMap>;
  readonly bank: Promise<FilmBank>;
}

export function loadTeachSources(manifest: Manifest, baseUrl: string): TeachSources {
  const get = (file: string) => downloadFile(modelFileUrl(file, baseUrl), file, manifest.files[file] ?? null);
  const settings = manifest.bank_map;
  const map = settings
    ? get(settings.file).then((bytes) => parseBankMap(bytes, settings))
    : Promise.reject(new GenerationError('file-missing', 'this model ships no bank map (python -m umcvae.export writes one)'));
  map.catch(() => undefined); // reported where it is shown
  const bank = get(manifest.film_bank.file).then((bytes) => FilmBank.fromBytes(bytes, manifest));
  bank.catch(() => undefined);
  return { map, bank };
}
