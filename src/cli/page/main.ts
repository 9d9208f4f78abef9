/**
 * The render page: one canvas, one WebGLRenderer, and `window.weft`.
 * To draw something new, add a scene factory to `sceneRegistry`
 * (scenes.ts) and, if you like, a shortcut next to `renderDemo` below.
 */
import * as THREE from 'three';
import type { PageInfo, RenderOptions, RenderResult, RenderSize, SceneSetup, ToneMappingName, WeftPageApi } from './api.ts';
import { countPrograms, disposeScene, renderToPng } from './render.ts';
import { sceneRegistry } from './scenes.ts';
import { materialStress } from './stress.ts';
import { jeansPreview } from './jeansPreview.ts';
import { asSpheres } from './figures.ts';
import { installSpeedApi } from './speed.ts';
import { installEdgesApi } from './edges.ts';
import { runProbe } from '../../three/testing.ts';
import { assertParams } from '../../model/index.ts';
import { installShaderFallback, shaderFailureCount } from '../../three/shaderFallback.ts';
import { ContextLossWatch, ContextLostError } from './contextLoss.ts';
import { installFaultsApi } from './faults.ts';
import { installSoakApi } from './soak.ts';

sceneRegistry['jeans-preview'] = jeansPreview;
sceneRegistry['as-spheres'] = asSpheres;

const TONE_MAPPING: Record<ToneMappingName, THREE.ToneMapping> = {
  none: THREE.NoToneMapping,
  linear: THREE.LinearToneMapping,
  reinhard: THREE.ReinhardToneMapping,
  cineon: THREE.CineonToneMapping,
  aces: THREE.ACESFilmicToneMapping,
  agx: THREE.AgXToneMapping,
  neutral: THREE.NeutralToneMapping,
};

/** Tone mapping and exposure when a render does not name them (kept per render, so renders do not depend on order). */
export const DEFAULT_TONE_MAPPING: ToneMappingName = 'none';
export const DEFAULT_EXPOSURE = 1;

/** Renders again after a shader failure, at most (each failure steps a material down one mode: analytic, lod, none). */
const SHADER_RETRIES = 3;

function pageInfo(renderer: THREE.WebGLRenderer): PageInfo {
  const gl = renderer.getContext();
  const dbg = gl.getExtension('WEBGL_debug_renderer_info');
  return {
    renderer: String(gl.getParameter(dbg ? dbg.UNMASKED_RENDERER_WEBGL : gl.RENDERER)),
    vendor: String(gl.getParameter(dbg ? dbg.UNMASKED_VENDOR_WEBGL : gl.VENDOR)),
    threeRevision: THREE.REVISION,
    extColorBufferFloat: renderer.extensions.has('EXT_color_buffer_float'),
    maxTextureSize: Number(gl.getParameter(gl.MAX_TEXTURE_SIZE)),
    extensions: gl.getSupportedExtensions() ?? [],
  };
}

function start(): void {
  const canvas = document.querySelector('canvas');
  if (!canvas) throw new Error('render page has no <canvas>');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap; // three 0.187 soft-filters PCF; PCFSoftShadowMap is gone (and warns)
  installShaderFallback(renderer);
  const contextWatch = new ContextLossWatch(canvas, renderer.getContext() as WebGL2RenderingContext);

  // Renders run one at a time: they share the renderer and the canvas.
  let queue: Promise<unknown> = Promise.resolve();

  async function renderNow(opts: RenderOptions): Promise<RenderResult> {
    const t0 = performance.now();
    const factory = sceneRegistry[opts.scene];
    if (!factory) throw new Error(`unknown page scene "${opts.scene}"; the page has ${Object.keys(sceneRegistry).join(', ')}`);
    const { width, height } = opts;
    if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1) {
      throw new Error(`render size must be positive integers, got ${width}x${height}`);
    }
    const toneMapping = opts.toneMapping ?? DEFAULT_TONE_MAPPING;
    if (!(toneMapping in TONE_MAPPING)) throw new Error(`unknown tone mapping "${toneMapping}"`);
    renderer.toneMapping = TONE_MAPPING[toneMapping];
    renderer.toneMappingExposure = opts.exposure ?? DEFAULT_EXPOSURE;

    // A render that lost the context waits for it and draws again on the restored one (once); a
    // render in which a shader program failed draws again with its materials stepped down to a
    // simpler mode (src/three/shaderFallback.ts), up to SHADER_RETRIES times.
    let restores = 0;
    for (let attempt = 0; ; attempt++) {
      const losses = contextWatch.losses;
      const failures = shaderFailureCount(renderer);
      const lostDuring = () => contextWatch.losses !== losses || contextWatch.lost;
      let setup: SceneSetup | undefined;
      let result: Omit<RenderResult, 'ms'> | undefined;
      let failure: unknown;
      try {
        setup = await factory({ width, height, params: opts.params, renderer });
        result = setup.render ? await setup.render() : await renderToPng(renderer, setup.scene, setup.camera, width, height);
      } catch (e) {
        failure = e;
      }
      const lost = lostDuring();
      // A scene whose context came back while it rendered is dropped, not disposed: its GL objects
      // went with the lost context (a dispose would delete them in the restored one).
      if (setup && (!lost || contextWatch.lost)) {
        if (setup.dispose) setup.dispose();
        else disposeScene(setup.scene);
      }
      if (lost) {
        if (restores++ > 0) throw new ContextLostError('it was lost again in the render after the restore');
        await contextWatch.restored();
        continue;
      }
      // (A draw with a failed program raises a GL error, which may have failed the render too.)
      if (shaderFailureCount(renderer) > failures && attempt < SHADER_RETRIES) continue;
      if (failure !== undefined) throw failure;
      return { ...result!, ms: Math.round(performance.now() - t0) };
    }
  }

  const api: WeftPageApi = {
    info: () => pageInfo(renderer),
    scenes: () => Object.keys(sceneRegistry),
    render(opts) {
      const run = queue.then(() => renderNow(opts));
      queue = run.catch(() => undefined);
      return run;
    },
    renderDemo: (size: RenderSize) => api.render({ width: size.width, height: size.height, scene: 'demo' }),
    countPrograms: () => countPrograms(renderer),
    probe: (fabric, cases, body) => Array.from(runProbe(renderer, assertParams(fabric), cases, body)),
    materialStress: (fabric, changes) => materialStress(renderer, assertParams(fabric), changes),
  };

  window.weft = api;
  installSpeedApi(renderer);
  installEdgesApi(renderer);
  installFaultsApi(renderer);
  installSoakApi(renderer);
  window.weftReady = true;
}

try {
  start();
} catch (e) {
  window.weftError = e instanceof Error ? `${e.name}: ${e.message}` : String(e);
  console.error('weft page failed to start:', window.weftError);
}
