// WovenFabricMaterial: the fabric model (src/model, GLSL twin in src/shaders) as a three.js
// material that behaves like the built-in ones.
//
// It extends MeshStandardMaterial and swaps three's physical shading for the fabric's inside the
// standard program, the way three's own chunks are meant to be replaced: everything else (all
// light types and their shadows, PMREM environment maps and scene.environment, fog, tone mapping,
// output colour space, clipping, skinning, logarithmic depth) is three's code, untouched.
//
//  - Direct lights: RE_Direct is redefined to RE_Direct_WovenFabric, which evaluates the fabric's
//    Ashikhmin-Shirley BRDF in the cloth frame, exactly like the reference model.
//  - Image-based and hemisphere light: three's physical IBL with the perturbed yarn normal, the
//    yarn's diffuse colour, and one isotropic roughness per material derived from the exponents
//    (iblRoughness); the yarn occlusion scales its specular like the direct specular's.
//
// Every fabric parameter is a uniform (or the weave texture): changing one never recompiles.
import * as THREE from 'three';
import { assertParams, BAKED_MAX_LOBES, defaultParams, FOOTPRINT_SLICE_CHOICES, isFootprintSlices, mergeParams, sameBakedInputs, SHEAR_SLICES, type FabricParams, type FootprintSlices, type UvBounds } from '../model/index.ts';
import { fabricGlsl } from '../shaders/index.ts';
import type { BakeReply, BakeRequest } from './bakeWorker.ts';
import {
  createFabricUniformStruct,
  bakedTexturesOf,
  createBakedTextures,
  createCrimpEndsTexture,
  createNoisePrefixTexture,
  createWeaveSatTexture,
  iblRoughness,
  updateWeaveTexture,
  writeFabricUniforms,
  type FabricUniformStruct,
} from './fabricUniforms.ts';

const vertexPars = /* glsl */ `
#ifndef USE_TANGENT
attribute vec4 tangent;
#endif
varying vec4 vFabricTangent;
`;
const vertexMain = /* glsl */ `
#include <fog_vertex>
// Cloth tangent along +u in view space; w carries the uv handedness. Geometry without a tangent
// attribute reads (0, 0, 0, 1) and the fragment falls back to screen-space derivatives.
vec3 fabricT = (modelViewMatrix * vec4(tangent.xyz, 0.0)).xyz;
float fabricTl = length(fabricT);
vFabricTangent = vec4(fabricTl > 0.0 ? fabricT / fabricTl : vec3(0.0), tangent.w);
`;

