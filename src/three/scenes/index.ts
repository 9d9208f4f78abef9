/**
 * Deterministic test scenes for the woven-fabric material: a cloth draped over
 * a box, a sphere, and an endless flat cloth seen at a grazing angle. Each
 * scene has three fixed camera distances. Nothing here touches the DOM at
 * import time; without a renderer the scenes build fine in Node.
 *
 * UV conventions (all fabric meshes): u runs along the weft, v along the warp,
 * and one UV unit is the same length in metres along u and v (see
 * `metresPerUv`), so square weave cells stay square.
 */
import * as THREE from 'three';
import { RoomEnvironment } from 'three/examples/jsm/environments/RoomEnvironment.js';
import { createDrapeGeometry, drapeLayout } from './drape.ts';
import { createPlaneGeometry, createSphereGeometry, planeLayout, sphereLayout } from './shapes.ts';
import { createJeansGeometry, jeansLayout } from './jeans/index.ts';

export {
  createDrapeGeometry,
  drapeConeReach,
  drapeLayout,
  drapePoint,
  drapeSegmentsForTriangles,
  DRAPE_DEFAULT_SEGMENTS_U,
  DRAPE_DEFAULT_SEGMENTS_V,
} from './drape.ts';
export type { DrapeGeometryOptions } from './drape.ts';
export { createPlaneGeometry, createSphereGeometry, planeLayout, sphereLayout } from './shapes.ts';
export { createJeansGeometry, jeansAxis, jeansLandmarks, jeansLayout, jeansPanelNames, jeansPanelPoint, jeansRegions } from './jeans/index.ts';
export type { JeansPanelName } from './jeans/index.ts';

export type SceneName = 'drape' | 'sphere' | 'plane';
export type Distance = 'near' | 'mid' | 'far';

export const sceneNames: readonly SceneName[] = Object.freeze(['drape', 'sphere', 'plane'] as const);
/**
 * Garment scenes: built by buildScene like the test scenes, but kept out of `sceneNames`, which
 * the golden images, the benchmarks and the CLI iterate.
 */
export type GarmentSceneName = 'jeans';
export const garmentScenes: readonly GarmentSceneName[] = Object.freeze(['jeans'] as const);
/** Every scene buildScene knows. */
export type AnySceneName = SceneName | GarmentSceneName;
export const distances: readonly Distance[] = Object.freeze(['near', 'mid', 'far'] as const);

/** Metres per UV unit on each scene's fabric mesh (same along u and v). */
export const metresPerUv: Readonly<Record<AnySceneName, number>> = Object.freeze({
  drape: drapeLayout.clothSize,
  sphere: sphereLayout.metresPerUv,
  plane: planeLayout.metresPerUv,
  jeans: jeansLayout.metresPerUv,
});

/**
 * Which sides of the cloth a scene draws. A garment shows its inside at the waist and the hems,
 * so the jeans and loaded garments are double-sided (back faces show the cloth's back weave, see
 * WovenFabricMaterial). The closed sphere and the endless plane never show their back. The
 * drape's corner cones do, wrongly: drawn double-sided, the corners turn to the back's white
 * weft when seen from outside (about a thousand triangles of each corner face the box's axis). The test scenes therefore draw front faces only, as they always have.
 */
export function clothSide(name: AnySceneName | 'garment'): THREE.Side {
  return name === 'jeans' || name === 'garment' ? THREE.DoubleSide : THREE.FrontSide;
}

/** The sides a user can ask for (`weft render --side`), as three's Side constants. */
export const clothSideNames = ['front', 'back', 'double'] as const;
export type ClothSideName = (typeof clothSideNames)[number];
export const clothSideOf: Readonly<Record<ClothSideName, THREE.Side>> = Object.freeze({ front: THREE.FrontSide, back: THREE.BackSide, double: THREE.DoubleSide });

export interface FabricScene {
  scene: THREE.Scene;
  camera: THREE.PerspectiveCamera;
  /** The fabric mesh, carrying the material passed to buildScene. */
  mesh: THREE.Mesh;
  /** Releases what buildScene created (not the fabric material). */
  dispose(): void;
}

export interface BuildSceneOptions {
  distance?: Distance;
  /** Camera aspect ratio, width / height; default 16/9. */
  aspect?: number;
  /** Needed only for the image-based environment (PMREM). */
  renderer?: THREE.WebGLRenderer;
  /** Set false to skip the RoomEnvironment even when a renderer is given. */
  environment?: boolean;
}

export const BACKGROUND_COLOR = 0x2a2a2a;
export const CAMERA_FOV = 40;

interface CameraPose {
  position: readonly [number, number, number];
  target: readonly [number, number, number];
}

