/**
 * The "latent z" section of the "see inside" view: the latent pad (the samples on stage follow it
 * while it is dragged, through the store and the studio's regeneration), and beside it two small
 * multiples decoded by the same generator once the point rests: the pad's z under every action,
 * and the first sample's bank entry under several z. Their requests are pure (`multiplesRequests`).
 */
import type { GeneratedMotions, MotionGenerator } from '../generator/client';
import { PAD_EXTENT } from '../generator/latentPad';
import { displayName, type Manifest } from '../generator/manifest';
import { MAX_COUNT, type GenerateRequest, type SampleInfo } from '../generator/request';
import { h } from '../ui/dom';
import type { StateStore } from '../ui/store';
import type { StudioState } from '../ui/urlState';
import { SAMPLE_COLORS } from '../viewer/viewer';
import type { Captions } from './captions';
import { LatentPadView } from './latentPadView';
import { SmallMultiples } from './smallMultiples';

/** How many z the "one action, several z" row shows. */
export const SEVERAL_Z = 6;
/** The point must rest this long before the small multiples are decoded again. */
const REST_MS = 350;

/** The small multiples' two requests for a state and the first sample on screen. */
export function multiplesRequests(s: Readonly<StudioState>, manifest: Manifest, first: SampleInfo | null): { everyAction: GenerateRequest; severalZ: GenerateRequest | null } {
  const z = s.zBlend > 0 ? { seedB: s.zSeedB, t: s.zBlend } : null;
  const actions = manifest.actions.slice(0, MAX_COUNT).map((a) => a.name);
  const common = { length: s.lengthFrames, seed: s.seed, z };
  return {
    everyAction: { ...common, action: actions[0] as string, actions, style: null, count: actions.length, film: { kind: 'random' }, pad: { u: s.pad.u, v: s.pad.v, shared: true } },
    severalZ: first ? { ...common, action: first.action, count: SEVERAL_Z, film: { kind: 'blend', entries: first.film.map((f) => ({ index: f.index, weight: f.weight })) } } : null,
  };
}

export class LatentSection {
  readonly el: HTMLElement;
  readonly pad: LatentPadView;
  readonly everyAction: SmallMultiples;
  readonly severalZ: SmallMultiples;
  /** small-multiple batches shown so far (the browser tests wait on it) */
  decoded = 0;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private key = '';
  private asked = 0;

  constructor(
    private readonly manifest: Manifest,
    private readonly store: StateStore,
    private readonly generator: MotionGenerator,
    private readonly colors: readonly string[],
    caps: Captions,
    private readonly first: () => SampleInfo | null,
    private readonly busy: () => boolean,
  ) {
    this.pad = new LatentPadView({ extent: PAD_EXTENT, onMove: (pad) => store.set({ pad }), onSettle: () => this.refresh() });
    this.everyAction = new SmallMultiples(manifest, 'Same z, every action.', caps.everyAction, 'every-action', Math.min(5, manifest.actions.length));
    this.severalZ = new SmallMultiples(manifest, 'One action, several z.', caps.severalZ, 'several-z', SEVERAL_Z);
    this.el = h(
      'div',
      { class: 'teach-latent' },
      h('div', { class: 'teach-pad-row' }, this.pad.el, h('p', { class: 'teach-caption' }, caps.pad)),
      this.everyAction.el,
      this.severalZ.el,
    );
  }

  sync(s: Readonly<StudioState>): void {
    this.pad.set(s.pad);
  }

  /** Decodes the small multiples again once the point rests and nothing is dragged. */
  refresh(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = null;
      if (this.busy() || this.pad.dragging) {
        this.refresh();
        return;
      }
      void this.decode();
    }, REST_MS);
  }

  private async decode(): Promise<void> {
    const s = this.store.get();
    const first = this.first();
    const reqs = multiplesRequests(s, this.manifest, first);
    const key = JSON.stringify(reqs);
    if (key === this.key) return;
    this.key = key;
    const id = ++this.asked;
    const names = this.manifest.actions.map(displayName);
    try {
      const every = await this.generator.generate(reqs.everyAction);
      if (id !== this.asked) return;
      this.everyAction.show(every, names, this.colors);
      let several: GeneratedMotions | null = null;
      if (reqs.severalZ) several = await this.generator.generate(reqs.severalZ);
      if (id !== this.asked) return;
      this.severalZ.show(several, Array.from({ length: SEVERAL_Z }, (_, i) => `z #${i + 1}`), SAMPLE_COLORS);
      this.decoded += 1;
    } catch (err) {
      this.key = '';
      this.everyAction.el.dataset.state = 'failed';
      this.everyAction.el.title = err instanceof Error ? err.message : String(err);
    }
  }

  frame(frame: number): void {
    this.everyAction.frame(frame);
    this.severalZ.frame(frame);
  }
}