const fragmentPars = /* glsl */ `
#if WEFT_AA_MODE == 5
#define WEFT_MAX_LOBES ${BAKED_MAX_LOBES}
#endif
${fabricGlsl}
uniform FabricParams fabric;
uniform highp usampler2D fabricWeave;
uniform highp usampler2D fabricWeaveSat;
uniform highp sampler2D fabricNoiseSums;
uniform highp sampler2D fabricCrimpEnds;
uniform float fabricIblRoughness;
#if WEFT_AA_MODE == 5
uniform highp sampler2DArray fabricBaked0;
uniform highp sampler2DArray fabricBaked1;
uniform highp sampler2DArray fabricBaked2;
uniform highp sampler2DArray fabricBaked3;
#endif
#ifdef WEFT_WASH
uniform sampler2D fabricWash;
// garment uv -> wash texture st: st = uv * xy + zw
uniform vec4 fabricWashTransform;
#endif
// The fabric at this pixel: the uniform, with the warp washed where a wash map says so (without
// a wash, the uniform itself: no per-pixel copy of the struct).
#ifdef WEFT_WASH
FabricParams fabricPx;
#else
#define fabricPx fabric
#endif
varying vec4 vFabricTangent;

#ifndef WEFT_AA_MODE
#define WEFT_AA_MODE 0
#endif
#ifndef WEFT_DEBUG_VIEW
#define WEFT_DEBUG_VIEW 0
#endif
// WEFT_AA_MODE: 0 none, 1 lod, 2 prefilter, 3 lod+prefilter, 4 analytic, 5 baked (aaModes).
vec2 fabricDuvDx;   // the pixel footprint: uv derivatives (taken in uniform control flow)
vec2 fabricDuvDy;
float fabricAlpha;  // the seed's LOD alpha (mode 1)
#if WEFT_AA_MODE == 4
#endif

#ifdef WEFT_SHADE_JITTER
// Per-pixel shading jitter (setShadingJitter): stratum width in pixels, pass index, and where in
// its stratum the pass's sample is (0..1 each way, window axes: x right, y up).
uniform vec4 fabricShadeJitter;
// pcg3d (Jarzynski and Olano 2020, "Hash Functions for GPU Rendering").
uvec3 fabricPcg3d(uvec3 v) {
  v = v * 1664525u + 1013904223u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  v ^= v >> 16u;
  v.x += v.y * v.z; v.y += v.z * v.x; v.z += v.x * v.y;
  return v;
}
#endif

// Per-fragment fabric state, set in main() and read by RE_Direct_WovenFabric.
vec2 fabricUv;      // where the weave is shaded: vUv, or vUv moved by the shading jitter
vec3 fabricTu;      // cloth x (along u, the weft direction), view space
vec3 fabricTv;      // cloth y (along v, the warp direction), view space
vec3 fabricNg;      // cloth z (the unperturbed normal), view space
vec3 fabricN;       // perturbed yarn normal, cloth frame
WeaveSample fabricSample;

vec3 fabricToCloth(vec3 d) {
  return vec3(dot(d, fabricTu), dot(d, fabricTv), dot(d, fabricNg));
}

// Tangent frame from screen-space derivatives (Schueler 2013), for geometry without tangents.
void fabricDerivativeFrame(vec3 eyePos, vec3 N, vec2 uv, out vec3 Tu, out vec3 Tv) {
  vec3 q0 = dFdx(eyePos);
  vec3 q1 = dFdy(eyePos);
  vec2 st0 = dFdx(uv);
  vec2 st1 = dFdy(uv);
  vec3 q1perp = cross(q1, N);
  vec3 q0perp = cross(N, q0);
  Tu = q1perp * st0.x + q0perp * st1.x;
  Tv = q1perp * st0.y + q0perp * st1.y;
}

void RE_Direct_WovenFabric(const in IncidentLight directLight, const in vec3 geometryPosition, const in vec3 geometryNormal,
                           const in vec3 geometryViewDir, const in vec3 geometryClearcoatNormal,
                           const in PhysicalMaterial material, inout ReflectedLight reflectedLight) {
  vec3 wi = fabricToCloth(directLight.direction);
  vec3 wo = fabricToCloth(geometryViewDir);
#if WEFT_AA_MODE == 1
  vec3 kd;
  vec3 ks;
  yarnColors(fabricPx, fabricSample, kd, ks);
  vec3 Nb = normalize(fabricN * (1.0 - fabricAlpha) + vec3(0.0, 0.0, fabricAlpha));
  vec3 radiance = yarnBrdfLod(fabricPx, fabricSample.warpUp, fabricN, kd, ks, wi, wo, fabricAlpha) * max(dot(Nb, wi), 0.0);
#elif WEFT_AA_MODE == 2 || WEFT_AA_MODE == 3
  uvec2 px = uvec2(gl_FragCoord.xy);
  vec3 radiance = evaluateFabricPrefilter(fabricPx, fabricWeave, fabricUv, wi, wo, fabricDuvDx, fabricDuvDy,
                                          length(vViewPosition), px.x + 65536u * px.y, WEFT_AA_MODE == 3);
#elif WEFT_AA_MODE == 4 || WEFT_AA_MODE == 5
  vec3 radiance = shadeFilteredPixel(fabricPx.fresnelF0, wi, wo);
#else
  vec3 radiance = yarnBrdf(fabricPx, fabricSample, fabricN, wi, wo) * max(dot(fabricN, wi), 0.0);
#endif
  reflectedLight.directDiffuse += radiance * directLight.color;
}
`;

