/** Random valid sequences and the invariants of a parsed one, shared by the link tests. */
import { EASINGS, MAX_SEGMENTS, MAX_SEQUENCE_FRAMES } from '../../../web/generator/sequenceSpec';
import type { SequenceLinkContext, SequenceState } from '../../../web/ui/sequenceLink';

export function randomSequence(rand: () => number, ctx: SequenceLinkContext): SequenceState {
  const pick = <T>(xs: readonly T[]): T => xs[Math.floor(rand() * xs.length)] as T;
  const n = 1 + Math.floor(rand() * MAX_SEGMENTS);
  const segments = Array.from({ length: n }, () => ({
    action: pick(ctx.actions),
    frames: 20 + Math.floor(rand() * 81), // 12 x 100 frames stay within the 1,200 limit
    style: rand() < 0.5 ? 'any' : pick(ctx.styles),
    entry: rand() < 0.3 ? Math.floor(rand() * ctx.bankCount) : null,
  }));
  return { segments, transition: Math.floor(rand() * 31), easing: pick(EASINGS) };
}

/** What is wrong with a parsed sequence (plain checks, fast enough for thousands of cases). */
export function sequenceViolations(s: SequenceState | null, ctx: SequenceLinkContext): string[] {
  if (s === null) return [];
  const bad: string[] = [];
  if (s.segments.length < 1 || s.segments.length > MAX_SEGMENTS) bad.push(`segments ${s.segments.length}`);
  let total = 0;
  for (const g of s.segments) {
    if (!ctx.actions.includes(g.action)) bad.push(`segment action ${g.action}`);
    if (!(g.style === 'any' || ctx.styles.includes(g.style))) bad.push(`segment style ${g.style}`);
    if (!(Number.isInteger(g.frames) && g.frames >= 20 && g.frames <= 200)) bad.push(`segment frames ${g.frames}`);
    if (!(g.entry === null || (Number.isInteger(g.entry) && g.entry >= 0 && g.entry < ctx.bankCount))) bad.push(`segment entry ${g.entry}`);
    if (Object.keys(g).sort().join() !== 'action,entry,frames,style') bad.push(`segment keys ${Object.keys(g).join()}`);
    total += g.frames;
  }
  if (total > MAX_SEQUENCE_FRAMES) bad.push(`frames ${total}`);
  if (!(Number.isInteger(s.transition) && s.transition >= 0 && s.transition <= 30)) bad.push(`transition ${s.transition}`);
  if (!EASINGS.includes(s.easing)) bad.push(`easing ${s.easing}`);
  return bad;
}
