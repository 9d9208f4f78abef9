// The Weft studio, first version: the drape (or another scene) with WovenFabricMaterial, a
// preset picker, and one control per fabric parameter, generated from the parameter schema.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import {
  colorParamKeys,
  numberParamKeys,
  parameterSpecs,
  presetLabels,
  presetNames,
  presets,
  type FabricParams,
  type NumberSpec,
  type PresetName,
} from '../model/index.ts';
import { aaModes, debugViews, WovenFabricMaterial, type AaMode, type DebugView } from '../three/WovenFabricMaterial.ts';
import { buildScene, distances, sceneNames, type Distance, type FabricScene, type SceneName } from '../three/scenes/index.ts';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const canvas = $<HTMLCanvasElement>('view');
const status = $<HTMLParagraphElement>('status');

function fatal(message: string): never {
  document.body.innerHTML = `<div class="fatal">${message}</div>`;
  throw new Error(message);
}

if (!canvas.getContext('webgl2')) {
  fatal('Weft needs WebGL 2, which this browser or GPU does not offer. Try a current Chrome, Firefox or Safari, or enable hardware acceleration.');
}

const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
renderer.shadowMap.enabled = true;
renderer.shadowMap.type = THREE.PCFSoftShadowMap;
renderer.toneMapping = THREE.NeutralToneMapping; // as `weft render`: keeps base colours recognisable

const state = {
  preset: 'denim' as PresetName,
  scene: 'drape' as SceneName,
  distance: 'far' as Distance,
};
const material = new WovenFabricMaterial({ fabric: presets[state.preset], aaMode: 'analytic' });
let current: FabricScene | null = null;
let controls: OrbitControls | null = null;

function fill(select: HTMLSelectElement, values: readonly string[], labels: (v: string) => string, value: string) {
  select.innerHTML = values.map((v) => `<option value="${v}">${labels(v)}</option>`).join('');
  select.value = value;
}

function loadScene() {
  controls?.dispose();
  current?.dispose();
  current = buildScene(state.scene, material, { distance: state.distance, aspect: canvas.clientWidth / Math.max(canvas.clientHeight, 1), renderer });
  controls = new OrbitControls(current.camera, canvas);
  const target = new THREE.Vector3();
  current.camera.getWorldDirection(target);
  // Orbit around the point the scene's camera looks at (on the mesh's bounding sphere).
  current.mesh.geometry.computeBoundingSphere();
  const centre = current.mesh.geometry.boundingSphere!.center.clone().applyMatrix4(current.mesh.matrixWorld);
  const dist = current.camera.position.distanceTo(centre);
  controls.target.copy(current.camera.position).addScaledVector(target, dist);
  controls.update();
}

// One control per parameter, from the schema (CONVENTIONS.md rule 4).
const inputs = new Map<keyof FabricParams, HTMLInputElement>();
function buildControls() {
  const root = $<HTMLDivElement>('params');
  root.innerHTML = '';
  for (const key of numberParamKeys) {
    const spec: NumberSpec = parameterSpecs[key];
    const label = document.createElement('label');
    label.title = spec.meaning;
    const toSlider = (v: number) => (spec.logScale ? Math.log(v) : v);
    const fromSlider = (v: number) => (spec.logScale ? Math.exp(v) : v);
    label.innerHTML = `<span>${spec.label} <span class="unit">${spec.unit === '1' ? '' : spec.unit}</span></span>
      <span class="row"><input type="range"><input type="number"></span>`;
    const [range, num] = label.querySelectorAll('input');
    range.min = String(toSlider(spec.min));
    range.max = String(toSlider(spec.max));
    range.step = spec.logScale ? String((toSlider(spec.max) - toSlider(spec.min)) / 500) : String(spec.step);
    num.min = String(spec.min);
    num.max = String(spec.max);
    num.step = String(spec.step);
    const apply = (v: number) => {
      const value = spec.integer ? Math.round(v) : v;
      if (setParam({ [key]: value })) {
        num.value = String(+value.toPrecision(4));
        range.value = String(toSlider(value));
      }
    };
    range.addEventListener('input', () => apply(fromSlider(Number(range.value))));
    num.addEventListener('change', () => apply(Number(num.value)));
    inputs.set(key, num);
    (num as HTMLInputElement & { sync?: (v: number) => void }).sync = (v) => {
      num.value = String(+v.toPrecision(4));
      range.value = String(toSlider(v));
    };
    root.appendChild(label);
  }
  for (const key of colorParamKeys) {
    const spec = parameterSpecs[key];
    const label = document.createElement('label');
    label.title = spec.meaning;
    label.innerHTML = `<span>${spec.label}</span><input type="color">`;
    const input = label.querySelector('input')!;
    input.addEventListener('input', () => setParam({ [key]: input.value }));
    inputs.set(key, input);
    root.appendChild(label);
  }
  syncControls();
}

function syncControls() {
  const p = material.fabric;
  for (const [key, input] of inputs) {
    const v = p[key];
    if (typeof v === 'number') (input as HTMLInputElement & { sync: (v: number) => void }).sync(v);
    else if (typeof v === 'string') input.value = v;
  }
}

/** Apply a change; a bad value is reported and the previous fabric kept. */
function setParam(change: Partial<FabricParams>): boolean {
  try {
    material.setFabric(change);
    status.className = 'ok';
    status.textContent = '';
    return true;
  } catch (e) {
    status.className = '';
    status.textContent = (e as Error).message;
    syncControls();
    return false;
  }
}

fill($('preset'), presetNames, (v) => presetLabels[v as PresetName], state.preset);
fill($('scene'), sceneNames, (v) => v, state.scene);
fill($('distance'), distances, (v) => v, state.distance);
const aaLabels: Record<AaMode, string> = {
  none: 'none (Kang 2010, 1 sample)',
  lod: 'seed LOD (eq. 5)',
  prefilter: 'seed prefilter (Alg. 1)',
  'lod+prefilter': 'seed LOD + prefilter',
  analytic: 'Weft analytic (1 sample)',
};
fill($('aa'), aaModes, (v) => aaLabels[v as AaMode], material.aaMode);
fill($('debug'), debugViews, (v) => (v === 'lod' ? 'LOD level / footprint' : 'shaded'), material.debugView);
// A define change: one shader compile per mode, then cached.
$<HTMLSelectElement>('aa').addEventListener('change', (e) => (material.aaMode = (e.target as HTMLSelectElement).value as AaMode));
$<HTMLSelectElement>('debug').addEventListener('change', (e) => (material.debugView = (e.target as HTMLSelectElement).value as DebugView));
$<HTMLSelectElement>('preset').addEventListener('change', (e) => {
  state.preset = (e.target as HTMLSelectElement).value as PresetName;
  setParam(presets[state.preset]);
  syncControls();
});
$<HTMLSelectElement>('scene').addEventListener('change', (e) => {
  state.scene = (e.target as HTMLSelectElement).value as SceneName;
  loadScene();
});
$<HTMLSelectElement>('distance').addEventListener('change', (e) => {
  state.distance = (e.target as HTMLSelectElement).value as Distance;
  loadScene();
});

function resize() {
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    if (current) {
      current.camera.aspect = w / Math.max(h, 1);
      current.camera.updateProjectionMatrix();
    }
  }
}

buildControls();
loadScene();
renderer.setAnimationLoop(() => {
  resize();
  controls?.update();
  if (current) renderer.render(current.scene, current.camera);
});
(window as unknown as { weftStudio: unknown }).weftStudio = { renderer, material, state };
