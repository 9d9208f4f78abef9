/**
 * Page-side anti-aliasing paths: N x N stratified jittered supersampling accumulated in linear
 * light, three's post-process anti-aliasing (a 4-sample multisampled target, FXAA, SMAA), a
 * coverage mask of the fabric mesh, camera overrides and batch renders (several material modes
 * and camera poses on one scene build). The quality bench (src/cli/bench/) drives all of it
 * through `window.weft.render({ scene: 'fabric', params })` (FabricRenderParams in api.ts).
 *
 * The pipeline is one three EffectComposer:
 *
 *   AccumulatePass             N² sub-pixel-jittered renders of the scene, averaged in linear
 *                              light, premultiplied by coverage (background transparent);
 *                              with `ssaaJitter: 'pixel'` the fabric also moves each pixel's
 *                              shading point inside the pass's stratum on its own
 *                              (WovenFabricMaterial.setShadingJitter): camera offsets alone
 *                              land on the rasteriser's sub-pixel grid (WebGL SUBPIXEL_BITS,
 *                              4 on SwiftShader: 1/16 pixel), the same positions in every pixel
 *   GTAOPass                   optional (`ssao`): ambient occlusion of the unjittered view,
 *                              multiplied into the premultiplied linear average
 *   ShaderPass(Unpremultiply)  colour / coverage: the mean colour of the covered samples
 *   OutputPass                 three's tone mapping and sRGB transfer (the renderer's settings),
 *                              applied once, after the average (shared/MEASURE.md, "Reference")
 *   ShaderPass(OverBackground) the solid background under it, in linear light, sRGB out
 *   FXAAPass | SMAAPass        optional, on the display-referred image, where three wants them
 *
 * Why the background is kept out of the average: a direct render clears the canvas to the
 * background colour converted to sRGB but not tone mapped, while OutputPass tone maps whatever it
 * is given, so a background rendered into the average would come out darker (Khronos Neutral has
 * a toe). Accumulating coverage in alpha and laying the background under the tone-mapped colour
 * keeps `ssaa: 1, post: 'none'` equal to the direct render up to 8-bit rounding
 * (test/cli/aa.test.ts), and partially covered edge pixels blend in linear light. A textured
 * background (none of the fabric scenes has one) is rendered into the samples and tone mapped.
 *
 * Three's SSAARenderPass is not used: it caps at 32 samples from fixed patterns, accumulates in
 * half float and is not stratified, and the reference needs 256 stratified, jittered samples.
 */
import * as THREE from 'three';
import { EffectComposer } from 'three/examples/jsm/postprocessing/EffectComposer.js';
import { FXAAPass } from 'three/examples/jsm/postprocessing/FXAAPass.js';
import { GTAOPass } from 'three/examples/jsm/postprocessing/GTAOPass.js';
import { OutputPass } from 'three/examples/jsm/postprocessing/OutputPass.js';
import { FullScreenQuad, Pass } from 'three/examples/jsm/postprocessing/Pass.js';
import { ShaderPass } from 'three/examples/jsm/postprocessing/ShaderPass.js';
import { SMAAPass } from 'three/examples/jsm/postprocessing/SMAAPass.js';
import type { FootprintSlices, WovenFabricMaterial } from '../../three/WovenFabricMaterial.ts';
import { FOOTPRINT_SLICE_CHOICES, isFootprintSlices, SHEAR_SLICES, validateParams, type FabricParams } from '../../model/index.ts';
import {
  MAX_PAGE_SSAA,
  postAaModes,
  type CameraPoseJson,
  type FabricBatchResult,
  type FabricRenderParams,
  type FabricVariant,
  type PostAaMode,
  type RenderResult,
  ssaaJitters,
  type SsaaJitter,
} from './api.ts';
import { countPrograms, hasFloatRenderTargets, MissingFloatRenderTargetError } from './render.ts';
import { bytesToBase64 } from '../../three/base64.ts';

/** Seed of the sub-pixel jitter (mulberry32): fixed, so every supersampled image is reproducible. */
export const JITTER_SEED = 0x5eedf00d;

/** Coverage samples of the `msaa` post mode (what three's examples and most GPUs default to). */
export const MSAA_SAMPLES = 4;

