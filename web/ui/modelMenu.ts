/**
 * The Model menu: every model of models/index.json; picking one opens the page on `?model=ID`
 * (its files load then, not before), keeping the settings after "#" that the model can take.
 * A model whose folder was not built when the index was written is listed, disabled, with the
 * command that builds it. "Compare with" opens the page on `?compare=ID` too: that model decoded
 * beside the first (web/studio/compare).
 */
import type { ModelEntry, ModelIndex } from '../generator/modelIndex';
import type { GenerationError } from '../generator/errors';
import { keepFolder } from '../io/localModel';
import { field, h } from './dom';

export interface ModelMenuOptions {
  readonly index: ModelIndex | null;
  readonly indexError: GenerationError | null;
  /** the entry shown now (null: the index could not be read) */
  readonly current: ModelEntry | null;
  /** opens the page on this model (the page's navigation) */
  readonly open: (entry: ModelEntry) => void;
  /** the compared model's id (null: none) */
  readonly compared: string | null;
  /** opens the page comparing with this model (null: no comparison) */
  readonly compare: (entry: ModelEntry | null) => void;
  /** the entry of a folder chosen on this computer (listed when it is the one shown) */
  readonly local: ModelEntry;
}

export interface ModelMenu {
  readonly el: HTMLElement;
  /** checks and keeps a chosen or dropped folder, then opens the page on it; an error stays in the menu */
  openFolder(files: readonly File[]): Promise<void>;
}

function optionLabel(e: ModelEntry): string {
  return e.built === false ? `${e.label} (not built: ${e.build})` : e.label;
}

export function modelMenu(opts: ModelMenuOptions): ModelMenu {
  const select = h('select', { class: 'select', 'data-control': 'model' });
  const listed = opts.index?.models ?? [];
  const models = opts.current?.id === opts.local.id ? [...listed, opts.local] : listed;
  for (const e of models) {
    const opt = h('option', { value: e.id, disabled: e.built === false && e.id !== opts.current?.id }, optionLabel(e));
    opt.title = e.detail;
    select.append(opt);
  }
  if (opts.current) select.value = opts.current.id;
  if (listed.length === 0 && models.length === 0) {
    select.append(h('option', { value: '' }, 'the shipped model'));
    select.disabled = true;
    select.title = opts.indexError ? `No model menu: ${opts.indexError.message}` : 'No model menu';
  }
  select.addEventListener('change', () => {
    const entry = models.find((m) => m.id === select.value);
    if (entry && entry.id !== opts.current?.id) opts.open(entry);
  });
  const detail = h('p', { class: 'hint', 'data-testid': 'model-detail' }, opts.current?.detail ?? opts.indexError?.message ?? '');
  const versus = h('select', { class: 'select', 'data-control': 'compare', disabled: models.length < 2 });
  versus.append(h('option', { value: '' }, 'nothing'));
  for (const e of models) {
    const opt = h('option', { value: e.id, disabled: e.built === false && e.id !== opts.compared }, optionLabel(e));
    opt.title = e.detail;
    versus.append(opt);
  }
  versus.value = opts.compared ?? '';
  versus.addEventListener('change', () => opts.compare(models.find((m) => m.id === versus.value) ?? null));
  // your own export: a folder picked here or dropped on the page (web/io/localModel)
  const picker = h('input', { type: 'file', multiple: true, webkitdirectory: true, class: 'offscreen', tabindex: '-1', 'aria-hidden': 'true', 'data-testid': 'model-folder-input' });
  const pick = h('button', { type: 'button', class: 'button', 'data-control': 'model-folder', title: 'A folder written by python -m umcvae.export: it is read here and never uploaded' }, 'Your own model folder…');
  pick.addEventListener('click', () => picker.click());
  const openFolder = async (files: readonly File[]) => {
    try {
      await keepFolder(files);
      opts.open(opts.local);
    } catch (err) {
      detail.textContent = err instanceof Error ? err.message : String(err);
      detail.dataset.error = 'true';
    }
  };
  picker.addEventListener('change', () => void openFolder([...(picker.files ?? [])]));
  return { el: h('div', { class: 'model-menu' }, field('Model', select), detail, field('Compare with', versus), pick, picker), openFolder };
}
