/**
 * The `sequence` part of the raw JSON export of an action sequence: its segments (action, style,
 * frame range [start, end), the bank row of each sample with its source clip) and the schedule
 * (requested transition length, easing, each seam's frame and actual transition width, and the
 * seam smoothing's settings); the whole sequence is decoded in one pass on one clock.
 */
import type { Manifest } from '../generator/manifest';
import type { SequenceRecord } from '../generator/sequenceSpec';
import { stepSettings } from '../motion/run';

export function sequenceSection(record: SequenceRecord, manifest: Manifest): Record<string, unknown> {
  const smoothing = stepSettings(manifest.motion_steps, 'seam_smoothing');
  const actionName = (id: number): string => manifest.actions[id]?.name ?? String(id);
  const styleName = (id: number | null): string | null => (id === null ? null : (manifest.styles[id]?.name ?? String(id)));
  return {
    frames: record.frames,
    segments: record.segments.map((s) => ({
      action: actionName(s.action),
      style: styleName(s.style),
      start: s.start,
      end: s.start + s.frames,
      frames: s.frames,
      entries: s.entries.map((index) => ({ index, clip: manifest.film_bank.entries[index]?.clip ?? null })),
    })),
    schedule: {
      transition: record.transition,
      easing: record.easing,
      placement: 'centred on each seam, clipped to both neighbouring segments',
      seams: record.seams.map((s) => ({ frame: s.frame, transition: s.width })),
      seam_smoothing: smoothing ? { sigma: smoothing.sigma, half: smoothing.half } : null,
    },
  };
}