/** Fixed camera poses: position and look-at target, metres. */
export const cameraPoses: Readonly<Record<AnySceneName, Readonly<Record<Distance, CameraPose>>>> = Object.freeze({
  drape: {
    // Product shot: the whole draped box, three-quarter view from above.
    far: { position: [1.55, 1.25, 2.05], target: [0, 0.26, 0] },
    // The top and the front side with its folds.
    mid: { position: [0.38, 0.95, 1.38], target: [0, 0.3, 0.15] },
    // Macro close-up about 7 cm from the top, looking over the front edge: at the presets'
    // densities a thread spans a few dozen pixels, so yarns and fibres resolve.
    near: { position: [0.03, 0.49, 0.43], target: [0.0, 0.455, 0.38] },
  },
  sphere: {
    // Whole sphere, small in frame.
    far: { position: [0, 0.6, 5.4], target: [0, 0, 0] },
    // Sphere fills the frame height.
    mid: { position: [0, 0.35, 1.5], target: [0, 0, 0] },
    // Macro close-up of the surface, about 7 cm away, at an oblique angle.
    near: { position: [0.112, 0.241, 0.506], target: [0.03, 0.08, 0.3] },
  },
  plane: {
    // Height above the cloth rises with distance; the horizon stays in view.
    far: { position: [0, 0.6, 0], target: [0, 0.33, -8] },
    mid: { position: [0, 0.45, 0], target: [0, 0.1, -4] },
    near: { position: [0, 0.3, 0], target: [0, 0, -1.6] },
  },
  jeans: {
    // The whole pair, about 3 m away (the seed's Fig. 13).
    far: { position: [0.9, 0.75, 2.85], target: [0, 0.52, 0] },
    // Hips and thighs, whiskers and the front pockets, about 1 m away.
    mid: { position: [0.35, 0.95, 1.05], target: [0.02, 0.78, 0.05] },
    // The front of the left thigh from about 30 cm (the seed's Fig. 12).
    near: { position: [0.17, 0.72, 0.36], target: [0.1, 0.66, 0.09] },
  },
});

interface LightRig {
  position: readonly [number, number, number];
  target: readonly [number, number, number];
  /** Half extent of the orthographic shadow camera, metres. */
  extent: number;
  near: number;
  far: number;
}

const lightRigs: Readonly<Record<AnySceneName, LightRig>> = {
  drape: { position: [1.6, 3.2, 1.2], target: [0, 0.2, 0], extent: 1.4, near: 1, far: 7 },
  sphere: { position: [2.6, 2.2, 1.0], target: [0, 0, 0], extent: 0.9, near: 1, far: 7 },
  plane: { position: [2.0, 4.0, -2.0], target: [0, 0, -5], extent: 8, near: 0.5, far: 20 },
  // From the jeans' left, as in the seed's Fig. 14: the inner thighs are in shade.
  jeans: { position: [-1.6, 2.6, 1.8], target: [0, 0.5, 0], extent: 0.9, near: 1, far: 7 },
};

function makeCamera(name: AnySceneName, distance: Distance, aspect: number): THREE.PerspectiveCamera {
  const near = name === 'plane' ? 0.02 : 0.01;
  const far = name === 'plane' ? 500 : 50;
  const camera = new THREE.PerspectiveCamera(CAMERA_FOV, aspect, near, far);
  const pose = cameraPoses[name][distance];
  camera.position.set(...pose.position);
  camera.lookAt(new THREE.Vector3(...pose.target));
  camera.name = `${name}-${distance}`;
  camera.updateProjectionMatrix();
  camera.updateMatrixWorld(true);
  return camera;
}

function addLights(scene: THREE.Scene, name: AnySceneName, owned: Array<{ dispose(): void }>): void {
  const rig = lightRigs[name];
  const sun = new THREE.DirectionalLight(0xffffff, 2.6);
  sun.name = 'sun';
  sun.position.set(...rig.position);
  sun.target.position.set(...rig.target);
  sun.castShadow = true;
  sun.shadow.mapSize.set(2048, 2048);
  const cam = sun.shadow.camera;
  cam.left = -rig.extent;
  cam.right = rig.extent;
  cam.top = rig.extent;
  cam.bottom = -rig.extent;
  cam.near = rig.near;
  cam.far = rig.far;
  cam.updateProjectionMatrix();
  // A shadow texel is 2 * extent / 2048 wide; a small depth bias plus a normal
  // offset of about three texels keeps acne off the cloth even where the light
  // grazes it (the corner cones), with no visible peter-panning.
  sun.shadow.bias = -0.0005;
  sun.shadow.normalBias = (3 * 2 * rig.extent) / 2048;
  scene.add(sun, sun.target);

  const sky = new THREE.HemisphereLight(0xe8eeff, 0x3a3632, 0.35);
  sky.name = 'sky';
  scene.add(sky);
  // Lights own their shadow maps once rendered.
  owned.push(sun, sky);
}

const roomEnvironments = new WeakMap<THREE.WebGLRenderer, THREE.WebGLRenderTarget>();
const warnedNoEnvironment = new WeakSet<THREE.WebGLRenderer>();

