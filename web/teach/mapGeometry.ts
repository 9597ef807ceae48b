/**
 * The bank map's geometry on its canvas: the points fitted into the canvas (one scale for both
 * axes, y up), the point nearest the pointer, the nearest point in an arrow key's direction, and a
 * pointer's place along a blend's segment. Pure: Node tests cover it.
 */

export interface Fit {
  readonly scale: number;
  readonly ox: number;
  readonly oy: number;
}

/** One scale for both axes (distances mean the same across and up), the points centred in w x h less `margin`. */
export function fitPoints(points: Float32Array, w: number, h: number, margin: number): Fit {
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (let i = 0; i + 1 < points.length; i += 2) {
    const x = points[i] as number, y = points[i + 1] as number;
    x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
  }
  if (!Number.isFinite(x0)) return { scale: 1, ox: w / 2, oy: h / 2 };
  const scale = Math.min((w - 2 * margin) / Math.max(x1 - x0, 1e-9), (h - 2 * margin) / Math.max(y1 - y0, 1e-9));
  return { scale, ox: w / 2 - scale * (x0 + x1) / 2, oy: h / 2 + scale * (y0 + y1) / 2 };
}

/** The points in canvas pixels, [count * 2]. */
export function screenPoints(points: Float32Array, fit: Fit): Float32Array {
  const out = new Float32Array(points.length);
  for (let i = 0; i + 1 < points.length; i += 2) {
    out[i] = fit.ox + fit.scale * (points[i] as number);
    out[i + 1] = fit.oy - fit.scale * (points[i + 1] as number);
  }
  return out;
}

/** The visible point nearest (x, y) within `radius` pixels, or -1. */
export function nearestPoint(screen: Float32Array, x: number, y: number, radius: number, visible: (i: number) => boolean = () => true, skip = -1): number {
  let best = -1;
  let bestD = radius * radius;
  for (let i = 0; 2 * i + 1 < screen.length; i++) {
    if (i === skip || !visible(i)) continue;
    const dx = (screen[2 * i] as number) - x, dy = (screen[2 * i + 1] as number) - y;
    const d = dx * dx + dy * dy;
    if (d <= bestD) {
      bestD = d;
      best = i;
    }
  }
  return best;
}

/** The visible point nearest `from` within 60 degrees of the direction (dx, dy) (screen pixels, y down), or -1. */
export function nearestInDirection(screen: Float32Array, from: number, dx: number, dy: number, visible: (i: number) => boolean = () => true): number {
  const fx = screen[2 * from] as number, fy = screen[2 * from + 1] as number;
  const len = Math.hypot(dx, dy) || 1;
  let best = -1;
  let bestScore = Infinity;
  for (let i = 0; 2 * i + 1 < screen.length; i++) {
    if (i === from || !visible(i)) continue;
    const px = (screen[2 * i] as number) - fx, py = (screen[2 * i + 1] as number) - fy;
    const d = Math.hypot(px, py);
    if (d < 1e-6) continue;
    const cos = (px * dx + py * dy) / (d * len);
    if (cos < 0.5) continue;
    const score = d * (2 - cos); // nearer and straighter first
    if (score < bestScore) {
      bestScore = score;
      best = i;
    }
  }
  return best;
}

/** Where (x, y) falls along the segment a -> b, in [0, 1]. */
export function alongSegment(ax: number, ay: number, bx: number, by: number, x: number, y: number): number {
  const vx = bx - ax, vy = by - ay;
  const l2 = vx * vx + vy * vy;
  if (l2 < 1e-9) return 0;
  return Math.min(1, Math.max(0, ((x - ax) * vx + (y - ay) * vy) / l2));
}

const PALETTE = ['#f2a65a', '#7fb0ff', '#8fd694', '#e88bb0', '#c9a0ff', '#f5d76e', '#6fd4d0', '#ff8c6b', '#b5c96a', '#a0a8ff', '#e0b48a', '#79c2ff'];

/** One colour per action: a fixed palette, then evenly spaced hues. */
export function actionColors(n: number): string[] {
  return Array.from({ length: n }, (_, i) => PALETTE[i] ?? `hsl(${Math.round((i * 137.5) % 360)} 65% 68%)`);
}
