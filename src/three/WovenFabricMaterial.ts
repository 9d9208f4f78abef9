// WovenFabricMaterial: the fabric model (src/model, GLSL twin in src/shaders) as a three.js
// material that behaves like the built-in ones.
//
// It extends MeshStandardMaterial and swaps three's physical shading for the fabric's inside the
// standard program, the way three's own chunks are meant to be replaced (the fabric's chunks are
// in src/shaders/chunks): everything else (all light types and their shadows, PMREM environment
// maps and scene.environment, fog, tone mapping, output colour space, clipping, skinning,
// logarithmic depth) is three's code, untouched.
//
//  - Direct lights: RE_Direct is redefined to RE_Direct_WovenFabric, which evaluates the fabric's
//    Ashikhmin-Shirley BRDF in the cloth frame, exactly like the reference model.
//  - Image-based and hemisphere light: three's physical IBL with the perturbed yarn normal, the
//    yarn's diffuse colour, and one isotropic roughness per material derived from the exponents
//    (iblRoughness); the yarn occlusion scales its specular like the direct specular's.
//
// Every fabric parameter is a uniform (or the weave texture): changing one never recompiles. The
// anti-aliasing mode, the debug view, the footprint's slices, a wash and the shading jitter are
// defines (one program each); the baked mode's bakes off the main thread are BakeJobs'. Where the
// GPU cannot run a mode (a program that fails to compile, src/three/shaderFallback.ts; no float
// render targets; textures over MAX_TEXTURE_SIZE) the material says so and steps down to a
// simpler one at its next draw.
import * as THREE from 'three';
import {
  aaModes, DEFAULT_FOOTPRINT_FILTER, defaultParams, FOOTPRINT_FILTER_CHOICES, FOOTPRINT_SLICE_CHOICES, isAaMode, isFootprintFilter, isFootprintSlices, mergeParams, sameBakedInputs,
  SHEAR_SLICES, type AaMode, type FabricParams, type FootprintFilter, type FootprintSlices, type UvBounds,
} from '../model/index.ts';
import { resolveFabricChunks } from '../shaders/chunks/index.ts';
import { aaModeDefines } from '../shaders/modes.glsl.ts';
import { BakeJobs, type BakedInputs } from './bakeJobs.ts';
import { setDefine, setDefines } from './defines.ts';
import {
  createFabricUniformStruct,
  bakedTexturesOf,
  createBakedTextures,
  createCrimpEndsTexture,
  createNoisePrefixTexture,
  createWeaveSatTexture,
  iblRoughness,
  updateThreadColourTexture,
  updateWeaveTexture,
  writeFabricUniforms,
  type FabricUniformStruct,
} from './fabricUniforms.ts';
import { attachShadingJitter } from './shadingJitter.ts';
import { shaderProgramFailed } from './shaderFallback.ts';
import { BoundWash } from './washTexture.ts';

/** The anti-aliasing modes (src/model/modes.ts, aaModeSpecs: what each is, its label and summary). */
export { aaModes, aaModeSpecs, type AaMode, type AaModeSpec } from '../model/index.ts';

/** Debug views (a define): `lod` paints the LOD level / footprint per pixel (the seed's Fig. 4). */
export const debugViews = ['none', 'lod'] as const;
export type DebugView = (typeof debugViews)[number];

