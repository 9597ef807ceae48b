/**
 * Camera behaviour: orbit (mouse / touch), "follow" (the target rides along with the performers'
 * mean root, keeping the viewing angle), and reset / frame-to-fit for the current layout.
 */
import { PerspectiveCamera, Vector3 } from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export type CameraMode = 'orbit' | 'follow';

/** Default viewing direction: in front of the bodies (+Z), a little to the side and above. */
const VIEW_DIRECTION = new Vector3(0.38, 0.2, 1).normalize();
/** For grids: higher, so the rows separate on screen and their labels do not collide. */
const GRID_DIRECTION = new Vector3(0.2, 0.62, 1).normalize();

export class CameraRig {
  readonly controls: OrbitControls;
  mode: CameraMode = 'orbit';
  private readonly camera: PerspectiveCamera;
  private readonly home = { position: new Vector3(2.6, 1.7, 6.2), target: new Vector3(0, 0.9, 0) };
  private readonly followPoint = new Vector3();
  private hasFollowPoint = false;

  constructor(camera: PerspectiveCamera, dom: HTMLElement) {
    this.camera = camera;
    this.controls = new OrbitControls(camera, dom);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.08;
    this.controls.minDistance = 1;
    this.controls.maxDistance = 40;
    this.controls.maxPolarAngle = Math.PI * 0.495; // never below the floor
    this.controls.target.copy(this.home.target);
    this.controls.update();
  }

  /**
   * Sets the home view so a ground box of half-size (hx, hz) around `centre` fits the screen,
   * and moves there. Called when the layout changes.
   */
  frame(centre: Vector3, hx: number, hz: number, height = 1.8, overhead = false): void {
    const vFov = (this.camera.fov * Math.PI) / 180;
    const hFov = 2 * Math.atan(Math.tan(vFov / 2) * this.camera.aspect);
    const radius = Math.max(hx, 0.6);
    const distW = radius / Math.tan(hFov / 2);
    const distH = (height * 0.62 + hz * 0.35) / Math.tan(vFov / 2);
    // Overhead: the front row is nearer than the target, so it needs the depth added.
    const dist = overhead ? Math.min(38, Math.max(4, Math.max(distW + hz * 1.1, (hz * 1.3 + 1) / Math.tan(vFov / 2)) * 1.1)) : Math.min(38, Math.max(3, Math.max(distW, distH) * 1.1 + hz * 0.6));
    this.home.target.set(centre.x, overhead ? 0.6 : Math.min(1.0, height * 0.5), centre.z);
    this.home.position.copy(this.home.target).addScaledVector(overhead ? GRID_DIRECTION : VIEW_DIRECTION, dist);
    this.reset();
  }

  /** Back to the home view (the "reset view" button and the R-less default). */
  reset(): void {
    this.camera.position.copy(this.home.position);
    this.controls.target.copy(this.home.target);
    this.hasFollowPoint = false;
    this.controls.update();
  }

  /** Per frame: in follow mode, shift camera and target by the followed point's motion. */
  update(follow: Vector3 | null): void {
    if (this.mode === 'follow' && follow) {
      if (this.hasFollowPoint) {
        const dx = follow.x - this.followPoint.x;
        const dz = follow.z - this.followPoint.z;
        // Large jumps are loop restarts: glide instead of teleporting.
        const k = Math.hypot(dx, dz) > 0.5 ? 0.12 : 1;
        this.camera.position.x += dx * k;
        this.camera.position.z += dz * k;
        this.controls.target.x += dx * k;
        this.controls.target.z += dz * k;
        this.followPoint.x += dx * k;
        this.followPoint.z += dz * k;
      } else {
        this.followPoint.copy(follow);
        this.hasFollowPoint = true;
      }
    } else {
      this.hasFollowPoint = false;
    }
    this.controls.update();
  }

  dispose(): void {
    this.controls.dispose();
  }
}
