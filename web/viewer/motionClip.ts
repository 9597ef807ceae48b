/**
 * One generated sample as playable data: per frame and joint a unit quaternion (from the 6D
 * rotation, Gram-Schmidt as in Zhou et al. 2019) and the root translation. Pure three.js math,
 * no scene, so it is tested in Node.
 */
import { Matrix4, Quaternion, Vector3 } from 'three';

export interface MotionClip {
  readonly frames: number;
  readonly joints: number;
  /** [frames, joints, 4] quaternions (x, y, z, w), local to the parent joint. */
  readonly quaternions: Float32Array;
  /** [frames, 3] root translation in metres (pose layout: relative to frame 0 / rest height). */
  readonly translation: Float32Array;
}

const b1 = new Vector3();
const b2 = new Vector3();
const b3 = new Vector3();
const m = new Matrix4();
const q = new Quaternion();

/**
 * 6D (a1, a2) -> rotation: b1 = a1/|a1|, b2 = (a2 - (b1.a2) b1)/|..|, b3 = b1 x b2.
 * 'columns': b1, b2, b3 are the matrix's columns; 'rows': its rows.
 */
export function rot6dToQuaternion(v: ArrayLike<number>, o: number, layout: 'columns' | 'rows', out: Quaternion): Quaternion {
  b1.set(v[o] as number, v[o + 1] as number, v[o + 2] as number);
  const a2x = v[o + 3] as number;
  const a2y = v[o + 4] as number;
  const a2z = v[o + 5] as number;
  if (b1.lengthSq() < 1e-12) b1.set(1, 0, 0);
  b1.normalize();
  const d = b1.x * a2x + b1.y * a2y + b1.z * a2z;
  b2.set(a2x - d * b1.x, a2y - d * b1.y, a2z - d * b1.z);
  if (b2.lengthSq() < 1e-12) {
    // a2 parallel to a1: any perpendicular completes the frame (degenerate network output).
    b2.set(Math.abs(b1.x) < 0.9 ? 1 : 0, Math.abs(b1.x) < 0.9 ? 0 : 1, 0);
    b2.addScaledVector(b1, -b2.dot(b1));
  }
  b2.normalize();
  b3.crossVectors(b1, b2);
  m.makeBasis(b1, b2, b3); // columns
  if (layout === 'rows') m.transpose();
  return out.setFromRotationMatrix(m);
}

/**
 * Sample `index` of a [count, T, channels] motion tensor, channels = joints * 6 + 3.
 */
export function clipFromMotion(data: Float32Array, dims: readonly [number, number, number], index: number, layout: 'columns' | 'rows'): MotionClip {
  const [, T, C] = dims;
  const J = (C - 3) / 6;
  const quaternions = new Float32Array(T * J * 4);
  const translation = new Float32Array(T * 3);
  const base = index * T * C;
  for (let t = 0; t < T; t++) {
    const f = base + t * C;
    for (let j = 0; j < J; j++) {
      rot6dToQuaternion(data, f + 6 * j, layout, q);
      // Keep consecutive frames in the same hemisphere, so interpolation takes the short way.
      const k = (t * J + j) * 4;
      let s = 1;
      if (t > 0) {
        const p = ((t - 1) * J + j) * 4;
        const dot = q.x * (quaternions[p] as number) + q.y * (quaternions[p + 1] as number) + q.z * (quaternions[p + 2] as number) + q.w * (quaternions[p + 3] as number);
        if (dot < 0) s = -1;
      }
      quaternions[k] = s * q.x;
      quaternions[k + 1] = s * q.y;
      quaternions[k + 2] = s * q.z;
      quaternions[k + 3] = s * q.w;
    }
    translation[t * 3] = data[f + 6 * J] as number;
    translation[t * 3 + 1] = data[f + 6 * J + 1] as number;
    translation[t * 3 + 2] = data[f + 6 * J + 2] as number;
  }
  return { frames: T, joints: J, quaternions, translation };
}