/** The anti-aliasing settings of one image. */
export interface AaSettings {
  /** Samples per axis, 1 to MAX_PAGE_SSAA. */
  ssaa: number;
  post: PostAaMode;
  /** Screen-space ambient occlusion after the average (createAoPass; default false). */
  ssao?: boolean;
  /** One jitter per render ('frame', default) or every pixel its own ('pixel'; FabricRenderParams.ssaaJitter). */
  jitter?: SsaaJitter;
}

/** mulberry32: a small, well-mixed 32-bit PRNG; returns floats in [0, 1). */
export function mulberry32(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/**
 * Sub-pixel sample offsets from the pixel centre, in pixels, for N x N stratified jittered
 * supersampling: one uniformly jittered sample in each of the N x N strata of the pixel, from
 * a PRNG seeded with `seed`. N = 1 gives the pixel centre itself (no jitter), as a direct render.
 */
export function stratifiedOffsets(n: number, seed: number = JITTER_SEED): Array<[number, number]> {
  if (!Number.isInteger(n) || n < 1) throw new RangeError(`stratifiedOffsets: n must be a positive integer, got ${n}`);
  if (n === 1) return [[0, 0]];
  const rand = mulberry32(seed);
  const offsets: Array<[number, number]> = [];
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) offsets.push([(i + rand()) / n - 0.5, (j + rand()) / n - 0.5]);
  }
  return offsets;
}

/**
 * Where a supersampling offset (pixels from the pixel centre, y down as setViewOffset has it)
 * lies in its stratum of an n x n grid: 0..1 each way, window axes (x right, y up), as
 * WovenFabricMaterial.setShadingJitter wants it.
 */
export function inStratum(ox: number, oy: number, n: number): [number, number] {
  const f = (t: number) => {
    const s = (t + 0.5) * n;
    return Math.min(Math.max(s - Math.min(Math.floor(s), n - 1), 0), 1);
  };
  return [f(ox), f(-oy)];
}

/** Validate the anti-aliasing fields of FabricRenderParams / FabricVariant (throws an Error naming the field). */
export function checkAaSettings(ssaa: unknown, post: unknown, where = 'params', ssao: unknown = false, jitter: unknown = 'frame'): AaSettings {
  const n = ssaa ?? 1;
  if (typeof n !== 'number' || !Number.isInteger(n) || n < 1 || n > MAX_PAGE_SSAA) {
    throw new Error(`${where}.ssaa must be an integer from 1 to ${MAX_PAGE_SSAA}, got ${JSON.stringify(ssaa)}`);
  }
  const p = post ?? 'none';
  if (!(postAaModes as readonly unknown[]).includes(p)) {
    throw new Error(`${where}.post must be one of ${postAaModes.join(', ')}, got ${JSON.stringify(post)}`);
  }
  if (typeof ssao !== 'boolean') throw new Error(`${where}.ssao must be true or false, got ${JSON.stringify(ssao)}`);
  if (!(ssaaJitters as readonly unknown[]).includes(jitter)) {
    throw new Error(`${where}.ssaaJitter must be one of ${ssaaJitters.join(', ')}, got ${JSON.stringify(jitter)}`);
  }
  return { ssaa: n, post: p as PostAaMode, ssao, jitter: jitter as SsaaJitter };
}

function isVec3(v: unknown): v is [number, number, number] {
  return Array.isArray(v) && v.length === 3 && v.every((x) => typeof x === 'number' && Number.isFinite(x));
}

/** Validate a camera pose (throws an Error naming the field). */
export function checkCameraPose(pose: unknown, where = 'params.camera'): CameraPoseJson {
  const p = pose as Partial<CameraPoseJson> | null;
  if (!p || typeof p !== 'object' || !isVec3(p.position) || !isVec3(p.target)) {
    throw new Error(`${where} must be { position: [x, y, z], target: [x, y, z] } with finite numbers, got ${JSON.stringify(pose)}`);
  }
  const d = Math.hypot(p.position[0] - p.target[0], p.position[1] - p.target[1], p.position[2] - p.target[2]);
  if (!(d > 0)) throw new Error(`${where}: position and target coincide`);
  if (p.near !== undefined && !(typeof p.near === 'number' && p.near > 0 && Number.isFinite(p.near))) {
    throw new Error(`${where}.near must be a positive number of metres, got ${JSON.stringify(p.near)}`);
  }
  return { position: p.position, target: p.target, ...(p.near !== undefined ? { near: p.near } : {}) };
}

