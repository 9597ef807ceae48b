/**
 * The body asset as the viewer uses it: parsed and checked once by web/body (parseBody), then any
 * number of posable GPU-skinned instances (web/body's SkinnedBody) sharing one geometry, each with
 * its own skeleton, material tint and shape. The viewer poses bones from its own interpolated quaternions (smooth
 * playback between the 20 fps frames), so this adapter only adds: joint names checked against the
 * manifest, shape by name, and the shaped rest joints the grounding and overlays need.
 */
import { Bone, BufferGeometry, Color, Group, MeshStandardMaterial, SkinnedMesh, Vector3 } from 'three';
import { BodyAssetError, parseBody, type BodyAsset } from '../body/asset';
import { blendShapes } from '../body/lbs';
import { SkinnedBody } from '../body/skinnedBody';
import { loadSimplifier, simplifiedGeometry } from './bodyLod';

export interface ShapeTarget {
  readonly name: string;
}

export class BodyTemplateError extends Error {
  override name = 'BodyTemplateError';
}

function toVectors(flat: ArrayLike<number>): Vector3[] {
  return Array.from({ length: flat.length / 3 }, (_, j) => new Vector3(flat[3 * j] as number, flat[3 * j + 1] as number, flat[3 * j + 2] as number));
}

export class BodyTemplate {
  /** [joints] rest joint positions of the default shape (body frame, metres) */
  readonly restJoints: readonly Vector3[];
  readonly shapes: readonly ShapeTarget[];
  private sharedGeometry: BufferGeometry | null = null;
  private lowGeometry: Promise<BufferGeometry> | null = null;

  private constructor(
    readonly asset: BodyAsset,
    /** joint names in manifest order (= the asset's order, checked) */
    readonly joints: readonly string[],
    readonly parents: readonly number[],
  ) {
    this.restJoints = toVectors(asset.jointsRest);
    this.shapes = asset.shapeNames.map((name) => ({ name }));
  }

  /** Parses body.glb bytes; the skin's joints must be the manifest's, in the same order. */
  static async parse(bytes: Uint8Array, joints: readonly string[], parents: readonly number[]): Promise<BodyTemplate> {
    let asset: BodyAsset;
    try {
      asset = parseBody(bytes);
    } catch (err) {
      if (err instanceof BodyAssetError) throw new BodyTemplateError(`body.glb: ${err.message}`);
      throw err;
    }
    const same = asset.jointNames.length === joints.length && asset.jointNames.every((n, i) => n === joints[i] && asset.parents[i] === parents[i]);
    if (!same) throw new BodyTemplateError(`body.glb's skeleton (${asset.jointNames.join(', ')}) is not the manifest's (${joints.join(', ')})`);
    return new BodyTemplate(asset, joints, parents);
  }

  instantiate(color: Color): BodyInstance {
    return new BodyInstance(this, color);
  }

  /** One geometry for every instance: the vertex buffers go to the GPU once. */
  geometry(): BufferGeometry {
    this.sharedGeometry ??= SkinnedBody.geometry(this.asset);
    return this.sharedGeometry;
  }

  /** The shared geometry with a simplified triangle list (web/viewer/bodyLod), made once. */
  lowDetailGeometry(): Promise<BufferGeometry> {
    this.lowGeometry ??= loadSimplifier().then((s) => simplifiedGeometry(this.geometry(), s));
    return this.lowGeometry;
  }
}

/** One posable body. `root` goes into the scene; pose it with setPose, shape it with setShape. */
export class BodyInstance {
  readonly root = new Group();
  readonly mesh: SkinnedMesh;
  readonly bones: readonly Bone[];
  readonly material: MeshStandardMaterial;
  /** Rest joint positions of the current shape, body frame. */
  readonly restJoints: Vector3[];
  private readonly body: SkinnedBody;
  private readonly rootIndex: number;

  constructor(
    private readonly template: BodyTemplate,
    color: Color,
  ) {
    this.material = new MeshStandardMaterial({ color, roughness: 0.62, metalness: 0 });
    this.body = new SkinnedBody(template.asset, this.material, template.geometry());
    this.mesh = this.body.mesh;
    this.mesh.castShadow = true;
    this.bones = this.body.bones;
    this.rootIndex = template.parents.indexOf(-1);
    this.restJoints = template.restJoints.map((v) => v.clone());
    this.root.add(this.mesh);
  }

  /** Shape values by name (missing names = 0): morph targets, joints and bind matrices. */
  setShape(weights: Readonly<Record<string, number>>): void {
    const { asset } = this.template;
    const values = asset.shapeNames.map((n) => weights[n] ?? 0);
    this.body.setShape(values);
    const joints = blendShapes(asset.jointsRest, asset.shapeJointDirs, values);
    toVectors(joints).forEach((v, j) => (this.restJoints[j] as Vector3).copy(v));
  }

  /** Draws `geometry` (the template's low-detail one) instead of the full mesh; null: the full mesh. */
  setDetailGeometry(geometry: BufferGeometry | null): void {
    this.mesh.geometry = geometry ?? this.template.geometry();
  }

  /** Rest position of the root joint (pelvis) for the current shape. */
  get restRoot(): Vector3 {
    return this.restJoints[this.rootIndex] as Vector3;
  }

  /** Local joint rotations [joints, 4] (x, y, z, w) and the root's position in the body frame. */
  setPose(quats: Float32Array, rootPosition: Vector3): void {
    this.bones.forEach((b, j) => b.quaternion.fromArray(quats, j * 4));
    (this.bones[this.rootIndex] as Bone).position.copy(rootPosition);
  }

  dispose(): void {
    this.material.dispose();
    this.body.dispose();
    this.root.removeFromParent();
  }
}
