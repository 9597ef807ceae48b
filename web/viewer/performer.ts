/**
 * One sample on stage: a skinned body playing its clip, with its overlays (skeleton, joint
 * trails, contact shadow) and its label. Placed by the viewer's layout.
 */
import {
  AdditiveBlending,
  BufferAttribute,
  BufferGeometry,
  CanvasTexture,
  Color,
  Group,
  Line,
  LineBasicMaterial,
  LineSegments,
  Mesh,
  MeshBasicMaterial,
  PlaneGeometry,
  Points,
  PointsMaterial,
  Vector3,
} from 'three';
import { CSS2DObject } from 'three/examples/jsm/renderers/CSS2DRenderer.js';
import type { BodyInstance, BodyTemplate } from './bodyTemplate';
import { groundShift, jointPaths, sampleClip, type MotionClip } from './motionClip';
import { radialGradientTexture } from './gradientTexture';

/** Joints whose paths the trails draw (by SMPL name; absent names are skipped). */
const TRAIL_JOINTS = ['left_wrist', 'right_wrist', 'left_foot', 'right_foot'];
const TRAIL_COLORS = ['#7fb0ff', '#7fb0ff', '#f2a65a', '#f2a65a'];

let shadowTexture: CanvasTexture | null = null;
function contactShadowTexture(): CanvasTexture {
  shadowTexture ??= radialGradientTexture(128, [[0, 'rgba(0,0,0,0.75)'], [0.45, 'rgba(0,0,0,0.35)'], [1, 'rgba(0,0,0,0)']]);
  return shadowTexture;
}

let dot: CanvasTexture | null = null;
/** A round dot for the skeleton's joints (Points draw squares otherwise). */
function dotTexture(): CanvasTexture {
  if (dot) return dot;
  const c = document.createElement('canvas');
  c.width = c.height = 32;
  const ctx = c.getContext('2d');
  if (ctx) {
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.arc(16, 16, 14, 0, Math.PI * 2);
    ctx.fill();
  }
  dot = new CanvasTexture(c);
  return dot;
}

export interface PerformerLabel {
  /** e.g. "Walk" or "Walk → Run" */
  readonly title: string;
  /** e.g. "Elderly" (hidden in the compact grid labels); empty when none */
  readonly style: string;
  readonly detail: string;
  /** the recogniser's verdict (web/studio/verdict), on its own line; the timeline leaves it as it is */
  readonly verdict?: string;
  readonly color: string;
}

export class Performer {
  /** Placed by the layout (x, z); everything of this sample hangs below it. */
  readonly group = new Group();
  readonly body: BodyInstance;
  private clip: MotionClip | null = null;
  /** [frames, joints, 3] joint positions in the group's frame, after grounding. */
  private paths: Float32Array = new Float32Array(0);
  private ground = 0;
  private legScale = 1;
  private inPlace = false;
  private readonly quats: Float32Array;
  private readonly trans = new Float32Array(3);
  private readonly joints: Float32Array;
  private readonly rootPos = new Vector3();
  private readonly skeletonLines: LineSegments;
  private readonly skeletonPoints: Points;
  private readonly trails: { line: Line; joint: number }[] = [];
  private readonly contact: Mesh;
  private readonly label: CSS2DObject;
  private readonly labelEl: HTMLDivElement;
  private labelKey = '';
  private readonly headIndex: number;

  constructor(
    private readonly template: BodyTemplate,
    color: Color,
  ) {
    const J = template.joints.length;
    this.body = template.instantiate(color);
    this.headIndex = Math.max(0, template.joints.indexOf('head'));
    this.quats = new Float32Array(J * 4);
    this.joints = new Float32Array(J * 3);
    this.group.add(this.body.root);

    const bonePairs = template.parents.filter((p) => p >= 0).length;
    const segGeo = new BufferGeometry();
    segGeo.setAttribute('position', new BufferAttribute(new Float32Array(bonePairs * 6), 3));
    this.skeletonLines = new LineSegments(segGeo, new LineBasicMaterial({ color: '#ffd9a8', depthTest: false, transparent: true, opacity: 0.95 }));
    this.skeletonLines.renderOrder = 10;
    this.skeletonLines.frustumCulled = false;
    const ptGeo = new BufferGeometry();
    ptGeo.setAttribute('position', new BufferAttribute(new Float32Array(J * 3), 3));
    this.skeletonPoints = new Points(ptGeo, new PointsMaterial({ color: '#f2a65a', size: 7, sizeAttenuation: false, depthTest: false, transparent: true, map: dotTexture(), alphaTest: 0.3 }));
    this.skeletonPoints.renderOrder = 11;
    this.skeletonPoints.frustumCulled = false;
    this.group.add(this.skeletonLines, this.skeletonPoints);

    TRAIL_JOINTS.forEach((name, i) => {
      const joint = template.joints.indexOf(name);
      if (joint < 0) return;
      const line = new Line(new BufferGeometry(), new LineBasicMaterial({ color: TRAIL_COLORS[i], transparent: true, opacity: 0.85, blending: AdditiveBlending, depthWrite: false }));
      line.frustumCulled = false;
      this.trails.push({ line, joint });
      this.group.add(line);
    });

    this.contact = new Mesh(new PlaneGeometry(1, 1), new MeshBasicMaterial({ map: contactShadowTexture(), transparent: true, depthWrite: false, opacity: 0.8 }));
    this.contact.rotation.x = -Math.PI / 2;
    this.contact.renderOrder = 2;
    this.group.add(this.contact);

    this.labelEl = document.createElement('div');
    this.labelEl.className = 'label3d';
    this.label = new CSS2DObject(this.labelEl);
    this.group.add(this.label);
  }

