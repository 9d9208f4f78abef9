/**
 * The render page's numerics-at-the-edges API (`window.weftEdges`, types in edges-api.ts), for
 * test/three/edges.test.ts: many GPU probes in one call (random parameter sets, grazing and
 * back-facing directions, uvs far from the origin), and small renders of WovenFabricMaterial on
 * meshes given as plain arrays, whose float pixels are counted (not finite, covered, lit), so
 * that degenerate tangents and uv triangles are checked through the material's real program.
 * Each call runs its jobs back to back: one page.evaluate for a whole batch.
 */
import * as THREE from 'three';
import { assertParams, type AaMode } from '../../model/index.ts';
import { runProbe } from '../../three/testing.ts';
import { WovenFabricMaterial } from '../../three/WovenFabricMaterial.ts';
import type { EdgeFrameJob, EdgeFrameResult, EdgeMeshJson, WeftEdgesApi } from './edges-api.ts';

function meshGeometry(m: EdgeMeshJson): THREE.BufferGeometry {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(m.position), 3));
  g.setAttribute('normal', new THREE.BufferAttribute(new Float32Array(m.normal), 3));
  g.setAttribute('uv', new THREE.BufferAttribute(new Float32Array(m.uv), 2));
  if (m.tangent) g.setAttribute('tangent', new THREE.BufferAttribute(new Float32Array(m.tangent), 4));
  g.setIndex(m.index);
  return g;
}

/** The float pixels of one render, counted. */
function countPixels(pixels: Float32Array): EdgeFrameResult {
  const r: EdgeFrameResult = { nonFinite: 0, covered: 0, lit: 0, minChannel: Infinity };
  for (let i = 0; i < pixels.length; i += 4) {
    const rgba = pixels.subarray(i, i + 4);
    if (!rgba.every(Number.isFinite)) {
      r.nonFinite++;
      continue;
    }
    if (!(rgba[3]! > 0)) continue;
    r.covered++;
    if (rgba[0]! + rgba[1]! + rgba[2]! > 0) r.lit++;
    r.minChannel = Math.min(r.minChannel, rgba[0]!, rgba[1]!, rgba[2]!);
  }
  return r;
}

export function installEdgesApi(renderer: THREE.WebGLRenderer): void {
  // One material a mode and side for the page's life: a job changes its fabric (uniforms and
  // textures, no recompile), and its program outlives every batch (compiling is most of the cost).
  const materials = new Map<string, WovenFabricMaterial>();

  function renderFrames(jobs: EdgeFrameJob[]): EdgeFrameResult[] {
    const materialFor = (aaMode: AaMode, doubleSided: boolean) => {
      const key = `${aaMode}:${doubleSided}`;
      let m = materials.get(key);
      if (!m) {
        m = new WovenFabricMaterial({ aaMode, side: doubleSided ? THREE.DoubleSide : THREE.FrontSide });
        materials.set(key, m);
      }
      return m;
    };
    const scene = new THREE.Scene();
    const sun = new THREE.DirectionalLight(0xffffff, 3);
    scene.add(sun, sun.target, new THREE.HemisphereLight(0xffffff, 0x404040, 0.5));
    const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
    const prevTarget = renderer.getRenderTarget();
    const prevClear = renderer.getClearColor(new THREE.Color());
    const prevAlpha = renderer.getClearAlpha();
    const results: EdgeFrameResult[] = [];
    try {
      renderer.setClearColor(0x000000, 0);
      for (const job of jobs) {
        const material = materialFor(job.aaMode, job.doubleSided ?? true);
        // A material wearing the job's fabric already keeps it: each job's copy is its own object,
        // whose new pattern would rebuild and re-upload every texture.
        const fabric = JSON.stringify(job.fabric);
        if (material.userData.edgesFabric !== fabric) material.setFabric(assertParams(job.fabric));
        material.userData.edgesFabric = fabric;
        const geometry = meshGeometry(job.mesh);
        const mesh = new THREE.Mesh(geometry, material);
        mesh.frustumCulled = false;
        scene.add(mesh);
        sun.position.set(...job.light);
        camera.position.set(...job.eye);
        camera.lookAt(0, 0, 0);
        camera.updateProjectionMatrix();
        const target = new THREE.WebGLRenderTarget(job.size, job.size, { type: THREE.FloatType, format: THREE.RGBAFormat, depthBuffer: true });
        try {
          renderer.setRenderTarget(target);
          renderer.clear();
          renderer.render(scene, camera);
          const pixels = new Float32Array(job.size * job.size * 4).fill(Number.NaN);
          renderer.readRenderTargetPixels(target, 0, 0, job.size, job.size, pixels);
          results.push(countPixels(pixels));
        } finally {
          scene.remove(mesh);
          geometry.dispose();
          target.dispose();
        }
      }
    } finally {
      renderer.setRenderTarget(prevTarget);
      renderer.setClearColor(prevClear, prevAlpha);
    }
    return results;
  }

  const api: WeftEdgesApi = {
    probeBatch: (jobs) => jobs.map((j) => Array.from(runProbe(renderer, assertParams(j.fabric), j.cases, j.body))),
    renderFrames,
  };
  window.weftEdges = api;
}
