import { describe, it, expect } from 'vitest';
import * as THREE from 'three';
import {
  buildScene,
  createDrapeGeometry,
  distances,
  drapeSegmentsForTriangles,
  drapeLayout,
  metresPerUv,
  planeLayout,
  sceneNames,
  sphereLayout,
  type Distance,
  type SceneName,
} from '../../src/three/scenes/index.ts';

function attr(geometry: THREE.BufferGeometry, name: string): THREE.BufferAttribute {
  const a = geometry.getAttribute(name);
  expect(a, `attribute ${name}`).toBeDefined();
  return a as THREE.BufferAttribute;
}

function expectFinite(geometry: THREE.BufferGeometry): void {
  for (const name of ['position', 'normal', 'uv', 'tangent']) {
    const array = attr(geometry, name).array;
    let bad = 0;
    for (let i = 0; i < array.length; i++) if (!Number.isFinite(array[i])) bad++;
    expect(bad, `non-finite values in ${name}`).toBe(0);
  }
}

function expectUnitNormalsAndTangents(geometry: THREE.BufferGeometry): void {
  const n = attr(geometry, 'normal');
  const t = attr(geometry, 'tangent');
  expect(t.itemSize).toBe(4);
  let worstN = 0;
  let worstT = 0;
  let worstDot = 0;
  for (let i = 0; i < n.count; i++) {
    const nx = n.getX(i), ny = n.getY(i), nz = n.getZ(i);
    const tx = t.getX(i), ty = t.getY(i), tz = t.getZ(i);
    worstN = Math.max(worstN, Math.abs(Math.hypot(nx, ny, nz) - 1));
    worstT = Math.max(worstT, Math.abs(Math.hypot(tx, ty, tz) - 1));
    worstDot = Math.max(worstDot, Math.abs(nx * tx + ny * ty + nz * tz));
    expect(Math.abs(t.getW(i))).toBe(1);
  }
  expect(worstN).toBeLessThan(1e-3);
  expect(worstT).toBeLessThan(1e-3);
  expect(worstDot).toBeLessThan(1e-3);
}

/**
 * Ratio of 3D edge length to UV edge length, per edge of every triangle: for a
 * stretch-free mapping it is the same (metres per UV unit) everywhere.
 */
function stretchRatios(geometry: THREE.BufferGeometry): Float64Array {
  const p = attr(geometry, 'position');
  const uv = attr(geometry, 'uv');
  const index = geometry.getIndex();
  expect(index).not.toBeNull();
  const triangles = index!.count / 3;
  const ratios = new Float64Array(triangles);
  for (let f = 0; f < triangles; f++) {
    let l3 = 0;
    let l2 = 0;
    for (let e = 0; e < 3; e++) {
      const i = index!.getX(3 * f + e);
      const j = index!.getX(3 * f + ((e + 1) % 3));
      l3 += Math.hypot(p.getX(i) - p.getX(j), p.getY(i) - p.getY(j), p.getZ(i) - p.getZ(j));
      l2 += Math.hypot(uv.getX(i) - uv.getX(j), uv.getY(i) - uv.getY(j));
    }
    ratios[f] = l3 / l2;
  }
  return ratios;
}

