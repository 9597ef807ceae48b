/**
 * Where one generation's click-to-motion time goes, stage by stage. Each stage is also a
 * performance.measure named 'studio:<stage>', so a Chrome performance trace (category
 * blink.user_timing) shows it on the timeline; the worker adds its own 'studio:worker-plan' and
 * 'studio:decode'. The page benchmark (scripts/page-bench) reads them from the trace.
 */

export interface StageBreakdown {
  /** page: state to requests, checked and posted to the worker */
  readonly plan: number;
  /** worker: latents and FiLM parameters of the batch (the engine's request planning) */
  readonly workerPlan: number;
  /** worker: the decoder's session run */
  readonly decode: number;
  /** post to answer less the worker's own work: messaging, queueing, a busy main thread */
  readonly transit: number;
  /** decoder output to playable clips */
  readonly clips: number;
  /** performers, skeletons, paths and layout for the new clips */
  readonly setup: number;
  /** until the next animation frame starts */
  readonly wait: number;
  /** that frame's update and draw calls */
  readonly render: number;
  /** control change to the end of the first frame (what __studio.lastLatencyMs reports) */
  readonly total: number;
  readonly samples: number;
}

/** Timestamps (performance.now()) of one generation, from the control change to its first frame. */
export class GenerationTiming {
  readonly changedAt: number;
  posted = NaN;
  received = NaN;
  clipsBuilt = NaN;
  setUp = NaN;
  /** summed over the generation's requests, as the worker reported them */
  workerPlanMs = 0;
  decodeMs = 0;
  samples = 0;

  constructor(changedAt: number) {
    this.changedAt = changedAt;
  }

  /** The breakdown once the first frame ran from `frameStart` to `frameEnd`. */
  breakdown(frameStart: number, frameEnd: number): StageBreakdown {
    const span = (a: number, b: number) => (Number.isFinite(a) && Number.isFinite(b) ? Math.max(0, b - a) : 0);
    return {
      plan: span(this.changedAt, this.posted),
      workerPlan: this.workerPlanMs,
      decode: this.decodeMs,
      transit: Math.max(0, span(this.posted, this.received) - this.workerPlanMs - this.decodeMs),
      clips: span(this.received, this.clipsBuilt),
      setup: span(this.clipsBuilt, this.setUp),
      wait: span(this.setUp, frameStart),
      render: span(frameStart, frameEnd),
      total: span(this.changedAt, frameEnd),
      samples: this.samples,
    };
  }

  /** Writes the stages as performance measures (for traces); silent where unsupported. */
  measure(frameStart: number, frameEnd: number): void {
    const spans: [string, number, number][] = [
      ['generation', this.changedAt, frameEnd],
      ['plan', this.changedAt, this.posted],
      ['roundtrip', this.posted, this.received],
      ['clips', this.received, this.clipsBuilt],
      ['setup', this.clipsBuilt, this.setUp],
      ['wait', this.setUp, frameStart],
      ['render', frameStart, frameEnd],
    ];
    for (const [name, start, end] of spans) measure(name, start, end);
  }
}

/** performance.measure('studio:<name>') from `start` to `end`; skipped when either is unknown. */
export function measure(name: string, start: number, end: number): void {
  if (!Number.isFinite(start) || !Number.isFinite(end) || end < start) return;
  try {
    performance.measure(`studio:${name}`, { start, end });
    performance.clearMeasures(`studio:${name}`); // the trace has it; the timeline need not grow
  } catch {
    // User Timing level 3 missing: the numbers still reach the hook
  }
}
