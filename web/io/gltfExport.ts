/**
 * Binary glTF (.glb) of the skinned body with generated motions as animation clips.
 *
 * Conventions: metres, Y up, +Z forward, +X the body's left (glTF's own axes, so Blender, Unity
 * and three.js import it unchanged); one clip per motion, keyframes at every frame (1 / fps),
 * a quaternion track per joint and a translation track on the pelvis. The body's shape (its
 * morph target weights) is exported as it is on the page.
 *
 * Bundle size: GLTFExporter is only needed when a visitor downloads, so load this module lazily:
 * `const { exportGlb } = await import('./io/gltfExport')`.
 */
import { AnimationClip, QuaternionKeyframeTrack, VectorKeyframeTrack, type Object3D, type SkinnedMesh } from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { clone as cloneSkinned } from 'three/examples/jsm/utils/SkeletonUtils.js';
import { fullDetail } from '../viewer/bodyLod';
import { NUM_JOINTS, matrixToQuaternion, motionToLocalTransforms } from './motionTracks';

/**
 * An AnimationClip for one motion. motion: [frames, 147] in the pose layout; jointNames: the 24
 * bone names (manifest skeleton.joints, as the body's bones are named); restPelvisM: the
 * pelvis bone's rest position in its parent's frame (metres), the origin of the root translation.
 */
export function motionClip(
  name: string,
  motion: ArrayLike<number>,
  fps: number,
  jointNames: readonly string[],
  restPelvisM: readonly number[],
): AnimationClip {
  if (jointNames.length !== NUM_JOINTS) throw new Error(`expected ${NUM_JOINTS} joint names, got ${jointNames.length}`);
  if (!(fps > 0) || !Number.isFinite(fps)) throw new Error(`fps must be positive, got ${fps}`);
  const { frames, rotations, rootPositionsM } = motionToLocalTransforms(motion, restPelvisM);
  const times = new Float32Array(frames);
  for (let t = 0; t < frames; t++) times[t] = t / fps;

  const tracks = [];
  for (let j = 0; j < NUM_JOINTS; j++) {
    const q = new Float32Array(frames * 4);
    for (let t = 0; t < frames; t++) {
      matrixToQuaternion(rotations, (t * NUM_JOINTS + j) * 9, q, t * 4);
      // Keep consecutive keys in one hemisphere: players that interpolate components (Blender's
      // quaternion curves) would otherwise swing the long way round.
      if (t > 0) {
        const o = t * 4;
        const dot = q[o]! * q[o - 4]! + q[o + 1]! * q[o - 3]! + q[o + 2]! * q[o - 2]! + q[o + 3]! * q[o - 1]!;
        if (dot < 0) for (let k = 0; k < 4; k++) q[o + k] = -q[o + k]!;
      }
    }
    tracks.push(new QuaternionKeyframeTrack(`${jointNames[j]}.quaternion`, times, q));
  }
  tracks.push(new VectorKeyframeTrack(`${jointNames[0]}.position`, times, Float32Array.from(rootPositionsM)));
  return new AnimationClip(name, frames > 1 ? (frames - 1) / fps : 0, tracks);
}

/** The rest position (metres, parent frame) of the named bone of the first SkinnedMesh under `body`. */
export function restBonePosition(body: Object3D, boneName: string): [number, number, number] {
  const copy = cloneSkinned(body);
  const mesh = findSkinnedMesh(copy);
  mesh.skeleton.pose();
  const bone = mesh.skeleton.bones.find((b) => b.name === boneName);
  if (!bone) throw new Error(`the body has no bone named "${boneName}"`);
  return [bone.position.x, bone.position.y, bone.position.z];
}

/**
 * The .glb bytes of `body` (an Object3D holding a SkinnedMesh and its bones, e.g. the body asset's
 * scene) with `clips`. The body is cloned and put in its bind pose at the origin first, so what
 * the viewer currently shows (a posed, offset sample, the simplified body of a low render
 * quality) does not leak into the file.
 */
export async function exportGlb(body: Object3D, clips: readonly AnimationClip[]): Promise<ArrayBuffer> {
  const copy = cloneSkinned(body);
  copy.position.set(0, 0, 0);
  copy.quaternion.identity();
  copy.scale.set(1, 1, 1);
  copy.traverse((o) => {
    if (!(o as SkinnedMesh).isSkinnedMesh) return;
    const mesh = o as SkinnedMesh;
    mesh.skeleton.pose();
    mesh.geometry = fullDetail(mesh.geometry); // the full body even while the page draws the simplified one
  });
  copy.updateMatrixWorld(true);
  const out = await new GLTFExporter().parseAsync(copy, {
    binary: true,
    animations: [...clips],
    onlyVisible: false,
  });
  if (!(out instanceof ArrayBuffer)) throw new Error('GLTFExporter did not return binary glTF');
  return out;
}

function findSkinnedMesh(root: Object3D): SkinnedMesh {
  let found: SkinnedMesh | null = null;
  root.traverse((o) => {
    if (!found && (o as SkinnedMesh).isSkinnedMesh) found = o as SkinnedMesh;
  });
  if (!found) throw new Error('the body has no SkinnedMesh');
  return found;
}
