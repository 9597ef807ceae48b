/** Shared test inputs: the committed body.glb, the Python parity fixture, and glb patching. */
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';

const REPO = resolve(__dirname, '../../..');

export function bodyBytes(): Uint8Array {
  return new Uint8Array(readFileSync(resolve(REPO, 'public/models/body.glb')));
}

export interface SkinningFixture {
  bodySha256: string;
  shapeNames: string[];
  poses: number[][];
  shapes: number[][];
  vertexIndices: number[];
  joints: number[][][];
  vertices: number[][][];
}

export function skinningFixture(): SkinningFixture {
  return JSON.parse(readFileSync(resolve(REPO, 'tests/fixtures/body/skinning.json'), 'utf8')) as SkinningFixture;
}

// eslint-disable-next-line @typescript-eslint/no-explicit-any
type Json = any;

/** Splits a glb into its JSON and BIN chunk. */
export function splitGlb(bytes: Uint8Array): { gltf: Json; bin: Uint8Array } {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const jsonLength = view.getUint32(12, true);
  const gltf = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength))) as Json;
  const binLength = view.getUint32(20 + jsonLength, true);
  const bin = bytes.slice(28 + jsonLength, 28 + jsonLength + binLength);
  return { gltf, bin };
}

/** Reassembles a glb after editing its JSON (and optionally its BIN chunk). */
export function patchGlb(bytes: Uint8Array, edit: (gltf: Json, bin: Uint8Array) => void): Uint8Array {
  const { gltf, bin } = splitGlb(bytes);
  edit(gltf, bin);
  let text = new TextEncoder().encode(JSON.stringify(gltf));
  const pad = (4 - (text.length % 4)) % 4;
  if (pad) text = Uint8Array.from([...text, ...new Array<number>(pad).fill(0x20)]);
  const out = new Uint8Array(28 + text.length + bin.length);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, out.length, true);
  view.setUint32(12, text.length, true);
  view.setUint32(16, 0x4e4f534a, true);
  out.set(text, 20);
  view.setUint32(20 + text.length, bin.length, true);
  view.setUint32(24 + text.length, 0x004e4942, true);
  out.set(bin, 28 + text.length);
  return out;
}