/** Put `camera` at `pose` (up +y; its near clip too when the pose has one). */
export function applyCameraPose(camera: THREE.PerspectiveCamera, pose: CameraPoseJson): void {
  camera.up.set(0, 1, 0);
  camera.position.set(...pose.position);
  camera.lookAt(new THREE.Vector3(...pose.target));
  if (pose.near !== undefined && pose.near !== camera.near) {
    camera.near = pose.near;
    camera.updateProjectionMatrix();
  }
  camera.updateMatrixWorld(true);
}

/** Does `params` ask for the pipeline of this module (rather than the page's direct render)? */
export function wantsAaPipeline(params: FabricRenderParams): boolean {
  return (
    params.ssaa !== undefined || params.post !== undefined || params.ssao !== undefined || params.cameras !== undefined || params.variants !== undefined
  );
}

const FULLSCREEN_VERTEX = /* glsl */ `
  varying vec2 vUv;
  void main() {
    vUv = uv;
    gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
  }`;

/** sum' = sum + weight * sample (sum ignored for the first sample): one step of the running average. */
const AccumulateShader = {
  name: 'WeftAccumulateShader',
  uniforms: {
    tSample: { value: null as THREE.Texture | null },
    tSum: { value: null as THREE.Texture | null },
    uWeight: { value: 1 },
    uFirst: { value: 1 },
  },
  vertexShader: FULLSCREEN_VERTEX,
  fragmentShader: /* glsl */ `
    uniform sampler2D tSample;
    uniform sampler2D tSum;
    uniform float uWeight;
    uniform float uFirst;
    varying vec2 vUv;
    void main() {
      vec4 s = uWeight * texture2D(tSample, vUv);
      if (uFirst < 0.5) s += texture2D(tSum, vUv);
      gl_FragColor = s;
    }`,
};

/** Premultiplied (colour * coverage, coverage) to (mean colour of the covered samples, coverage). */
const UnpremultiplyShader = {
  name: 'WeftUnpremultiplyShader',
  uniforms: { tDiffuse: { value: null as THREE.Texture | null } },
  vertexShader: FULLSCREEN_VERTEX,
  fragmentShader: /* glsl */ `
    uniform sampler2D tDiffuse;
    varying vec2 vUv;
    void main() {
      vec4 s = texture2D(tDiffuse, vUv);
      gl_FragColor = s.a > 0.0 ? vec4(s.rgb / s.a, s.a) : vec4(0.0);
    }`,
};

/**
 * Display-referred colour (sRGB, coverage in alpha) over a solid linear background, blended in
 * linear light, sRGB out. sRGBTransferEOTF / OETF are three's (colorspace_pars_fragment).
 */
const OverBackgroundShader = {
  name: 'WeftOverBackgroundShader',
  uniforms: {
    tDiffuse: { value: null as THREE.Texture | null },
    uBackground: { value: new THREE.Color(0, 0, 0) },
  },
  vertexShader: FULLSCREEN_VERTEX,
  fragmentShader: /* glsl */ `
    uniform sampler2D tDiffuse;
    uniform vec3 uBackground;
    varying vec2 vUv;
    void main() {
      vec4 c = texture2D(tDiffuse, vUv);
      vec3 linear = mix(uBackground, sRGBTransferEOTF(vec4(c.rgb, 1.0)).rgb, clamp(c.a, 0.0, 1.0));
      gl_FragColor = sRGBTransferOETF(vec4(linear, 1.0));
    }`,
};

/**
 * The solid background a direct render would show (linear): scene.background as a Color, else the
 * renderer's clear colour when there is no background; null for a textured background.
 */
function solidBackground(renderer: THREE.WebGLRenderer, scene: THREE.Scene): THREE.Color | null {
  const bg = scene.background;
  if (bg === null) return renderer.getClearColor(new THREE.Color());
  return (bg as THREE.Color).isColor ? (bg as THREE.Color).clone() : null;
}