/**
 * three's RoomEnvironment prefiltered for image-based light (PMREM), made once per renderer and
 * shared by every scene built for it: it depends on nothing but the renderer, and making it draws a
 * cube map and its blur chain, which on a CPU rasteriser costs many times a small frame. It lives
 * as long as the renderer (a scene's dispose leaves it); a restored WebGL context, which has lost
 * the target's pixels, makes a new one.
 *
 * Null, with one warning, on a GPU that cannot render to half-float targets (neither
 * EXT_color_buffer_float nor EXT_color_buffer_half_float), which PMREM needs: the scene is then
 * lit by its lights alone, instead of by a black environment drawn with WebGL errors.
 */
export function roomEnvironment(renderer: THREE.WebGLRenderer): THREE.Texture | null {
  if (!renderer.extensions.has('EXT_color_buffer_float') && !renderer.extensions.has('EXT_color_buffer_half_float')) {
    if (!warnedNoEnvironment.has(renderer)) {
      warnedNoEnvironment.add(renderer);
      console.warn('Weft: this GPU cannot render to half-float targets (no EXT_color_buffer_float or EXT_color_buffer_half_float): the scene is lit without its image-based environment');
    }
    return null;
  }
  let target = roomEnvironments.get(renderer);
  if (!target) {
    const pmrem = new THREE.PMREMGenerator(renderer);
    const room = new RoomEnvironment();
    target = pmrem.fromScene(room, 0.04);
    room.dispose();
    pmrem.dispose();
    roomEnvironments.set(renderer, target);
    const made = target;
    // Its GL objects went with the lost context: forget it (a dispose would delete them in the new one).
    renderer.domElement.addEventListener?.('webglcontextrestored', () => {
      if (roomEnvironments.get(renderer) === made) roomEnvironments.delete(renderer);
    }, { once: true });
  }
  return target.texture;
}

/**
 * Builds one of the test scenes around `material`. The fabric mesh casts and
 * receives shadows. dispose() frees the geometries, helper materials and the
 * environment map created here, never the passed-in material.
 */
export function buildScene(name: AnySceneName, material: THREE.Material, opts: BuildSceneOptions = {}): FabricScene {
  const distance = opts.distance ?? 'mid';
  const aspect = opts.aspect ?? 16 / 9;
  if (!(sceneNames as readonly string[]).includes(name) && !(garmentScenes as readonly string[]).includes(name)) throw new RangeError(`buildScene: unknown scene ${String(name)}`);
  if (!distances.includes(distance)) throw new RangeError(`buildScene: unknown distance ${String(distance)}`);
  if (!(aspect > 0) || !Number.isFinite(aspect)) throw new RangeError(`buildScene: bad aspect ${aspect}`);

  const owned: Array<{ dispose(): void }> = [];
  const scene = new THREE.Scene();
  scene.name = name;
  scene.background = new THREE.Color(BACKGROUND_COLOR);

  let geometry: THREE.BufferGeometry;
  switch (name) {
    case 'drape':
      geometry = createDrapeGeometry();
      break;
    case 'sphere':
      geometry = createSphereGeometry();
      break;
    case 'plane':
      geometry = createPlaneGeometry();
      break;
    case 'jeans':
      geometry = createJeansGeometry();
      break;
  }
  owned.push(geometry);
  const mesh = new THREE.Mesh(geometry, material);
  mesh.name = 'fabric';
  mesh.castShadow = true;
  mesh.receiveShadow = true;
  mesh.userData.metresPerUv = metresPerUv[name];
  scene.add(mesh);

  if (name === 'drape') {
    const boxGeometry = new THREE.BoxGeometry(drapeLayout.boxWidth, drapeLayout.boxHeight, drapeLayout.boxDepth);
    const boxMaterial = new THREE.MeshStandardMaterial({ color: 0x8a8a8a, roughness: 0.7, metalness: 0 });
    const box = new THREE.Mesh(boxGeometry, boxMaterial);
    box.name = 'box';
    box.position.y = drapeLayout.boxHeight / 2;
    box.castShadow = true;
    box.receiveShadow = true;
    const groundGeometry = new THREE.PlaneGeometry(12, 12);
    groundGeometry.rotateX(-Math.PI / 2);
    const groundMaterial = new THREE.MeshStandardMaterial({ color: 0x606060, roughness: 0.95, metalness: 0 });
    const ground = new THREE.Mesh(groundGeometry, groundMaterial);
    ground.name = 'ground';
    ground.receiveShadow = true;
    scene.add(box, ground);
    owned.push(boxGeometry, boxMaterial, groundGeometry, groundMaterial);
  }

  addLights(scene, name, owned);

  if (opts.renderer && opts.environment !== false) {
    scene.environment = roomEnvironment(opts.renderer);
    scene.environmentIntensity = 0.12;
  }

  const camera = makeCamera(name, distance, aspect);
  scene.updateMatrixWorld(true);

  let disposed = false;
  return {
    scene,
    camera,
    mesh,
    dispose() {
      if (disposed) return;
      disposed = true;
      for (const resource of owned) resource.dispose();
      scene.environment = null;
      scene.clear();
    },
  };
}
