/**
 * `window.weftFaults`: GPU faults staged in the render page for test/three/faults.test.ts.
 *
 *  - restoreRoundTrip: a fabric scene per mode drawn, the context lost and restored
 *    (WEBGL_lose_context), the same scene objects drawn again: three re-creates programs and textures from what the
 *    material keeps (weave, thread colours, baked statistics, wash), so the two images match.
 *  - limitedGpu: a second renderer on a context that hides extensions and reports a smaller
 *    MAX_TEXTURE_SIZE (getExtension, getSupportedExtensions and getParameter patched before three
 *    sees the context), drawing the material in the modes that need what is missing, with what
 *    the material said and chose.
 *
 * A context lost in a render of `window.weft.render` and a shader that fails to compile are staged
 * by the test itself on the page's context (see main.ts and src/three/shaderFallback.ts).
 */
import * as THREE from 'three';
import { assertParams, type AaMode } from '../../model/index.ts';
import { buildScene } from '../../three/scenes/index.ts';
import { WovenFabricMaterial } from '../../three/WovenFabricMaterial.ts';
import { createWashTexture } from '../../three/washTexture.ts';
import { MissingFloatRenderTargetError, renderToPng } from './render.ts';

/** What limitedGpu hides and reports. */
export interface LimitedGpuOptions {
  /** Extensions getExtension and getSupportedExtensions deny. */
  hideExtensions: string[];
  /** MAX_TEXTURE_SIZE to report (default the real one). */
  maxTextureSize?: number;
  fabric: unknown;
  /** Modes to draw the fabric in, one image each. */
  modes: AaMode[];
  /** A wash map of this size (a ramp) on the cloth. */
  washSize?: { width: number; height: number };
  size: number;
  /** Light the scene with the image-based environment too (default false). */
  environment?: boolean;
}

export interface LimitedGpuResult {
  /** What three saw: EXT_color_buffer_float and MAX_TEXTURE_SIZE. */
  floatRenderTargets: boolean;
  maxTextureSize: number;
  /** Per drawn mode: the mode the material ended in, its baked textures' type, the wash texture's size as bound, the image's spread of grey levels. */
  draws: { asked: AaMode; drawn: AaMode; bakedType: number | null; washBound: [number, number] | null; greySpread: number }[];
  /** console.warn and console.error lines while it drew. */
  messages: string[];
  /** renderToPng's message on this GPU ('' when it rendered). */
  renderToPngError: string;
  glErrors: number[];
}

export interface RestoreRoundTripResult {
  /** The canvas pixels (RGBA, bottom row first) before the loss and after the restore. */
  before: number[];
  after: number[];
  /** Whether the material drew the restored context from the same texture objects (three uploaded them again; the material rebuilt nothing). */
  sameTextures: boolean;
}

declare global {
  interface Window {
    weftFaults?: {
      restoreRoundTrip(fabric: unknown, modes: AaMode[], size: number): Promise<RestoreRoundTripResult[]>;
      limitedGpu(opts: LimitedGpuOptions): Promise<LimitedGpuResult>;
    };
  }
}

/** A wash map: a left-to-right ramp, so a scaled copy keeps its look. */
function rampWash(width: number, height: number): THREE.DataTexture {
  const data = new Float32Array(width * height);
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) data[y * width + x] = x / Math.max(width - 1, 1);
  return createWashTexture({ width, height, data, bounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } });
}

function readCanvas(renderer: THREE.WebGLRenderer, size: number): Uint8Array {
  const gl = renderer.getContext();
  const out = new Uint8Array(size * size * 4);
  gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, out);
  return out;
}

function greySpread(pixels: Uint8Array): number {
  let lo = 255;
  let hi = 0;
  for (let i = 0; i < pixels.length; i += 4) {
    const g = (pixels[i]! + pixels[i + 1]! + pixels[i + 2]!) / 3;
    lo = Math.min(lo, g);
    hi = Math.max(hi, g);
  }
  return hi - lo;
}

function nextEvent(target: EventTarget, type: string): Promise<void> {
  return new Promise((resolve) => target.addEventListener(type, () => setTimeout(resolve, 0), { once: true }));
}