const fragmentSetup = /* glsl */ `
#include <lights_physical_fragment>
fabricDuvDx = dFdx(vUv);
#ifdef WEFT_WASH
fabricPx = washFabric(fabric, texture(fabricWash, vUv * fabricWashTransform.xy + fabricWashTransform.zw).r);
#endif
fabricDuvDy = dFdy(vUv);
fabricUv = vUv;
#ifdef WEFT_SHADE_JITTER
{
  // The pass's sample moved to a point of its stratum of its own for every pixel and pass: the
  // stratum's offset rotated by a hashed one, wrapped in the stratum (Cranley-Patterson), so the
  // samples stay one per stratum.
  uvec3 h = fabricPcg3d(uvec3(uvec2(gl_FragCoord.xy), uint(fabricShadeJitter.y)));
  vec2 r = fabricShadeJitter.zw;
  vec2 d = (fract(r + vec2(h.xy >> 8u) * (1.0 / 16777216.0)) - r) * fabricShadeJitter.x;
  fabricUv = vUv + fabricDuvDx * d.x + fabricDuvDy * d.y;
}
#endif
{
  // The back of the cloth shows the back's weave (fabricBack). three flips the winding for
  // BackSide, so there every drawn face is a back face.
#ifdef FLIP_SIDED
  fabricBack = gl_FrontFacing;
#else
  fabricBack = !gl_FrontFacing;
#endif
  // The cloth frame in view space: geometric normal, tangent along u, bitangent along v. On a
  // back face three has turned the normal towards the viewer; u and v keep their directions, so
  // the frame is the face's mirrored, as the cloth is when seen from behind.
  fabricNg = normalize(normal);
  vec3 Tu;
  vec3 Tv;
  if (dot(vFabricTangent.xyz, vFabricTangent.xyz) > 0.25) {
    Tu = vFabricTangent.xyz;
    Tv = cross(fabricNg, Tu) * vFabricTangent.w * (fabricBack ? -1.0 : 1.0);
  } else {
    fabricDerivativeFrame(-vViewPosition, fabricNg, vUv, Tu, Tv);
  }
  fabricTu = normalize(Tu - dot(Tu, fabricNg) * fabricNg);
  // Re-orthogonalise v too, keeping its side (uv handedness).
  fabricTv = cross(fabricNg, fabricTu) * (dot(cross(fabricNg, fabricTu), Tv) < 0.0 ? -1.0 : 1.0);

  vec3 kd;
  vec3 ks;
#if WEFT_AA_MODE < 4
  // The centre sample (the analytic mode has its filtered yarns instead).
  fabricSample = weaveLookup(fabricWeave, fabricPx.threadsPerUnit, fabricUv);
  fabricN = yarnNormal(fabricPx, fabricSample);
  yarnColors(fabricPx, fabricSample, kd, ks);
  vec3 iblN = fabricN;
  float iblOcclusion = yarnOcclusion(fabricN);
#else
  vec3 iblN;
  float iblOcclusion;
#endif
  fabricAlpha = lodAlpha(fabricPx.threadsPerUnit, fabricDuvDx, fabricDuvDy);
#if WEFT_AA_MODE == 1 || WEFT_AA_MODE == 3
  iblN = normalize(fabricN * (1.0 - fabricAlpha) + vec3(0.0, 0.0, fabricAlpha));
  iblOcclusion = iblN.z;
#elif WEFT_AA_MODE == 4
  // The entries' weighted means (the weights sum to 1).
  filteredPixel(fabricPx, fabricWeave, fabricWeaveSat, fabricNoiseSums, fabricCrimpEnds, fabricUv, fabricDuvDx, fabricDuvDy);
  filteredMeans(iblN, kd, ks, iblOcclusion);
#elif WEFT_AA_MODE == 5
  bakedPixel(fabricPx, fabricWeave, fabricNoiseSums, fabricBaked0, fabricBaked1, fabricBaked2, fabricBaked3, fabricUv, fabricDuvDx, fabricDuvDy);
  filteredMeans(iblN, kd, ks, iblOcclusion);
#endif

  // three's IBL and hemisphere light see the (filtered) yarn normal and the yarn's colours.
  normal = normalize(iblN.x * fabricTu + iblN.y * fabricTv + iblN.z * fabricNg);
  ks *= iblOcclusion;
  material.diffuseColor = kd;
  material.diffuseContribution = kd * (1.0 - fabricPx.fresnelF0);
  material.metalness = 0.0;
  material.roughness = fabricIblRoughness;
  material.specularColor = ks * fabricPx.fresnelF0;
  material.specularColorBlended = material.specularColor;
  material.specularF90 = max(max(ks.r, ks.g), ks.b);
}
`;

/**
 * Anti-aliasing modes of the fabric shading (a define: changing it recompiles, once per mode).
 *  - none: Kang 2010 as the seed implements it, one sample per pixel;
 *  - lod: the seed's two-level LOD (section 4.1, eq. 5);
 *  - prefilter: the seed's Algorithm 1, adaptive jittered supersampling in the shader;
 *  - lod+prefilter: both (the seed's Table 1 configuration);
 *  - analytic: Weft's footprint-prefiltered model, one shading sample per pixel;
 *  - baked: the pattern's normal statistics baked into mipmapped textures (src/model/baked.ts),
 *    one shading sample per pixel, two widened lobes.
 */
