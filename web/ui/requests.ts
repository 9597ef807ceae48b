/**
 * From the studio's state to engine requests. Pure, so the mapping (which the URL format and
 * the README promise) is unit-tested.
 *
 * - view 'samples': one request of `samples` motions of the chosen action.
 * - view 'review_samples': one request of REVIEW_SAMPLES motions of the chosen action.
 * - view 'review_actions': every action once (paper sampling) in one batch (per MAX_COUNT).
 * FiLM: A alone at t = 0 with A = auto is the paper's sampling ({kind: 'random'}); anything else
 * is a blend (1 - t) A + t B. z: slerp(z(seed), z(zSeedB), zBlend) when zBlend > 0.
 * - a sequence (state.sequence): one request of `samples` motions of the whole sequence, in place
 *   of the view's (not in the 'teach' view, whose samples take the latent pad's z).
 */
import type { FilmSource as EngineFilmSource, FilmSpec, GenerateRequest } from '../generator/request';
import type { Manifest } from '../generator/manifest';
import { MAX_COUNT } from '../generator/request';
import type { FilmSource, StudioState } from './urlState';

export const REVIEW_SAMPLES = 9;

/** Keys of the state that change the generated motion (others are display-only). */
export const MOTION_KEYS = ['action', 'style', 'lengthFrames', 'samples', 'seed', 'filmA', 'filmB', 'filmBlend', 'zSeedB', 'zBlend', 'view', 'sequence', 'footLock', 'pad', 'source'] as const;

function source(src: FilmSource, state: Readonly<StudioState>): EngineFilmSource {
  const style = state.style === 'any' ? null : state.style;
  switch (src.kind) {
    case 'auto':
      return { action: state.action, style };
    case 'entry':
      return { index: src.index };
    case 'action':
      return { action: src.action };
  }
}

export function filmSpec(state: Readonly<StudioState>): FilmSpec {
  const t = state.filmBlend;
  if (state.filmA.kind === 'auto' && t === 0) return { kind: 'random' };
  const entries = [
    { ...source(state.filmA, state), weight: 1 - t },
    { ...source(state.filmB, state), weight: t },
  ].filter((e) => e.weight > 0);
  return { kind: 'blend', entries };
}

export function requestsFor(state: Readonly<StudioState>, manifest: Manifest): GenerateRequest[] {
  // the teach view explains one clip: it shows the samples, never the sequence, and moves z on the pad
  if (state.sequence && state.view !== 'teach') return [sequenceRequest(state)];
  const z = state.zBlend > 0 ? { seedB: state.zSeedB, t: state.zBlend } : null;
  const pad = state.view === 'teach' && (state.pad.u !== 0 || state.pad.v !== 0) ? { u: state.pad.u, v: state.pad.v } : null;
  const common = { length: state.lengthFrames, seed: state.seed, z, ...(pad ? { pad } : {}) };
  if (state.view === 'review_actions') {
    // Every action once, sampled as in the paper (a random bank entry of that action): this
    // view judges label compliance, so the FiLM blend and the style filter do not apply.
    // In the manifest's order, MAX_COUNT actions a batch.
    const runs: string[][] = [];
    manifest.actions.forEach((a, i) => {
      if (i % MAX_COUNT === 0) runs.push([]);
      runs[runs.length - 1]!.push(a.name);
    });
    return runs.map((chunk) => ({ ...common, action: chunk[0] as string, actions: chunk, style: null, count: chunk.length, film: { kind: 'random' } }));
  }
  return [
    {
      ...common,
      action: state.action,
      style: state.style === 'any' ? null : state.style,
      count: state.view === 'review_samples' ? REVIEW_SAMPLES : state.samples,
      film: filmSpec(state),
    },
  ];
}

/** The engine request of the state's sequence (state.sequence must be set). */
export function sequenceRequest(state: Readonly<StudioState>): GenerateRequest {
  const seq = state.sequence!;
  const segments = seq.segments.map((g) => ({ action: g.action, frames: g.frames, style: g.style === 'any' ? null : g.style, entry: g.entry }));
  const length = segments.reduce((n, g) => n + g.frames, 0);
  return { action: segments[0]?.action ?? state.action, length, seed: state.seed, count: state.samples, sequence: { segments, transition: seq.transition, easing: seq.easing } };
}
