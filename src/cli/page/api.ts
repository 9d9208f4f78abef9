/**
 * Types shared by the render page (browser) and the harness (Node).
 * Type-only on the Node side: nothing here may touch the DOM at import time.
 */
import type { Camera, Scene } from 'three';
import type { UvBounds } from '../../model/wash.ts';
import type { AaMode } from '../../model/modes.ts';
import type { GarmentUnits, GarmentUp } from '../../three/garmentFrame.ts';

export type ToneMappingName = 'none' | 'linear' | 'reinhard' | 'cineon' | 'aces' | 'agx' | 'neutral';

export interface RenderSize {
  /** Drawing-buffer width in pixels (device pixel ratio is forced to 1). */
  width: number;
  /** Drawing-buffer height in pixels. */
  height: number;
}

/** What `window.weft.render()` takes: plain JSON, so it crosses page.evaluate. */
export interface RenderOptions extends RenderSize {
  /** Name of a scene factory in the page's registry (`window.weft.scenes()`). */
  scene: string;
  /** Passed unchanged to the scene factory. */
  params?: unknown;
  /** Renderer tone mapping for this render (default DEFAULT_TONE_MAPPING in main.ts: 'none'). */
  toneMapping?: ToneMappingName;
  /** renderer.toneMappingExposure for this render (default 1). */
  exposure?: number;
}

export interface NonBackground {
  /** Pixels of the float render whose RGB differs from the background / clear colour. */
  count: number;
  /** count / (width * height). */
  share: number;
}

export interface RenderResult extends RenderSize {
  /** The canvas as a PNG, base64 (no `data:` prefix). sRGB output, renderer tone mapping. */
  png: string;
  /** Pixels of the RGBA32F render with any NaN or ±Infinity channel. */
  nanCount: number;
  /**
   * Coverage measured on the float render against a solid background
   * (scene.background as a Color, else the renderer's clear colour);
   * absent when the background is a texture.
   */
  nonBackground?: NonBackground;
  /** renderer.info.programs.length right after the canvas pass (before the float pass, which compiles its own linear/no-tone-mapping variants). */
  programs: number;
  /** Wall time in the page for the whole call, ms. */
  ms: number;
  /**
   * Coverage mask of the fabric mesh (FabricRenderParams.mask): one bit per pixel, 1 where the
   * fabric is seen at the pixel centre, rows top to bottom, bit i of byte i >> 3 for pixel i
   * (least significant bit first), base64. Decode with unpackMask (src/cli/bench/mask.ts).
   */
  mask?: string;
  /** Scene renders averaged per pixel by the anti-aliasing pipeline (ssaa²; absent for the direct render). */
  samplesPerPixel?: number;
  /** Batch renders (FabricRenderParams.cameras / variants). */
  batch?: FabricBatchResult;
}

export interface PageInfo {
  /** UNMASKED_RENDERER_WEBGL, e.g. "ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device ...". */
  renderer: string;
  vendor: string;
  /** three.js REVISION. */
  threeRevision: string;
  extColorBufferFloat: boolean;
  maxTextureSize: number;
  /** Every WebGL2 extension the context offers. */
  extensions: string[];
}

/** What a scene factory returns. */
export interface SceneSetup {
  scene: Scene;
  camera: Camera;
  /**
   * Frees what the factory made. When absent, the page disposes every
   * geometry, material and texture reachable from `scene` after rendering.
   */
  dispose?: () => void;
  /**
   * Draws the setup itself (e.g. the anti-aliasing pipeline of aa.ts) instead of the page's
   * direct renderToPng; the renderer's size is set by it.
   */
  render?: () => Promise<Omit<RenderResult, 'ms'>>;
}

export interface SceneFactoryInput extends RenderSize {
  params: unknown;
  /** The page's renderer (for PMREM environments and shadow settings). */
  renderer: import('three').WebGLRenderer;
}