export const aaModes = ['none', 'lod', 'prefilter', 'lod+prefilter', 'analytic', 'baked'] as const;
export type AaMode = (typeof aaModes)[number];

/** Debug views (a define): `lod` paints the LOD level / footprint per pixel (the seed's Fig. 4). */
export const debugViews = ['none', 'lod'] as const;
export type DebugView = (typeof debugViews)[number];

// Debug view 'lod' (the seed's Fig. 4): lighter where the weave level is drawn. For the analytic mode
// it paints the footprint size on a log ramp from 1/64 cell (dark blue) to 4 cells (yellow).
const debugFragment = /* glsl */ `
#include <opaque_fragment>
#if WEFT_DEBUG_VIEW == 1
{
#if WEFT_AA_MODE >= 4
  vec2 fpBox = footprintBox(fabric.threadsPerUnit, fabricDuvDx, fabricDuvDy);
  float fpCells = max(fpBox.x, fpBox.y);
  float t = clamp((log2(max(fpCells, 1e-6)) + 6.0) / 8.0, 0.0, 1.0);
#else
  float t = fabricAlpha;
#endif
  gl_FragColor = vec4(mix(vec3(0.05, 0.08, 0.35), vec3(1.0, 0.9, 0.3), t), 1.0);
}
#endif
`;

export interface WovenFabricMaterialParameters extends THREE.MeshStandardMaterialParameters {
  /** Fabric parameters (validated); missing keys take the schema's defaults. */
  fabric?: Partial<FabricParams>;
  /** Anti-aliasing mode (default 'none'). */
  aaMode?: AaMode;
  /** Debug view (default 'none'). */
  debugView?: DebugView;
  /**
   * Slices of a sheared pixel footprint in the analytic mode (FOOTPRINT_SLICE_CHOICES, default
   * SHEAR_SLICES = 4; 1 turns slicing off). Like a texture's anisotropy: more is closer to the
   * supersampled reference where the footprint is sheared (the twill's diagonal across a pixel),
   * and costs more arithmetic and coverage fetches there (not more lobes: the slices' parts are
   * merged per cell and strip).
   */
  footprintSlices?: FootprintSlices;
  /**
   * Bake the baked mode's statistics in a Web Worker when the pattern or yarn geometry changes
   * (default false: on the calling thread, at once, as tests and the CLI want). The material
   * keeps drawing with the previous bake meanwhile and swaps the new one in when it arrives
   * (`bakePending`, `whenBaked()`, a 'baked' event). The first bake, and any bake where Worker is
   * missing or fails, runs on the calling thread.
   */
  asyncBake?: boolean;
}

export type { FootprintSlices };

/** Version of the injected shader code; part of the program cache key. */
const SHADER_VERSION = 'weft-fabric-1';

export class WovenFabricMaterial extends THREE.MeshStandardMaterial {
  readonly isWovenFabricMaterial = true;

  private _fabric: FabricParams;
  private readonly fabricUniforms: {
    fabric: { value: FabricUniformStruct };
    fabricWeave: { value: THREE.DataTexture };
    fabricWeaveSat: { value: THREE.DataTexture };
    fabricNoiseSums: { value: THREE.DataTexture };
    fabricCrimpEnds: { value: THREE.DataTexture };
    fabricIblRoughness: { value: number };
    fabricWash: { value: THREE.Texture | null };
    fabricWashTransform: { value: THREE.Vector4 };
    fabricBaked0: { value: THREE.DataArrayTexture | null };
    fabricBaked1: { value: THREE.DataArrayTexture | null };
    fabricBaked2: { value: THREE.DataArrayTexture | null };
    fabricBaked3: { value: THREE.DataArrayTexture | null };
    fabricShadeJitter: { value: THREE.Vector4 };
  };

  private _aaMode: AaMode = 'none';
  private _washBounds: UvBounds = { uMin: 0, uMax: 1, vMin: 0, vMax: 1 };
  private _debugView: DebugView = 'none';
  private _footprintSlices: FootprintSlices = SHEAR_SLICES;
  /** What the baked textures were made from, and whether as half floats. */
  private _baked: { params: FabricParams; half: boolean } | null = null;
  private _bakedHalf = false;
  private _asyncBake: boolean;
  private _bakeWorker: Worker | null = null;
  /** The latest bake posted to the worker and not yet in (its id, inputs and precision). */
  private _bakeJob: { id: number; params: FabricParams; half: boolean } | null = null;
  private _bakeIds = 0;
  private _bakeWaiters: Array<() => void> = [];

