/**
 * Compare: a second model decoded beside the one on screen (`?compare=ID`), on the same clock,
 * for the same action, length and seeds. The engine draws z from the seed (web/generator/prng),
 * so where the two latent sizes agree both models decode the same z; where they differ, the same
 * seed gives each model its own z (the label says so). The second model's requests are the
 * state's, read in its own terms: actions and styles by name, bank entries (which are rows of one
 * model's bank) as a seeded random entry of the action, and the all-actions view limited to the
 * actions both models have. Pure, so the mapping is unit-tested.
 */
import type { GenerateRequest } from '../generator/request';
import type { Manifest } from '../generator/manifest';
import { requestsFor } from '../ui/requests';
import type { FilmSource, StudioState } from '../ui/urlState';

export const COMPARE_PARAM = 'compare';

/** The `?compare=` of a query string, or null. */
export function compareParam(search: string): string | null {
  const v = new URLSearchParams(search).get(COMPARE_PARAM);
  return v === null || v === '' ? null : v;
}

export interface CompareRequests {
  /** the second model's requests (empty when it cannot show the state) */
  readonly requests: GenerateRequest[];
  /** why it shows nothing or less: the actions it lacks (empty: it shows what the first does) */
  readonly missing: readonly string[];
  /** the same z as the first model (the latent sizes agree) */
  readonly sameZ: boolean;
}

const names = (list: Manifest['actions'] | Manifest['styles']) => new Set(list.map((a) => a.name));

/** The actions of `a`, in its order, that `b` has too. */
export function sharedActions(a: Manifest, b: Manifest): string[] {
  const inB = names(b.actions);
  return a.actions.map((x) => x.name).filter((n) => inB.has(n));
}

/** The state (of the first model) as the second model `b` can take it, and the actions it lacks. */
export function stateFor(state: Readonly<StudioState>, b: Manifest): { state: StudioState; missing: string[] } {
  const actions = names(b.actions);
  const styles = names(b.styles);
  const style = (s: string) => (s === 'any' || styles.has(s) ? s : 'any');
  const film = (f: FilmSource): FilmSource => (f.kind === 'entry' || (f.kind === 'action' && !actions.has(f.action)) ? { kind: 'auto' } : f);
  const missing = new Set<string>();
  const need = (a: string) => {
    if (!actions.has(a)) missing.add(a);
  };
  let sequence = state.sequence;
  if (sequence && state.view !== 'teach') {
    sequence.segments.forEach((s) => need(s.action));
    sequence = { ...sequence, segments: sequence.segments.map((s) => ({ ...s, style: style(s.style), entry: null })) };
  } else if (state.view !== 'review_actions') {
    need(state.action);
  }
  const filmA = film(state.filmA);
  const filmB = film(state.filmB);
  // a blend between two "auto" sources of one action is the paper's sampling again
  const filmBlend = filmA.kind === 'auto' && filmB.kind === 'auto' ? 0 : state.filmBlend;
  return { state: { ...state, style: style(state.style), filmA, filmB, filmBlend, sequence }, missing: [...missing] };
}

/** The second model's requests for the first model's state (manifests `a` on screen, `b` compared). */
export function compareRequests(state: Readonly<StudioState>, a: Manifest, b: Manifest): CompareRequests {
  const sameZ = a.decoder.latent_dim === b.decoder.latent_dim;
  const mapped = stateFor(state, b);
  if (mapped.missing.length > 0) return { requests: [], missing: mapped.missing, sameZ };
  if (state.view === 'review_actions' && !state.sequence) {
    const shared = new Set(sharedActions(a, b));
    const onlyShared: Manifest = { ...b, actions: b.actions.filter((x) => shared.has(x.name)) };
    const missing = a.actions.map((x) => x.name).filter((n) => !shared.has(n));
    return { requests: onlyShared.actions.length > 0 ? requestsFor(mapped.state, onlyShared) : [], missing, sameZ };
  }
  return { requests: requestsFor(mapped.state, b), missing: [], sameZ };
}