async function restoreRoundTrip(renderer: THREE.WebGLRenderer, fabric: unknown, modes: AaMode[], size: number): Promise<RestoreRoundTripResult[]> {
  const wash = rampWash(64, 32);
  const drawn = modes.map((aaMode) => {
    const material = new WovenFabricMaterial({ fabric: assertParams(fabric), aaMode });
    material.setWash(wash);
    // No environment map: a render target's pixels do not survive a loss (the scenes make a new
    // one for the restored context); the subject here is what the material uploads.
    return { material, built: buildScene('plane', material, { distance: 'near', aspect: 1, renderer, environment: false }) };
  });
  const textures = (m: WovenFabricMaterial) => [m.weaveTexture, ...m.bakedTextures, m.wash];
  const draw = () =>
    drawn.map(({ built }) => {
      renderer.setPixelRatio(1);
      renderer.setSize(size, size, false);
      renderer.render(built.scene, built.camera);
      return readCanvas(renderer, size);
    });
  try {
    const before = draw();
    const bound = drawn.map(({ material }) => textures(material));
    const canvas = renderer.domElement;
    const lose = renderer.getContext().getExtension('WEBGL_lose_context')!;
    const lost = nextEvent(canvas, 'webglcontextlost');
    lose.loseContext();
    await lost;
    const restored = nextEvent(canvas, 'webglcontextrestored');
    lose.restoreContext();
    await restored;
    const after = draw();
    return drawn.map(({ material }, k) => ({
      before: Array.from(before[k]!),
      after: Array.from(after[k]!),
      sameTextures: textures(material).every((t, i) => t === bound[k]![i]),
    }));
  } finally {
    for (const { material, built } of drawn) {
      built.dispose();
      material.dispose();
    }
    wash.dispose();
    // three's listeners of the lost context delete their objects in the new one on dispose
    // (INVALID_OPERATION, which WebGL keeps until read): read them here, not in the next render.
    const gl = renderer.getContext();
    while (gl.getError() !== gl.NO_ERROR);
  }
}

/** A WebGL 2 context whose getExtension, getSupportedExtensions and getParameter lie as asked. */
function limitedContext(canvas: HTMLCanvasElement, hide: ReadonlySet<string>, maxTextureSize?: number): WebGL2RenderingContext {
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true })!;
  const getExtension = gl.getExtension.bind(gl);
  const getSupportedExtensions = gl.getSupportedExtensions.bind(gl);
  const getParameter = gl.getParameter.bind(gl);
  Object.assign(gl, {
    getExtension: (name: string) => (hide.has(name) ? null : getExtension(name)),
    getSupportedExtensions: () => (getSupportedExtensions() ?? []).filter((n) => !hide.has(n)),
    getParameter: (p: number) => (p === gl.MAX_TEXTURE_SIZE && maxTextureSize !== undefined ? maxTextureSize : getParameter(p)),
  });
  return gl;
}

async function limitedGpu(opts: LimitedGpuOptions): Promise<LimitedGpuResult> {
  const canvas = document.createElement('canvas');
  const gl = limitedContext(canvas, new Set(opts.hideExtensions), opts.maxTextureSize);
  const renderer = new THREE.WebGLRenderer({ canvas, context: gl, antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(opts.size, opts.size, false);
  const messages: string[] = [];
  const { warn, error } = console;
  console.warn = (...a: unknown[]) => void messages.push(a.map(String).join(' '));
  console.error = (...a: unknown[]) => void messages.push(a.map(String).join(' '));
  const glErrors: number[] = [];
  const draws: LimitedGpuResult['draws'] = [];
  let renderToPngError = '';
  const wash = opts.washSize ? rampWash(opts.washSize.width, opts.washSize.height) : null;
  try {
    for (const mode of opts.modes) {
      const material = new WovenFabricMaterial({ fabric: assertParams(opts.fabric), aaMode: mode });
      if (wash) material.setWash(wash);
      const built = buildScene('plane', material, { distance: 'near', aspect: 1, renderer, environment: opts.environment ?? false });
      renderer.render(built.scene, built.camera);
      renderer.render(built.scene, built.camera); // a mode stepped down in the first draw shows in the second
      for (let e = gl.getError(); e !== gl.NO_ERROR; e = gl.getError()) glErrors.push(e);
      const baked = material.bakedTextures[0];
      const washUniform = (material as unknown as { fabricUniforms: { fabricWash: { value: THREE.DataTexture | null } } }).fabricUniforms.fabricWash.value;
      draws.push({
        asked: mode,
        drawn: material.aaMode,
        bakedType: material.aaMode === 'baked' && baked ? baked.type : null,
        washBound: washUniform ? [washUniform.image.width, washUniform.image.height] : null,
        greySpread: greySpread(readCanvas(renderer, opts.size)),
      });
      if (mode === opts.modes[0]) {
        try {
          await renderToPng(renderer, built.scene, built.camera, opts.size, opts.size);
        } catch (e) {
          if (!(e instanceof MissingFloatRenderTargetError)) throw e;
          renderToPngError = e.message;
        }
      }
      built.dispose();
      material.dispose();
    }
    return { floatRenderTargets: renderer.extensions.has('EXT_color_buffer_float'), maxTextureSize: renderer.capabilities.maxTextureSize, draws, messages, renderToPngError, glErrors };
  } finally {
    console.warn = warn;
    console.error = error;
    wash?.dispose();
    renderer.dispose();
    renderer.forceContextLoss();
  }
}

export function installFaultsApi(renderer: THREE.WebGLRenderer): void {
  window.weftFaults = {
    restoreRoundTrip: (fabric, modes, size) => restoreRoundTrip(renderer, fabric, modes, size),
    limitedGpu,
  };
}
