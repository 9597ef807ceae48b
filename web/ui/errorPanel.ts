/**
 * The failure panel: what failed and what the visitor (or the site's owner) can do about it.
 * Shown instead of a blank page for no WebGL, no WebAssembly, and missing or corrupt files.
 */
import { GenerationError, type GenerationErrorCode } from '../generator/errors';
import { h } from './dom';

export type StudioErrorKind = GenerationErrorCode | 'webgl-unsupported' | 'manifest-missing' | 'body-invalid' | 'unexpected';

interface Advice {
  readonly title: string;
  readonly todo: string;
}

const ADVICE: Partial<Record<StudioErrorKind, Advice>> = {
  'webgl-unsupported': {
    title: 'This browser cannot show 3D graphics',
    todo: 'The studio needs WebGL 2. Use a current Chrome, Edge, Firefox or Safari, and check that hardware acceleration is switched on in the browser settings.',
  },
  'wasm-unsupported': {
    title: 'This browser cannot run the model',
    todo: 'The generator runs as WebAssembly. Use a current browser, and check that WebAssembly is not disabled by a policy or an extension.',
  },
  'manifest-missing': {
    title: 'The model is missing',
    todo: 'public/models/manifest.json could not be loaded. If you host this site, run the export (python -m umcvae.export) and deploy the whole public/models folder (a host that answers a missing file with the site\'s index.html hides the 404); otherwise try again later.',
  },
  'manifest-invalid': {
    title: 'The model description is broken',
    todo: 'manifest.json does not match the format the page expects. Re-run the export (python -m umcvae.export) and deploy its output unchanged.',
  },
  'index-invalid': {
    title: 'The list of models is broken',
    todo: 'public/models/index.json does not match the format the page expects. Rewrite it with python -m umcvae.model_index and deploy it with the models it lists.',
  },
  'model-unknown': {
    title: 'The link names an unknown model',
    todo: 'Open the page without "?model=" to get the shipped model, or pick one from the Model menu.',
  },
  'model-absent': {
    title: 'This model is not built on this site',
    todo: 'The message names the command that builds its folder; run it, rebuild the site, or open the page without "?model=" for the shipped model.',
  },
  'file-missing': {
    title: 'A file could not be downloaded',
    todo: 'Check your connection and reload. If you host this site, make sure every file of public/models and of the build\'s assets folder was deployed.',
  },
  'file-truncated': {
    title: 'A model file arrived incomplete',
    todo: 'Reload the page. If it happens again, the deployed file is cut short: deploy public/models again (large files sometimes fail to upload completely, or are Git LFS pointers).',
  },
  'file-corrupt': {
    title: 'A file is corrupt',
    todo: 'Its bytes are not the ones the export or the build wrote (the message says which check failed). Reload the page; if that does not help, deploy the files of one export together (manifest.json, decoder.onnx, film_bank.bin, body.glb) and the build\'s assets folder unchanged.',
  },
  'file-unreadable': {
    title: 'A model file could not be opened',
    todo: 'The file arrived complete and matches its checksum, but onnxruntime could not open it: the export and this page\'s onnxruntime-web do not fit together. Re-run the export (python -m umcvae.export) with the versions in export/requirements.txt and rebuild the page.',
  },
  'model-mismatch': {
    title: 'The model files do not fit together',
    todo: 'decoder.onnx does not fit manifest.json and film_bank.bin (the message says which input, output or size differs): they come from different exports. Deploy the files of one export together: re-run python -m umcvae.export and deploy public/models unchanged.',
  },
  'body-invalid': {
    title: 'The body model could not be read',
    todo: 'body.glb does not have the expected skeleton. Rebuild it (python -m umcvae.body.build) and deploy it with the matching manifest.',
  },
  'worker-crashed': {
    title: 'The generator stopped',
    todo: 'Reload the page. If it keeps failing, the browser may be low on memory: close other tabs and try again.',
  },
};

export class ErrorPanel {
  readonly el: HTMLElement;
  private readonly title: HTMLElement;
  private readonly what: HTMLElement;
  private readonly todo: HTMLElement;
  private readonly code: HTMLElement;

  constructor() {
    this.title = h('h2', { class: 'error-title' });
    this.what = h('p', { class: 'error-what' });
    this.todo = h('p', { class: 'error-todo' });
    this.code = h('code', { class: 'error-code' });
    const reload = h('button', { type: 'button', class: 'button primary' }, 'Reload');
    reload.addEventListener('click', () => location.reload());
    this.el = h(
      'div',
      { class: 'error-panel', role: 'alertdialog', 'aria-modal': 'true', 'aria-labelledby': 'error-title', hidden: true, 'data-testid': 'error-panel' },
      h('div', { class: 'error-card' }, h('div', { class: 'error-icon', 'aria-hidden': 'true' }, '!'), this.title, this.what, this.todo, h('div', { class: 'error-actions' }, reload, this.code)),
    );
    this.title.id = 'error-title';
  }

  get visible(): boolean {
    return !this.el.hidden;
  }

  show(kind: StudioErrorKind, message: string): void {
    const advice = ADVICE[kind] ?? { title: 'Something went wrong', todo: 'Reload the page. If the problem stays, please report it with the message above.' };
    this.title.textContent = advice.title;
    this.what.textContent = message;
    this.todo.textContent = advice.todo;
    this.code.textContent = kind;
    this.el.dataset.kind = kind;
    this.el.hidden = false;
  }

  /** Shows any thrown value, using a GenerationError's code when it is one. */
  showError(err: unknown, fallback: StudioErrorKind = 'unexpected'): void {
    if (err instanceof GenerationError) this.show(err.code, err.message);
    else this.show(fallback, err instanceof Error ? err.message : String(err));
  }
}
