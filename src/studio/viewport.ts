// The studio's viewport: the renderer, the scene the fabric is shown on, the orbit, the lighting
// and the render loop. It draws on demand (after a change, while the camera or the cloth moves),
// not every display frame, and renders the shadow map only when what casts it moved. It keeps the
// orbit above the floor, reads out the frame time (the median of the last second), draws at half resolution while the user orbits or drags the cloth (restored
// when they stop), splits the view between the seed paper's method and Weft's when asked, and
// survives a lost WebGL context (also one lost while a program compiles): it shows a notice, and
// when the context comes back it builds the same scene with the same fabric, light and view again.
// A shader that fails to compile falls back to a simpler mode instead of a blank view. What the scene holds comes from the
// studio (src/studio/studio.ts), which calls `show` with the scene and `setLighting` / `setView`.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { buildScene, clothSide, type AnySceneName, type Distance, type FabricScene } from '../three/scenes/index.ts';
import { buildGarmentScene } from '../three/garmentScene.ts';
import { WovenFabricMaterial } from '../three/WovenFabricMaterial.ts';
import { installShaderFallback } from '../three/shaderFallback.ts';
import { FrameStats } from './frameStats.ts';
import { applyLighting, type LightingChoice } from './lighting.ts';

/** A scene of buildScene, or the loaded garment file. */
export type StudioSceneName = AnySceneName | 'garment';

/** A camera: where it is and what it looks at, metres. */
export interface ViewPose {
  position: [number, number, number];
  target: [number, number, number];
}

/** What `show` builds: a named scene or a garment's geometry, seen from a pose or a distance. */
export interface SceneRequest {
  name: StudioSceneName;
  garment: THREE.BufferGeometry | null;
  distance: Distance;
  view: ViewPose | null;
  lighting: LightingChoice;
}

/** The seed paper's method in the comparison: its two-level LOD with the adaptive prefilter. */
export const SEED_MODE = 'lod+prefilter' as const;

/** Pixel ratio while the user orbits or drags, as a share of the display's. */
const INTERACTIVE_RESOLUTION = 0.5;
/** How long after the last orbit or drag the full resolution comes back, ms. */
const SETTLE_MS = 250;

export interface ViewportEvents {
  /** The user moved the camera (after the orbit ends). */
  viewChanged?: (view: ViewPose) => void;
  /** The context was lost (true) or is back and the scene rebuilt (false). */
  contextLost?: (lost: boolean) => void;
  /** A scene was built (the cloth simulation hooks on here). */
  sceneBuilt?: (scene: FabricScene, name: StudioSceneName) => void;
  /** Each display frame: the cloth applies its latest positions; true while something moves on its own. */
  beforeRender?: () => boolean;
}

export class Viewport {
  readonly renderer: THREE.WebGLRenderer;
  readonly frameStats = new FrameStats();
  current: FabricScene | null = null;
  controls: OrbitControls | null = null;
  /** The material of the seed's half of the comparison, made on first use. */
  private seedMaterial: WovenFabricMaterial | null = null;
  private compareOn = false;
  private request: SceneRequest | null = null;
  private interacting = 0;
  private settleTimer: ReturnType<typeof setTimeout> | null = null;
  private lost = false;
  private readonly fullRatio: number;
  /** Something changed since the last render: draw the next display frame. */
  private dirty = true;
  /** Whether the last display frame drew (a frame after idle ones starts a new frame-time window). */
  private drewLast = false;
  /** When the last render was, ms (the readout says idle after a second without one). */
  lastRenderAt = -Infinity;