/** Count pixels with a NaN or infinite channel in a float or half-float render target. */
function countNonFinite(renderer: THREE.WebGLRenderer, target: THREE.WebGLRenderTarget): number {
  const { width, height } = target;
  let count = 0;
  if (target.texture.type === THREE.HalfFloatType) {
    const px = new Uint16Array(width * height * 4);
    renderer.readRenderTargetPixels(target, 0, 0, width, height, px);
    // A half float is NaN or infinite when its 5 exponent bits are all set.
    for (let i = 0; i < px.length; i += 4) {
      if ((px[i]! & 0x7c00) === 0x7c00 || (px[i + 1]! & 0x7c00) === 0x7c00 || (px[i + 2]! & 0x7c00) === 0x7c00 || (px[i + 3]! & 0x7c00) === 0x7c00) count++;
    }
    return count;
  }
  const px = new Float32Array(width * height * 4);
  px.fill(Number.NaN); // a failed read counts every pixel, never none
  renderer.readRenderTargetPixels(target, 0, 0, width, height, px);
  for (let i = 0; i < px.length; i += 4) {
    if (!Number.isFinite(px[i]!) || !Number.isFinite(px[i + 1]!) || !Number.isFinite(px[i + 2]!) || !Number.isFinite(px[i + 3]!)) count++;
  }
  return count;
}

/** Can this context multisample an RGBA32F renderbuffer `samples` times? */
function canMultisampleFloat(renderer: THREE.WebGLRenderer, samples: number): boolean {
  const gl = renderer.getContext() as WebGL2RenderingContext;
  const counts = gl.getInternalformatParameter(gl.RENDERBUFFER, gl.RGBA32F, gl.SAMPLES) as Int32Array | null;
  return !!counts && Array.from(counts).some((s) => s >= samples);
}

/**
 * Renders the scene N x N times with stratified sub-pixel jitter (camera.setViewOffset) into a
 * linear float target and writes the average, premultiplied by coverage, to the write buffer: a
 * running sum ping-ponged between two float targets (no blending extension needed), weights
 * 1 / N². With `msaa` each sample is itself a 4-sample multisampled render, resolved by three.
 */
class AccumulatePass extends Pass {
  /** NaN / infinite pixels of the last average. */
  nanCount = 0;
  /** Count them after each render (a full read-back; the speed bench turns it off so it times only the drawing). */
  checkFinite = true;
  private readonly offsets: Array<[number, number]>;
  private readonly strata: number;
  private readonly sampleTarget: THREE.WebGLRenderTarget;
  private readonly sums: [THREE.WebGLRenderTarget, THREE.WebGLRenderTarget];
  private readonly material: THREE.ShaderMaterial;
  private readonly quad: FullScreenQuad;

  constructor(
    private readonly scene: THREE.Scene,
    private readonly camera: THREE.PerspectiveCamera,
    n: number,
    msaa: boolean,
    sampleType: THREE.TextureDataType,
    private readonly jittered: WovenFabricMaterial | null = null,
  ) {
    super();
    this.strata = n;
    this.offsets = stratifiedOffsets(n);
    const linear = { minFilter: THREE.NearestFilter, magFilter: THREE.NearestFilter, generateMipmaps: false, colorSpace: THREE.LinearSRGBColorSpace };
    this.sampleTarget = new THREE.WebGLRenderTarget(1, 1, { ...linear, type: sampleType, depthBuffer: true, samples: msaa ? MSAA_SAMPLES : 0 });
    this.sampleTarget.texture.name = 'weft.aa.sample';
    const sum = (name: string) => {
      const t = new THREE.WebGLRenderTarget(1, 1, { ...linear, type: THREE.FloatType, depthBuffer: false });
      t.texture.name = name;
      return t;
    };
    this.sums = [sum('weft.aa.sumA'), sum('weft.aa.sumB')];
    this.material = new THREE.ShaderMaterial({
      name: AccumulateShader.name,
      uniforms: THREE.UniformsUtils.clone(AccumulateShader.uniforms),
      vertexShader: AccumulateShader.vertexShader,
      fragmentShader: AccumulateShader.fragmentShader,
      depthTest: false,
      depthWrite: false,
    });
    this.quad = new FullScreenQuad(this.material);
  }

  get samples(): number {
    return this.offsets.length;
  }

  override setSize(width: number, height: number): void {
    this.sampleTarget.setSize(width, height);
    this.sums[0].setSize(width, height);
    this.sums[1].setSize(width, height);
  }

