/**
 * The latent pad's point in the link (the "see inside" view, web/teach): `pad=u,v`, each in
 * standard deviations of z along the pad's directions (web/generator/latentPad). Absent at the
 * centre. Kept apart from urlState.ts, which calls these two functions.
 */
import { PAD_EXTENT } from '../generator/latentPad';

export interface PadPoint {
  readonly u: number;
  readonly v: number;
}

export const PAD_CENTRE: PadPoint = { u: 0, v: 0 };
const NUMBER = /^[+-]?(\d+(\.\d*)?|\.\d+)$/;

/** `pad`'s value -> the point; anything malformed or off the pad is the centre, with a notice. */
export function parsePad(value: string | undefined, note: (key: string, value: string, reason: string) => void): PadPoint {
  if (value === undefined) return PAD_CENTRE;
  const parts = value.split(',');
  if (parts.length !== 2 || !parts.every((p) => p.length <= 12 && NUMBER.test(p))) {
    note('pad', value, 'expected two numbers "u,v"');
    return PAD_CENTRE;
  }
  const [u, v] = parts.map(Number) as [number, number];
  if (Math.abs(u) > PAD_EXTENT || Math.abs(v) > PAD_EXTENT) {
    note('pad', value, `out of range -${PAD_EXTENT} to ${PAD_EXTENT}`);
    return PAD_CENTRE;
  }
  return { u: u === 0 ? 0 : u, v: v === 0 ? 0 : v };
}

/** Writes `pad` unless the point is the centre. */
export function writePad(p: URLSearchParams, pad: PadPoint): void {
  if (pad.u !== 0 || pad.v !== 0) p.set('pad', `${String(pad.u)},${String(pad.v)}`);
}
