/**
 * The 3D view of the studio: a Stage, the performers (one per sample) on one shared clock, their
 * layout (side by side, or a review grid), overlays, labels and the camera rig.
 */
import { Color, Vector3, type BufferGeometry } from 'three';
import { CSS2DRenderer } from 'three/examples/jsm/renderers/CSS2DRenderer.js';
import type { BodyTemplate } from './bodyTemplate';
import { CameraRig, type CameraMode } from './cameraRig';
import { PlaybackClock } from './clock';
import { extentOfPath, layoutGrid, layoutRow, type Extent } from './layout';
import type { MotionClip } from './motionClip';
import { Performer, type PerformerLabel } from './performer';
import { RenderQuality, type QualityLevel } from './renderQuality';
import { Stage, type StageOptions } from './stage';

/** Sample colours (muted, tell-apart on the dark floor); the labels use the same swatches. */
export const SAMPLE_COLORS = ['#d9c4ae', '#9fb9de', '#cfa9d6', '#a8d2b3', '#e6b68a', '#b7bfcc', '#e3a3a3', '#a3d8dd', '#d7d39a'];

export type LayoutMode = 'row' | 'grid';

export interface ViewerSample {
  readonly clip: MotionClip;
  readonly label: Omit<PerformerLabel, 'color'>;
}

/** Half the arm span plus a margin: the ground box a body needs around its root path. */
const BODY_HALF_WIDTH_M = 0.55;
const GAP_M = 0.35;
/** Review grid cells: wider, so the labels of neighbours do not collide. */
const GRID_GAP_M = 1.1;

export class Viewer {
  readonly stage: Stage;
  readonly clock = new PlaybackClock();
  readonly camera: CameraRig;
  private readonly labels: CSS2DRenderer;
  private template: BodyTemplate | null = null;
  private performers: Performer[] = [];
  /** performers off stage since the sample count shrank, last one first back */
  private readonly spare: Performer[] = [];
  private shape: Readonly<Record<string, number>> = {};
  private overlays = { mesh: true, skeleton: false, trails: false };
  private layoutKey = '';
  private readonly followPoint = new Vector3();
  private readonly tmp = new Vector3();
  private readonly quality: RenderQuality | null;
  /** the simplified body while the quality level asks for it (loaded on first use), else null */
  private detailGeometry: BufferGeometry | null = null;
  private lowDetail = false;

  constructor(container: HTMLElement, options: StageOptions = {}) {
    this.stage = new Stage(container, options);
    this.quality = options.adaptiveResolution === false ? null : new RenderQuality();
    this.labels = new CSS2DRenderer();
    this.labels.domElement.className = 'labels-layer';
    Object.assign(this.labels.domElement.style, { position: 'absolute', inset: '0', pointerEvents: 'none' });
    container.appendChild(this.labels.domElement);
    this.camera = new CameraRig(this.stage.camera, this.stage.renderer.domElement);
    new ResizeObserver(() => this.labels.setSize(container.clientWidth, container.clientHeight)).observe(container);
    this.labels.setSize(container.clientWidth, container.clientHeight);
  }

  setTemplate(template: BodyTemplate): void {
    this.template = template;
    this.detailGeometry = null;
    for (const p of this.spare.splice(0)) p.dispose();
    if (this.lowDetail) this.setLowDetail(true);
  }

  /**
   * Shows these samples (replacing the previous ones) on the shared clock. Re-frames the camera
   * when the number of samples or the layout mode changed, not on every regeneration, so a
   * visitor's orbit survives slider drags.
   */
  setSamples(samples: readonly ViewerSample[], fps: number, mode: LayoutMode, columns?: number): void {
    const template = this.template;
    if (!template) return;
    // Performers (skinned mesh, skeleton, material, overlays) are kept across generations: fewer
    // samples park the extra ones, more samples bring them back before building new ones.
    while (this.performers.length > samples.length) {
      const p = this.performers.pop() as Performer;
      p.detach();
      this.spare.push(p);
    }
    while (this.performers.length < samples.length) {
      const p = this.spare.pop() ?? new Performer(template, new Color(SAMPLE_COLORS[this.performers.length % SAMPLE_COLORS.length]));
      p.setShape(this.shape);
      p.body.setDetailGeometry(this.detailGeometry);
      this.stage.content.add(p.group);
      this.performers.push(p);
    }
    samples.forEach((s, i) => {
      const p = this.performers[i] as Performer;
      p.setInPlace(mode === 'grid');
      p.setClip(s.clip);
      p.setLabel({ ...s.label, color: SAMPLE_COLORS[i % SAMPLE_COLORS.length] as string });
    });
    this.applyVisibility();
    this.clock.setClip(Math.max(1, ...samples.map((s) => s.clip.frames)), fps);
    this.layout(mode, `${mode}:${samples.length}:${columns ?? ''}`, columns);
    this.update();
  }

  setShape(weights: Readonly<Record<string, number>>): void {
    this.shape = { ...weights };
    for (const p of this.performers) p.setShape(this.shape);
    this.update();
  }