  override render(renderer: THREE.WebGLRenderer, writeBuffer: THREE.WebGLRenderTarget): void {
    const { scene, camera } = this;
    const { width, height } = this.sampleTarget;
    const savedBackground = scene.background;
    const savedClear = renderer.getClearColor(new THREE.Color());
    const savedClearAlpha = renderer.getClearAlpha();
    const bg = solidBackground(renderer, scene);
    const uniforms = this.material.uniforms;
    const last = this.offsets.length - 1;
    try {
      // Coverage goes to alpha: the background is laid under the tone-mapped colour later.
      if (bg) scene.background = null;
      renderer.setClearColor(0x000000, 0);
      for (let k = 0; k <= last; k++) {
        const [ox, oy] = this.offsets[k]!;
        if (last > 0) camera.setViewOffset(width, height, ox, oy, width, height);
        this.jittered?.setShadingJitter(this.strata, k, inStratum(ox, oy, this.strata));
        renderer.setRenderTarget(this.sampleTarget);
        renderer.render(scene, camera);
        // The light's shadow map does not depend on the view: render it once per call (the caller restores autoUpdate).
        renderer.shadowMap.autoUpdate = false;
        uniforms.tSample!.value = this.sampleTarget.texture;
        uniforms.tSum!.value = k > 0 ? this.sums[(k - 1) % 2]!.texture : null;
        uniforms.uWeight!.value = 1 / this.offsets.length;
        uniforms.uFirst!.value = k === 0 ? 1 : 0;
        renderer.setRenderTarget(k === last ? writeBuffer : this.sums[k % 2]!);
        this.quad.render(renderer);
      }
    } finally {
      if (last > 0) camera.clearViewOffset();
      this.jittered?.setShadingJitter(0);
      scene.background = savedBackground;
      renderer.setClearColor(savedClear, savedClearAlpha);
    }
    this.nanCount = this.checkFinite ? countNonFinite(renderer, writeBuffer) : 0;
  }

  override dispose(): void {
    this.sampleTarget.dispose();
    this.sums[0].dispose();
    this.sums[1].dispose();
    this.material.dispose();
    this.quad.dispose();
  }
}

/** Wait until SMAAPass's two lookup textures (data-URL images, decoded asynchronously) can be uploaded. */
async function smaaTexturesReady(pass: SMAAPass): Promise<void> {
  const internals = pass as unknown as { _areaTexture?: THREE.Texture; _searchTexture?: THREE.Texture };
  const textures = [internals._areaTexture, internals._searchTexture];
  if (textures.some((t) => !t || !(t.image instanceof HTMLImageElement))) {
    throw new Error('SMAAPass has no _areaTexture / _searchTexture images: three changed its internals; update smaaTexturesReady in src/cli/page/aa.ts');
  }
  await Promise.all(
    textures.map(async (t) => {
      await (t!.image as HTMLImageElement).decode();
      t!.needsUpdate = true;
    }),
  );
}

/** Seed of Math.random while GTAOPass builds its noise texture (see withSeededRandom). */
export const AO_NOISE_SEED = 0xa0c1a5;

/**
 * Run `make` with Math.random replaced by mulberry32(seed). GTAOPass draws its Poisson-denoise
 * noise from Math.random (through SimplexNoise) in its constructor; seeding it makes every AO
 * image reproducible byte for byte.
 */
function withSeededRandom<T>(seed: number, make: () => T): T {
  const saved = Math.random;
  Math.random = mulberry32(seed);
  try {
    return make();
  } finally {
    Math.random = saved;
  }
}

/**
 * GTAO settings, world space (metres): the drape's folds and the gap between the thighs are
 * 2-30 cm across, so occluders within 30 cm count, and a depth gap over 10 cm is not an occluder
 * (a leg does not darken the floor behind it). The exponent 2 (three's `scale`: ao²) makes the
 * occlusion read at the seed's strength (its Fig. 14); with 1 the thighs barely darken.
 */
export const AO_SETTINGS = Object.freeze({ radius: 0.3, thickness: 0.1, distanceExponent: 1, distanceFallOff: 1, scale: 2, samples: 16 });

/** GTAOPass whose dispose() also frees the two materials three's leaves behind (their programs stay otherwise). */
class DisposingGtaoPass extends GTAOPass {
  override dispose(): void {
    super.dispose();
    this.gtaoMaterial.dispose();
    this.blendMaterial.dispose();
  }
}

/**
 * The seed's SSAO (§4.2.2) as three's GTAOPass in the composer: it renders its own normal and
 * depth buffer of the scene, and multiplies its input (the premultiplied linear average) by the
 * denoised AO, so coverage stays as it was.
 */
