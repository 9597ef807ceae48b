/**
 * From control changes to motions on screen: each change of a motion key asks the engine for the
 * view's motions (throttled while a slider is dragged), and the newest answer replaces what the
 * viewer shows. Keeps the bookkeeping of the test hook: when a generation reached the screen, its
 * latency and where that went (web/perf/stages).
 */
import type { GeneratedMotions, MotionGenerator } from '../generator/client';
import { GenerationError } from '../generator/errors';
import { runtimeLabel } from '../generator/threads';
import type { FootLockSettings, Manifest } from '../generator/manifest';
import { lockFeet, type FootLockSkeleton } from '../body/footLock';
import { GenerationTiming } from '../perf/stages';
import { FrameHold } from './frameHold';
import { requestsFor } from '../ui/requests';
import type { StateStore } from '../ui/store';
import { throttle } from '../ui/throttle';
import { clipFromMotion } from '../viewer/motionClip';
import type { Viewer, ViewerSample } from '../viewer/viewer';
import type { StudioHook } from './hook';
import { concatMotions, sampleLabels } from './motions';

const REGENERATE_INTERVAL_MS = 90;
/** Engine failures that leave nothing to retry: the error panel, not the status line. */
const FATAL = ['worker-crashed', 'not-loaded', 'file-corrupt', 'inference-failed'];

export interface GenerationOptions {
  readonly store: StateStore;
  readonly manifest: Manifest;
  readonly generator: MotionGenerator;
  readonly viewer: Viewer;
  readonly hook: StudioHook;
  /** the "Generating" pill: data-on while the newest request is running */
  readonly busy: HTMLElement;
  readonly setStatus: (text: string) => void;
  readonly fail: (err: unknown) => void;
}

export class Generations {
  /** the motions on screen (for the downloads and the hook) */
  current: GeneratedMotions | null = null;
  readonly schedule: ReturnType<typeof throttle<[]>>;
  private seq = 0;
  private shownSeq = 0;
  private inFlight = 0;
  /** the shown generation whose first frame is still to come */
  private awaiting: GenerationTiming | null = null;
  private readonly hold = new FrameHold();

  /** the manifest's foot lock, applied to each answer before it is shown or downloaded */
  private readonly lock: { skeleton: FootLockSkeleton; settings: FootLockSettings } | null;

  constructor(private readonly o: GenerationOptions) {
    this.schedule = throttle(() => void this.regenerate(), REGENERATE_INTERVAL_MS);
    const m = o.manifest;
    this.lock = m.foot_lock ? {
      settings: m.foot_lock,
      skeleton: { joints: m.skeleton.joints, parents: m.skeleton.parents, restJoints: m.skeleton.rest_joints_m.flat(), rot6d: m.pose.rot6d },
    } : null;
  }

  /** No regeneration scheduled or running, and the latest motion is on screen. */
  settled(): boolean {
    return !this.schedule.pending() && this.inFlight === 0 && this.awaiting === null;
  }

  async regenerate(): Promise<void> {
    const { store, manifest, generator, viewer, hook, busy } = this.o;
    const id = ++this.seq;
    const timing = new GenerationTiming(performance.now());
    this.inFlight += 1;
    busy.dataset.on = 'true';
    const state = store.get();
    try {
      // every request goes to the worker at once; it decodes them in order
      const requests = requestsFor(state, manifest);
      const pending = requests.map((r) => generator.generate(r));
      timing.posted = performance.now();
      const size = requests.reduce((n, r) => n + r.count * r.length, 0);
      this.hold.requested(id, timing.posted, size);
      const results = await Promise.all(pending).finally(() => this.hold.answered(id));
      timing.received = performance.now();
      this.hold.worked(results.reduce((s, r) => s + r.decodeMs, 0), size);
      if (id < this.shownSeq) return; // a newer result is already on screen
      const decoded = concatMotions(results);
      if (!decoded) return;
      const lock = state.footLock ? this.lock : null;
      if (lock) lockFeet(decoded.data, decoded.dims, lock.skeleton, lock.settings, manifest.fps);
      const motions: GeneratedMotions = lock ? { ...decoded, footLock: lock.settings } : decoded;
      this.shownSeq = id;
      this.current = motions;
      const labels = sampleLabels(manifest, motions);
      const samples: ViewerSample[] = labels.map((label, i) => ({ clip: clipFromMotion(motions.data, motions.dims, i, manifest.pose.rot6d), label }));
      timing.clipsBuilt = performance.now();
      viewer.setSamples(samples, manifest.fps, state.view === 'samples' || state.view === 'teach' || state.sequence ? 'row' : 'grid');
      timing.setUp = performance.now();
      timing.workerPlanMs = motions.planMs;
      timing.decodeMs = motions.runMs;
      timing.samples = motions.dims[0];
      hook.lastDecodeMs = motions.decodeMs;
      this.awaiting = timing;
      this.o.setStatus(`${motions.dims[0]} × ${motions.dims[1]} frames decoded in ${motions.decodeMs.toFixed(0)} ms · ${runtimeLabel(generator.runtime.backend, generator.runtime.threads)}`);
    } catch (err) {
      if (err instanceof GenerationError && FATAL.includes(err.code)) this.o.fail(err);
      else this.o.setStatus(err instanceof Error ? err.message : String(err));
    } finally {
      this.inFlight -= 1;
      if (id === this.seq) busy.dataset.on = 'false';
    }
  }

  /**
   * Whether the render loop should skip the frame that would start `now`: the newest motion is
   * due from the worker sooner than a frame takes (web/studio/frameHold).
   */
  holdFrame(now: number): boolean {
    return this.hold.hold(now);
  }

  /** The render loop drew two frames `ms` apart. */
  frameInterval(ms: number): void {
    this.hold.frameInterval(ms);
  }

  /**
   * Called by the render loop after each frame (drawn from `frameStart` to now). Returns true
   * when that frame was the first to show a new generation.
   */
  frameDrawn(frameStart: number): boolean {
    const timing = this.awaiting;
    if (timing === null || this.o.viewer.sampleCount === 0) return false;
    const end = performance.now();
    const stages = timing.breakdown(frameStart, end);
    timing.measure(frameStart, end);
    this.awaiting = null;
    const { hook } = this.o;
    hook.lastLatencyMs = stages.total;
    hook.lastStages = stages;
    hook.generation += 1;
    return true;
  }
}