/** `params` of the `fabric` page scene: plain JSON. */
export interface FabricRenderParams {
  /** A complete, validated fabric parameter set (src/model/params.ts). */
  fabric: unknown;
  scene: 'drape' | 'sphere' | 'plane' | 'jeans';
  distance: 'near' | 'mid' | 'far';
  /**
   * A procedural wash (generateWash, src/three/scenes/jeans/wash.ts) from this seed, laid over the jeans' uv
   * layout (the jeans scene only; other scenes get the landmark-free base wash over 0..1).
   */
  wash?: { seed: number; strength?: number; width?: number } | WashMapJson;
  /**
   * A garment file (glTF, GLB or OBJ with uvs; src/three/garment.ts) shown instead of `scene`, in
   * the scene's lights with the camera framed on its bounding box (src/three/garmentScene.ts). A
   * seeded wash covers its uv range.
   */
  garment?: GarmentFileJson;
  /** Image-based light from three's RoomEnvironment (default true). */
  environment?: boolean;
  /** The material's anti-aliasing mode (src/model/modes.ts, aaModes; default 'none'). */
  aaMode?: AaMode;
  /** The material's footprintSlices: 1, 2 or 4 (default 4). */
  footprintSlices?: number;
  /** The material's footprintFilter: 'box' (default) or 'lowPass'. */
  footprintFilter?: string;
  /** The material's debug view (default 'none'). */
  debugView?: 'none' | 'lod';
  /**
   * Which faces of the cloth are drawn (back faces show the cloth's back weave); default the
   * scene's (src/three/scenes clothSide: double for the jeans and garments, else front).
   */
  side?: 'front' | 'back' | 'double';
  /**
   * N x N stratified jittered supersampling (1 to 32; src/cli/page/aa.ts): N² sub-pixel-jittered
   * renders averaged in linear light, then one output transform. Setting it (or `post`) selects
   * the anti-aliasing pipeline of aa.ts; 1 renders the pixel centres, like the direct render.
   */
  ssaa?: number;
  /**
   * Whose jitter the `ssaa` samples have (default 'frame'): 'frame', one jittered offset per
   * render, the same for every pixel (a camera offset: what a renderer's supersampling does);
   * 'pixel', every pixel its own jitter in every stratum (the same camera offsets, each pixel's
   * weave shaded at its own random point of the pass's stratum: setShadingJitter in
   * src/three/testing.ts). The quality bench's reference uses 'pixel': its measuring protocol
   * (docs/BENCHMARKS.md) asks for jittered samples per pixel.
   */
  ssaaJitter?: SsaaJitter;
  /**
   * How the `ssaa` samples are resolved into pixels (default 'box'): 'box', each pixel the mean
   * of its own samples; 'gaussian', pbrt's Gaussian filter (sigma 0.5 px, radius 1.5 px) over the
   * samples of the pixel and its neighbours, a low-pass that leaves out what the box passes just
   * above the pixel frequency (SSAA_GAUSSIAN in aaSettings.ts). In a batch, a variant that
   * differs from the one before it only in this field is resolved from that variant's samples.
   */
  ssaaFilter?: SsaaFilter;
  /** three's post-process anti-aliasing after the render (default 'none'). */
  post?: PostAaMode;
  /**
   * Screen-space ambient occlusion (the seed's §4.2.2) through three's GTAOPass: computed once
   * per image from the unjittered camera and multiplied into the linear colour after the `ssaa`
   * average, before tone mapping (src/cli/page/aa.ts). Selects the anti-aliasing pipeline.
   */
  ssao?: boolean;
  /** Also return a coverage mask of the fabric mesh (RenderResult.mask / FabricBatchResult.masks). */
  mask?: boolean;
  /** Override the scene's camera pose (metres, world space). */
  camera?: CameraPoseJson;
  /**
   * Batch: render every pose of `cameras` (default: the one camera) for every variant of
   * `variants` (default: one variant, the fields above) on one scene build; the images come back
   * in RenderResult.batch, `png` is the first of them.
   */
  cameras?: CameraPoseJson[];
  variants?: FabricVariant[];
}

/** An explicit wash map (e.g. a PNG read by `weft render --wash`): see WashMap in src/model/wash.ts. */
export interface WashMapJson {
  width: number;
  height: number;
  /** width * height 8-bit values (0 raw indigo, 255 fully washed), rows top (v = vMax) to bottom, base64. */
  data: string;
  /** The uv range the map covers. */
  bounds: UvBounds;
  /** Scales the map, 0 to 1 (default 1). */
  strength?: number;
}

/**
 * A garment file's name (for messages) and its contents: base64, or a URL on the page's own
 * origin that serves the bytes (the CLI's way: a large file never passes through page.evaluate).
 */
export interface GarmentFileJson {
  fileName: string;
  base64?: string;
  url?: string;
  /** The file's up axis (loadGarment's option; absent: y for glTF, guessed for OBJ). */
  up?: GarmentUp;
  /** The file's units (loadGarment's option; absent: metres for glTF, guessed for OBJ). */
  units?: GarmentUnits;
}