  constructor(parameters: WovenFabricMaterialParameters = {}) {
    const { fabric, aaMode, debugView, footprintSlices, asyncBake, ...standard } = parameters;
    super();
    this._asyncBake = asyncBake === true;
    const params = assertParams({ ...defaultParams(), ...(fabric ?? {}) });
    this._fabric = params;
    const struct = createFabricUniformStruct();
    writeFabricUniforms(struct, params);
    this.fabricUniforms = {
      fabric: { value: struct },
      fabricWeave: { value: updateWeaveTexture(null, params) },
      fabricWeaveSat: { value: createWeaveSatTexture(params) },
      fabricNoiseSums: { value: createNoisePrefixTexture() },
      fabricCrimpEnds: { value: createCrimpEndsTexture(params) },
      fabricIblRoughness: { value: iblRoughness(params) },
      fabricWash: { value: null },
      fabricWashTransform: { value: new THREE.Vector4(1, 1, 0, 0) },
      fabricBaked0: { value: null },
      fabricBaked1: { value: null },
      fabricBaked2: { value: null },
      fabricBaked3: { value: null },
      fabricShadeJitter: { value: new THREE.Vector4(0, 0, 0, 0) },
    };
    // Standard-material properties that the fabric shading replaces are pinned so that three's
    // bookkeeping (transmission, metalness maps) stays out of the way.
    this.metalness = 0;
    this.roughness = 1;
    this.setValues(standard);
    this.defines = { ...(this.defines ?? {}), USE_UV: '', WEFT_FABRIC: '' };
    this.aaMode = aaMode ?? 'none';
    this.debugView = debugView ?? 'none';
    this.footprintSlices = footprintSlices ?? SHEAR_SLICES;
  }

  /**
   * Slices of a sheared footprint in the analytic mode (a define: one program per value there;
   * the other modes do not read it and keep one program whatever it is).
   */
  get footprintSlices(): FootprintSlices {
    return this._footprintSlices;
  }
  set footprintSlices(n: FootprintSlices) {
    if (!isFootprintSlices(n)) {
      throw new RangeError(`WovenFabricMaterial: footprintSlices must be one of ${FOOTPRINT_SLICE_CHOICES.join(', ')}, got ${JSON.stringify(n)}`);
    }
    this._footprintSlices = n;
    this.syncSlicesDefine();
  }

  /**
   * Per-pixel shading jitter, for supersampled references (the quality bench's). A pass of
   * n x n supersampling puts its sample at `offset` (0..1 each way, x right, y up) inside one of
   * the pixel's n x n strata, the same for every pixel (a camera offset moves them all alike).
   * With `strata` n > 0 each pixel shades the weave instead at its own uniformly random point of
   * that stratum, drawn from the pixel and `pass`: the passes then sample every pixel
   * stratified and jittered with its own jitter. 0 (the default) shades at the sample. Turning
   * it on or off changes a define; the rest are uniforms.
   */
  setShadingJitter(strata: number, pass = 0, offset: readonly [number, number] = [0.5, 0.5]): this {
    if (!Number.isInteger(strata) || strata < 0) throw new RangeError(`WovenFabricMaterial.setShadingJitter: strata must be a non-negative integer, got ${JSON.stringify(strata)}`);
    if (!Number.isInteger(pass) || pass < 0) throw new RangeError(`WovenFabricMaterial.setShadingJitter: pass must be a non-negative integer, got ${JSON.stringify(pass)}`);
    if (!offset.every((x) => x >= 0 && x <= 1)) throw new RangeError(`WovenFabricMaterial.setShadingJitter: offset must be in [0, 1] each way, got ${JSON.stringify(offset)}`);
    this.fabricUniforms.fabricShadeJitter.value.set(strata > 0 ? 1 / strata : 0, pass, offset[0], offset[1]);
    const has = strata > 0;
    if (has !== (this.defines!.WEFT_SHADE_JITTER !== undefined)) {
      if (has) this.defines!.WEFT_SHADE_JITTER = '';
      else delete this.defines!.WEFT_SHADE_JITTER;
      this.needsUpdate = true;
    }
    return this;
  }

  /** The anti-aliasing mode; setting it changes a define (one program per mode). */
  get aaMode(): AaMode {
    return this._aaMode;
  }
  set aaMode(mode: AaMode) {
    this._aaMode = this.setIndexDefine('WEFT_AA_MODE', 'aaMode', aaModes, mode);
    this.syncSlicesDefine();
    this.syncBaked();
  }