export interface WovenFabricMaterialParameters extends THREE.MeshStandardMaterialParameters {
  /** Fabric parameters (validated); missing keys take the schema's defaults. */
  fabric?: Partial<FabricParams>;
  /** Anti-aliasing mode (aaModes; default 'none'). */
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
   * What the analytic mode averages a pixel over (FOOTPRINT_FILTER_CHOICES): 'box' (default), the
   * footprint alone, with the box filter's moiré arcs where a pixel spans about one thread;
   * 'lowPass', the footprint and the footprint twice as large, weighted one half each, a low-pass
   * about a pixel wide that keeps most of the arcs away at some cost (docs/MODEL.md, "The
   * footprint filter").
   */
  footprintFilter?: FootprintFilter;
  /**
   * Bake the baked mode's statistics in a Web Worker when the pattern or yarn geometry changes
   * (default false: on the calling thread, at once, as tests and the CLI want). The material
   * keeps drawing with the previous bake meanwhile and swaps the new one in when it arrives
   * (`bakePending`, `whenBaked()`, a 'baked' event). The first bake, and any bake where Worker is
   * missing or fails, runs on the calling thread.
   */
  asyncBake?: boolean;
}

export type { FootprintFilter, FootprintSlices };

/** Version of the injected shader code; part of the program cache key. */
const SHADER_VERSION = 'weft-fabric-3';

/**
 * The parameters that the thread-colour texture depends on (threadColourTable): the sequences,
 * the base colours, and the pattern (whose shares weight the colour tables). A change of any of
 * them re-uploads the texture; nothing is re-baked.
 */
const THREAD_COLOUR_INPUTS = ['pattern', 'warpColours', 'weftColours', 'warpDiffuse', 'warpSpecular', 'weftDiffuse', 'weftSpecular'] as const;

/**
 * The simpler mode a material steps down to when its program fails on the GPU (src/three/
 * shaderFallback.ts): the seed's LOD, which reads the weave table alone, then no filtering.
 */
const SHADER_FALLBACK: Record<AaMode, AaMode | null> = { none: null, lod: 'none', prefilter: 'lod', 'lod+prefilter': 'lod', analytic: 'lod', baked: 'lod' };

/** The mode the analytic and baked modes step down to when the weave's summed-area table exceeds MAX_TEXTURE_SIZE: the seed's method, which does not read it. */
const LARGE_WEAVE_FALLBACK: AaMode = 'lod+prefilter';

/** The error for fabric parameters the schema refused: every bad field, one a line. */
function invalidFabric(errors: readonly string[]): RangeError {
  return new RangeError(`WovenFabricMaterial: invalid fabric parameters:\n  ${errors.join('\n  ')}`);
}

/** A texture's size in texels (its image's). */
function textureSize(t: THREE.Texture): { width: number; height: number } {
  return t.image as { width: number; height: number };
}

export class WovenFabricMaterial extends THREE.MeshStandardMaterial {
  readonly isWovenFabricMaterial = true;

