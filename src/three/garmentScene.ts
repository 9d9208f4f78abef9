/**
 * Where a wash goes on a scene (`sceneWashLayout`), and a loaded garment (src/three/garment.ts) as a
 * fabric scene (`buildGarmentScene`), for `weft render`, the render page and the studio:
 * buildScene's background, lights and environment around the garment's geometry, with the sun's
 * shadow camera and the view framed on the garment's bounding box.
 *
 *   const garment = await loadGarment(bytes, 'skirt.glb');
 *   const built = buildGarmentScene(garment.geometry, material, { distance: 'far', aspect, renderer });
 *
 * `far` shows the whole garment; `mid` and `near` look at a point of its surface seen near the
 * centre of the far view from 0.9 and 0.3 bounding radii away: the centre's, when the surface there
 * faces the view, else the best-facing of a few points around it (a centre ray that passes through
 * a sleeve or waist opening, or meets the cloth edge-on, would frame the background).
 */
import * as THREE from 'three';
import { washHeightFor, type UvBounds } from '../model/wash.ts';
import type { GarmentRegions } from './scenes/jeans/index.ts';
import { buildScene, CAMERA_FOV, jeansRegions, type AnySceneName, type BuildSceneOptions, type Distance, type FabricScene } from './scenes/index.ts';

/** The uv range a wash covers on a scene of buildScene, and the regions generateWash places washes by. */
export interface WashLayout {
  bounds: UvBounds;
  regions?: GarmentRegions;
}

/** The jeans' layout for the jeans; the unit square, without regions (the base wash), elsewhere. */
export function sceneWashLayout(scene: AnySceneName): WashLayout {
  if (scene !== 'jeans') return { bounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } };
  const regions = jeansRegions();
  return { bounds: regions.bounds, regions };
}

/**
 * The size of a procedural wash over `bounds`: `width` pixels across (default 1024, as the render
 * page), or for a uv range taller than wide, `width` pixels up; the other side keeps the aspect.
 */
export function washSizeFor(bounds: UvBounds, width = 1024): { width: number; height: number } {
  const height = washHeightFor(bounds, width);
  if (height <= width) return { width, height };
  return { width: Math.max(1, Math.round((width * width) / height)), height: width };
}

/** From the garment's centre towards the camera: three-quarter front, a little above (the jeans' far pose). */
const VIEW_DIRECTION = new THREE.Vector3(0.3, 0.08, 1).normalize();
/** From the garment's centre towards the sun: from the left, as the jeans' rig. */
const SUN_DIRECTION = new THREE.Vector3(-1.6, 2.6, 1.8).normalize();
/** Camera distance from the framed surface point, bounding radii (`far` frames the whole sphere). */
const CLOSE_RADII: Record<Exclude<Distance, 'far'>, number> = { mid: 0.9, near: 0.3 };
/** Margin around the bounding sphere in the far view. */
const FAR_MARGIN = 1.05;
/**
 * Where the close views look for the surface they frame: points of the far view (normalized device
 * coordinates), the centre first; the first whose surface faces the ray (|cos| >= FACING) is taken,
 * else the one that faces it most, less PROBE_OFF_CENTRE per unit off the centre.
 */
const PROBES: ReadonlyArray<readonly [number, number]> = [
  [0, 0], [0.2, 0], [-0.2, 0], [0, 0.2], [0, -0.2],
  [0.4, 0], [-0.4, 0], [0, 0.4], [0, -0.4], [0.3, 0.3], [-0.3, 0.3], [0.3, -0.3], [-0.3, -0.3],
];
const FACING = 0.5;
const PROBE_OFF_CENTRE = 0.3;

/**
 * Builds a fabric scene around `geometry` (not copied). dispose() frees what buildScene made, never
 * the geometry or the material: a caller that keeps a garment across distances rebuilds the scene
 * only.
 */
