/**
 * The decoder's clock [T, 3]: per frame (t, t_next, w), its time encoding being
 * (1 - w) TE(t) + w TE(t_next). A clip counts t = 0..T-1 (clipClock); a cyclic action's clip, and a
 * cyclic action's segment of a sequence, restart t every `restart_every` frames (restartClock),
 * because the decoder was trained on 64-frame windows and loses its motion past t = 56 (mirror of
 * export/umcvae/decoder_clock.py; settings from the manifest's "clock").
 */
import type { ClockSettings, Manifest } from './manifest';

/** Frames after a restart's crossfade that must be inside the clip and free of transitions: the root continuation fits the path on them. */
export const AFTER = 4;

/** One clip's clock [T, 3]: (t, t, 0) for t = 0..T-1. */
export function clipClock(frames: number): Float32Array {
  const out = new Float32Array(frames * 3);
  for (let t = 0; t < frames; t++) {
    out[3 * t] = t;
    out[3 * t + 1] = t;
  }
  return out;
}

/**
 * The clock with the time of each stretch outside the transitions (w = 0) restarted whenever it
 * reaches `restartEvery`: over the next `crossfade` frames (t, t - s, (k + 0.5) / crossfade), s the
 * restart's frame, then t - s. A restart begins only where cyclic[t] (default: every frame) and the
 * next `crossfade` + AFTER frames are inside the clip and free of transitions (a restart cut off
 * by the end or a transition left the root sliding back); a transition stays as it is.
 */
export function restartClock(clock: Float32Array, restartEvery: number, crossfade: number, cyclic?: ArrayLike<boolean>): Float32Array {
  const frames = clock.length / 3;
  if (!Number.isInteger(frames)) throw new Error(`a clock has 3 values per frame, got ${clock.length}`);
  if (!(restartEvery >= 1 && crossfade >= 1)) throw new Error(`restartEvery and crossfade must be >= 1, got ${restartEvery} and ${crossfade}`);
  if (cyclic && cyclic.length !== frames) throw new Error(`cyclic has ${cyclic.length} frames, the clock ${frames}`);
  const free = (i: number) => clock[3 * i + 2] === 0;
  const out = new Float32Array(clock);
  let shift = 0;
  let start = 0;
  let left = 0;
  let afterTransition = false;
  for (let i = 0; i < frames; i++) {
    const t = clock[3 * i] as number;
    if (!free(i)) {
      out[3 * i] = t - shift;
      afterTransition = true;
      left = 0;
      continue;
    }
    if (afterTransition) { // the next segment's own time, from its transition's start
      shift = 0;
      afterTransition = false;
    }
    if (left === 0 && t - shift >= restartEvery && (cyclic ? cyclic[i] : true) && i + crossfade + AFTER <= frames) {
      let clear = true;
      for (let k = i; k < i + crossfade + AFTER; k++) clear &&= free(k);
      if (clear) {
        start = t;
        left = crossfade;
      }
    }
    if (left > 0) {
      out[3 * i] = t - shift;
      out[3 * i + 1] = t - start;
      out[3 * i + 2] = (crossfade - left + 0.5) / crossfade;
      left -= 1;
      if (left === 0) shift = start;
    } else {
      out[3 * i] = t - shift;
      out[3 * i + 1] = t - shift;
      out[3 * i + 2] = 0;
    }
  }
  return out;
}

/** Whether the manifest restarts the clock of this action's clips. */
export function isCyclic(manifest: Manifest, action: number): boolean {
  const name = manifest.actions[action]?.name;
  return !!manifest.clock && name !== undefined && manifest.clock.cyclic_actions.includes(name);
}

/** The clock of a clip of `frames` frames of these actions: restarted when the manifest says so and all of them are cyclic. */
export function clipClockFor(manifest: Manifest, frames: number, actions: readonly number[]): Float32Array {
  const clock = clipClock(frames);
  const s: ClockSettings | undefined = manifest.clock;
  if (!s || actions.length === 0 || !actions.every((a) => isCyclic(manifest, a))) return clock;
  return restartClock(clock, s.restart_every, s.crossfade);
}