describe('drape geometry', () => {
  const geometry = createDrapeGeometry();
  const position = attr(geometry, 'position');

  it('has about the seed paper mesh size', () => {
    expect(position.count).toBeGreaterThanOrEqual(18_000);
    expect(position.count).toBeLessThanOrEqual(19_500);
    const triangles = geometry.getIndex()!.count / 3;
    expect(triangles).toBeGreaterThanOrEqual(36_000);
    expect(triangles).toBeLessThanOrEqual(38_500);
  });

  it('has finite attributes, unit normals and tangents', () => {
    expectFinite(geometry);
    expectUnitNormalsAndTangents(geometry);
  });

  it('keeps uv in [0, 1]', () => {
    const uv = attr(geometry, 'uv');
    for (let i = 0; i < uv.count; i++) {
      expect(uv.getX(i)).toBeGreaterThanOrEqual(0);
      expect(uv.getX(i)).toBeLessThanOrEqual(1);
      expect(uv.getY(i)).toBeGreaterThanOrEqual(0);
      expect(uv.getY(i)).toBeLessThanOrEqual(1);
    }
  });

  it('stays outside the box and above the floor', () => {
    const margin = 0.001;
    const hx = drapeLayout.boxWidth / 2 + margin;
    const hz = drapeLayout.boxDepth / 2 + margin;
    const top = drapeLayout.boxHeight + margin;
    let inside = 0;
    let minY = Infinity;
    for (let i = 0; i < position.count; i++) {
      const x = position.getX(i), y = position.getY(i), z = position.getZ(i);
      if (Math.abs(x) < hx && Math.abs(z) < hz && y < top) inside++;
      minY = Math.min(minY, y);
    }
    expect(inside).toBe(0);
    expect(minY).toBeGreaterThan(0);
  });

  it('drapes: flat top, hanging sides, corners lowest', () => {
    const box = new THREE.Box3().setFromBufferAttribute(position);
    expect(box.max.y).toBeCloseTo(drapeLayout.boxHeight + drapeLayout.clearance, 4);
    // It hangs well down the sides but not onto the floor.
    expect(box.min.y).toBeLessThan(0.1);
    // Wider than the box (the corners flare out), narrower than the flat cloth.
    expect(box.max.x).toBeGreaterThan(drapeLayout.boxWidth / 2 + 0.1);
    expect(box.max.x).toBeLessThan(drapeLayout.clothSize / 2);
    // The middle of the cloth lies on the box top.
    const uv = attr(geometry, 'uv');
    let centre = -1;
    let best = Infinity;
    for (let i = 0; i < uv.count; i++) {
      const d = Math.hypot(uv.getX(i) - 0.5, uv.getY(i) - 0.5);
      if (d < best) { best = d; centre = i; }
    }
    expect(position.getY(centre)).toBeCloseTo(drapeLayout.boxHeight + drapeLayout.clearance, 6);
    const normal = attr(geometry, 'normal');
    expect(normal.getY(centre)).toBeGreaterThan(0.999);
  });

  it('maps uv to metres almost isometrically', () => {
    const ratios = stretchRatios(geometry);
    let mean = 0;
    for (const r of ratios) mean += r;
    mean /= ratios.length;
    // One UV unit is the side of the cloth.
    expect(mean / drapeLayout.clothSize).toBeGreaterThan(0.97);
    expect(mean / drapeLayout.clothSize).toBeLessThan(1.05);
    let within = 0;
    for (const r of ratios) if (Math.abs(r / mean - 1) <= 0.25) within++;
    expect(within / ratios.length).toBeGreaterThanOrEqual(0.95);
  });

  it('has tangents along +u', () => {
    // Along a row of the grid away from the folds the tangent follows the row.
    const uv = attr(geometry, 'uv');
    const t = attr(geometry, 'tangent');
    for (let i = 0; i < uv.count; i++) {
      if (Math.abs(uv.getX(i) - 0.5) < 0.2 && Math.abs(uv.getY(i) - 0.5) < 0.2) {
        expect(t.getX(i)).toBeGreaterThan(0.999);
        expect(t.getW(i)).toBe(1);
      }
    }
  });

  it('is deterministic, cached, and subdivides to the same shape', () => {
    const again = createDrapeGeometry();
    expect(again).not.toBe(geometry);
    const againPos = attr(again, 'position').array;
    let differ = 0;
    for (let i = 0; i < againPos.length; i++) if (againPos[i] !== position.array[i]) differ++;
    expect(differ).toBe(0);
    const fine = createDrapeGeometry({ segmentsU: 298, segmentsV: 250 });
    const finePos = attr(fine, 'position');
    expect(finePos.count).toBe(299 * 251);
    // Every coarse vertex is also a vertex of the fine grid (even rows/columns).
    let worst = 0;
    for (let j = 0; j <= 125; j++) {
      for (let i = 0; i <= 149; i++) {
        const a = j * 150 + i;
        const b = 2 * j * 299 + 2 * i;
        worst = Math.max(
          worst,
          Math.abs(position.getX(a) - finePos.getX(b)),
          Math.abs(position.getY(a) - finePos.getY(b)),
          Math.abs(position.getZ(a) - finePos.getZ(b)),
        );
      }
    }
    expect(worst).toBeLessThan(1e-6);
    again.dispose();
    fine.dispose();
  });

  it('picks segment counts for a triangle budget', () => {
    for (const target of [10_000, 37_500, 250_000, 1_000_000]) {
      const { segmentsU, segmentsV } = drapeSegmentsForTriangles(target);
      expect(Math.abs((2 * segmentsU * segmentsV) / target - 1)).toBeLessThan(0.02);
      expect(segmentsU / segmentsV).toBeCloseTo(149 / 125, 1);
    }
    const coarse = createDrapeGeometry(drapeSegmentsForTriangles(10_000));
    const ratios = stretchRatios(coarse);
    let mean = 0;
    for (const r of ratios) mean += r;
    mean /= ratios.length;
    let within = 0;
    for (const r of ratios) if (Math.abs(r / mean - 1) <= 0.25) within++;
    expect(within / ratios.length).toBeGreaterThanOrEqual(0.95);
    coarse.dispose();
  });

  it('rejects bad segment counts', () => {
    expect(() => createDrapeGeometry({ segmentsU: 1 })).toThrow(RangeError);
    expect(() => createDrapeGeometry({ segmentsV: 2.5 })).toThrow(RangeError);
  });
});