export function buildGarmentScene(geometry: THREE.BufferGeometry, material: THREE.Material, opts: BuildSceneOptions = {}): FabricScene {
  // The sphere scene: the cheapest geometry to replace; lights and camera are re-aimed below.
  const built = buildScene('sphere', material, opts);
  built.mesh.geometry.dispose();
  built.mesh.geometry = geometry;
  delete built.mesh.userData.metresPerUv; // a garment file's uv scale is its own
  built.scene.name = 'garment';
  geometry.computeBoundingBox();
  const sphere = geometry.boundingBox!.getBoundingSphere(new THREE.Sphere());
  if (!(sphere.radius > 0) || !Number.isFinite(sphere.radius)) throw new RangeError(`buildGarmentScene: the garment has no extent (bounding radius ${sphere.radius})`);
  aimSun(built.scene, sphere);
  frameCamera(built.camera, built.mesh, sphere, opts.distance ?? 'mid');
  built.scene.updateMatrixWorld(true);
  return built;
}

function aimSun(scene: THREE.Scene, sphere: THREE.Sphere): void {
  const sun = scene.getObjectByName('sun');
  if (!(sun instanceof THREE.DirectionalLight)) throw new Error('buildGarmentScene: the scene has no sun');
  const r = sphere.radius;
  sun.position.copy(sphere.center).addScaledVector(SUN_DIRECTION, 3 * r);
  sun.target.position.copy(sphere.center);
  const cam = sun.shadow.camera;
  const extent = 1.05 * r;
  Object.assign(cam, { left: -extent, right: extent, top: extent, bottom: -extent, near: r, far: 5 * r });
  cam.updateProjectionMatrix();
  sun.shadow.normalBias = (3 * 2 * extent) / sun.shadow.mapSize.x;
}

function frameCamera(camera: THREE.PerspectiveCamera, mesh: THREE.Mesh, sphere: THREE.Sphere, distance: Distance): void {
  const r = sphere.radius;
  const halfV = THREE.MathUtils.degToRad(CAMERA_FOV) / 2;
  const halfH = Math.atan(Math.tan(halfV) * camera.aspect);
  const farDistance = (FAR_MARGIN * r) / Math.sin(Math.min(halfV, halfH));
  const farPosition = sphere.center.clone().addScaledVector(VIEW_DIRECTION, farDistance);
  let position = farPosition;
  let target = sphere.center.clone();
  if (distance !== 'far') {
    const found = closeTarget(camera, mesh, farPosition, sphere.center);
    // Back along the ray towards the far camera: nothing of the garment lies between.
    const towardsCamera = found ? found.direction.clone().negate() : VIEW_DIRECTION;
    if (found) target = found.point;
    position = target.clone().addScaledVector(towardsCamera, CLOSE_RADII[distance] * r);
  }
  camera.position.copy(position);
  camera.lookAt(target);
  const reach = position.distanceTo(sphere.center);
  camera.near = Math.max(1e-4 * r, Math.min(0.05 * position.distanceTo(target), reach - r));
  camera.far = reach + 2 * r;
  camera.name = `garment-${distance}`;
  camera.updateProjectionMatrix();
  camera.updateMatrixWorld(true);
}

/** The surface point the close views frame (see PROBES) and the ray's direction to it, or null when every probe misses. */
function closeTarget(camera: THREE.PerspectiveCamera, mesh: THREE.Mesh, farPosition: THREE.Vector3, center: THREE.Vector3): { point: THREE.Vector3; direction: THREE.Vector3 } | null {
  mesh.updateMatrixWorld(true);
  const far = new THREE.PerspectiveCamera(CAMERA_FOV, camera.aspect, 1e-3, 1e3);
  far.position.copy(farPosition);
  far.lookAt(center);
  far.updateMatrixWorld(true);
  const ray = new THREE.Raycaster();
  const normal = new THREE.Vector3();
  let best: { point: THREE.Vector3; direction: THREE.Vector3; score: number } | null = null;
  for (const [x, y] of PROBES) {
    ray.setFromCamera(new THREE.Vector2(x, y), far);
    const hit = ray.intersectObject(mesh, false)[0];
    if (!hit?.face) continue;
    normal.copy(hit.face.normal).transformDirection(mesh.matrixWorld);
    const facing = Math.abs(normal.dot(ray.ray.direction));
    if (facing >= FACING) return { point: hit.point, direction: ray.ray.direction.clone() };
    const score = facing - PROBE_OFF_CENTRE * Math.hypot(x, y);
    if (!best || score > best.score) best = { point: hit.point, direction: ray.ray.direction.clone(), score };
  }
  return best;
}