function createAoPass(scene: THREE.Scene, camera: THREE.PerspectiveCamera, width: number, height: number): Pass {
  const pass = withSeededRandom(AO_NOISE_SEED, () => new DisposingGtaoPass(scene, camera, width, height));
  pass.updateGtaoMaterial(AO_SETTINGS);
  return pass;
}

/** One composer for one (ssaa, post, ssao) setting at one size. */
export class AaPipeline {
  readonly accumulate: AccumulatePass;
  private readonly composer: EffectComposer;
  private readonly over: ShaderPass;
  private readonly smaa: SMAAPass | null = null;

  /** `fabric`: the material that `settings.jitter: 'pixel'` jitters (required then). */
  constructor(renderer: THREE.WebGLRenderer, scene: THREE.Scene, camera: THREE.PerspectiveCamera, width: number, height: number, settings: AaSettings, fabric?: WovenFabricMaterial) {
    // Float everywhere when float textures can be filtered (FXAA and SMAA sample between texels).
    const type = renderer.extensions.has('OES_texture_float_linear') ? THREE.FloatType : THREE.HalfFloatType;
    const msaa = settings.post === 'msaa';
    const sampleType = !msaa || canMultisampleFloat(renderer, MSAA_SAMPLES) ? THREE.FloatType : THREE.HalfFloatType;
    const target = new THREE.WebGLRenderTarget(width, height, { type, depthBuffer: false, colorSpace: THREE.LinearSRGBColorSpace });
    target.texture.name = 'weft.aa.composer';
    this.composer = new EffectComposer(renderer, target);
    this.composer.setPixelRatio(1);
    const pixelJitter = settings.jitter === 'pixel' && settings.ssaa > 1;
    if (pixelJitter && !fabric) throw new Error('AaPipeline: per-pixel jitter needs the fabric material');
    this.accumulate = new AccumulatePass(scene, camera, settings.ssaa, msaa, sampleType, pixelJitter ? fabric! : null);
    this.over = new ShaderPass(OverBackgroundShader);
    this.composer.addPass(this.accumulate);
    if (settings.ssao) this.composer.addPass(createAoPass(scene, camera, width, height));
    this.composer.addPass(new ShaderPass(UnpremultiplyShader));
    this.composer.addPass(new OutputPass());
    this.composer.addPass(this.over);
    if (settings.post === 'fxaa') this.composer.addPass(new FXAAPass());
    if (settings.post === 'smaa') {
      this.smaa = new SMAAPass();
      this.composer.addPass(this.smaa);
    }
    this.composer.setSize(width, height);
  }

  async ready(): Promise<void> {
    if (this.smaa) await smaaTexturesReady(this.smaa);
  }

  /** Draw to the canvas; returns the NaN count of the linear average. */
  render(renderer: THREE.WebGLRenderer, scene: THREE.Scene): number {
    const bg = solidBackground(renderer, scene);
    (this.over.uniforms.uBackground!.value as THREE.Color).copy(bg ?? new THREE.Color(0, 0, 0));
    this.composer.render(0);
    return this.accumulate.nanCount;
  }

  dispose(): void {
    for (const pass of this.composer.passes) pass.dispose();
    this.composer.dispose();
  }
}

/**
 * Render a coverage mask of `fabric`: 1 where the fabric mesh is seen at the pixel centre, 0 for
 * the background and every other object (which still occludes it: drawn depth-only). Returns the
 * packed bits as base64 (RenderResult.mask's layout).
 */