  get frames(): number {
    return this.clip?.frames ?? 1;
  }

  /** Root (x, z) over the clip in the group's frame, for the layout: [frames * 2]. */
  rootPathXZ(): Float32Array {
    const J = this.template.joints.length;
    const T = this.frames;
    const out = new Float32Array(T * 2);
    for (let t = 0; t < T; t++) {
      out[t * 2] = this.paths[t * J * 3] ?? 0;
      out[t * 2 + 1] = this.paths[t * J * 3 + 2] ?? 0;
    }
    return out;
  }

  setLabel(label: PerformerLabel): void {
    const key = JSON.stringify(label);
    if (key === this.labelKey) return; // same text: no DOM work (a slider drag keeps most labels)
    this.labelKey = key;
    this.labelEl.replaceChildren();
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = label.color;
    const b = document.createElement('b');
    b.textContent = label.title;
    const style = document.createElement('span');
    style.className = 'style';
    style.textContent = label.style ? ` · ${label.style}` : '';
    const sub = document.createElement('span');
    sub.className = 'sub';
    sub.textContent = label.detail;
    this.labelEl.append(sw, b, style, sub);
    if (label.verdict) this.labelEl.append(Object.assign(document.createElement('span'), { className: 'verdict', textContent: label.verdict }));
  }

  setClip(clip: MotionClip): void {
    this.clip = clip;
    this.recompute();
  }

  setShape(weights: Readonly<Record<string, number>>): void {
    this.body.setShape(weights);
    // Translation was learned for the rest leg length: scale it with the shaped pelvis height.
    const restY = this.template.restJoints[0]?.y ?? 1;
    this.legScale = restY > 0 ? this.body.restRoot.y / restY : 1;
    this.recompute();
  }

  /** In place: the root keeps its height but not its ground travel (the review grid). */
  setInPlace(inPlace: boolean): void {
    if (inPlace === this.inPlace) return;
    this.inPlace = inPlace;
    this.recompute();
  }

  setVisibility(mesh: boolean, skeleton: boolean, trails: boolean): void {
    this.body.mesh.visible = mesh;
    this.skeletonLines.visible = skeleton;
    this.skeletonPoints.visible = skeleton;
    for (const t of this.trails) t.line.visible = trails;
  }

  /** The root's current position in world space (for the follow camera). */
  rootWorld(out: Vector3): Vector3 {
    return out.copy(this.rootPos).add(this.group.position);
  }

  /** Poses the body at a fractional frame and updates overlays. */
  update(frame: number): void {
    const clip = this.clip;
    if (!clip) return;
    sampleClip(clip, frame, this.quats, this.trans);
    this.rootAt(this.trans, this.rootPos);
    this.body.setPose(this.quats, this.rootPos);
    this.body.root.updateMatrixWorld(true);

    const J = this.template.joints.length;
    const f = Math.min(clip.frames - 1, Math.max(0, frame));
    const i0 = Math.floor(f);
    const i1 = Math.min(clip.frames - 1, i0 + 1);
    const a = f - i0;
    for (let k = 0; k < J * 3; k++) {
      const x0 = this.paths[i0 * J * 3 + k] as number;
      this.joints[k] = x0 + a * ((this.paths[i1 * J * 3 + k] as number) - x0);
    }
    if (this.skeletonLines.visible) {
      const seg = this.skeletonLines.geometry.getAttribute('position') as BufferAttribute;
      let s = 0;
      this.template.parents.forEach((p, j) => {
        if (p < 0) return;
        for (let c = 0; c < 3; c++) {
          seg.array[s * 6 + c] = this.joints[p * 3 + c] as number;
          seg.array[s * 6 + 3 + c] = this.joints[j * 3 + c] as number;
        }
        s++;
      });
      seg.needsUpdate = true;
      const pts = this.skeletonPoints.geometry.getAttribute('position') as BufferAttribute;
      (pts.array as Float32Array).set(this.joints);
      pts.needsUpdate = true;
    }
    for (const t of this.trails) t.line.geometry.setDrawRange(0, Math.max(2, i1 + 1));

    const pelvisY = this.rootPos.y;
    const restY = this.body.restRoot.y;
    const lift = Math.max(0, pelvisY - restY * 0.85);
    const size = 0.95 + lift * 0.8;
    this.contact.position.set(this.rootPos.x, 0.003, this.rootPos.z);
    this.contact.scale.set(size, size * 0.85, 1);
    (this.contact.material as MeshBasicMaterial).opacity = Math.max(0.15, 0.8 - lift * 1.2);
    const headY = (this.body.restJoints[this.headIndex] ?? this.body.restRoot).y;
    this.label.position.set(this.rootPos.x, Math.max(headY, pelvisY) + 0.42, this.rootPos.z);
  }