  /**
   * The baked mode's statistics: baked when the mode is first chosen, and again when a parameter
   * they depend on changes (BAKED_INPUTS; the colours, exponents and density need none) or the
   * texture format must change (onBeforeRender). Other modes bake nothing; leaving the baked mode
   * keeps its textures until dispose().
   */
  private syncBaked(): void {
    if (this._aaMode !== 'baked') return;
    const u = this.fabricUniforms;
    const b = this._baked;
    const job = this._bakeJob;
    if (job && job.half === this._bakedHalf && sameBakedInputs(job.params, this._fabric)) return;
    if (b && u.fabricBaked0.value && b.half === this._bakedHalf && sameBakedInputs(b.params, this._fabric)) {
      this._bakeJob = null; // back to what is bound: a bake still under way is dropped when it arrives
      this.settleBake();
      return;
    }
    if (u.fabricBaked0.value && this.postBake()) return;
    this.bindBaked(createBakedTextures(this._fabric, this._bakedHalf), { params: this._fabric, half: this._bakedHalf });
  }

  private bindBaked(textures: THREE.DataArrayTexture[], baked: { params: FabricParams; half: boolean }): void {
    this.bakedSlots().forEach((slot, k) => {
      slot.value?.dispose();
      slot.value = textures[k]!;
    });
    this._baked = baked;
  }

  /** Post the current inputs to the bake worker; false where there is none to post to. */
  private postBake(): boolean {
    if (!this._asyncBake || typeof Worker === 'undefined') return false;
    if (!this._bakeWorker) {
      try {
        this._bakeWorker = new Worker(new URL('./bakeWorker.ts', import.meta.url), { type: 'module' });
      } catch (e) {
        console.warn(`WovenFabricMaterial: no bake worker (${e instanceof Error ? e.message : String(e)}); baking on this thread`);
        return false;
      }
      this._bakeWorker.onmessage = (e: MessageEvent<BakeReply>) => this.bakeArrived(e.data);
      this._bakeWorker.onerror = (e) => {
        e.preventDefault();
        this.bakeFailed(e.message || 'the worker failed to load');
      };
    }
    const job = { id: ++this._bakeIds, params: this._fabric, half: this._bakedHalf };
    this._bakeJob = job;
    this._bakeWorker.postMessage({ id: job.id, params: job.params } satisfies BakeRequest);
    return true;
  }

  private bakeArrived(reply: BakeReply): void {
    const job = this._bakeJob;
    if (!job || reply.id !== job.id) return; // superseded
    if ('error' in reply) {
      this.bakeFailed(reply.error);
      return;
    }
    this._bakeJob = null;
    if (this._aaMode === 'baked' && this.fabricUniforms.fabricBaked0.value) {
      this.bindBaked(bakedTexturesOf(reply.level, job.half), { params: job.params, half: job.half });
    }
    this.settleBake();
    this.dispatchEvent({ type: 'baked' } as never);
  }

  /** The worker failed: say so once, stop using it and bake here. */
  private bakeFailed(message: string): void {
    console.warn(`WovenFabricMaterial: the bake worker failed (${message}); baking on this thread`);
    this._bakeWorker?.terminate();
    this._bakeWorker = null;
    this._asyncBake = false;
    this._bakeJob = null;
    if (this._aaMode === 'baked' && this.fabricUniforms.fabricBaked0.value) {
      this.bindBaked(createBakedTextures(this._fabric, this._bakedHalf), { params: this._fabric, half: this._bakedHalf });
    }
    this.settleBake();
    this.dispatchEvent({ type: 'baked' } as never);
  }

  private settleBake(): void {
    if (this._bakeJob) return;
    const waiters = this._bakeWaiters;
    this._bakeWaiters = [];
    for (const w of waiters) w();
  }

  /** Whether a bake is under way in the worker (asyncBake); the textures bound are the previous bake's. */
  get bakePending(): boolean {
    return this._bakeJob !== null;
  }

  /** Resolves once no bake is under way (at once when none is). */
  whenBaked(): Promise<void> {
    if (!this._bakeJob) return Promise.resolve();
    return new Promise((resolve) => this._bakeWaiters.push(resolve));
  }

  private bakedSlots(): { value: THREE.DataArrayTexture | null }[] {
    const u = this.fabricUniforms;
    return [u.fabricBaked0, u.fabricBaked1, u.fabricBaked2, u.fabricBaked3];
  }

