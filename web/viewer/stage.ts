/**
 * The studio: renderer, scene, lights with soft shadows, a ground with a fading grid, fog, and
 * the render loop. Knows nothing about motions; performers are added to `stage.content`.
 */
import {
  ACESFilmicToneMapping,
  Color,
  DirectionalLight,
  Fog,
  Group,
  HemisphereLight,
  Mesh,
  MeshBasicMaterial,
  MeshStandardMaterial,
  PCFShadowMap,
  PerspectiveCamera,
  PlaneGeometry,
  Scene,
  ShaderMaterial,
  SRGBColorSpace,
  Vector3,
  WebGLRenderer,
} from 'three';
import { radialGradientTexture } from './gradientTexture';

export interface StageOptions {
  /** Keep the drawing buffer so tests can read pixels back (costs a little speed). */
  readonly preserveDrawingBuffer?: boolean;
  /** Cap on devicePixelRatio (2 by default). */
  readonly maxPixelRatio?: number;
  /** Key light shadow map resolution (2048 by default). */
  readonly shadowMapSize?: number;
  /** Multisample anti-aliasing (on by default; software renderers in tests pay dearly for it). */
  readonly antialias?: boolean;
  /** Scale the drawing buffer with the frame time and drop the scene's detail when frames stay slow (web/viewer/renderQuality; on by default). */
  readonly adaptiveResolution?: boolean;
}

const BACKGROUND = new Color('#14171d');

/**
 * The studio backdrop, darker at the top and lightest at the horizon: a CSS gradient behind the
 * transparent canvas, because a full-screen textured quad drawn every frame costs a software
 * renderer about a third of its frame. The colours of the sRGB scene background it replaces
 * (three.js does not tone-map those).
 */
const BACKDROP = 'linear-gradient(to bottom, #0c0e12 0%, #181b22 62%, #14171d 100%)';

/** A subtle radial vignette on a large disc, so the floor fades into the background. */
function groundMaterial(): MeshStandardMaterial {
  const tex = radialGradientTexture(512, [[0, '#3a3f4a'], [0.55, '#262a32'], [1, '#14171d']]);
  tex.colorSpace = SRGBColorSpace;
  return new MeshStandardMaterial({ map: tex, roughness: 0.95, metalness: 0 });
}

/** An anti-aliased grid drawn in the fragment shader, fading with distance (no line aliasing). */
function gridMaterial(): ShaderMaterial {
  return new ShaderMaterial({
    transparent: true,
    depthWrite: false,
    uniforms: { uColor: { value: new Color('#8a93a6') }, uFade: { value: 14 } },
    vertexShader: /* glsl */ `
      varying vec3 vWorld;
      void main() {
        vec4 w = modelMatrix * vec4(position, 1.0);
        vWorld = w.xyz;
        gl_Position = projectionMatrix * viewMatrix * w;
      }`,
    fragmentShader: /* glsl */ `
      uniform vec3 uColor;
      uniform float uFade;
      varying vec3 vWorld;
      float line(vec2 p, float cell) {
        vec2 c = p / cell;
        vec2 g = abs(fract(c - 0.5) - 0.5) / fwidth(c);
        return 1.0 - min(min(g.x, g.y), 1.0);
      }
      void main() {
        float minor = line(vWorld.xz, 0.5) * 0.18;
        float major = line(vWorld.xz, 2.0) * 0.38;
        float fade = 1.0 - smoothstep(uFade * 0.35, uFade, length(vWorld.xz));
        float a = max(minor, major) * fade;
        if (a < 0.003) discard;
        gl_FragColor = vec4(uColor, a);
      }`,
  });
}

export class Stage {
  readonly renderer: WebGLRenderer;
  readonly scene = new Scene();
  readonly camera: PerspectiveCamera;
  /** Performers, labels and overlays go here. */
  readonly content = new Group();
  readonly keyLight: DirectionalLight;
  private readonly container: HTMLElement;
  private readonly maxPixelRatio: number;
  private readonly resizeObserver: ResizeObserver;
  /** drawing-buffer scale on top of the pixel ratio (dynamic resolution) */
  private renderScale = 1;
  private readonly ground: Mesh;
  private readonly groundLit: MeshStandardMaterial;
  private groundFlat: MeshBasicMaterial | null = null;
  private shadows = true;