  /**
   * The lowest point of the skinned surface (world y, metres) at each of `frames` frames spread
   * over the clip, from every `stride`-th vertex through three.js's own skinning
   * (SkinnedMesh.getVertexPosition). For checks of the feet on the ground; leaves the body posed
   * at `restoreFrame`.
   */
  lowestSurface(frames: number, stride: number, restoreFrame: number): number[] {
    const mesh = this.body.mesh;
    const count = mesh.geometry.getAttribute('position').count;
    const v = new Vector3();
    const out: number[] = [];
    const T = this.frames;
    for (let k = 0; k < frames; k++) {
      this.update(frames > 1 ? (k * (T - 1)) / (frames - 1) : 0);
      this.group.updateMatrixWorld(true);
      let lowest = Infinity;
      for (let i = 0; i < count; i += stride) {
        mesh.getVertexPosition(i, v).applyMatrix4(mesh.matrixWorld);
        if (v.y < lowest) lowest = v.y;
      }
      out.push(lowest);
    }
    this.update(restoreFrame);
    return out;
  }

  /**
   * Takes the performer off stage, ready to come back with the next clip (the viewer keeps it,
   * with its skeleton, materials and GPU buffers, for when the sample count grows again).
   */
  detach(): void {
    this.group.removeFromParent();
    this.label.element.remove(); // the label layer re-adds it when the performer is drawn again
  }

  dispose(): void {
    this.body.dispose();
    this.group.removeFromParent();
    this.skeletonLines.geometry.dispose();
    this.skeletonPoints.geometry.dispose();
    for (const t of this.trails) t.line.geometry.dispose();
    this.label.element.remove();
  }

  private rootAt(trans: ArrayLike<number>, out: Vector3): Vector3 {
    const r = this.body.restRoot;
    const s = this.legScale;
    const k = this.inPlace ? 0 : s;
    return out.set(r.x + (trans[0] as number) * k, r.y + (trans[1] as number) * s + this.ground, r.z + (trans[2] as number) * k);
  }

  private recompute(): void {
    const clip = this.clip;
    if (!clip) return;
    this.ground = 0;
    const tr = new Float32Array(3);
    const at = (t: number, out: Vector3) => {
      tr[0] = clip.translation[t * 3] as number;
      tr[1] = clip.translation[t * 3 + 1] as number;
      tr[2] = clip.translation[t * 3 + 2] as number;
      this.rootAt(tr, out);
    };
    const rest = this.body.restJoints;
    const paths = jointPaths(clip, rest, this.template.parents, at, this.paths);
    // The shift moves the root, so every joint: added to the paths instead of a second pass.
    this.ground = groundShift(paths, clip.frames, rest.map((v) => v.y));
    for (let i = 1; i < clip.frames * clip.joints * 3; i += 3) paths[i] = (paths[i] as number) + this.ground;
    this.paths = paths;
    const J = this.template.joints.length;
    for (const t of this.trails) {
      // one buffer per trail, grown when a clip is longer, updated in place otherwise
      let attr = t.line.geometry.getAttribute('position') as BufferAttribute | undefined;
      if (!attr || attr.count < clip.frames) {
        attr = new BufferAttribute(new Float32Array(clip.frames * 3), 3);
        t.line.geometry.setAttribute('position', attr);
      }
      const pos = attr.array as Float32Array;
      for (let f = 0; f < clip.frames; f++) for (let c = 0; c < 3; c++) pos[f * 3 + c] = paths[(f * J + t.joint) * 3 + c] as number;
      attr.needsUpdate = true;
    }
  }
}
