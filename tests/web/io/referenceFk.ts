/** Forward kinematics written independently of web/io (three.js maths), the yardstick of the export tests. */
import { Matrix4, Quaternion, Vector3 } from 'three';

/** 6D (first two columns) at x[o..o+6) -> rotation as a three.js Matrix4 (Gram-Schmidt). */
export function rot6dMatrix(x: ArrayLike<number>, o: number): Matrix4 {
  const a1 = new Vector3(x[o] as number, x[o + 1] as number, x[o + 2] as number);
  const a2 = new Vector3(x[o + 3] as number, x[o + 4] as number, x[o + 5] as number);
  const b1 = a1.clone().normalize();
  const b2 = a2.clone().sub(b1.clone().multiplyScalar(b1.dot(a2))).normalize();
  const b3 = new Vector3().crossVectors(b1, b2);
  return new Matrix4().makeBasis(b1, b2, b3);
}

export function rot6dQuaternion(x: ArrayLike<number>, o: number): Quaternion {
  return new Quaternion().setFromRotationMatrix(rot6dMatrix(x, o));
}

/** World joint positions [frames][24] in metres: pelvis = rest pelvis + translation, joint
 * j = parent + G_parent (rest_j - rest_parent). */
export function referenceJointPositions(motion: Float32Array, parents: readonly number[], rest: readonly number[][]): Vector3[][] {
  const frames = motion.length / 147;
  const out: Vector3[][] = [];
  for (let t = 0; t < frames; t++) {
    const b = t * 147;
    const global: Matrix4[] = [];
    const pos: Vector3[] = [];
    for (let j = 0; j < 24; j++) {
      const local = rot6dMatrix(motion, b + 6 * j);
      const p = parents[j] as number;
      const r = rest[j] as number[];
      if (p < 0) {
        global.push(local);
        pos.push(new Vector3(r[0]! + motion[b + 144]!, r[1]! + motion[b + 145]!, r[2]! + motion[b + 146]!));
      } else {
        const rp = rest[p] as number[];
        const off = new Vector3(r[0]! - rp[0]!, r[1]! - rp[1]!, r[2]! - rp[2]!).applyMatrix4(global[p]!);
        pos.push(pos[p]!.clone().add(off));
        global.push(global[p]!.clone().multiply(local));
      }
    }
    out.push(pos);
  }
  return out;
}