  constructor(
    readonly canvas: HTMLCanvasElement,
    readonly material: WovenFabricMaterial,
    private readonly events: ViewportEvents = {},
  ) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    this.fullRatio = Math.min(window.devicePixelRatio, 2);
    this.renderer.setPixelRatio(this.fullRatio);
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap; // three 0.187's PCF is soft; PCFSoftShadowMap is gone
    this.renderer.shadowMap.autoUpdate = false; // see invalidate
    this.renderer.toneMapping = THREE.NeutralToneMapping; // as `weft render`: keeps base colours recognisable
    // A program that fails on this GPU is reported with its log; the material steps down to a
    // simpler mode at the next frame, drawn at once (src/three/shaderFallback.ts).
    installShaderFallback(this.renderer, () => this.invalidate(true));
    canvas.addEventListener('webglcontextlost', (e) => {
      e.preventDefault(); // ask for the context back
      this.lost = true;
      this.events.contextLost?.(true);
    });
    canvas.addEventListener('webglcontextrestored', () => {
      this.lost = false;
      // three re-creates its GL state; the scene's shadow maps, environment and the material's
      // textures upload again from the data they keep once the scene is built anew. The old
      // scene's GL objects went with the lost context: it is dropped, not disposed (disposing
      // would delete objects of the old context in the new one).
      this.controls?.dispose();
      this.controls = null;
      this.current = null;
      // After the other listeners of the event (the environment map's forgets the lost one).
      setTimeout(() => {
        if (this.request) this.show(this.request);
        this.events.contextLost?.(false);
      }, 0);
    });
  }

  /** A change waits for the next display frame to be drawn. */
  get drawPending(): boolean {
    return this.dirty;
  }

  get contextLost(): boolean {
    return this.lost;
  }

  /** Builds the scene of `request`; when that throws, the current scene stays and the error goes up. */
  show(request: SceneRequest): void {
    const opts = { distance: request.distance, aspect: this.aspect(), renderer: this.renderer };
    const side = clothSide(request.name);
    if (this.material.side !== side) {
      this.material.side = side; // one program per side (three's DOUBLE_SIDED define)
      this.material.needsUpdate = true;
    }
    let next: FabricScene;
    if (request.name === 'garment') {
      if (!request.garment) throw new Error('no garment file is loaded');
      next = buildGarmentScene(request.garment, this.material, opts);
    } else {
      next = buildScene(request.name, this.material, opts);
    }
    this.controls?.dispose();
    this.current?.dispose();
    this.current = next;
    this.request = { ...request };
    applyLighting(next.scene, this.renderer, request.lighting);
    this.makeControls(request.view);
    this.events.sceneBuilt?.(next, request.name);
    this.invalidate(true);
  }

  /** Draw again at the next display frame; `shadows`: what casts them moved, render the shadow map too. */
  invalidate(shadows = false): void {
    this.dirty = true;
    if (shadows) this.renderer.shadowMap.needsUpdate = true;
  }

  setLighting(choice: LightingChoice): void {
    if (this.request) this.request.lighting = choice;
    if (this.current) applyLighting(this.current.scene, this.renderer, choice);
    this.invalidate(true);
  }

  /** The camera now. */
  get view(): ViewPose | null {
    if (!this.current || !this.controls) return null;
    const p = this.current.camera.position;
    const t = this.controls.target;
    return { position: [p.x, p.y, p.z], target: [t.x, t.y, t.z] };
  }

  /** Moves the camera to `view`, or to the scene's pose at `distance` when null. */
  setView(view: ViewPose | null, distance: Distance): void {
    if (!this.request) return;
    this.request = { ...this.request, view, distance };
    if (view === null) {
      this.show(this.request); // the scene's own pose at that distance
      return;
    }
    this.makeControls(view);
  }

  private makeControls(view: ViewPose | null): void {
    const scene = this.current!;
    const camera = scene.camera;
    this.controls?.dispose();
    let target: THREE.Vector3;
    if (view) {
      camera.position.set(...view.position);
      target = new THREE.Vector3(...view.target);
    } else {
      // Orbit around the point the scene's camera looks at, at the mesh's bounding-sphere centre's distance.
      const direction = new THREE.Vector3();
      camera.getWorldDirection(direction);
      scene.mesh.geometry.computeBoundingSphere();
      const centre = scene.mesh.geometry.boundingSphere!.center.clone().applyMatrix4(scene.mesh.matrixWorld);
      target = camera.position.clone().addScaledVector(direction, camera.position.distanceTo(centre));
    }
    const controls = new OrbitControls(camera, this.canvas);
    controls.target.copy(target);
    controls.enableDamping = false;
    // Above the floor: never below the height of what the camera looks at.
    controls.maxPolarAngle = Math.PI / 2 - 0.01;
    controls.minDistance = 0.02;
    controls.maxDistance = 40;
    controls.addEventListener('start', () => this.beginInteraction());
    controls.addEventListener('change', () => this.invalidate());
    controls.addEventListener('end', () => {
      this.endInteraction();
      const v = this.view;
      if (v) this.events.viewChanged?.(v);
    });
    controls.update();
    this.controls = controls;
    this.invalidate();
  }

  /** While the user orbits or drags: half resolution, restored a moment after the last one ends. */
  beginInteraction(): void {
    this.interacting++;
    if (this.settleTimer) clearTimeout(this.settleTimer);
    this.settleTimer = null;
    if (this.renderer.getPixelRatio() !== this.fullRatio * INTERACTIVE_RESOLUTION) {
      this.renderer.setPixelRatio(this.fullRatio * INTERACTIVE_RESOLUTION);
      this.invalidate();
    }
  }

  endInteraction(): void {
    this.interacting = Math.max(0, this.interacting - 1);
    if (this.interacting > 0) return;
    if (this.settleTimer) clearTimeout(this.settleTimer);
    this.settleTimer = setTimeout(() => {
      this.settleTimer = null;
      if (this.interacting === 0) {
        this.renderer.setPixelRatio(this.fullRatio);
        this.invalidate();
      }
    }, SETTLE_MS);
  }

  /** The drawing resolution now, as a share of the full one (0.5 while the user orbits or drags). */
  get resolutionShare(): number {
    return this.renderer.getPixelRatio() / this.fullRatio;
  }

  /** The seed's method on the left half, Weft's on the right. */
  get compare(): boolean {
    return this.compareOn;
  }

  set compare(on: boolean) {
    this.compareOn = on;
    if (on && !this.seedMaterial) {
      this.seedMaterial = new WovenFabricMaterial({ fabric: this.material.fabric, aaMode: SEED_MODE });
    }
    this.invalidate();
  }

  /** Keeps the seed's half on the same fabric and wash as the main material. */
  syncSeedMaterial(): void {
    const seed = this.seedMaterial;
    if (!seed) return;
    seed.setFabric(this.material.fabric);
    if (seed.wash !== this.material.wash) seed.setWash(this.material.wash, this.material.washBounds);
    if (seed.side !== this.material.side) {
      seed.side = this.material.side;
      seed.needsUpdate = true;
    }
  }

  private aspect(): number {
    return this.canvas.clientWidth / Math.max(this.canvas.clientHeight, 1);
  }

  private resize(): void {
    const w = this.canvas.clientWidth;
    const h = this.canvas.clientHeight;
    const ratio = this.renderer.getPixelRatio();
    if (this.canvas.width !== Math.floor(w * ratio) || this.canvas.height !== Math.floor(h * ratio)) {
      this.renderer.setSize(w, h, false);
      if (this.current) {
        this.current.camera.aspect = w / Math.max(h, 1);
        this.current.camera.updateProjectionMatrix();
      }
      this.dirty = true;
    }
  }

  /** Draws the viewport as it is now: the render loop calls it when something changed or moves. */
  renderFrame(): void {
    const scene = this.current;
    if (!scene || this.lost) return;
    this.dirty = false;
    if (!this.compareOn || !this.seedMaterial) {
      this.renderer.render(scene.scene, scene.camera);
      return;
    }
    this.syncSeedMaterial();
    const size = this.renderer.getSize(new THREE.Vector2());
    const half = Math.floor(size.x / 2);
    const r = this.renderer;
    r.setScissorTest(true);
    scene.mesh.material = this.seedMaterial;
    r.setScissor(0, 0, half, size.y);
    r.render(scene.scene, scene.camera);
    scene.mesh.material = this.material;
    r.setScissor(half, 0, size.x - half, size.y);
    r.render(scene.scene, scene.camera);
    r.setScissorTest(false);
  }

  /** The render loop: each display frame draws when something changed or moves. */
  start(): void {
    this.invalidate(true);
    this.renderer.setAnimationLoop((time) => {
      if (!this.current || this.lost) return;
      this.resize();
      const moving = this.events.beforeRender?.() ?? false;
      if (moving) this.invalidate(true); // the cloth moved: its shadow too
      if (!this.dirty) {
        this.drewLast = false;
        return;
      }
      if (!this.drewLast) this.frameStats.reset();
      this.frameStats.frame(time);
      this.renderFrame();
      this.drewLast = true;
      this.lastRenderAt = time;
    });
  }

  dispose(): void {
    this.renderer.setAnimationLoop(null);
    this.controls?.dispose();
    this.current?.dispose();
    this.seedMaterial?.dispose();
    this.renderer.dispose();
  }
}