  constructor(container: HTMLElement, options: StageOptions = {}) {
    this.container = container;
    this.maxPixelRatio = options.maxPixelRatio ?? 2;
    this.renderer = new WebGLRenderer({
      alpha: true, // the backdrop shows through (BACKDROP)
      antialias: options.antialias ?? true,
      preserveDrawingBuffer: options.preserveDrawingBuffer ?? false,
      powerPreference: 'high-performance',
    });
    this.renderer.outputColorSpace = SRGBColorSpace;
    this.renderer.toneMapping = ACESFilmicToneMapping;
    this.renderer.toneMappingExposure = 1.05;
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = PCFShadowMap;
    this.renderer.domElement.classList.add('stage-canvas');
    this.renderer.domElement.setAttribute('aria-label', 'Generated motions, 3D view');
    container.appendChild(this.renderer.domElement);
    this.renderer.setClearColor(0x000000, 0);
    container.style.background = BACKDROP;

    this.scene.fog = new Fog(BACKGROUND, 12, 30);
    this.camera = new PerspectiveCamera(35, 1, 0.05, 100);
    this.camera.position.set(2.6, 1.7, 6.2);

    const hemi = new HemisphereLight('#dfe8ff', '#2a2622', 1.1);
    this.scene.add(hemi);
    this.keyLight = new DirectionalLight('#fff3e6', 2.4);
    this.keyLight.position.set(3.5, 7, 4.5);
    this.keyLight.castShadow = true;
    this.keyLight.shadow.mapSize.set(options.shadowMapSize ?? 2048, options.shadowMapSize ?? 2048);
    this.keyLight.shadow.radius = 6;
    this.keyLight.shadow.bias = -0.0004;
    this.keyLight.shadow.normalBias = 0.02;
    this.fitShadow(new Vector3(), 4);
    this.scene.add(this.keyLight, this.keyLight.target);
    const rim = new DirectionalLight('#9fb8ff', 1.1);
    rim.position.set(-4, 3, -5);
    this.scene.add(rim);

    this.groundLit = groundMaterial();
    const ground = new Mesh(new PlaneGeometry(60, 60), this.groundLit);
    this.ground = ground;
    ground.rotation.x = -Math.PI / 2;
    ground.receiveShadow = true;
    ground.name = 'ground';
    this.scene.add(ground);
    const grid = new Mesh(new PlaneGeometry(60, 60), gridMaterial());
    grid.rotation.x = -Math.PI / 2;
    grid.position.y = 0.001;
    grid.renderOrder = 1;
    this.scene.add(grid);
    this.scene.add(this.content);

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
  }

  /** Aims the key light's shadow camera at a ground area of `radius` metres around `centre`. */
  fitShadow(centre: Vector3, radius: number): void {
    const cam = this.keyLight.shadow.camera;
    const r = Math.max(2, radius);
    cam.left = -r;
    cam.right = r;
    cam.top = r;
    cam.bottom = -r;
    cam.near = 0.5;
    cam.far = 30;
    cam.updateProjectionMatrix();
    this.keyLight.target.position.copy(centre);
    this.keyLight.position.copy(centre).add(new Vector3(3.5, 7, 4.5));
  }

  /** Fog starts behind what the camera frames (`distance` m away), so big layouts stay clear. */
  fitFog(distance: number): void {
    const fog = this.scene.fog as Fog;
    fog.near = Math.max(12, distance * 1.6);
    fog.far = Math.max(30, distance * 4);
  }

  /** Draws `scale` times the pixels of the canvas's size (the page shows it stretched). */
  setRenderScale(scale: number): void {
    if (scale === this.renderScale) return;
    this.renderScale = scale;
    this.resize();
  }

  /**
   * Cheap lighting for slow renderers (web/viewer/renderQuality): no shadow map (the performers'
   * contact shadows stay) and an unlit floor with the same vignette. Each switch recompiles the
   * scene's shaders, so the quality levels change it rarely (one step per window of frames).
   */
  setCheapLighting(cheap: boolean): void {
    if (cheap === !this.shadows) return;
    this.shadows = !cheap;
    this.renderer.shadowMap.enabled = this.shadows;
    // brighter than the texture: the lit floor's hemisphere and key light, roughly
    this.groundFlat ??= new MeshBasicMaterial({ map: this.groundLit.map, color: new Color(1.9, 1.9, 1.9) });
    this.ground.material = cheap ? this.groundFlat : this.groundLit;
    this.scene.traverse((o) => {
      const m = (o as Mesh).material;
      if (m) for (const mat of Array.isArray(m) ? m : [m]) mat.needsUpdate = true;
    });
  }

  resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, this.maxPixelRatio) * this.renderScale);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  render(): void {
    this.renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.resizeObserver.disconnect();
    this.renderer.dispose();
  }
}

/** True when this browser can create a WebGL2 context (checked before building the stage). */
export function webglAvailable(): boolean {
  try {
    const c = document.createElement('canvas');
    return !!c.getContext('webgl2');
  } catch {
    return false;
  }
}
