/**
 * Adaptive render quality: the drawing buffer's scale, then the scene's detail, follow the frame
 * time, so a slow renderer (software WebGL, a weak GPU) keeps its frame rate and a fast one keeps
 * full quality. One step down when a window of frames is over the budget (its upper quartile: two
 * frames in eight that miss the display's 30-frames-per-second slot are enough, one hiccup is not);
 * when frames are far over it (FAR_OVER times), a decision after a few frames and a jump to the
 * first level predicted to fit, so a renderer at 3 frames per second reaches its level in seconds,
 * not one level per window; one step up when the upper level's predicted frame stays well within
 * the budget. Pure: fed frame intervals in ms, returns the level.
 *
 * The levels' order and costs come from measurements on SwiftShader (docs/page-bench.md): pixels
 * go first (a weak GPU is fill-bound), but a software renderer pays mostly per triangle, so the
 * last levels draw the simplified body (web/viewer/bodyLod) and then drop the shadow map and the
 * lit floor.
 */
export interface QualityLevel {
  /** drawing-buffer scale on top of the pixel ratio */
  readonly scale: number;
  /** the simplified body instead of the full mesh */
  readonly lowDetail: boolean;
  /** no shadow map, unlit floor (contact shadows stay) */
  readonly cheapLighting: boolean;
  /** frame cost relative to level 0, for the step-up prediction */
  readonly cost: number;
}

const level = (scale: number, lowDetail: boolean, cheapLighting: boolean, cost: number): QualityLevel => ({ scale, lowDetail, cheapLighting, cost });

/**
 * Costs: pixel count for the scale steps; the detail steps from SwiftShader frames at 0.35
 * (full body 611 ms, simplified body 1/8 of the triangles 3x less, then cheap lighting half again);
 * the last level, a smaller buffer again, is what keeps slider drags at 30 frames per second on
 * SwiftShader (docs/page-bench.md).
 */
export const QUALITY_LEVELS: readonly QualityLevel[] = [
  level(1, false, false, 1),
  level(0.75, false, false, 0.75 ** 2),
  level(0.5, false, false, 0.5 ** 2),
  level(0.35, false, false, 0.35 ** 2),
  level(0.35, true, false, 0.35 ** 2 / 3),
  level(0.35, true, true, 0.35 ** 2 / 6),
  level(0.25, true, true, 0.25 ** 2 / 6),
];

export interface RenderQualityOptions {
  /** the frame time to stay under (ms); 30 frames per second by default */
  readonly budgetMs?: number;
  /** frames per decision */
  readonly window?: number;
  /** the lowest level allowed (QUALITY_LEVELS index); all of them by default */
  readonly floor?: number;
}

/** Intervals this short are the display's own rate: the frame's real cost is unknown, but low. */
const VSYNC_MS = 20;
/** Frames this many times over the budget are far over it: decide early and skip levels. */
export const FAR_OVER = 3;
/** Frames per decision while every one of them is far over the budget. */
const FAR_WINDOW = 3;

export class RenderQuality {
  private index = 0;
  private readonly recent: number[] = [];
  private readonly budgetMs: number;
  private readonly window: number;
  private readonly floor: number;
  /** windows to wait after a step down before trying a step up (doubles each step down) */
  private cooldown = 1;
  private waited = 0;

  constructor(options: RenderQualityOptions = {}) {
    this.budgetMs = options.budgetMs ?? 1000 / 30;
    this.window = options.window ?? 8;
    this.floor = Math.min(QUALITY_LEVELS.length - 1, Math.max(0, options.floor ?? QUALITY_LEVELS.length - 1));
  }

  get level(): QualityLevel {
    return QUALITY_LEVELS[this.index] as QualityLevel;
  }

  /** The level's index in QUALITY_LEVELS (0: full quality). */
  get levelIndex(): number {
    return this.index;
  }

  get scale(): number {
    return this.level.scale;
  }

  /** Feeds one frame interval; returns the new level when it changed, else null. */
  frame(ms: number): QualityLevel | null {
    if (!(ms > 0) || !Number.isFinite(ms)) return null;
    this.recent.push(ms);
    const far = this.recent.length >= FAR_WINDOW && this.recent.every((t) => t > this.budgetMs * FAR_OVER);
    if (this.recent.length < this.window && !far) return null;
    const sorted = [...this.recent].sort((a, b) => a - b);
    const median = sorted[sorted.length >> 1] as number;
    // intervals come in whole display frames (16.7, 33.3, 50 ms): a median at 33.3 ms hid up to 3 of
    // 8 frames at 50 ms (25 frames per second)
    const slow = sorted[Math.floor(sorted.length * 0.75)] as number;
    this.recent.length = 0;
    this.waited += 1;
    const up = QUALITY_LEVELS[this.index - 1];
    if (slow > this.budgetMs * 1.1 && this.index < this.floor) {
      this.index = far ? this.firstFitting(median) : this.index + 1;
      this.cooldown = Math.min(32, this.cooldown * 2);
    } else if (up !== undefined && this.waited >= this.cooldown && (median < VSYNC_MS || (median * up.cost) / this.level.cost < this.budgetMs * 0.75)) {
      this.index -= 1;
    } else return null;
    this.waited = 0;
    return this.level;
  }

  /** The first level below the current one whose predicted frame fits the budget, else the floor. */
  private firstFitting(median: number): number {
    const cost = this.level.cost;
    let next = this.index + 1;
    while (next < this.floor && (median * (QUALITY_LEVELS[next] as QualityLevel).cost) / cost > this.budgetMs) next += 1;
    return next;
  }
}
