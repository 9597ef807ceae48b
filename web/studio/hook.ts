/**
 * The test hook (and a handy console handle): window.__studio. The browser tests and the page
 * benchmark read the page's state and timings here; nothing in the page reads it back.
 */
import type { StudioState } from '../ui/urlState';
import type { Viewer } from '../viewer/viewer';
import type { StageBreakdown } from '../perf/stages';
import type { TeachProbe } from '../teach/teachPanel';
import type { DecoderInputs, RuntimeInfo } from '../generator/protocol';

export interface StudioHook {
  ready: boolean;
  error: { kind: string; message: string } | null;
  framesRendered: number;
  /** ms from navigation start to the first frame that showed an animated motion */
  firstFrameMs: number | null;
  /** motions shown so far (increments each time a generation reaches the screen) */
  generation: number;
  /** ms from the control change that asked for the last shown motion to its first frame on screen */
  lastLatencyMs: number | null;
  lastDecodeMs: number | null;
  /** where the last shown motion's latency went, stage by stage (ms) */
  lastStages: StageBreakdown | null;
  /** start-up phases, ms after navigation: manifest read, model ready (worker), body parsed */
  timings: Record<string, number>;
  /** true when the page shows the user's own SMPL body (public/models/user/body.glb) */
  userBody: boolean;
  /** the shown model's id in models/index.json (null: the index could not be read) */
  model: string | null;
  /** the compared model (`?compare=ID`): its id, its samples on screen (after the first model's),
   * whether it decoded the same z, and the actions of the view it lacks; null: no comparison */
  compare: { model: string; samples: number; sameZ: boolean; missing: string[] } | null;
  /** the recogniser's verdict on the samples on screen (per sample, per segment); null: not asked for */
  verdict: { action: string; confidence: number; nearest: string; distance: number }[][] | null;
  /** true when no regeneration is scheduled or running and the latest motion is on screen */
  settled: () => boolean;
  state: () => StudioState;
  set: (patch: Partial<StudioState>) => void;
  lastMotion: () => { dims: number[]; data: number[] } | null;
  actions: () => string[];
  clock: () => { frame: number; playing: boolean; frames: number };
  /** camera, target, followed point; with groundFrames > 0 each body's lowest surface y per frame */
  probe: (groundFrames?: number) => ReturnType<Viewer['probe']> | null;
  /** the "see inside" view's map and pad, where the tests point (web/teach) */
  teach: TeachProbe | null;
  /** the decoder's backend and threads, once the model is loaded */
  runtime: RuntimeInfo | null;
  /** one decoder run of given inputs (the parity check against the torch goldens) */
  decode: (inputs: DecoderInputs) => Promise<{ dims: readonly number[]; data: Float32Array }>;
}

/** Creates the hook in its not-ready state and publishes it as window.__studio. */
export function installHook(): StudioHook {
  const hook: StudioHook = {
    ready: false,
    error: null,
    framesRendered: 0,
    firstFrameMs: null,
    generation: 0,
    lastLatencyMs: null,
    lastDecodeMs: null,
    lastStages: null,
    timings: {},
    userBody: false,
    model: null,
    compare: null,
    verdict: null,
    settled: () => false,
    state: () => {
      throw new Error('not ready');
    },
    set: () => undefined,
    lastMotion: () => null,
    actions: () => [],
    clock: () => ({ frame: 0, playing: false, frames: 0 }),
    probe: () => null,
    teach: null,
    runtime: null,
    decode: () => Promise.reject(new Error('not ready')),
  };
  (window as unknown as { __studio: StudioHook }).__studio = hook;
  return hook;
}