export function renderCoverageMask(
  renderer: THREE.WebGLRenderer,
  scene: THREE.Scene,
  camera: THREE.Camera,
  fabric: THREE.Object3D,
  width: number,
  height: number,
): string {
  const target = new THREE.WebGLRenderTarget(width, height, {
    type: THREE.UnsignedByteType,
    minFilter: THREE.NearestFilter,
    magFilter: THREE.NearestFilter,
    generateMipmaps: false,
    depthBuffer: true,
  });
  const fabricObjects = new Set<THREE.Object3D>();
  fabric.traverse((o) => fabricObjects.add(o));
  const made: THREE.Material[] = [];
  const savedMaterials = new Map<THREE.Mesh, THREE.Material | THREE.Material[]>();
  const savedVisible = new Map<THREE.Object3D, boolean>();
  const substitute = (m: THREE.Material, white: boolean): THREE.Material => {
    const s = white ? new THREE.MeshBasicMaterial({ color: 0xffffff, side: m.side }) : new THREE.MeshBasicMaterial({ colorWrite: false, side: m.side });
    made.push(s);
    return s;
  };
  const savedBackground = scene.background;
  const savedClear = renderer.getClearColor(new THREE.Color());
  const savedClearAlpha = renderer.getClearAlpha();
  const savedAutoUpdate = renderer.shadowMap.autoUpdate;
  try {
    scene.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (mesh.isMesh) {
        savedMaterials.set(mesh, mesh.material);
        const white = fabricObjects.has(mesh);
        mesh.material = Array.isArray(mesh.material) ? mesh.material.map((m) => substitute(m, white)) : substitute(mesh.material, white);
      } else if ((o as THREE.Points).isPoints || (o as THREE.Line).isLine || (o as THREE.Sprite).isSprite) {
        savedVisible.set(o, o.visible);
        o.visible = false;
      }
    });
    scene.background = null;
    renderer.setClearColor(0x000000, 0);
    renderer.shadowMap.autoUpdate = false;
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    const px = new Uint8Array(width * height * 4);
    renderer.readRenderTargetPixels(target, 0, 0, width, height, px);
    const bits = new Uint8Array(Math.ceil((width * height) / 8));
    for (let y = 0; y < height; y++) {
      // readPixels rows run bottom to top; the mask's run top to bottom like the PNG.
      const row = (height - 1 - y) * width;
      for (let x = 0; x < width; x++) {
        if (px[(row + x) * 4]! >= 128) {
          const i = y * width + x;
          bits[i >> 3]! |= 1 << (i & 7);
        }
      }
    }
    return bytesToBase64(bits);
  } finally {
    renderer.setRenderTarget(null);
    for (const [mesh, m] of savedMaterials) mesh.material = m;
    for (const [o, v] of savedVisible) o.visible = v;
    for (const m of made) m.dispose();
    scene.background = savedBackground;
    renderer.setClearColor(savedClear, savedClearAlpha);
    renderer.shadowMap.autoUpdate = savedAutoUpdate;
    target.dispose();
  }
}

function canvasPng(renderer: THREE.WebGLRenderer): string {
  return renderer.domElement.toDataURL('image/png').replace(/^data:image\/png;base64,/, '');
}

/** What renderFabricAa needs from the fabric scene factory. */
export interface FabricAaScene {
  renderer: THREE.WebGLRenderer;
  scene: THREE.Scene;
  camera: THREE.PerspectiveCamera;
  /** The fabric mesh (for the mask). */
  mesh: THREE.Mesh;
  material: WovenFabricMaterial;
}

interface ResolvedVariant {
  aaMode: NonNullable<FabricRenderParams['aaMode']>;
  debugView: NonNullable<FabricRenderParams['debugView']>;
  footprintSlices: FootprintSlices;
  aa: AaSettings;
  /** The variant's own fabric, validated; null: the scene's. */
  fabric: FabricParams | null;
  /** The variant's own camera poses; null: the batch's. */
  cameras: CameraPoseJson[] | null;
}

/** Validate a list of camera poses (throws an Error naming the field). */
function checkCameraPoses(poses: unknown, where: string): CameraPoseJson[] {
  if (!Array.isArray(poses) || poses.length === 0) throw new Error(`${where} must be a non-empty array of camera poses`);
  return poses.map((c, i) => checkCameraPose(c, `${where}[${i}]`));
}

function checkVariantFabric(fabric: unknown, where: string): FabricParams {
  const r = validateParams(fabric);
  if (!r.ok) throw new Error(`${where}.fabric: ${r.errors.join('; ')}`);
  return r.params;
}

function checkFootprintSlices(n: unknown, where: string): FootprintSlices {
  if (n === undefined) return SHEAR_SLICES;
  if (!isFootprintSlices(n)) throw new Error(`${where}.footprintSlices must be one of ${FOOTPRINT_SLICE_CHOICES.join(', ')}, got ${JSON.stringify(n)}`);
  return n;
}

