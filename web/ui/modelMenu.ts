/**
 * The Model menu: every model of models/index.json; picking one opens the page on `?model=ID`
 * (its files load then, not before), keeping the settings after "#" that the model can take.
 * A model whose folder was not built when the index was written is listed, disabled, with the
 * command that builds it. "Compare with" opens the page on `?compare=ID` too: that model decoded
 * beside the first (web/studio/compare).
 */
import type { ModelEntry, ModelIndex } from '../generator/modelIndex';
import type { GenerationError } from '../generator/errors';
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
}

function optionLabel(e: ModelEntry): string {
  return e.built === false ? `${e.label} (not built: ${e.build})` : e.label;
}

export function modelMenu(opts: ModelMenuOptions): HTMLElement {
  const select = h('select', { class: 'select', 'data-control': 'model' });
  const models = opts.index?.models ?? [];
  for (const e of models) {
    const opt = h('option', { value: e.id, disabled: e.built === false && e.id !== opts.current?.id }, optionLabel(e));
    opt.title = e.detail;
    select.append(opt);
  }
  if (opts.current) select.value = opts.current.id;
  if (models.length === 0) {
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
  return h('div', { class: 'model-menu' }, field('Model', select), detail, field('Compare with', versus));
}
