/**
 * The sphere and the grazing-angle plane of the test scenes. Both carry
 * position, normal, uv and an analytic tangent (xyz along +u, w = +1).
 */
import * as THREE from 'three';

/**
 * Every fabric mesh of the test scenes uses the same UV scale, the drape's cloth side: one UV
 * unit is 1.6 m along u and v, so a preset's threads per UV unit mean the same physical density
 * on the drape, the sphere and the plane.
 */
export const SCENE_METRES_PER_UV = 1.6;

export const sphereLayout = Object.freeze({
  radius: 0.5,
  widthSegments: 128,
  heightSegments: 64,
  /**
   * u goes once round the equator (pi m) and v pole to pole (pi/2 m), scaled so that one UV
   * unit is SCENE_METRES_PER_UV both ways at the equator, where weave cells are square:
   * u in [0, pi / 1.6], v in [0, pi / 3.2].
   */
  metresPerUv: SCENE_METRES_PER_UV,
});

export const planeLayout = Object.freeze({
  /** Across the view (world x), metres. */
  width: 300,
  /** Along the view (world -z), metres. */
  depth: 200,
  /** How far the plane reaches behind the camera origin (world +z), metres. */
  behind: 4,
  widthSegments: 60,
  depthSegments: 200,
  /** UVs are metres / SCENE_METRES_PER_UV. */
  metresPerUv: SCENE_METRES_PER_UV,
});

export function createSphereGeometry(): THREE.BufferGeometry {
  const { radius, widthSegments, heightSegments } = sphereLayout;
  const geometry = new THREE.SphereGeometry(radius, widthSegments, heightSegments);
  const uv = geometry.getAttribute('uv') as THREE.BufferAttribute;
  const count = uv.count;
  const tangents = new Float32Array(4 * count);
  for (let i = 0; i < count; i++) {
    // three's sphere: x = -r cos(phi) sin(theta), z = r sin(phi) sin(theta),
    // phi = 2 pi u, so d/du points along (sin phi, 0, cos phi), defined at the
    // poles too.
    const phi = 2 * Math.PI * uv.getX(i);
    tangents[4 * i] = Math.sin(phi);
    tangents[4 * i + 1] = 0;
    tangents[4 * i + 2] = Math.cos(phi);
    tangents[4 * i + 3] = 1;
    // three shifts the pole vertices' u by half a segment (to -1/256 and
    // 1 + 1/256); clamp so that u stays in [0, 1].
    const k = (2 * Math.PI * radius) / sphereLayout.metresPerUv;
    uv.setXY(i, k * Math.min(1, Math.max(0, uv.getX(i))), 0.5 * k * uv.getY(i));
  }
  uv.needsUpdate = true;
  geometry.setAttribute('tangent', new THREE.BufferAttribute(tangents, 4));
  geometry.name = 'sphere';
  geometry.userData.metresPerUv = sphereLayout.metresPerUv;
  geometry.computeBoundingSphere();
  return geometry;
}

export function createPlaneGeometry(): THREE.BufferGeometry {
  const { width, depth, behind, widthSegments, depthSegments } = planeLayout;
  const geometry = new THREE.PlaneGeometry(width, depth, widthSegments, depthSegments);
  // Lay it on y = 0 facing up; its local +y (v) becomes world -z.
  geometry.rotateX(-Math.PI / 2);
  geometry.translate(0, 0, behind - depth / 2);
  const uv = geometry.getAttribute('uv') as THREE.BufferAttribute;
  const k = 1 / planeLayout.metresPerUv;
  for (let i = 0; i < uv.count; i++) uv.setXY(i, uv.getX(i) * width * k, uv.getY(i) * depth * k);
  uv.needsUpdate = true;
  // Exactly flat (the rotation leaves ~1e-14 in y) with exact normals.
  const position = geometry.getAttribute('position') as THREE.BufferAttribute;
  for (let i = 0; i < position.count; i++) position.setY(i, 0);
  const normal = geometry.getAttribute('normal') as THREE.BufferAttribute;
  for (let i = 0; i < normal.count; i++) normal.setXYZ(i, 0, 1, 0);
  const tangents = new Float32Array(4 * uv.count);
  for (let i = 0; i < uv.count; i++) {
    tangents[4 * i] = 1;
    tangents[4 * i + 3] = 1;
  }
  geometry.setAttribute('tangent', new THREE.BufferAttribute(tangents, 4));
  geometry.name = 'plane';
  geometry.userData.metresPerUv = planeLayout.metresPerUv;
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  return geometry;
}
