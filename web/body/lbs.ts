/**
 * CPU linear blend skinning and shape blend shapes: the reference the GPU path (three.js
 * SkinnedMesh, skinnedBody.ts) is tested against; mirror of export/umcvae/body/lbs.py.
 * Arrays are flat: positions [V*3], skin joints / weights [V*4], rotations [J*9] row-major.
 */
import type { BodyAsset } from './asset';
import { forwardKinematics } from './kinematics';
import { poseRotations } from './rot6d';
import { TRANSLATION_OFFSET } from './skeleton';

/** template [N*3] + sum_s shape[s] * dirs[s] -> [N*3] (N = vertices or joints). */
export function blendShapes(template: ArrayLike<number>, dirs: readonly ArrayLike<number>[],
  shape: ArrayLike<number> | undefined, out = new Float64Array(template.length)): Float64Array {
  for (let i = 0; i < template.length; i++) out[i] = template[i] as number;
  if (!shape) return out;
  if (shape.length !== dirs.length) throw new Error(`shape has ${shape.length} values, the body has ${dirs.length} shapes`);
  for (let s = 0; s < dirs.length; s++) {
    const w = shape[s] as number;
    const d = dirs[s] as ArrayLike<number>;
    if (w !== 0) for (let i = 0; i < template.length; i++) out[i] = (out[i] as number) + w * (d[i] as number);
  }
  return out;
}

/**
 * v' = sum_k w_k (R_jk (v - Jrest_jk) + J_jk) for every vertex.
 * rest [V*3]; skinJoints, skinWeights [V*4]; globalRotations [J*9]; joints, jointsRest [J*3].
 */
export function linearBlendSkinning(rest: ArrayLike<number>, skinJoints: ArrayLike<number>,
  skinWeights: ArrayLike<number>, globalRotations: ArrayLike<number>, joints: ArrayLike<number>,
  jointsRest: ArrayLike<number>, out = new Float64Array(rest.length)): Float64Array {
  const v = rest.length / 3;
  for (let i = 0; i < v; i++) {
    const x = rest[3 * i] as number, y = rest[3 * i + 1] as number, z = rest[3 * i + 2] as number;
    let ox = 0, oy = 0, oz = 0;
    for (let k = 0; k < 4; k++) {
      const w = skinWeights[4 * i + k] as number;
      if (w === 0) continue;
      const j = skinJoints[4 * i + k] as number;
      const dx = x - (jointsRest[3 * j] as number), dy = y - (jointsRest[3 * j + 1] as number), dz = z - (jointsRest[3 * j + 2] as number);
      const r = 9 * j;
      ox += w * ((globalRotations[r] as number) * dx + (globalRotations[r + 1] as number) * dy + (globalRotations[r + 2] as number) * dz + (joints[3 * j] as number));
      oy += w * ((globalRotations[r + 3] as number) * dx + (globalRotations[r + 4] as number) * dy + (globalRotations[r + 5] as number) * dz + (joints[3 * j + 1] as number));
      oz += w * ((globalRotations[r + 6] as number) * dx + (globalRotations[r + 7] as number) * dy + (globalRotations[r + 8] as number) * dz + (joints[3 * j + 2] as number));
    }
    out[3 * i] = ox;
    out[3 * i + 1] = oy;
    out[3 * i + 2] = oz;
  }
  return out;
}

export interface SkinnedFrame {
  /** [24*3] joint positions, metres, root translation included */
  readonly joints: Float64Array;
  /** [V*3] vertex positions */
  readonly vertices: Float64Array;
}

/**
 * One 147-channel frame (pose[offset .. offset+147)) and optional shape values -> joints and
 * vertices. The translation's Y is relative to the rest pelvis height, so it is simply added
 * to the rest pelvis, which already stands at that height.
 */
export function skinPose147(asset: BodyAsset, pose: ArrayLike<number>, shape?: ArrayLike<number>, offset = 0): SkinnedFrame {
  const n = asset.parents.length;
  const rest = blendShapes(asset.positions, asset.shapeVertexDirs, shape);
  const jointsRest = blendShapes(asset.jointsRest, asset.shapeJointDirs, shape);
  const { globalRotations, joints } = forwardKinematics(poseRotations(pose, n, offset), jointsRest, asset.parents);
  const vertices = linearBlendSkinning(rest, asset.skinJoints, asset.skinWeights, globalRotations, joints, jointsRest);
  const t = [0, 1, 2].map((k) => pose[offset + TRANSLATION_OFFSET + k] as number);
  for (let i = 0; i < joints.length; i++) joints[i] = (joints[i] as number) + (t[i % 3] as number);
  for (let i = 0; i < vertices.length; i++) vertices[i] = (vertices[i] as number) + (t[i % 3] as number);
  return { joints, vertices };
}
