/** Canvas-drawn gradient textures for the stage (floor vignette) and the contact shadows. */
import { CanvasTexture } from 'three';

export type ColorStops = readonly (readonly [number, string])[];

/** A square texture of `size` px with a radial gradient from the centre (0) to the edge (1). */
export function radialGradientTexture(size: number, stops: ColorStops): CanvasTexture {
  const c = document.createElement('canvas');
  c.width = c.height = size;
  const ctx = c.getContext('2d');
  if (ctx) {
    const g = ctx.createRadialGradient(size / 2, size / 2, 0, size / 2, size / 2, size / 2);
    for (const [at, color] of stops) g.addColorStop(at, color);
    ctx.fillStyle = g;
    ctx.fillRect(0, 0, size, size);
  }
  return new CanvasTexture(c);
}