/**
 * The pose at a fractional frame: slerp between neighbouring frames' quaternions and lerp of the
 * translation. Writes [joints, 4] into `outQuats` and 3 values into `outTranslation`.
 */
export function sampleClip(clip: MotionClip, frame: number, outQuats: Float32Array, outTranslation: Float32Array): void {
  const f = Math.min(clip.frames - 1, Math.max(0, frame));
  const i0 = Math.floor(f);
  const i1 = Math.min(clip.frames - 1, i0 + 1);
  const a = f - i0;
  const J = clip.joints;
  for (let j = 0; j < J; j++) {
    Quaternion.slerpFlat(outQuats as unknown as number[], j * 4, clip.quaternions as unknown as number[], (i0 * J + j) * 4, clip.quaternions as unknown as number[], (i1 * J + j) * 4, a);
  }
  for (let k = 0; k < 3; k++) {
    const x0 = clip.translation[i0 * 3 + k] as number;
    const x1 = clip.translation[i1 * 3 + k] as number;
    outTranslation[k] = x0 + a * (x1 - x0);
  }
}

/** Total ground distance the root travels over the clip (x, z), in metres. */
export function rootTravel(clip: MotionClip): number {
  let d = 0;
  for (let t = 1; t < clip.frames; t++) {
    d += Math.hypot((clip.translation[t * 3] as number) - (clip.translation[(t - 1) * 3] as number), (clip.translation[t * 3 + 2] as number) - (clip.translation[(t - 1) * 3 + 2] as number));
  }
  return d;
}

/**
 * Forward kinematics over the whole clip: world joint positions [frames, joints, 3] (body frame)
 * from the clip's local rotations, rest joint positions [joints][3] (T-pose, identity rest
 * rotations) and a root position per frame given by `rootAt(frame, out)`. Writes into `reuse` when
 * it has the right length.
 */
export function jointPaths(
  clip: MotionClip,
  rest: readonly { x: number; y: number; z: number }[],
  parents: readonly number[],
  rootAt: (frame: number, out: Vector3) => void,
  reuse?: Float32Array,
): Float32Array {
  const J = clip.joints;
  const out = reuse?.length === clip.frames * J * 3 ? reuse : new Float32Array(clip.frames * J * 3);
  const world = Array.from({ length: J }, () => new Quaternion());
  const pos = Array.from({ length: J }, () => new Vector3());
  const local = new Quaternion();
  const off = new Vector3();
  for (let t = 0; t < clip.frames; t++) {
    for (let j = 0; j < J; j++) {
      local.fromArray(clip.quaternions, (t * J + j) * 4);
      const p = parents[j] as number;
      const w = world[j] as Quaternion;
      const x = pos[j] as Vector3;
      if (p < 0) {
        w.copy(local);
        rootAt(t, x);
      } else {
        const r = rest[j] as { x: number; y: number; z: number };
        const rp = rest[p] as { x: number; y: number; z: number };
        off.set(r.x - rp.x, r.y - rp.y, r.z - rp.z).applyQuaternion(world[p] as Quaternion);
        x.copy(pos[p] as Vector3).add(off);
        w.multiplyQuaternions(world[p] as Quaternion, local);
      }
      out[(t * J + j) * 3] = x.x;
      out[(t * J + j) * 3 + 1] = x.y;
      out[(t * J + j) * 3 + 2] = x.z;
    }
  }
  return out;
}

/**
 * Vertical shift that puts the clip's lowest contact on the floor: joints are compared with
 * their own rest height (capped at `capM`, about an ankle), so the lowest foot over the whole
 * clip ends at its rest height above y = 0. Returns the shift in metres.
 */
export function groundShift(paths: Float32Array, frames: number, restHeights: readonly number[], capM = 0.08): number {
  const J = restHeights.length;
  let lowest = Infinity;
  for (let t = 0; t < frames; t++) {
    for (let j = 0; j < J; j++) {
      const h = (paths[(t * J + j) * 3 + 1] as number) - Math.min(restHeights[j] as number, capM);
      if (h < lowest) lowest = h;
    }
  }
  return Number.isFinite(lowest) ? -lowest : 0;
}
