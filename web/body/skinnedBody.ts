/**
 * three.js adapter: a SkinnedMesh + Skeleton built from a parsed BodyAsset (GPU skinning in the
 * page). Per frame, `setPose` turns the 6D rotations into bone quaternions and moves the root
 * bone by the translation; `setShape` drives the morph targets and moves the joints with them.
 *
 * Rest frames are world-aligned (docs/architecture.md), so a bone's rest transform is a pure
 * translation by its offset from the parent and its inverse bind matrix a translation by
 * -joint: the pose's local rotations go straight into bone.quaternion.
 */
import {
  Bone,
  BufferAttribute,
  BufferGeometry,
  Float32BufferAttribute,
  Matrix4,
  MeshStandardMaterial,
  Skeleton,
  SkinnedMesh,
  Uint16BufferAttribute,
  type Material,
} from 'three';
import type { BodyAsset } from './asset';
import { blendShapes } from './lbs';
import { rot6dToMatrix } from './rot6d';
import { POSE_CHANNELS, TRANSLATION_OFFSET } from './skeleton';

export class SkinnedBody {
  readonly mesh: SkinnedMesh;
  readonly skeleton: Skeleton;
  readonly bones: readonly Bone[];
  readonly shapeNames: readonly string[];
  private readonly asset: BodyAsset;
  /** rest joints of the current shape [24*3] */
  private jointsRest: Float64Array;
  private readonly translation = new Float64Array(3);
  private readonly rotation = new Float64Array(9);
  private readonly m4 = new Matrix4();
  /** false when the geometry was handed in (shared by several bodies, disposed by its owner) */
  private readonly ownsGeometry: boolean;

  /**
   * `geometry` from SkinnedBody.geometry(asset) lets several bodies share one set of vertex
   * buffers on the GPU (each body keeps its own skeleton, material and shape influences).
   */
  constructor(asset: BodyAsset, material: Material = new MeshStandardMaterial({ color: 0xcc9e85, roughness: 0.7 }), geometry?: BufferGeometry) {
    this.asset = asset;
    this.shapeNames = asset.shapeNames;
    this.ownsGeometry = geometry === undefined;
    this.mesh = new SkinnedMesh(geometry ?? SkinnedBody.geometry(asset), material);
    this.mesh.name = 'body';
    this.mesh.frustumCulled = false; // the rest-pose bounds do not follow the animation
    this.bones = asset.jointNames.map((name) => Object.assign(new Bone(), { name }));
    asset.parents.forEach((p, j) => {
      const bone = this.bones[j] as Bone;
      if (p >= 0) (this.bones[p] as Bone).add(bone);
      else this.mesh.add(bone);
    });
    this.jointsRest = Float64Array.from(asset.jointsRest);
    this.skeleton = new Skeleton([...this.bones], this.bones.map(() => new Matrix4()));
    this.applyRestJoints();
    this.mesh.bind(this.skeleton, new Matrix4());
    this.setPose(undefined);
  }

  /** The asset's mesh as three.js geometry: positions, normals, UVs, skin, shape morph targets. */
  static geometry(asset: BodyAsset): BufferGeometry {
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new Float32BufferAttribute(asset.positions, 3));
    if (asset.normals) geometry.setAttribute('normal', new Float32BufferAttribute(asset.normals, 3));
    else geometry.computeVertexNormals();
    if (asset.uvs) geometry.setAttribute('uv', new Float32BufferAttribute(asset.uvs, 2));
    geometry.setAttribute('skinIndex', new Uint16BufferAttribute(Uint16Array.from(asset.skinJoints), 4));
    geometry.setAttribute('skinWeight', new Float32BufferAttribute(asset.skinWeights, 4));
    geometry.setIndex(new BufferAttribute(asset.indices, 1));
    if (asset.shapeVertexDirs.length) {
      // offsets per unit of shape, added to the rest positions (three applies them before skinning)
      geometry.morphAttributes.position = asset.shapeVertexDirs.map((d) => new Float32BufferAttribute(d, 3));
      geometry.morphTargetsRelative = true;
    }
    return geometry;
  }

  /**
   * pose[offset .. offset+147): 24 local rotations as 6D then the root translation (metres);
   * undefined = the rest pose.
   */
  setPose(pose: ArrayLike<number> | undefined, offset = 0): void {
    if (pose && pose.length < offset + POSE_CHANNELS) throw new Error(`pose needs ${POSE_CHANNELS} values from offset ${offset}`);
    this.bones.forEach((bone, j) => {
      if (!pose) {
        bone.quaternion.identity();
        return;
      }
      const r = rot6dToMatrix(pose, offset + 6 * j, this.rotation, 0);
      this.m4.set(r[0]!, r[1]!, r[2]!, 0, r[3]!, r[4]!, r[5]!, 0, r[6]!, r[7]!, r[8]!, 0, 0, 0, 0, 1);
      bone.quaternion.setFromRotationMatrix(this.m4);
    });
    for (let k = 0; k < 3; k++) this.translation[k] = pose ? (pose[offset + TRANSLATION_OFFSET + k] as number) : 0;
    this.placeRoot();
  }

  /** shape values, one per shapeNames entry (0 = default body); moves vertices and joints. */
  setShape(values: ArrayLike<number>): void {
    if (values.length !== this.shapeNames.length) {
      throw new Error(`shape has ${values.length} values, the body has ${this.shapeNames.length} shapes`);
    }
    const influences = this.mesh.morphTargetInfluences ?? [];
    for (let s = 0; s < values.length; s++) influences[s] = values[s] as number;
    this.jointsRest = blendShapes(this.asset.jointsRest, this.asset.shapeJointDirs, values);
    this.applyRestJoints();
  }

  /** Bone rest offsets and inverse bind matrices for the current shape's joints. */
  private applyRestJoints(): void {
    const j3 = this.jointsRest;
    this.asset.parents.forEach((p, j) => {
      const bone = this.bones[j] as Bone;
      if (p >= 0) bone.position.set(j3[3 * j]! - j3[3 * p]!, j3[3 * j + 1]! - j3[3 * p + 1]!, j3[3 * j + 2]! - j3[3 * p + 2]!);
      (this.skeleton.boneInverses[j] as Matrix4).makeTranslation(-j3[3 * j]!, -j3[3 * j + 1]!, -j3[3 * j + 2]!);
    });
    this.placeRoot();
  }

  private placeRoot(): void {
    const root = this.asset.parents.indexOf(-1);
    const j3 = this.jointsRest;
    (this.bones[root] as Bone).position.set(
      j3[3 * root]! + this.translation[0]!, j3[3 * root + 1]! + this.translation[1]!, j3[3 * root + 2]! + this.translation[2]!);
  }

  dispose(): void {
    if (this.ownsGeometry) this.mesh.geometry.dispose();
    this.skeleton.dispose();
  }
}
