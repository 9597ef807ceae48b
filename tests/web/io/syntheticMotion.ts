/** Test fixtures shared by the export tests: an SMPL-like rest skeleton (metres, soles at y = 0,
 * Y up, +Z forward, +X the body's left) and seeded random motions in the pose layout. */
import { SMPL_JOINTS as JOINTS, SMPL_PARENTS as PARENTS } from '../../../web/body/skeleton';

export const SMPL_JOINTS: string[] = [...JOINTS];
export const SMPL_PARENTS: number[] = [...PARENTS];
export const REST_JOINTS_M: number[][] = [
  [0, 0.93, 0], [0.07, 0.84, 0], [-0.07, 0.84, 0], [0, 1.04, -0.01], [0.1, 0.47, 0.01],
  [-0.1, 0.47, 0.01], [0, 1.17, 0.01], [0.09, 0.07, -0.03], [-0.09, 0.07, -0.03], [0, 1.22, 0.02],
  [0.11, 0.02, 0.09], [-0.11, 0.02, 0.09], [0, 1.43, -0.01], [0.08, 1.34, 0], [-0.08, 1.34, 0],
  [0, 1.5, 0.04], [0.17, 1.37, -0.01], [-0.17, 1.37, -0.01], [0.43, 1.36, -0.03], [-0.43, 1.36, -0.03],
  [0.68, 1.37, -0.03], [-0.68, 1.37, -0.03], [0.76, 1.36, -0.04], [-0.76, 1.36, -0.04],
];

export function mulberry32(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** [frames, 147] float32: unnormalised random 6D per joint (any rotation) and a wandering root. */
export function randomMotion(frames: number, seed: number): Float32Array {
  const rand = mulberry32(seed);
  const gauss = (): number => Math.sqrt(-2 * Math.log(1 - rand())) * Math.cos(2 * Math.PI * rand());
  const m = new Float32Array(frames * 147);
  let x = 0, z = 0;
  for (let t = 0; t < frames; t++) {
    for (let c = 0; c < 144; c++) m[t * 147 + c] = gauss();
    if (t > 0) {
      x += 0.05 * gauss();
      z += 0.05 + 0.02 * gauss();
    }
    m[t * 147 + 144] = x;
    m[t * 147 + 145] = 0.1 * gauss();
    m[t * 147 + 146] = z;
  }
  return m;
}
