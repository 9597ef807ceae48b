/** Small 2D-canvas helpers of the "see inside" view: crisp sizing, the colour scales, colour chips. */

/** A colour chip (set through the CSSOM: the page's CSP allows no inline style attribute). */
export function swatch(color: string, className = 'teach-dot'): HTMLElement {
  const el = document.createElement('i');
  el.className = className;
  el.style.background = color;
  return el;
}

/** Sizes the canvas's backing store to its CSS box times the pixel ratio; returns the context in CSS pixels. */
export function fitCanvas(canvas: HTMLCanvasElement): { ctx: CanvasRenderingContext2D; w: number; h: number } {
  const ratio = Math.min(2, window.devicePixelRatio || 1);
  const w = Math.max(1, canvas.clientWidth);
  const h = Math.max(1, canvas.clientHeight);
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
  }
  const ctx = canvas.getContext('2d') as CanvasRenderingContext2D;
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { ctx, w, h };
}

/** A diverging colour for x in [-1, 1]: blue below 0, the panel's grey at 0, orange above. */
export function diverging(x: number): string {
  const t = Math.max(-1, Math.min(1, x));
  const mid = [38, 43, 54];
  const end = t < 0 ? [127, 176, 255] : [242, 166, 90];
  const a = Math.abs(t) ** 0.8;
  const c = mid.map((m, i) => Math.round(m + (((end[i] as number) - m) * a)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
}