function resolveVariants(params: FabricRenderParams): ResolvedVariant[] {
  if (params.variants !== undefined && (!Array.isArray(params.variants) || params.variants.length === 0)) {
    throw new Error('params.variants must be a non-empty array');
  }
  const list: FabricVariant[] = params.variants ?? [{}];
  return list.map((v, i) => {
    const where = params.variants ? `params.variants[${i}]` : 'params';
    return {
      aaMode: v.aaMode ?? params.aaMode ?? 'none',
      debugView: v.debugView ?? params.debugView ?? 'none',
      footprintSlices: checkFootprintSlices(v.footprintSlices ?? params.footprintSlices, where),
      aa: checkAaSettings(v.ssaa ?? params.ssaa, v.post ?? params.post, where, v.ssao ?? params.ssao ?? false, v.ssaaJitter ?? params.ssaaJitter ?? 'frame'),
      fabric: v.fabric === undefined ? null : checkVariantFabric(v.fabric, where),
      cameras: v.cameras === undefined ? null : checkCameraPoses(v.cameras, `${where}.cameras`),
    };
  });
}

/**
 * Render the fabric scene through the anti-aliasing pipeline: every variant (material mode,
 * ssaa, post) from every camera pose, on this one scene build. Single renders (no `cameras`, no
 * `variants`) return just `png` (and `mask`); batches also return `batch`.
 */
export async function renderFabricAa(s: FabricAaScene, params: FabricRenderParams, width: number, height: number): Promise<Omit<RenderResult, 'ms'>> {
  const { renderer, scene, camera, material } = s;
  if (!hasFloatRenderTargets(renderer)) {
    throw new MissingFloatRenderTargetError('EXT_color_buffer_float is not available: the anti-aliasing pipeline accumulates in RGBA32F targets');
  }
  const variants = resolveVariants(params);
  const cameras: Array<CameraPoseJson | null> = params.cameras !== undefined ? checkCameraPoses(params.cameras, 'params.cameras') : [null];
  const sceneFabric = material.fabric;
  const batch = params.cameras !== undefined || params.variants !== undefined;

  renderer.setPixelRatio(1);
  renderer.setSize(width, height, true);
  camera.aspect = width / height;
  camera.updateProjectionMatrix();

  const pipelines = new Map<string, AaPipeline>();
  const savedAutoUpdate = renderer.shadowMap.autoUpdate;
  const images: string[][] = [];
  const nanCounts: number[][] = [];
  const variantMs: number[] = [];
  let masks: string[] | undefined;
  try {
    renderer.shadowMap.autoUpdate = true;
    renderer.shadowMap.needsUpdate = true;
    for (const v of variants) {
      const t0 = performance.now();
      material.aaMode = v.aaMode;
      material.debugView = v.debugView;
      material.footprintSlices = v.footprintSlices;
      material.setFabric(v.fabric ?? sceneFabric);
      const key = `${v.aa.ssaa}:${v.aa.post}:${v.aa.ssao === true}:${v.aa.jitter ?? 'frame'}`;
      let pipeline = pipelines.get(key);
      if (!pipeline) {
        pipeline = new AaPipeline(renderer, scene, camera, width, height, v.aa, material);
        pipelines.set(key, pipeline);
        await pipeline.ready();
      }
      const row: string[] = [];
      const nans: number[] = [];
      for (const pose of v.cameras ?? cameras) {
        if (pose) applyCameraPose(camera, pose);
        nans.push(pipeline.render(renderer, scene));
        row.push(canvasPng(renderer));
      }
      images.push(row);
      nanCounts.push(nans);
      variantMs.push(Math.round(performance.now() - t0));
    }
    if (params.mask) {
      masks = cameras.map((pose) => {
        if (pose) applyCameraPose(camera, pose);
        return renderCoverageMask(renderer, scene, camera, s.mesh, width, height);
      });
    }
  } finally {
    renderer.shadowMap.autoUpdate = savedAutoUpdate;
    renderer.setRenderTarget(null);
    for (const p of pipelines.values()) p.dispose();
  }
  const result: Omit<RenderResult, 'ms'> = {
    png: images[0]![0]!,
    width,
    height,
    nanCount: nanCounts[0]![0]!,
    programs: countPrograms(renderer),
    samplesPerPixel: variants[0]!.aa.ssaa ** 2,
    ...(masks ? { mask: masks[0]! } : {}),
  };
  if (batch) {
    const b: FabricBatchResult = { images, nanCounts, variantMs, ...(masks ? { masks } : {}) };
    result.batch = b;
  }
  return result;
}
