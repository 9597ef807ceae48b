// The "see inside" view's drags for the page bench (scripts/page-bench.mjs), measured like its
// sliders': each prepares the view and returns the drag's path, phase (seconds into the drag,
// mod 1) -> client point, pressed at phase 0.
//   latent pad        a circle of 2 standard deviations round the seed's z (the motion follows)
//   bank map: blend   the handle of a blend between two far-apart entries, swept along their segment
//   bank map: link    from one entry toward another and back, the pointer snapping to the points

/** Whether the built site has the view (a baseline from before it has not). */
export async function hasTeach(page) {
  return page.evaluate(() => window.__studio.teach != null);
}

async function openTeach(page, settle, patch = {}) {
  await page.evaluate((p) => window.__studio.set({ samples: 1, view: 'teach', lengthFrames: 60, filmBlend: 0, pad: { u: 0, v: 0 }, ...p }), patch);
  await settle(page);
  await page.waitForFunction(() => window.__studio.teach.mapReady(), null, { timeout: 60_000 });
}

async function padPath(page, settle) {
  await openTeach(page, settle);
  await page.locator('[data-control="latent-pad"]').scrollIntoViewIfNeeded();
  const [c, e] = await page.evaluate(() => [window.__studio.teach.padPoint(0, 0), window.__studio.teach.padPoint(1, 0)]);
  const r = 2 * (e.x - c.x);
  return (phase) => ({ x: c.x + r * Math.sin(2 * Math.PI * phase), y: c.y - r * Math.cos(2 * Math.PI * phase) });
}

/** Two entries far apart on the map (the first and the farthest from it), their client points. */
async function farPair(page) {
  await page.locator('[data-control="bank-map"]').scrollIntoViewIfNeeded();
  return page.evaluate(() => {
    const t = window.__studio.teach;
    const a = t.mapPoint(0);
    let best = 1;
    let bestD = 0;
    for (let i = 1; t.mapPoint(i); i++) {
      const p = t.mapPoint(i);
      const d = Math.hypot(p.x - a.x, p.y - a.y);
      if (d > bestD) [best, bestD] = [i, d];
    }
    return { a: 0, b: best, pa: a, pb: t.mapPoint(best) };
  });
}

async function blendPath(page, settle) {
  await openTeach(page, settle);
  const { a, b } = await farPair(page);
  await page.evaluate(([i, j]) => window.__studio.set({ filmA: { kind: 'entry', index: i }, filmB: { kind: 'entry', index: j }, filmBlend: 0.5 }), [a, b]);
  await settle(page);
  const { pa, pb } = await farPair(page);
  const at = (t) => ({ x: pa.x + t * (pb.x - pa.x), y: pa.y + t * (pb.y - pa.y) });
  return (phase) => at(0.5 + 0.4 * Math.sin(2 * Math.PI * phase));
}

async function linkPath(page, settle) {
  await openTeach(page, settle);
  const { pa, pb } = await farPair(page);
  return (phase) => {
    const t = phase < 0.5 ? 2 * phase : 2 - 2 * phase;
    return { x: pa.x + t * (pb.x - pa.x), y: pa.y + t * (pb.y - pa.y) + 20 * Math.sin(6 * Math.PI * phase) };
  };
}

export const TEACH_DRAGS = [['latent pad', padPath], ['bank map: blend handle', blendPath], ['bank map: point to point', linkPath]];
