/**
 * When to skip drawing a frame: while a new motion is due from the worker sooner than a frame
 * takes to draw. On a software renderer a frame costs hundreds of ms and keeps the main thread
 * waiting for the GPU, so an answer that lands during it waits the whole frame, and the motion
 * reaches the screen one frame later than it could; holding the frame until the answer (or its
 * expected time) puts the new motion in the next frame. With a GPU frames are shorter than a
 * decode and nothing is held. Pure: fed times in ms.
 */
const SMOOTHING = 0.3;
/** expected worker time before any answer came back */
const DEFAULT_WORK_MS = 50;
/** margin on the expected worker time: holding a little long costs less than missing the answer */
const MARGIN = 1.3;

export class FrameHold {
  /** smoothed interval between drawn frames */
  private frameMs = 16;
  /** smoothed worker time by request size (samples x frames) */
  private readonly workMs = new Map<number, number>();
  /** when the newest request's answer is expected */
  private dueAt = -Infinity;
  private newest = 0;

  /** A drawn frame followed the previous drawn frame after `ms`. */
  frameInterval(ms: number): void {
    if (ms > 0 && Number.isFinite(ms)) this.frameMs += SMOOTHING * (ms - this.frameMs);
  }

  /** Request `id` of `size` (samples x frames) was posted at `now`; the worker answers in order. */
  requested(id: number, now: number, size: number): void {
    this.newest = id;
    this.dueAt = Math.max(this.dueAt, now) + this.expected(size) * MARGIN;
  }

  /** Request `id` was answered (or failed). */
  answered(id: number): void {
    if (id >= this.newest) this.dueAt = -Infinity;
  }

  /** An answer of `size` took `workMs` of worker time. */
  worked(workMs: number, size: number): void {
    if (!(workMs > 0) || !Number.isFinite(workMs)) return;
    const prev = this.workMs.get(size);
    this.workMs.set(size, prev === undefined ? workMs : prev + SMOOTHING * (workMs - prev));
  }

  /** True when the frame that would start at `now` should not be drawn. */
  hold(now: number): boolean {
    const wait = this.dueAt - now;
    return wait > 0 && wait < this.frameMs;
  }

  /** Worker time expected for `size`: as measured, else scaled from the nearest size measured. */
  private expected(size: number): number {
    const known = this.workMs.get(size);
    if (known !== undefined) return known;
    let best: [number, number] | null = null;
    for (const [k, ms] of this.workMs) if (!best || Math.abs(k - size) < Math.abs(best[0] - size)) best = [k, ms];
    return best ? (best[1] * size) / best[0] : DEFAULT_WORK_MS;
  }
}
