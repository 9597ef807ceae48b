/**
 * The About panel's explanation in plain words, its facts (actions, sizes, layers, the bank) read
 * from the manifest (web/teach/captions.ts `teachFacts`), so another model's manifest gives other
 * words; without a manifest the words stay general. Pure: Node tests cover it.
 */
import { clipLengths, type Manifest } from '../generator/manifest';
import { listWords, teachFacts, type TeachFacts } from '../teach/captions';

/** The GRU layers latent reinforcement feeds z to (every layer after the first), in words. */
export function reinforcedLayers(gruLayers: number): string {
  if (gruLayers < 2) return 'the later GRU layers';
  return gruLayers === 2 ? 'GRU layer 2' : `GRU layers 2-${gruLayers}`;
}

function reinforcement(m: Manifest | null | undefined): boolean {
  const cfg = (m?.model?.config ?? {}) as Record<string, unknown>;
  return cfg.latent_reinforcement !== false;
}

function actionExamples(f: TeachFacts | null): string {
  if (!f || f.actions.length === 0) return '';
  const shown = f.actions.slice(0, 3).map((a) => `"${a.toLowerCase()}"`);
  return f.actions.length > 3 ? ` (${shown.join(', ')}, ...)` : ` (${listWords(shown)})`;
}

/** The manifest's facts, or null without one (or with only a part of one, as some tests give). */
export function aboutFacts(manifest: Manifest | null | undefined): TeachFacts | null {
  return manifest && Array.isArray(manifest.actions) ? teachFacts(manifest) : null;
}

/** "; it was trained on windows of up to N frames ..." from the manifest, or nothing without it. */
function trainedFor(f: TeachFacts | null, manifest: Manifest | null | undefined): string {
  if (!f || !f.trainFrames || !manifest) return '';
  const seconds = (n: number) => `${n} frames (${(n / f.fps).toFixed(1)} s)`;
  const trained = `; it was trained on windows of up to ${seconds(f.trainFrames)}`;
  if (f.heldFrames && f.heldFrames > f.trainFrames) {
    return `${trained}, and its clips were measured to keep their action up to ${seconds(f.heldFrames)}, so the page offers clips up to ${clipLengths(manifest)[1]} frames`;
  }
  return `${trained}, and the page offers clips up to that length`;
}

/** One paragraph per string. */
export function explanation(manifest?: Manifest | null): string[] {
  const f = aboutFacts(manifest);
  const z = f ? `a latent code z of ${f.latent} numbers` : 'a latent code z';
  const decoder = f && f.gruLayers > 0 ? `decoder of ${f.gruLayers} GRU layers` : 'GRU decoder';
  const bank = f ? `a FiLM bank of ${f.bankCount.toLocaleString('en-US')} entries` : 'a FiLM bank';
  const paragraphs = [
    `UM-CVAE is a conditional variational autoencoder that makes a 3D human motion for an action you choose${actionExamples(f)}. ` +
      'It separates what is common to all motions from what is specific to the action.',
    `An action-agnostic encoder looks at a motion without its label and compresses it into ${z}: ` +
      'rhythm, pace and posture, whatever the action. Here z is simply drawn at random from a seed.',
    'During training, an action-aware "teacher" encoder sees the motion and its label and produces two vectors, ' +
      'gamma and beta. FiLM (feature-wise linear modulation) turns z into z\u2032 = gamma \u00d7 z + beta, which the ' +
      `${decoder} turns back into a motion, frame by frame${trainedFor(f, manifest)}.`,
    'At inference there is no motion to show the teacher, so the (gamma, beta) pairs it produced for the training ' +
      `motions are stored in ${bank}. Generating means: pick a bank entry of the action, modulate a random z, ` +
      'decode. Blending two entries (slider A\u2013B) morphs one action or style into another.',
    'Every clip, and every sequence of actions, is decoded in one pass on one clock, from its first frame to its last: ' +
      'in a sequence, gamma and beta move frame by frame from one segment\u2019s bank entry to the next over each transition, ' +
      'the GRU carrying the motion across the seams, which a light low-pass then smooths.',
  ];
  if (reinforcement(manifest)) {
    paragraphs.push(`Latent reinforcement adds the unmodulated z once more to the input of ${reinforcedLayers(f?.gruLayers ?? 0)}, ` +
      'so the decoder keeps listening to z: different seeds give visibly different motions of the same action.');
  }
  return paragraphs;
}
