/**
 * Dynamic resolution: the drawing buffer's scale follows the frame time, so a slow renderer
 * (software WebGL, a weak GPU) keeps its frame rate with fewer pixels, and a fast one keeps full
 * resolution. One step down when the median frame of a window is over the budget; one step up
 * when the next level's predicted frame (pixel count ratio) stays well within it. Pure: fed
 * frame intervals in ms, returns the scale.
 */
export const SCALE_LEVELS = [1, 0.75, 0.5, 0.35] as const;

export interface RenderScaleOptions {
  /** the frame time to stay under (ms); 30 frames per second by default */
  readonly budgetMs?: number;
  /** frames per decision */
  readonly window?: number;
}

/** Intervals this short are the display's own rate: the frame's real cost is unknown, but low. */
const VSYNC_MS = 20;

export class RenderScale {
  private level = 0;
  private readonly recent: number[] = [];
  private readonly budgetMs: number;
  private readonly window: number;
  /** windows to wait after a step down before trying a step up (doubles each step down) */
  private cooldown = 1;
  private waited = 0;

  constructor(options: RenderScaleOptions = {}) {
    this.budgetMs = options.budgetMs ?? 1000 / 30;
    this.window = options.window ?? 8;
  }

  get scale(): number {
    return SCALE_LEVELS[this.level] as number;
  }

  /** Feeds one frame interval; returns the new scale when it changed, else null. */
  frame(ms: number): number | null {
    if (!(ms > 0) || !Number.isFinite(ms)) return null;
    this.recent.push(ms);
    if (this.recent.length < this.window) return null;
    const sorted = [...this.recent].sort((a, b) => a - b);
    const median = sorted[sorted.length >> 1] as number;
    this.recent.length = 0;
    this.waited += 1;
    const up = SCALE_LEVELS[this.level - 1];
    if (median > this.budgetMs * 1.1 && this.level < SCALE_LEVELS.length - 1) {
      this.level += 1;
      this.cooldown = Math.min(32, this.cooldown * 2);
    } else if (up !== undefined && this.waited >= this.cooldown && (median < VSYNC_MS || median * (up / this.scale) ** 2 < this.budgetMs * 0.75)) {
      this.level -= 1;
    } else return null;
    this.waited = 0;
    return this.scale;
  }
}