/** Post-process anti-aliasing through three's passes: a 4-sample multisampled target, FXAA, SMAA. */
export const postAaModes = ['none', 'msaa', 'fxaa', 'smaa'] as const;
export type PostAaMode = (typeof postAaModes)[number];

/** FabricRenderParams.ssaaJitter. */
export const ssaaJitters = ['frame', 'pixel'] as const;
export type SsaaJitter = (typeof ssaaJitters)[number];

/** FabricRenderParams.ssaaFilter. */
export const ssaaFilters = ['box', 'gaussian'] as const;
export type SsaaFilter = (typeof ssaaFilters)[number];

/** Largest FabricRenderParams.ssaa: 32 x 32 = 1024 samples (the measuring protocol's reference, docs/BENCHMARKS.md, is 16 x 16; 32 x 32 checks that reference where it is itself under-resolved). */
export const MAX_PAGE_SSAA = 32;

/** A camera pose: position and look-at target, metres, world space (up is +y). */
export interface CameraPoseJson {
  position: [number, number, number];
  target: [number, number, number];
  /** Near clip distance, metres (default: the scene camera's); for macro views closer than it. */
  near?: number;
}

/** One image variant of a batch render; unset fields take the FabricRenderParams values. */
export interface FabricVariant {
  aaMode?: FabricRenderParams['aaMode'];
  debugView?: FabricRenderParams['debugView'];
  /** The material's footprintSlices (1, 2 or 4; default the material's, 4). */
  footprintSlices?: number;
  /** The material's footprintFilter ('box' or 'lowPass'; default the request's, else 'box'). */
  footprintFilter?: string;
  ssaa?: number;
  ssaaJitter?: SsaaJitter;
  ssaaFilter?: SsaaFilter;
  post?: PostAaMode;
  ssao?: boolean;
  /** A complete fabric parameter set for this variant (default FabricRenderParams.fabric): uniforms only, no new scene build. */
  fabric?: unknown;
  /** This variant's camera poses (default FabricRenderParams.cameras, or the scene's camera). */
  cameras?: CameraPoseJson[];
}

/** What a batch render (FabricRenderParams.cameras / variants) returns, variant-major. */
export interface FabricBatchResult {
  /** images[variant][camera]: PNG, base64 (a variant with its own `cameras` has a row of their length). */
  images: string[][];
  /** NaN / infinite pixels of the linear (accumulated) render, [variant][camera]. */
  nanCounts: number[][];
  /** Coverage mask per camera (mask: true), as RenderResult.mask. */
  masks?: string[];
  /** Page wall time per variant (all cameras, compile included), ms. */
  variantMs: number[];
}

/** One GPU probe case, cloth frame (see src/three/probe.ts). */
export interface ProbeCaseJson {
  uv: [number, number];
  wi: [number, number, number];
  wo: [number, number, number];
}

/** Page-side code that builds what to draw; registered by name in the page. */
export type SceneFactory = (input: SceneFactoryInput) => SceneSetup | Promise<SceneSetup>;

/** `window.weft`. */
export interface WeftPageApi {
  info(): PageInfo;
  /** Names accepted by `render({ scene })`. */
  scenes(): string[];
  render(opts: RenderOptions): Promise<RenderResult>;
  /** A lit MeshStandardMaterial sphere: `render({ ...size, scene: 'demo' })`. */
  renderDemo(size: RenderSize): Promise<RenderResult>;
  /** renderer.info.programs.length now. */
  countPrograms(): number;
  /** Evaluate GLSL `body` of `vec3 probe(vec2 uv, vec3 wi, vec3 wo)` per case; 3 floats per case. */
  probe(fabric: unknown, cases: ProbeCaseJson[], body: string): number[];
  /**
   * The material test: a fabric drape with directional, point, spot and hemisphere lights,
   * shadows and an environment map, then `changes` parameter changes with a render after each.
   * Returns GL errors seen and the program counts before and after the changes.
   */
  materialStress(fabric: unknown, changes: number): Promise<{ glErrors: number[]; programsBefore: number; programsAfter: number; materialVersionBefore: number; materialVersionAfter: number; nanCount: number }>;
}

declare global {
  interface Window {
    /** true once the renderer exists and `window.weft` is installed. */
    weftReady?: boolean;
    /** Set instead of weftReady when the page cannot start (e.g. no WebGL2). */
    weftError?: string;
    weft?: WeftPageApi;
  }
}