  /** The baked textures bound (null outside the baked mode until it is first chosen); for tests and tools. */
  get bakedTextures(): (THREE.DataArrayTexture | null)[] {
    return this.bakedSlots().map((s) => s.value);
  }

  /** The slices compiled in: footprintSlices in the analytic mode, which alone reads them; else the default. */
  private syncSlicesDefine(): void {
    const n = this._aaMode === 'analytic' ? this._footprintSlices : SHEAR_SLICES;
    if (this.defines!.WEFT_SHEAR_SLICES !== n) {
      this.defines!.WEFT_SHEAR_SLICES = n;
      this.needsUpdate = true;
    }
  }

  get debugView(): DebugView {
    return this._debugView;
  }
  set debugView(view: DebugView) {
    this._debugView = this.setIndexDefine('WEFT_DEBUG_VIEW', 'debugView', debugViews, view);
  }

  /** Set a define to the index of `value` in `choices`; only a real change rebuilds the program. */
  private setIndexDefine<T extends string>(define: string, what: string, choices: readonly T[], value: T): T {
    const index = choices.indexOf(value);
    if (index < 0) throw new RangeError(`WovenFabricMaterial: unknown ${what} "${value}"; choose one of ${choices.join(', ')}`);
    if (this.defines![define] !== index) {
      this.defines![define] = index;
      this.needsUpdate = true;
    }
    return value;
  }

  /** The wash map (seed §5.2), or null; see setWash. */
  get wash(): THREE.Texture | null {
    return this.fabricUniforms.fabricWash.value;
  }

  /**
   * Fade the warp's indigo where a wash map says so (its red channel: 0 raw, 1 fully washed; a
   * colour map's red is its value). `bounds` is the garment's uv range that the texture spans
   * (default 0..1 both ways). null removes the wash. Adding or removing a wash changes a define
   * (one program with, one without); changing the texture or its bounds does not. The texture
   * stays the caller's: dispose() does not free it.
   * @throws RangeError when the bounds are empty or not finite (the material keeps its wash).
   */
  setWash(texture: THREE.Texture | null, bounds: UvBounds = { uMin: 0, uMax: 1, vMin: 0, vMax: 1 }): this {
    const du = bounds.uMax - bounds.uMin;
    const dv = bounds.vMax - bounds.vMin;
    if (![bounds.uMin, bounds.uMax, bounds.vMin, bounds.vMax].every(Number.isFinite) || !(du > 0) || !(dv > 0)) {
      throw new RangeError(`WovenFabricMaterial.setWash: the wash's uv bounds must be finite with uMax > uMin and vMax > vMin, got u ${bounds.uMin}..${bounds.uMax}, v ${bounds.vMin}..${bounds.vMax}`);
    }
    this.fabricUniforms.fabricWash.value = texture;
    this.fabricUniforms.fabricWashTransform.value.set(1 / du, 1 / dv, -bounds.uMin / du, -bounds.vMin / dv);
    this._washBounds = { ...bounds };
    const has = texture !== null;
    const had = this.defines!.WEFT_WASH !== undefined;
    if (has !== had) {
      if (has) this.defines!.WEFT_WASH = '';
      else delete this.defines!.WEFT_WASH;
      this.needsUpdate = true;
    }
    return this;
  }

  /** The current fabric parameters (a validated, frozen-by-convention object). */
  get fabric(): FabricParams {
    return this._fabric;
  }

  /**
   * Change fabric parameters. Everything is a uniform or a texture upload: no recompile.
   * Throws a RangeError naming every bad parameter; the material keeps its previous state then.
   */
  setFabric(overrides: Partial<FabricParams>): this {
    const r = mergeParams(this._fabric, overrides);
    if (!r.ok) throw new RangeError(`WovenFabricMaterial: invalid fabric parameters:\n  ${r.errors.join('\n  ')}`);
    const prev = this._fabric;
    this._fabric = r.params;
    writeFabricUniforms(this.fabricUniforms.fabric.value, r.params);
    this.fabricUniforms.fabricIblRoughness.value = iblRoughness(r.params);
    if (r.params.pattern !== prev.pattern) {
      this.fabricUniforms.fabricWeave.value = updateWeaveTexture(this.fabricUniforms.fabricWeave.value, r.params);
      this.fabricUniforms.fabricWeaveSat.value.dispose();
      this.fabricUniforms.fabricWeaveSat.value = createWeaveSatTexture(r.params);
      this.fabricUniforms.fabricCrimpEnds.value.dispose();
      this.fabricUniforms.fabricCrimpEnds.value = createCrimpEndsTexture(r.params);
    }
    this.syncBaked();
    return this;
  }

