// The cloth test page: the drape scene (buildScene) with a plain MeshStandardMaterial, or the
// project's WovenFabricMaterial with ?material=woven, its ClothController (a worker) and a
// ClothInteraction on the canvas with a stand-in for the orbit, drawn each animation frame.
// Query: w, h (canvas size, default 320 x 200), distance (near | mid | far, default far),
// shadows=1, material=woven, worker=0 (the main-thread fallback), solver={json} (solver options).
import * as THREE from 'three';
import { buildScene, DRAPE_DEFAULT_SEGMENTS_U, type Distance } from '../../../src/three/scenes/index.ts';
import { WovenFabricMaterial } from '../../../src/three/WovenFabricMaterial.ts';
import { ClothController } from '../../../src/studio/cloth/ClothController.ts';
import { ClothInteraction } from '../../../src/studio/cloth/ClothInteraction.ts';

const q = new URLSearchParams(location.search);
const width = Number(q.get('w') ?? 320);
const height = Number(q.get('h') ?? 200);
const canvas = document.getElementById('view') as HTMLCanvasElement;
const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(width, height);
renderer.shadowMap.enabled = q.get('shadows') === '1';
const material =
  q.get('material') === 'woven' ? new WovenFabricMaterial({ aaMode: 'analytic' }) : new THREE.MeshStandardMaterial({ color: 0x3b5bb5, roughness: 0.8 });
const scene = buildScene('drape', material, { aspect: width / height, distance: (q.get('distance') ?? 'far') as Distance });
const orbit = { enabled: true };
const controller = new ClothController(scene.mesh, { worker: q.get('worker') !== '0', solver: q.get('solver') ? JSON.parse(q.get('solver')!) : undefined });
const interaction = new ClothInteraction({ canvas, camera: () => scene.camera, mesh: scene.mesh, controller, controls: () => orbit });

let frames = 0;
let updateMs = 0;
let updates = 0;
const draw = () => {
  const t0 = performance.now();
  const before = controller.frames;
  controller.update();
  if (controller.frames > before) {
    // The main thread's share of the cloth: copying a frame into the geometry (or, without a
    // worker, stepping the solver too).
    updateMs += performance.now() - t0;
    updates++;
  }
  renderer.render(scene.scene, scene.camera);
  frames++;
  requestAnimationFrame(draw);
};
requestAnimationFrame(draw);

/** Where world point p falls on the page, CSS px. */
function toScreen(p: [number, number, number]): [number, number] {
  const v = new THREE.Vector3(...p).project(scene.camera);
  const r = canvas.getBoundingClientRect();
  return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
}

export interface ClothPage {
  controller: ClothController;
  interaction: ClothInteraction;
  orbit: { enabled: boolean };
  /** Frames drawn so far. */
  frames(): number;
  /** Mean time of controller.update() on the frames that applied a new shape, ms. */
  updateMs(): number;
  /** A copy of the mesh's positions now. */
  positions(): number[];
  /** Where mesh vertex k is drawn, CSS px. */
  vertexOnScreen(k: number): [number, number];
  toScreen(p: [number, number, number]): [number, number];
  /** Move the camera (to look closely at a part of the cloth). */
  setCamera(position: [number, number, number], target: [number, number, number]): void;
  /** The drape's grid: vertices along u and v. */
  grid: { nu: number; nv: number };
}

const position = scene.mesh.geometry.getAttribute('position');
const nu = DRAPE_DEFAULT_SEGMENTS_U + 1;
(window as unknown as { clothPage: ClothPage }).clothPage = {
  controller,
  interaction,
  orbit,
  frames: () => frames,
  updateMs: () => (updates ? updateMs / updates : 0),
  positions: () => Array.from(position.array as Float32Array),
  vertexOnScreen: (k) => toScreen([position.getX(k), position.getY(k), position.getZ(k)]),
  toScreen,
  setCamera: (p, t) => {
    scene.camera.position.set(...p);
    scene.camera.lookAt(...t);
    scene.camera.updateMatrixWorld(true);
  },
  grid: { nu, nv: position.count / nu },
};
