/**
 * From control changes to motions on screen: each change of a motion key asks the engine for the
 * view's motions (throttled while a slider is dragged), and the newest answer replaces what the
 * viewer shows. Keeps the bookkeeping of the test hook: when a generation reached the screen, its
 * latency and where that went (web/perf/stages).
 */
import type { GeneratedMotions, MotionGenerator } from '../generator/client';
import { GenerationError } from '../generator/errors';
import { runtimeLabel } from '../generator/threads';
import type { Manifest } from '../generator/manifest';
import { run } from '../motion/run';
import type { MotionBody } from '../motion/step';
import { GenerationTiming } from '../perf/stages';
import { FrameHold } from './frameHold';
import { requestsFor } from '../ui/requests';
import type { StateStore } from '../ui/store';
import type { StudioState } from '../ui/urlState';
import { throttle } from '../ui/throttle';
import { clipFromMotion } from '../viewer/motionClip';
import type { Viewer, ViewerSample } from '../viewer/viewer';
import type { StudioHook } from './hook';
import { concatMotions, sampleLabels } from './motions';
import { compareRequests } from './compare';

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
  /** the real clips of the state's view (source 'real'), shown like the engine's answer */
  readonly real?: (state: Readonly<StudioState>) => Promise<GeneratedMotions>;
  /** one more line per sample for its label (the recogniser's verdict), or null for none */
  readonly verdict?: (motions: GeneratedMotions) => Promise<string[] | null>;
  /** a second model decoded beside the first (web/studio/compare), its samples after the first's */
  readonly compare?: ComparedModel;
}

export interface ComparedModel {
  readonly id: string;
  readonly manifest: Manifest;
  readonly generator: MotionGenerator;
  /** the two models' names on the labels */
  readonly labels: readonly [string, string];
}

const motionBody = (m: Manifest): MotionBody => ({
  fps: m.fps,
  skeleton: { joints: m.skeleton.joints, parents: m.skeleton.parents, restJoints: m.skeleton.rest_joints_m.flat(), rot6d: m.pose.rot6d },
});

/** The labels of both models' samples, each title led by its model's name (`b`: none when the compared model had nothing to show). */
function comparedLabels(manifest: Manifest, a: GeneratedMotions, cmp: ComparedModel, b: GeneratedMotions | null): ViewerSample['label'][] {
  const named = (l: ViewerSample['label'], model: string) => ({ ...l, title: `${model} · ${l.title}` });
  return [...sampleLabels(manifest, a).map((l) => named(l, cmp.labels[0])), ...(b ? sampleLabels(cmp.manifest, b).map((l) => named(l, cmp.labels[1])) : [])];
}

/** The status line's word on the compared model: what it shows, what it lacks, which z. */
function compareNote(missing: readonly string[], samples: number, sameZ: boolean): string {
  const lacks = missing.length > 0 ? `has no ${missing.join(', ')}` : '';
  if (samples === 0) return `${lacks || 'nothing to show'} (nothing shown)`;
  const z = sameZ ? 'the same z' : 'its own z (another latent size)';
  return [`${samples} sample(s), ${z}`, lacks].filter(Boolean).join('; ');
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

  /** what the motion steps need of the model (web/motion/run), and of the compared one */
  private readonly body: MotionBody;
  private readonly bodyB: MotionBody | null;

  constructor(private readonly o: GenerationOptions) {
    this.schedule = throttle(() => void this.regenerate(), REGENERATE_INTERVAL_MS);
    this.body = motionBody(o.manifest);
    this.bodyB = o.compare ? motionBody(o.compare.manifest) : null;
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
      const requests = state.source === 'real' && this.o.real ? [] : requestsFor(state, manifest);
      const pending = requests.length > 0 ? requests.map((r) => generator.generate(r)) : [this.o.real!(state)];
      // the compared model decodes the same state in its own terms (not real clips: they are the data's)
      const cmp = this.o.compare && requests.length > 0 ? { ...this.o.compare, asked: compareRequests(state, manifest, this.o.compare.manifest) } : null;
      const pendingB = cmp ? cmp.asked.requests.map((r) => cmp.generator.generate(r)) : [];
      timing.posted = performance.now();
      const size = requests.reduce((n, r) => n + r.count * r.length, 0);
      this.hold.requested(id, timing.posted, size);
      const [results, resultsB] = await Promise.all([Promise.all(pending), Promise.all(pendingB)]).finally(() => this.hold.answered(id));
      timing.received = performance.now();
      hook.timings.firstMotion ??= timing.received;
      this.hold.worked(results.reduce((s, r) => s + r.decodeMs, 0), size);
      if (id < this.shownSeq) return; // a newer result is already on screen
      // the one place the page turns the decoder's output into the motion it draws and downloads
      // (real clips are drawn as captured: no foot lock)
      const footLock = state.footLock && state.source !== 'real';
      const moved = (list: readonly GeneratedMotions[], m: Manifest, body: MotionBody) =>
        list.map((r): GeneratedMotions => {
          const segments = r.request.sequence ? r.request.sequence.segments.map((s) => s.frames) : null;
          const steps = run(r, { segments, footLock }, m.motion_steps, body);
          return steps.length > 0 ? { ...r, steps } : r;
        });
      const motionsA = concatMotions(moved(results, manifest, this.body));
      if (!motionsA) return;
      const motionsB = cmp ? concatMotions(moved(resultsB, cmp.manifest, this.bodyB!)) : null;
      const motions = motionsB ? concatMotions([motionsA, motionsB])! : motionsA;
      // the recogniser's verdict, when asked for, goes on the labels (it reads the motion as shown)
      const extra = this.o.verdict ? await this.o.verdict(motions) : null;
      if (id < this.shownSeq) return;
      this.shownSeq = id;
      this.current = motions;
      const labels = (cmp ? comparedLabels(manifest, motionsA, cmp, motionsB) : sampleLabels(manifest, motionsA)).map((l, i) => (extra?.[i] ? { ...l, verdict: extra[i] } : l));
      const samples: ViewerSample[] = labels.map((label, i) => ({ clip: clipFromMotion(motions.data, motions.dims, i, manifest.pose.rot6d), label }));
      timing.clipsBuilt = performance.now();
      hook.compare = cmp ? { model: cmp.id, samples: motionsB?.dims[0] ?? 0, sameZ: cmp.asked.sameZ, missing: [...cmp.asked.missing] } : null;
      if (motionsB) {
        // one row per model, the same seeds one above the other
        viewer.setSamples(samples, manifest.fps, 'grid', Math.max(motionsA.dims[0], motionsB.dims[0]));
      } else {
        viewer.setSamples(samples, manifest.fps, state.view === 'samples' || state.view === 'teach' || state.sequence ? 'row' : 'grid');
      }
      timing.setUp = performance.now();
      timing.workerPlanMs = motions.planMs;
      timing.decodeMs = motions.runMs;
      timing.samples = motions.dims[0];
      hook.lastDecodeMs = motions.decodeMs;
      this.awaiting = timing;
      const compared = cmp ? ` · ${cmp.labels[1]}: ${compareNote(cmp.asked.missing, motionsB?.dims[0] ?? 0, cmp.asked.sameZ)}` : '';
      this.o.setStatus(state.source === 'real' ? `${motions.dims[0]} real clip(s) × ${motions.dims[1]} frames (test split, CC BY-NC 4.0)` : `${motionsA.dims[0]} × ${motions.dims[1]} frames decoded in ${motions.decodeMs.toFixed(0)} ms · ${runtimeLabel(generator.runtime.backend, generator.runtime.threads)}${compared}`);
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
