/**
 * What the "see inside" view says aloud: the model's facts read from the manifest (actions, sizes,
 * layers, bank), and plain-language captions built from them. Nothing about the model is written
 * here; a manifest of another model gives other words. Pure: Node tests cover it.
 */
import { displayName, type Manifest } from '../generator/manifest';
import { PAD_EXTENT } from '../generator/latentPad';

export interface TeachFacts {
  readonly actions: readonly string[];
  readonly styles: readonly string[];
  /** z's length (and gamma's, beta's) */
  readonly latent: number;
  readonly gruLayers: number;
  readonly gruHidden: number;
  readonly bankCount: number;
  readonly joints: number;
  readonly channels: number;
  readonly fps: number;
  /** the frames of the training windows, when the manifest says */
  readonly trainFrames: number | null;
  /** how long its clips were measured to keep their action, when longer than its windows */
  readonly heldFrames: number | null;
  /** share of the bank's variance the map shows (its two axes together), null without a map */
  readonly mapVariance: number | null;
}

export function teachFacts(m: Manifest): TeachFacts {
  // the GRUs' size from the model's config (the graph takes z, gamma and beta only)
  const cfg = (m.model?.config ?? {}) as Record<string, unknown>;
  const size = (key: string) => (typeof cfg[key] === 'number' ? (cfg[key] as number) : 0);
  const v = m.bank_map?.variance;
  return {
    actions: m.actions.map(displayName),
    styles: m.styles.map(displayName),
    latent: m.decoder.latent_dim,
    gruLayers: size('decoder_gru_layers'),
    gruHidden: size('decoder_hidden'),
    bankCount: m.film_bank.count,
    joints: m.skeleton.joints.length,
    channels: m.pose.channels,
    fps: m.fps,
    trainFrames: m.decoder.train_lengths?.[1] ?? m.decoder.train_length ?? null,
    heldFrames: m.decoder.held_frames ?? null,
    mapVariance: v ? v[0] + v[1] : null,
  };
}

/** "a, b and c" */
export function listWords(words: readonly string[]): string {
  if (words.length <= 1) return words.join('');
  return `${words.slice(0, -1).join(', ')} and ${words[words.length - 1]}`;
}

const count = (n: number, one: string, many = `${one}s`) => `${n.toLocaleString('en-US')} ${n === 1 ? one : many}`;

export interface Captions {
  readonly intro: string;
  readonly latent: string;
  readonly film: string;
  readonly modulation: string;
  readonly decoder: string;
  readonly body: string;
  readonly pad: string;
  readonly everyAction: string;
  readonly severalZ: string;
  readonly bank: string;
}

export function captions(f: TeachFacts): Captions {
  const actions = `${count(f.actions.length, 'action')} (${listWords(f.actions.map((a) => a.toLowerCase()))})`;
  const styles = f.styles.length > 0 ? ` in ${count(f.styles.length, 'style')}` : '';
  const gru = f.gruLayers > 0 ? `${count(f.gruLayers, 'GRU layer')} of ${f.gruHidden} units` : 'GRU layers';
  return {
    intro:
      `This model makes ${actions}${styles}. It keeps apart how a body moves (the latent z) and which action it performs (FiLM\u2019s \u03b3 and \u03b2).`,
    latent:
      `A latent is a list of ${f.latent} numbers that holds how a motion moves (its pace, rhythm and posture) but not which action it is. ` +
      'Here it is drawn at random from the seed: a new seed, a new latent.',
    film:
      `FiLM (feature-wise linear modulation) writes the action into the latent: ${f.latent} scales \u03b3 and ${f.latent} shifts \u03b2, one per number of z. ` +
      'They come from the FiLM bank, recorded from one training clip.',
    modulation: 'Each number of z is multiplied by its \u03b3 and shifted by its \u03b2: z\u2032 = \u03b3 \u00b7 z + \u03b2. The same z with another (\u03b3, \u03b2) makes another action.',
    decoder:
      `A recurrent decoder (${gru}) writes the motion one frame at a time, ${f.fps} frames a second; latent reinforcement feeds it z again so that the latent keeps its say. ` +
      `Each frame is ${f.channels} numbers: ${f.joints} joint rotations of 6 numbers and the root\u2019s position. Below, a few joints\u2019 angles over time.`,
    body: `Each joint\u2019s rotation turns its bone and the skin follows: the ${f.joints}-joint body on the stage plays the numbers above.`,
    pad:
      `Drag the point to move z in a flat slice of its ${f.latent}-dimensional space, up to ${PAD_EXTENT} standard deviations along two random directions; ` +
      'the centre is the seed\u2019s own z. The action stays; the manner changes.',
    everyAction: 'The same z under every action: the \u201chow\u201d stays, the \u201cwhat\u201d changes. This is the uncoupling the model is named for.',
    severalZ: 'One action (the same bank entry) under several z: the \u201cwhat\u201d stays, the \u201chow\u201d changes.',
    bank:
      `Why a bank? While training, an action-aware encoder read each training motion with its label and gave its (\u03b3, \u03b2). ` +
      `To generate there is no motion to read, so the model draws from the ${count(f.bankCount, 'pair')} it recorded, one per training clip. ` +
      'Each point is one entry; points close together modulate z alike' +
      (f.mapVariance !== null ? ` (the two axes are the bank\u2019s principal components and keep ${Math.round(f.mapVariance * 100)}% of its spread).` : '.') +
      ' Click a point to play it; drag from one point to another to blend them.',
  };
}

/** A bank entry as the view names it: "#12 Walk · Normal · clip". */
export function entryName(m: Manifest, i: number): string {
  const e = m.film_bank.entries[i];
  if (!e) return `#${i}`;
  const style = m.styles[e.style];
  return `#${i} ${displayName(m.actions[e.action] ?? { id: e.action, name: String(e.action) })}${style ? ` \u00b7 ${displayName(style)}` : ''} \u00b7 ${e.clip}`;
}
