/**
 * `window.weftSoak`: a long session in the render page, for test/three/soak.test.ts. One scene at
 * a tiny size (the subject is what is allocated and freed, not the picture), and three kinds of
 * churn, each followed by a render:
 *
 *  - material rebuilds: a new WovenFabricMaterial (cycling presets and modes, a wash on some, a
 *    bake on a few), drawn, then disposed;
 *  - preset switches: one material's setFabric through every preset;
 *  - garment loads: loadGarment on a small OBJ, buildGarmentScene around it, drawn, both freed.
 *
 * A material of each mode used stays alive throughout (made in `begin`), as in an app, so the
 * programs stay compiled: a program whose last material is disposed is deleted, and compiling
 * the fabric's program again on each rebuild would measure the compiler, not leaks.
 * `snapshot` gives renderer.info's counts; the test takes the heap through CDP after a GC.
 */
import * as THREE from 'three';
import { presets, type AaMode, type FabricParams } from '../../model/index.ts';
import { loadGarment } from '../../three/garment.ts';
import { buildGarmentScene } from '../../three/garmentScene.ts';
import { buildScene, type FabricScene } from '../../three/scenes/index.ts';
import { WovenFabricMaterial } from '../../three/WovenFabricMaterial.ts';
import { createWashTexture } from '../../three/washTexture.ts';

/** Modes the rebuilt materials cycle through; every BAKED_EVERY-th is baked instead (a bake costs as much as a hundred renders here). */
export const SOAK_MODES: readonly AaMode[] = ['none', 'analytic', 'lod+prefilter'];
const BAKED_EVERY = 50;
/** The mode whose rebuilt materials get a wash (each wash is a program variant of its mode). */
const WASHED_MODE: AaMode = 'none';

export interface SoakCounts {
  materials: number;
  presetSwitches: number;
  garmentLoads: number;
}

export interface SoakSnapshot {
  geometries: number;
  textures: number;
  programs: number;
}

declare global {
  interface Window {
    weftSoak?: {
      /** Build the scene and the keepers, draw once; returns the counts to come back to. */
      begin(size: number): Promise<SoakSnapshot>;
      run(counts: SoakCounts): Promise<{ ms: number; rendered: number }>;
      snapshot(): SoakSnapshot;
      /** Free the scene and the keepers. */
      end(): SoakSnapshot;
    };
  }
}

/** A small garment: an OBJ grid of n x n quads with uvs and normals, gently curved. */
function gridObj(n: number): string {
  const lines: string[] = ['# soak garment'];
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) {
      const u = i / n;
      const v = j / n;
      lines.push(`v ${(u - 0.5) * 0.6} ${(v - 0.5) * 0.6} ${0.1 * Math.sin(Math.PI * u)}`, `vt ${u} ${v}`, 'vn 0 0 1');
    }
  }
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const a = j * (n + 1) + i + 1;
      const b = a + 1;
      const c = a + n + 1;
      const d = c + 1;
      lines.push(`f ${a}/${a}/${a} ${b}/${b}/${b} ${d}/${d}/${d}`, `f ${a}/${a}/${a} ${d}/${d}/${d} ${c}/${c}/${c}`);
    }
  }
  return lines.join('\n');
}

function washTexture(seed: number): THREE.DataTexture {
  const width = 32;
  const height = 16;
  const data = new Float32Array(width * height);
  for (let k = 0; k < data.length; k++) data[k] = ((k * 7 + seed * 13) % 97) / 96;
  return createWashTexture({ width, height, data, bounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } });
}

export function installSoakApi(renderer: THREE.WebGLRenderer): void {
  const fabrics: FabricParams[] = Object.values(presets);
  let built: FabricScene | null = null;
  let keepers: WovenFabricMaterial[] = [];
  let switcher: WovenFabricMaterial | null = null;
  const garmentObj = gridObj(6);
  let savedShadowAutoUpdate = true;

  const snapshot = (): SoakSnapshot => ({
    geometries: renderer.info.memory.geometries,
    textures: renderer.info.memory.textures,
    programs: renderer.info.programs?.length ?? 0,
  });
  const draw = (scene: FabricScene) => renderer.render(scene.scene, scene.camera);
  const garmentRound = async (k: number) => {
    const garment = await loadGarment(garmentObj, `soak-${k}.obj`);
    const garmentScene = buildGarmentScene(garment.geometry, switcher!, { distance: k % 2 ? 'far' : 'mid', aspect: 1, renderer, environment: false });
    draw(garmentScene);
    garmentScene.dispose();
    garment.geometry.dispose();
  };

  window.weftSoak = {
    async begin(size) {
      renderer.setPixelRatio(1);
      renderer.setSize(size, size, false);
      // Shadows drawn once: the shadow map is the renderer's, and redrawing it each render would
      // measure the rasteriser. No environment map: its PMREM is made once per renderer anyway.
      savedShadowAutoUpdate = renderer.shadowMap.autoUpdate;
      renderer.shadowMap.autoUpdate = false;
      renderer.shadowMap.needsUpdate = true;
      switcher = new WovenFabricMaterial({ fabric: fabrics[0], aaMode: 'analytic' });
      built = buildScene('sphere', switcher, { distance: 'mid', aspect: 1, renderer, environment: false });
      keepers = [...SOAK_MODES, 'baked' as const].map((aaMode) => new WovenFabricMaterial({ fabric: fabrics[0], aaMode }));
      const washed = new WovenFabricMaterial({ fabric: fabrics[0], aaMode: WASHED_MODE });
      washed.setWash(washTexture(0));
      keepers.push(washed);
      for (const m of keepers) {
        built.mesh.material = m;
        draw(built);
      }
      built.mesh.material = switcher;
      draw(built);
      // A garment scene's sun has no shadow map (drawn once, above): three binds its one empty
      // texture in its place, made at the first such draw and kept.
      await garmentRound(0);
      return snapshot();
    },
    async run(counts) {
      const scene = built!;
      const t0 = performance.now();
      let rendered = 0;
      for (let k = 0; k < counts.materials; k++) {
        const aaMode = k % BAKED_EVERY === BAKED_EVERY - 1 ? 'baked' : SOAK_MODES[k % SOAK_MODES.length]!;
        const material = new WovenFabricMaterial({ fabric: fabrics[k % fabrics.length], aaMode });
        const wash = aaMode === WASHED_MODE && k % 2 === 0 ? washTexture(k) : null;
        if (wash) material.setWash(wash);
        scene.mesh.material = material;
        draw(scene);
        rendered++;
        scene.mesh.material = switcher!;
        material.dispose();
        wash?.dispose();
      }
      for (let k = 0; k < counts.presetSwitches; k++) {
        switcher!.setFabric(fabrics[(k + 1) % fabrics.length]!);
        draw(scene);
        rendered++;
      }
      switcher!.setFabric(fabrics[0]!);
      for (let k = 0; k < counts.garmentLoads; k++) {
        await garmentRound(k);
        rendered++;
      }
      draw(scene);
      return { ms: Math.round(performance.now() - t0), rendered };
    },
    snapshot,
    end() {
      built?.dispose();
      for (const m of keepers) {
        m.wash?.dispose();
        m.dispose();
      }
      switcher?.dispose();
      keepers = [];
      switcher = null;
      built = null;
      renderer.shadowMap.autoUpdate = savedShadowAutoUpdate;
      return snapshot();
    },
  };
}