  /** The weave-table texture currently bound (exposed for tests and tools). */
  get weaveTexture(): THREE.DataTexture {
    return this.fabricUniforms.fabricWeave.value;
  }

  override onBeforeCompile(shader: THREE.WebGLProgramParametersWithUniforms): void {
    Object.assign(shader.uniforms, this.fabricUniforms);
    shader.vertexShader = shader.vertexShader
      .replace('#include <common>', `#include <common>\n${vertexPars}`)
      .replace('#include <fog_vertex>', vertexMain);
    shader.fragmentShader = shader.fragmentShader
      .replace('#include <opaque_fragment>', debugFragment)
      .replace('#include <lights_physical_pars_fragment>', `#include <lights_physical_pars_fragment>\n${fragmentPars}\n#undef RE_Direct\n#define RE_Direct RE_Direct_WovenFabric`)
      .replace('#include <lights_physical_fragment>', fragmentSetup);
  }

  /**
   * Geometry without a tangent attribute would leave the attribute's value undefined; give it
   * MikkTSpace-style tangents when it can have them, else zeros (the shader then derives the
   * frame from screen-space derivatives). Runs once per geometry.
   */
  override onBeforeRender(renderer: THREE.WebGLRenderer, _s: THREE.Scene, _c: THREE.Camera, geometry: THREE.BufferGeometry): void {
    if (this._aaMode === 'baked') this.checkBakedSupport(renderer);
    if (geometry.attributes.tangent) return;
    const a = geometry.attributes;
    if (geometry.index && a.position && a.normal && a.uv) geometry.computeTangents();
    else geometry.setAttribute('tangent', new THREE.BufferAttribute(new Float32Array(a.position.count * 4), 4));
  }

  /**
   * The baked mode's GPU needs: colour-renderable float textures (EXT_color_buffer_float) for the
   * GPU to build their mip chain; linear filtering of 32-bit floats (OES_texture_float_linear),
   * else half floats. Without the first the material says so once and falls back to the analytic
   * mode, which needs neither.
   */
  private checkBakedSupport(renderer: THREE.WebGLRenderer): void {
    const ext = renderer.extensions;
    if (!ext.has('EXT_color_buffer_float')) {
      console.warn('WovenFabricMaterial: the baked mode needs the WebGL2 extension EXT_color_buffer_float (to mipmap its statistics), which this GPU lacks; using the analytic mode instead.');
      this.aaMode = 'analytic';
      return;
    }
    const half = !ext.has('OES_texture_float_linear');
    if (half !== this._bakedHalf) {
      this._bakedHalf = half;
      this.syncBaked();
    }
  }

  override customProgramCacheKey(): string {
    return `${SHADER_VERSION}:${this._aaMode}:${this._debugView}:${this.defines!.WEFT_SHEAR_SLICES}:${this.wash ? 'wash' : ''}:${this.defines!.WEFT_SHADE_JITTER !== undefined ? 'jitter' : ''}`;
  }

  override copy(source: WovenFabricMaterial): this {
    super.copy(source);
    if (source.isWovenFabricMaterial && this.fabricUniforms) {
      // MeshStandardMaterial.copy resets the defines to its own: without the fabric's (USE_UV
      // among them: it declares the vUv that the fabric reads) a clone's shader would read an
      // undeclared vUv.
      this.defines = { ...source.defines };
      this.fabricUniforms.fabricShadeJitter.value.copy(source.fabricUniforms.fabricShadeJitter.value);
      this._asyncBake = source._asyncBake;
      this.setFabric(source.fabric);
      this.aaMode = source.aaMode;
      this.debugView = source.debugView;
      this.footprintSlices = source.footprintSlices;
      this.setWash(source.wash, source._washBounds);
    }
    return this;
  }

  override dispose(): void {
    this.fabricUniforms.fabricWeave.value.dispose();
    this.fabricUniforms.fabricWeaveSat.value.dispose();
    this.fabricUniforms.fabricNoiseSums.value.dispose();
    this.fabricUniforms.fabricCrimpEnds.value.dispose();
    for (const slot of this.bakedSlots()) {
      slot.value?.dispose();
      slot.value = null;
    }
    this._baked = null;
    this._bakeWorker?.terminate();
    this._bakeWorker = null;
    this._bakeJob = null;
    this.settleBake();
    super.dispose();
  }
}
