// The Weft studio page: where a designer drafts a weave, colours it thread by thread, sees it on a
// garment in real time, and keeps, shares and exports the work. This file starts it: it checks for
// WebGL 2, opens the document the page was given (a link's fabric, else the one local storage kept,
// else denim on the drape), restores a garment file kept from the last visit, and wires the
// viewport's tools (compare, animate, the cloth), the frame-time readout, the lost-context notice
// and the file actions. The pieces: viewport.ts (rendering), studio.ts (the document and its
// changes), panel.ts (the controls), actions.ts (files), cloth/ (the simulated drape).
import * as THREE from 'three';
import { WovenFabricMaterial } from '../three/WovenFabricMaterial.ts';
import { savePicture, saveJson, saveWif, shareLink, openFile } from './actions.ts';
import { ClothController } from './cloth/ClothController.ts';
import { ClothInteraction } from './cloth/ClothInteraction.ts';
import { defaultDocument, type StudioDocument } from './document.ts';
import { readGarment, type LoadedGarment } from './files.ts';
import { formatFrameTime } from './frameStats.ts';
import { StudioPanel } from './panel.ts';
import { documentFromHash, loadFromStorage, loadGarmentFiles } from './persist.ts';
import { Studio } from './studio.ts';
import { Viewport } from './viewport.ts';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

/** Replaces the page with one message (no HTML from anywhere: text only). */
function fatal(text: string): never {
  const box = document.createElement('div');
  box.className = 'fatal';
  box.textContent = text;
  document.body.replaceChildren(box);
  throw new Error(text);
}

const canvas = $<HTMLCanvasElement>('view');
if (!document.createElement('canvas').getContext('webgl2')) {
  fatal('The Weft studio needs WebGL 2, which this browser or GPU does not offer. Try a current Chrome, Firefox or Safari, or turn on hardware acceleration in the browser\'s settings.');
}

/** The document the page opens with, and what went wrong finding it (said once it shows). */
async function firstDocument(): Promise<{ doc: StudioDocument; problem: string }> {
  if (/[#&]f=/.test(location.hash)) {
    try {
      return { doc: await documentFromHash(location.hash), problem: '' };
    } catch (e) {
      return { doc: defaultDocument(), problem: e instanceof Error ? e.message : String(e) };
    }
  }
  const kept = loadFromStorage(window.localStorage);
  if (kept && 'error' in kept) return { doc: defaultDocument(), problem: kept.error };
  return { doc: kept ?? defaultDocument(), problem: '' };
}

const material = new WovenFabricMaterial({ aaMode: 'analytic', asyncBake: true });
let cloth: ClothController | null = null;
let interaction: ClothInteraction | null = null;
const notice = $<HTMLDivElement>('notice');

const panel = new StudioPanel();
const viewport = new Viewport(canvas, material, {
  viewChanged: (view) => studio.setView(view),
  contextLost: (lost) => {
    notice.hidden = !lost;
    notice.textContent = lost ? 'The GPU has reset and the view is lost for the moment. Weft will bring it back, with your fabric, as soon as the browser returns the GPU.' : '';
  },
  sceneBuilt: (scene, name) => {
    interaction?.dispose();
    cloth?.dispose();
    interaction = null;
    cloth = null;
    if (name !== 'drape') return;
    cloth = new ClothController(scene.mesh);
    interaction = new ClothInteraction({
      canvas,
      camera: () => viewport.current!.camera,
      mesh: scene.mesh,
      controller: cloth,
      controls: () => viewport.controls,
      onGrab: () => viewport.beginInteraction(),
      onRelease: () => viewport.endInteraction(),
    });
  },
  beforeRender: () => {
    if (!cloth) return false;
    const applied = cloth.frames;
    cloth.update();
    // Draw while it moves, and the last frame it sends as it comes to rest.
    return cloth.moving || cloth.frames !== applied;
  },
});

const { doc: first, problem } = await firstDocument();
let start = first;
let garmentProblem = '';
let restoredGarment: LoadedGarment | null = null;
if (first.scene.name === 'garment') {
  try {
    const files = await loadGarmentFiles();
    if (!files) throw new Error('the browser kept no garment file from the last visit');
    restoredGarment = await readGarment(files);
  } catch (e) {
    garmentProblem = `your garment could not be restored (${e instanceof Error ? e.message : String(e)}); showing the drape`;
    start = { ...first, scene: { ...first.scene, name: 'drape' }, view: null };
  }
}

const studio = new Studio(viewport, material, panel, start);
studio.garment = restoredGarment;
studio.onAnimate = (on) => cloth?.animate(on);
panel.attach(studio);
studio.start(defaultDocument());
if (problem || garmentProblem) panel.status([problem, garmentProblem].filter(Boolean).join('; '), 'error');
viewport.start();

// ---- the viewport's tools
const compareLabels = $<HTMLDivElement>('compare-labels');
$('compare').addEventListener('click', (e) => {
  viewport.compare = !viewport.compare;
  (e.target as HTMLButtonElement).setAttribute('aria-pressed', String(viewport.compare));
  compareLabels.hidden = !viewport.compare;
});
$('reset-cloth').addEventListener('click', () => cloth?.reset());
const frameTime = $<HTMLSpanElement>('frame-time');
setInterval(() => {
  const idle = performance.now() - viewport.lastRenderAt > 1000;
  const share = viewport.resolutionShare;
  frameTime.textContent = `${formatFrameTime(viewport.frameStats.lastMedianMs)}${idle ? ' · idle' : share < 1 ? ' · moving: half resolution' : ''}`;
}, 250);
// A bake that arrives from the worker changes the picture.
material.addEventListener('baked' as never, () => viewport.invalidate());

// ---- files
const report = (text: string, kind: 'error' | 'note' = 'error') => panel.status(text, kind);
$('open').addEventListener('click', () => $<HTMLInputElement>('open-file').click());
$<HTMLInputElement>('open-file').addEventListener('change', (e) => {
  const input = e.target as HTMLInputElement;
  const file = input.files?.[0];
  input.value = '';
  if (file) void openFile(studio, file, report);
});
const guard = (action: () => void) => () => {
  try {
    action();
  } catch (e) {
    report(e instanceof Error ? e.message : String(e));
  }
};
$('save').addEventListener('click', guard(() => saveJson(studio)));
$('export-json').addEventListener('click', guard(() => saveJson(studio)));
$('export-wif').addEventListener('click', guard(() => saveWif(studio)));
$('share').addEventListener('click', () => void shareLink(studio, report));
$('export-png').addEventListener('click', () => void savePicture(studio, Number($<HTMLInputElement>('export-width').value), Number($<HTMLInputElement>('export-height').value), report));

// For the tests and for a curious designer's console.
(window as unknown as { weftStudio: unknown }).weftStudio = {
  studio,
  viewport,
  material,
  renderer: viewport.renderer,
  panel,
  get cloth() {
    return cloth;
  },
  savePicture: (w: number, h: number) => savePicture(studio, w, h, report),
  testing: {
    /** Where, in client pixels, the drape's front side is seen halfway down (a point to grab). */
    hemPoint() {
      const shown = viewport.current!;
      const p = new THREE.Vector3(0, 0.22, 0.42).project(shown.camera);
      const r = canvas.getBoundingClientRect();
      return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
    },
    /** The sum of the fabric mesh's vertex coordinates: it changes when the cloth moves. */
    positionSum() {
      const a = viewport.current!.mesh.geometry.getAttribute('position').array as Float32Array;
      let sum = 0;
      for (let i = 0; i < a.length; i++) sum += a[i]!;
      return sum;
    },
  },
};