  private _fabric: FabricParams;
  private readonly fabricUniforms: {
    fabric: { value: FabricUniformStruct };
    fabricWeave: { value: THREE.DataTexture };
    fabricWeaveSat: { value: THREE.DataTexture };
    fabricNoiseSums: { value: THREE.DataTexture };
    fabricCrimpEnds: { value: THREE.DataTexture };
    fabricThreadColours: { value: THREE.DataTexture };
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
  private _footprintFilter: FootprintFilter = DEFAULT_FOOTPRINT_FILTER;
  /** What the baked textures were made from, and whether as half floats. */
  private _baked: BakedInputs | null = null;
  private _bakedHalf = false;
  private readonly bakes: BakeJobs;
  /** The caller's wash (setWash) as bound: itself, or a copy scaled to the GPU's MAX_TEXTURE_SIZE. */
  private readonly boundWash: BoundWash;
  /** The MAX_TEXTURE_SIZE whose overruns were last reported (each is said once per limit and fabric). */
  private reportedLimit: { maxSize: number; fabric: FabricParams } | null = null;

  constructor(parameters: WovenFabricMaterialParameters = {}) {
    const { fabric, aaMode, debugView, footprintSlices, footprintFilter, asyncBake, ...standard } = parameters;
    super();
    // What the worker's bakes do here: bind what arrives (or, when the worker failed, bake here)
    // while the baked mode is on, then tell the listeners.
    this.bakes = new BakeJobs(asyncBake === true, {
      arrived: (level, inputs) => {
        if (this.bakedBound) this.bindBaked(bakedTexturesOf(level, inputs.half), inputs);
      },
      failed: () => {
        if (this.bakedBound) this.bakeHere();
      },
      settled: () => this.dispatchEvent({ type: 'baked' } as never),
    });
    // Checked as setFabric's overrides are: a value that is no object of parameters (a string, a
    // number) is refused, not spread into unknown keys or into nothing.
    const initial = mergeParams(defaultParams(), fabric ?? {});
    if (!initial.ok) throw invalidFabric(initial.errors);
    const params = initial.params;
    this._fabric = params;
    const struct = createFabricUniformStruct();
    writeFabricUniforms(struct, params);
    this.fabricUniforms = {
      fabric: { value: struct },
      fabricWeave: { value: updateWeaveTexture(null, params) },
      fabricWeaveSat: { value: createWeaveSatTexture(params) },
      fabricNoiseSums: { value: createNoisePrefixTexture() },
      fabricCrimpEnds: { value: createCrimpEndsTexture(params) },
      fabricThreadColours: { value: updateThreadColourTexture(null, params) },
      fabricIblRoughness: { value: iblRoughness(params) },
      fabricWash: { value: null },
      fabricWashTransform: { value: new THREE.Vector4(1, 1, 0, 0) },
      fabricBaked0: { value: null },
      fabricBaked1: { value: null },
      fabricBaked2: { value: null },
      fabricBaked3: { value: null },
      fabricShadeJitter: attachShadingJitter(this).uniform,
    };
    this.boundWash = new BoundWash(this.fabricUniforms.fabricWash);
    // Standard-material properties that the fabric shading replaces are pinned so that three's
    // bookkeeping (transmission, metalness maps) stays out of the way.
    this.metalness = 0;
    this.roughness = 1;
    this.setValues(standard);
    this.defines = { ...(this.defines ?? {}), USE_UV: '', FABRIC_MATERIAL: '' };
    this.aaMode = aaMode ?? 'none';
    this.debugView = debugView ?? 'none';
    this.footprintSlices = footprintSlices ?? SHEAR_SLICES;
    this.footprintFilter = footprintFilter ?? DEFAULT_FOOTPRINT_FILTER;
  }

  /**
   * The analytic mode's footprint filter (a define, FABRIC_FOOTPRINT_LOW_PASS for 'lowPass': one
   * program per value there; the other modes do not read it).
   */
  get footprintFilter(): FootprintFilter {
    return this._footprintFilter;
  }
  set footprintFilter(f: FootprintFilter) {
    if (!isFootprintFilter(f)) {
      throw new RangeError(`WovenFabricMaterial: footprintFilter must be one of ${FOOTPRINT_FILTER_CHOICES.join(', ')}, got ${JSON.stringify(f)}`);
    }
    this._footprintFilter = f;
    this.syncFootprintDefines();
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
    this.syncFootprintDefines();
  }

  /**
   * The anti-aliasing mode (aaModes); setting it swaps the previous mode's defines for the new
   * one's (src/shaders/modes.glsl.ts: one program per mode).
   * @throws RangeError naming the modes, for any other value (the material keeps its mode).
   */
  get aaMode(): AaMode {
    return this._aaMode;
  }
  set aaMode(mode: AaMode) {
    if (!isAaMode(mode)) throw new RangeError(`WovenFabricMaterial: unknown aaMode "${String(mode)}"; choose one of ${aaModes.join(', ')}`);
    const changes: Record<string, string | number | undefined> = {};
    for (const name of Object.keys(aaModeDefines(this._aaMode))) changes[name] = undefined;
    setDefines(this, Object.assign(changes, aaModeDefines(mode)));
    this._aaMode = mode;
    this.syncFootprintDefines();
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
    const job = this.bakes.posted;
    if (job && job.half === this._bakedHalf && sameBakedInputs(job.params, this._fabric)) return;
    if (b && u.fabricBaked0.value && b.half === this._bakedHalf && sameBakedInputs(b.params, this._fabric)) {
      this.bakes.drop(); // back to what is bound: a bake still under way is dropped when it arrives
      return;
    }
    if (u.fabricBaked0.value && this.bakes.post({ params: this._fabric, half: this._bakedHalf })) return;
    this.bakeHere();
  }

  /** Whether the baked mode is on with textures bound (what a bake from the worker replaces). */
  private get bakedBound(): boolean {
    return this._aaMode === 'baked' && this.fabricUniforms.fabricBaked0.value !== null;
  }

  /** Bake the current inputs on this thread and bind them. */
  private bakeHere(): void {
    this.bindBaked(createBakedTextures(this._fabric, this._bakedHalf), { params: this._fabric, half: this._bakedHalf });
  }

  private bindBaked(textures: THREE.DataArrayTexture[], baked: BakedInputs): void {
    this.bakedSlots().forEach((slot, k) => {
      slot.value?.dispose();
      slot.value = textures[k]!;
    });
    this._baked = baked;
  }

  /** Whether a bake is under way in the worker (asyncBake); the textures bound are the previous bake's. */
  get bakePending(): boolean {
    return this.bakes.pending;
  }

  /** Resolves once no bake is under way (at once when none is). */
  whenBaked(): Promise<void> {
    return this.bakes.whenDone();
  }

  private bakedSlots(): { value: THREE.DataArrayTexture | null }[] {
    const u = this.fabricUniforms;
    return [u.fabricBaked0, u.fabricBaked1, u.fabricBaked2, u.fabricBaked3];
  }

  /** The baked textures bound (null outside the baked mode until it is first chosen); for tests and tools. */
  get bakedTextures(): (THREE.DataArrayTexture | null)[] {
    return this.bakedSlots().map((s) => s.value);
  }

  /**
   * The slices and footprint filter compiled in (FABRIC_SHEAR_SLICES, FABRIC_FOOTPRINT_LOW_PASS): the
   * material's in the analytic mode, which alone reads them; else the defaults.
   */
  private syncFootprintDefines(): void {
    const analytic = this._aaMode === 'analytic';
    setDefine(this, 'FABRIC_SHEAR_SLICES', analytic ? this._footprintSlices : SHEAR_SLICES);
    setDefine(this, 'FABRIC_FOOTPRINT_LOW_PASS', analytic && this._footprintFilter === 'lowPass' ? '' : undefined);
  }

  /** The debug view; 'lod' sets FABRIC_DEBUG_LOD (one program with, one without). */
  get debugView(): DebugView {
    return this._debugView;
  }
  set debugView(view: DebugView) {
    if (!debugViews.includes(view)) throw new RangeError(`WovenFabricMaterial: unknown debugView "${String(view)}"; choose one of ${debugViews.join(', ')}`);
    this._debugView = view;
    setDefine(this, 'FABRIC_DEBUG_LOD', view === 'lod' ? '' : undefined);
  }

  /** The wash map (seed §5.2), or null; see setWash. */
  get wash(): THREE.Texture | null {
    return this.boundWash.texture;
  }

  /** The garment's uv range that the wash spans (see setWash). */
  get washBounds(): UvBounds {
    return { ...this._washBounds };
  }

  /**
   * Fade the warp's indigo where a wash map says so (its red channel: 0 raw, 1 fully washed; a
   * colour map's red is its value). `bounds` is the garment's uv range that the texture spans
   * (default 0..1 both ways). null removes the wash. Adding or removing a wash changes a define
   * (FABRIC_WASH: one program with, one without); changing the texture or its bounds does not.
   * The texture stays the caller's: dispose() does not free it.
   * @throws RangeError when the bounds are empty or not finite (the material keeps its wash).
   */
  setWash(texture: THREE.Texture | null, bounds: UvBounds = { uMin: 0, uMax: 1, vMin: 0, vMax: 1 }): this {
    const du = bounds.uMax - bounds.uMin;
    const dv = bounds.vMax - bounds.vMin;
    if (![bounds.uMin, bounds.uMax, bounds.vMin, bounds.vMax].every(Number.isFinite) || !(du > 0) || !(dv > 0)) {
      throw new RangeError(`WovenFabricMaterial.setWash: the wash's uv bounds must be finite with uMax > uMin and vMax > vMin, got u ${bounds.uMin}..${bounds.uMax}, v ${bounds.vMin}..${bounds.vMax}`);
    }
    this.boundWash.set(texture);
    this.fabricUniforms.fabricWashTransform.value.set(1 / du, 1 / dv, -bounds.uMin / du, -bounds.vMin / dv);
    this._washBounds = { ...bounds };
    setDefine(this, 'FABRIC_WASH', texture !== null ? '' : undefined);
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
    if (!r.ok) throw invalidFabric(r.errors);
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
    if (THREAD_COLOUR_INPUTS.some((k) => r.params[k] !== prev[k])) {
      this.fabricUniforms.fabricThreadColours.value = updateThreadColourTexture(this.fabricUniforms.fabricThreadColours.value, r.params);
    }
    this.syncBaked();
    return this;
  }

  /** The weave-table texture currently bound (exposed for tests and tools). */
  get weaveTexture(): THREE.DataTexture {
    return this.fabricUniforms.fabricWeave.value;
  }

  /** The fabric's uniforms, and its chunks (src/shaders/chunks) placed in three's standard program. */
  override onBeforeCompile(shader: THREE.WebGLProgramParametersWithUniforms): void {
    Object.assign(shader.uniforms, this.fabricUniforms);
    shader.vertexShader = resolveFabricChunks(
      shader.vertexShader
        .replace('#include <common>', '#include <common>\n#include <fabric_pars_vertex>')
        .replace('#include <fog_vertex>', '#include <fog_vertex>\n#include <fabric_vertex>'),
    );
    shader.fragmentShader = resolveFabricChunks(
      shader.fragmentShader
        .replace('#include <opaque_fragment>', '#include <opaque_fragment>\n#include <fabric_debug_fragment>')
        .replace(
          '#include <lights_physical_pars_fragment>',
          '#include <lights_physical_pars_fragment>\n#include <fabric_pars_fragment>\n#include <fabric_shade_jitter_pars_fragment>\n#include <fabric_lights_pars_fragment>',
        )
        .replace('#include <lights_physical_fragment>', '#include <lights_physical_fragment>\n#include <fabric_frame_fragment>'),
    );
  }

  /**
   * Geometry without a tangent attribute would leave the attribute's value undefined; give it
   * MikkTSpace-style tangents when it can have them, else zeros (the shader then derives the
   * frame from screen-space derivatives). Runs once per geometry.
   */
  override onBeforeRender(renderer: THREE.WebGLRenderer, _s: THREE.Scene, _c: THREE.Camera, geometry: THREE.BufferGeometry): void {
    this.fallBackFromFailedShader(renderer);
    this.checkTextureLimits(renderer);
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

  /**
   * When this material's program failed to compile or link on `renderer` (installShaderFallback
   * reported it), step down to a simpler mode (SHADER_FALLBACK; from 'none', drop the debug view);
   * true when it did. The draw that found the failure was lost; this runs before the next.
   */
  fallBackFromFailedShader(renderer: THREE.WebGLRenderer): boolean {
    if (!shaderProgramFailed(renderer, this)) return false;
    const simpler = SHADER_FALLBACK[this._aaMode];
    if (simpler !== null) {
      this.aaMode = simpler;
      return true;
    }
    if (this._debugView !== 'none') {
      this.debugView = 'none';
      return true;
    }
    return false;
  }

  /**
   * The textures against the GPU's MAX_TEXTURE_SIZE (WebGL 2 promises 2048; patterns are at most
   * 1024 x 1024, wash maps 8192 across): a wash over it is drawn from a copy scaled to fit
   * (BoundWash); a summed-area table over it (2H + 1 rows: a pattern more than 1023 picks
   * high on a 2048 GPU) sends the analytic and baked modes, which read it, to the seed's method;
   * the weave's other tables, which fit on any WebGL 2 GPU, are refused with a message if not.
   */
  private checkTextureLimits(renderer: THREE.WebGLRenderer): void {
    const maxSize = renderer.capabilities.maxTextureSize;
    const fits = (t: THREE.Texture) => textureSize(t).width <= maxSize && textureSize(t).height <= maxSize;
    this.boundWash.fit(maxSize);
    const u = this.fabricUniforms;
    if ((this._aaMode === 'analytic' || this._aaMode === 'baked') && !fits(u.fabricWeaveSat.value)) {
      const sat = textureSize(u.fabricWeaveSat.value);
      console.warn(`WovenFabricMaterial: the ${this._aaMode} mode reads the weave's summed-area table, ${sat.width} x ${sat.height} texels, over this GPU's MAX_TEXTURE_SIZE ${maxSize}; using the seed's '${LARGE_WEAVE_FALLBACK}' mode instead.`);
      this.aaMode = LARGE_WEAVE_FALLBACK;
    }
    const reported = this.reportedLimit;
    if (reported && reported.maxSize === maxSize && reported.fabric === this._fabric) return;
    this.reportedLimit = { maxSize, fabric: this._fabric };
    const tooLarge = [u.fabricWeave.value, u.fabricCrimpEnds.value, u.fabricThreadColours.value].filter((t) => !fits(t));
    if (tooLarge.length > 0) {
      const sizes = tooLarge.map((t) => `${textureSize(t).width} x ${textureSize(t).height}`).join(', ');
      console.error(`WovenFabricMaterial: this fabric needs textures of ${sizes} texels, over this GPU's MAX_TEXTURE_SIZE ${maxSize} (below WebGL 2's 2048); the cloth cannot be drawn right here: use a smaller weave repeat or fewer colour threads.`);
    }
  }

  override customProgramCacheKey(): string {
    return `${SHADER_VERSION}:${this._aaMode}:${this._debugView}:${this.defines!.FABRIC_SHEAR_SLICES}:${this.defines!.FABRIC_FOOTPRINT_LOW_PASS !== undefined ? 'lowPass' : ''}:${this.wash ? 'wash' : ''}:${this.defines!.FABRIC_SHADE_JITTER !== undefined ? 'jitter' : ''}`;
  }

  override copy(source: WovenFabricMaterial): this {
    super.copy(source);
    if (source.isWovenFabricMaterial && this.fabricUniforms) {
      // MeshStandardMaterial.copy resets the defines to its own: without the fabric's (USE_UV
      // among them: it declares the vUv that the fabric reads) a clone's shader would read an
      // undeclared vUv.
      this.defines = { ...source.defines };
      this.fabricUniforms.fabricShadeJitter.value.copy(source.fabricUniforms.fabricShadeJitter.value);
      this.bakes.enabled = source.bakes.enabled;
      this.setFabric(source.fabric);
      this.aaMode = source.aaMode;
      this.debugView = source.debugView;
      this.footprintSlices = source.footprintSlices;
      this.footprintFilter = source.footprintFilter;
      this.setWash(source.wash, source._washBounds);
    }
    return this;
  }

  override dispose(): void {
    this.fabricUniforms.fabricWeave.value.dispose();
    this.fabricUniforms.fabricWeaveSat.value.dispose();
    this.fabricUniforms.fabricNoiseSums.value.dispose();
    this.fabricUniforms.fabricCrimpEnds.value.dispose();
    this.fabricUniforms.fabricThreadColours.value.dispose();
    this.boundWash.dispose();
    for (const slot of this.bakedSlots()) {
      slot.value?.dispose();
      slot.value = null;
    }
    this._baked = null;
    this.bakes.dispose();
    super.dispose();
  }
}