describe('scenes', () => {
  const material = new THREE.MeshStandardMaterial();

  it('lists the scenes and distances', () => {
    expect([...sceneNames]).toEqual(['drape', 'sphere', 'plane']);
    expect([...distances]).toEqual(['near', 'mid', 'far']);
  });

  for (const name of sceneNames) {
    for (const distance of distances) {
      it(`builds ${name} / ${distance} without a renderer`, () => {
        const built = buildScene(name, material, { distance, aspect: 4 / 3 });
        const { scene, camera, mesh } = built;
        expect(mesh.material).toBe(material);
        expect(mesh.castShadow).toBe(true);
        expect(mesh.receiveShadow).toBe(true);
        expect(scene.children).toContain(mesh);
        expect(camera).toBeInstanceOf(THREE.PerspectiveCamera);
        expect(camera.aspect).toBeCloseTo(4 / 3);
        expect(camera.fov).toBeGreaterThanOrEqual(35);
        expect(camera.fov).toBeLessThanOrEqual(45);
        expect(scene.background).toBeInstanceOf(THREE.Color);
        expect(scene.environment).toBeNull();

        const geometry = mesh.geometry;
        expectFinite(geometry);
        expectUnitNormalsAndTangents(geometry);

        const lights = scene.children.filter((c): c is THREE.DirectionalLight => c instanceof THREE.DirectionalLight);
        expect(lights).toHaveLength(1);
        expect(lights[0].castShadow).toBe(true);
        expect(lights[0].shadow.mapSize.x).toBe(2048);
        expect(scene.children.some((c) => c instanceof THREE.HemisphereLight)).toBe(true);

        if (name !== 'plane') {
          // The camera looks at the mesh.
          geometry.computeBoundingSphere();
          const centre = geometry.boundingSphere!.center.clone().applyMatrix4(mesh.matrixWorld).project(camera);
          expect(Math.abs(centre.x)).toBeLessThan(1);
          expect(Math.abs(centre.y)).toBeLessThan(1);
          expect(Math.abs(centre.z)).toBeLessThan(1);
          // No fabric vertex inside the view is cut by the near plane (close-ups may have cloth
          // behind the camera, but never in front of it closer than `near`).
          const p = attr(geometry, 'position');
          const v = new THREE.Vector3();
          const viewMatrix = camera.matrixWorldInverse;
          const tanY = Math.tan((camera.fov * Math.PI) / 360);
          let minDepth = Infinity;
          for (let i = 0; i < p.count; i++) {
            v.fromBufferAttribute(p, i).applyMatrix4(viewMatrix);
            const depth = -v.z;
            if (depth <= 0) continue;
            if (Math.abs(v.y) > depth * tanY || Math.abs(v.x) > depth * tanY * camera.aspect) continue;
            minDepth = Math.min(minDepth, depth);
          }
          expect(minDepth).toBeGreaterThan(camera.near);
        } else {
          // The horizon is in view, with the cloth below it and sky above.
          const horizon = new THREE.Vector3(camera.position.x, camera.position.y, camera.position.z - 450).project(camera);
          expect(Math.abs(horizon.y)).toBeLessThan(0.9);
          const farEdge = new THREE.Vector3(0, 0, planeLayout.behind - planeLayout.depth).project(camera);
          expect(farEdge.y).toBeLessThan(horizon.y);
          expect(horizon.y - farEdge.y).toBeLessThan(0.02);
          expect(camera.position.y).toBeGreaterThanOrEqual(0.25);
          expect(camera.position.y).toBeLessThanOrEqual(0.65);
          // The bottom of the view meets the cloth.
          const ray = new THREE.Raycaster();
          ray.setFromCamera(new THREE.Vector2(0, -1), camera);
          expect(ray.intersectObject(mesh).length).toBeGreaterThan(0);
        }
        expect(() => built.dispose()).not.toThrow();
        expect(() => built.dispose()).not.toThrow();
      });
    }
  }

  it('scene extras: drape has the box and the ground', () => {
    const { scene, dispose } = buildScene('drape', material, {});
    const names = scene.children.map((c) => c.name);
    expect(names).toContain('box');
    expect(names).toContain('ground');
    const ground = scene.getObjectByName('ground') as THREE.Mesh;
    expect(ground.receiveShadow).toBe(true);
    dispose();
  });

  it('moves the camera in with distance', () => {
    for (const name of ['drape', 'sphere'] as SceneName[]) {
      const range = (d: Distance) => {
        const built = buildScene(name, material, { distance: d });
        const r = built.camera.position.distanceTo(new THREE.Vector3(0, name === 'drape' ? 0.3 : 0, 0));
        built.dispose();
        return r;
      };
      expect(range('near')).toBeLessThan(range('mid'));
      expect(range('mid')).toBeLessThan(range('far'));
    }
    const heights = distances.map((d) => {
      const built = buildScene('plane', material, { distance: d });
      const y = built.camera.position.y;
      built.dispose();
      return y;
    });
    expect(heights[0]).toBeLessThan(heights[1]);
    expect(heights[1]).toBeLessThan(heights[2]);
  });

  it('keeps uv proportional to metres on the sphere and the plane', () => {
    // One UV scale for every scene: presets mean the same physical density everywhere.
    expect(metresPerUv.sphere).toBe(metresPerUv.drape);
    expect(metresPerUv.plane).toBe(metresPerUv.drape);
    const sphere = buildScene('sphere', material, {});
    const uv = attr(sphere.mesh.geometry, 'uv');
    const uMax = (2 * Math.PI * sphereLayout.radius) / metresPerUv.sphere;
    for (let i = 0; i < uv.count; i++) {
      expect(uv.getX(i)).toBeGreaterThanOrEqual(0);
      expect(uv.getX(i)).toBeLessThanOrEqual(uMax + 1e-6);
      expect(uv.getY(i)).toBeGreaterThanOrEqual(0);
      expect(uv.getY(i)).toBeLessThanOrEqual(uMax / 2 + 1e-6);
    }
    // Near the equator the cells are square in metres.
    const ratios = stretchRatios(sphere.mesh.geometry);
    const p = attr(sphere.mesh.geometry, 'position');
    const index = sphere.mesh.geometry.getIndex()!;
    for (let f = 0; f < ratios.length; f++) {
      if (Math.abs(p.getY(index.getX(3 * f))) < 0.02) {
        expect(ratios[f] / metresPerUv.sphere).toBeGreaterThan(0.97);
        expect(ratios[f] / metresPerUv.sphere).toBeLessThan(1.03);
      }
    }
    sphere.dispose();

    const plane = buildScene('plane', material, {});
    const planeRatios = stretchRatios(plane.mesh.geometry);
    for (const r of planeRatios) expect(r / metresPerUv.plane).toBeCloseTo(1, 3);
    const box = new THREE.Box3().setFromBufferAttribute(attr(plane.mesh.geometry, 'position'));
    expect(box.min.y).toBe(0);
    expect(box.max.y).toBe(0);
    expect(box.max.z - box.min.z).toBeCloseTo(planeLayout.depth);
    plane.dispose();
  });

  it('does not dispose the fabric material', () => {
    let disposed = 0;
    const own = new THREE.MeshStandardMaterial();
    own.addEventListener('dispose', () => disposed++);
    const built = buildScene('drape', own, { distance: 'far' });
    let geometryDisposed = 0;
    built.mesh.geometry.addEventListener('dispose', () => geometryDisposed++);
    built.dispose();
    expect(disposed).toBe(0);
    expect(geometryDisposed).toBe(1);
  });

  it('rejects unknown names', () => {
    expect(() => buildScene('cube' as SceneName, material, {})).toThrow(RangeError);
    expect(() => buildScene('drape', material, { distance: 'close' as Distance })).toThrow(RangeError);
  });
});