  setOverlays(mesh: boolean, skeleton: boolean, trails: boolean): void {
    this.overlays = { mesh, skeleton, trails };
    this.applyVisibility();
  }

  setCameraMode(mode: CameraMode): void {
    this.camera.mode = mode;
  }

  resetCamera(): void {
    this.camera.reset();
  }

  /** The first sample's body root (skinned mesh and bones), e.g. for the glTF export. */
  firstBody(): import('three').Object3D | null {
    return this.performers[0]?.body.root ?? null;
  }

  get sampleCount(): number {
    return this.performers.length;
  }

  /** Poses every performer at the clock's frame (call once per animation frame). */
  update(): void {
    const frame = this.clock.frame;
    this.followPoint.set(0, 0, 0);
    for (const p of this.performers) {
      p.update(frame);
      this.followPoint.add(p.rootWorld(this.tmp));
    }
    if (this.performers.length > 0) this.followPoint.multiplyScalar(1 / this.performers.length);
    this.camera.update(this.performers.length > 0 ? this.followPoint : null);
  }

  /** For the browser tests and the page bench: the camera, the followed point, each body's lowest
   * surface point per frame, the adaptive render quality's level (QUALITY_LEVELS index; -1: off) and
   * whether the bodies are drawn with the simplified mesh. */
  probe(groundFrames = 0, stride = 4): { camera: number[]; target: number[]; follow: number[]; mode: CameraMode; lowest: number[][]; quality: number; lowDetail: boolean } {
    const cam = this.stage.camera.position;
    const target = this.camera.controls.target;
    const frame = this.clock.frame;
    return {
      camera: [cam.x, cam.y, cam.z],
      target: [target.x, target.y, target.z],
      follow: [this.followPoint.x, this.followPoint.y, this.followPoint.z],
      mode: this.camera.mode,
      lowest: groundFrames > 0 ? this.performers.map((p) => p.lowestSurface(groundFrames, stride, frame)) : [],
      quality: this.quality?.levelIndex ?? -1,
      lowDetail: this.detailGeometry !== null,
    };
  }

  /** The last two frames were drawn `ms` apart: adapts the resolution and detail to the frame time. */
  frameInterval(ms: number): void {
    const level = this.quality?.frame(ms);
    if (level) this.applyQuality(level);
  }

  applyQuality(level: QualityLevel): void {
    this.stage.setRenderScale(level.scale);
    this.stage.setCheapLighting(level.cheapLighting);
    this.setLowDetail(level.lowDetail);
  }

  /** Bodies drawn with the simplified mesh (web/viewer/bodyLod) or the full one. */
  private setLowDetail(low: boolean): void {
    this.lowDetail = low;
    const template = this.template;
    if (!low || !template) {
      this.detailGeometry = null;
      for (const p of [...this.performers, ...this.spare]) p.body.setDetailGeometry(null);
      return;
    }
    void template.lowDetailGeometry().then((g) => {
      if (!this.lowDetail || this.template !== template) return; // changed while it loaded
      this.detailGeometry = g;
      for (const p of [...this.performers, ...this.spare]) p.body.setDetailGeometry(g);
    }, () => undefined); // no simplifier (no WebAssembly): the full mesh stays
  }

  render(): void {
    this.stage.render();
    this.labels.render(this.stage.scene, this.stage.camera);
  }

  private applyVisibility(): void {
    for (const p of this.performers) p.setVisibility(this.overlays.mesh, this.overlays.skeleton, this.overlays.trails);
  }

  private layout(mode: LayoutMode, key: string, columns?: number): void {
    const extents: Extent[] = this.performers.map((p) => extentOfPath(p.rootPathXZ(), BODY_HALF_WIDTH_M));
    const placements = mode === 'grid' ? layoutGrid(extents, GRID_GAP_M, columns) : layoutRow(extents, GAP_M);
    let minX = Infinity;
    let maxX = -Infinity;
    let minZ = Infinity;
    let maxZ = -Infinity;
    this.performers.forEach((p, i) => {
      const pl = placements[i] as { x: number; z: number };
      const e = extents[i] as Extent;
      p.group.position.set(pl.x, 0, pl.z);
      minX = Math.min(minX, e.minX + pl.x);
      maxX = Math.max(maxX, e.maxX + pl.x);
      minZ = Math.min(minZ, e.minZ + pl.z);
      maxZ = Math.max(maxZ, e.maxZ + pl.z);
    });
    if (!Number.isFinite(minX)) return;
    const centre = new Vector3((minX + maxX) / 2, 0, (minZ + maxZ) / 2);
    const hx = (maxX - minX) / 2;
    const hz = (maxZ - minZ) / 2;
    this.stage.fitShadow(centre, Math.max(hx, hz) + 1.5);
    this.labels.domElement.classList.toggle('labels-compact', mode === 'grid');
    if (key !== this.layoutKey) {
      this.layoutKey = key;
      this.camera.frame(centre, hx, hz, 1.8, mode === 'grid');
    }
    this.stage.fitFog(this.stage.camera.position.distanceTo(this.camera.controls.target));
  }
}
