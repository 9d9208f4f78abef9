/**
 * Records one frame of three's as a native OpenGL program can replay it (bench/gpu/run.py): the
 * GLSL ES 3.00 each program was compiled from (gl.getShaderSource: what three passed in, not
 * ANGLE's translation), every uniform's value as the program held it at each draw (read back
 * with gl.getUniform right after the draw: what three's refresh actually set), the textures bound
 * to each sampler, the geometry, and the draw state. Nothing is retyped: the native harness draws
 * the very programs the speed bench times.
 *
 * Draws are recorded from Object3D.onAfterRender / onAfterShadow, which three calls right after
 * each draw call, while its program, uniforms and texture bindings are still current.
 */
import * as THREE from 'three';
import type { FabricScene } from '../../three/scenes/index.ts';
import type { WovenFabricMaterial } from '../../three/WovenFabricMaterial.ts';
import { bytesToBase64 } from '../../three/base64.ts';
import type { ExportDraw, ExportDrawState, ExportGeometry, ExportProgram, ExportTexture, ExportUniform, GpuCapture, SpeedVariant } from './speed-api.ts';

/** A variant to capture: its cloth material; ssaa variants supersample `base`'s draws. */
export interface CaptureVariant {
  name: SpeedVariant;
  material: THREE.Material;
  ssaa: number;
  base: SpeedVariant | null;
}

/** GLSL names of the uniform types gl.getActiveUniform reports (WebGL 2). */
const GL_TYPE_NAMES: Readonly<Record<number, string>> = {
  0x1406: 'float', 0x8b50: 'vec2', 0x8b51: 'vec3', 0x8b52: 'vec4',
  0x1404: 'int', 0x8b53: 'ivec2', 0x8b54: 'ivec3', 0x8b55: 'ivec4',
  0x1405: 'uint', 0x8dc6: 'uvec2', 0x8dc7: 'uvec3', 0x8dc8: 'uvec4',
  0x8b56: 'bool', 0x8b57: 'bvec2', 0x8b58: 'bvec3', 0x8b59: 'bvec4',
  0x8b5a: 'mat2', 0x8b5b: 'mat3', 0x8b5c: 'mat4',
  0x8b65: 'mat2x3', 0x8b66: 'mat2x4', 0x8b67: 'mat3x2', 0x8b68: 'mat3x4', 0x8b69: 'mat4x2', 0x8b6a: 'mat4x3',
  0x8b5e: 'sampler2D', 0x8b5f: 'sampler3D', 0x8b60: 'samplerCube', 0x8b62: 'sampler2DShadow',
  0x8dc1: 'sampler2DArray', 0x8dc4: 'sampler2DArrayShadow', 0x8dc5: 'samplerCubeShadow',
  0x8dca: 'isampler2D', 0x8dcb: 'isampler3D', 0x8dcc: 'isamplerCube', 0x8dcf: 'isampler2DArray',
  0x8dd2: 'usampler2D', 0x8dd3: 'usampler3D', 0x8dd4: 'usamplerCube', 0x8dd7: 'usampler2DArray',
};

const DEPTH_FUNCS: Readonly<Record<number, ExportDrawState['depthFunc']>> = {
  0x0200: 'never', 0x0201: 'less', 0x0202: 'equal', 0x0203: 'lequal', 0x0204: 'greater', 0x0205: 'notequal', 0x0206: 'gequal', 0x0207: 'always',
};

function typeName(type: number): string {
  const name = GL_TYPE_NAMES[type];
  if (!name) throw new Error(`gpu capture: uniform type 0x${type.toString(16)} is not known`);
  return name;
}

function isSampler(type: string): boolean {
  return type.includes('sampler');
}

function toBase64(view: ArrayBufferView): string {
  return bytesToBase64(new Uint8Array(view.buffer, view.byteOffset, view.byteLength));
}

/** gl.getUniform's value as flat numbers. */
function flatten(v: unknown): number[] {
  if (typeof v === 'number') return [v];
  if (typeof v === 'boolean') return [v ? 1 : 0];
  if (ArrayBuffer.isView(v)) return Array.from(v as unknown as ArrayLike<number>);
  if (Array.isArray(v)) return v.map((x) => (typeof x === 'boolean' ? (x ? 1 : 0) : Number(x)));
  throw new Error(`gpu capture: unexpected uniform value ${String(v)}`);
}

/** Every uniform of `program` outside uniform blocks, as the program holds it now. */
function readUniforms(gl: WebGL2RenderingContext, program: WebGLProgram): ExportUniform[] {
  const n = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS) as number;
  const indices = Array.from({ length: n }, (_, i) => i);
  const blocks = n ? (gl.getActiveUniforms(program, indices, gl.UNIFORM_BLOCK_INDEX) as number[]) : [];
  const out: ExportUniform[] = [];
  for (const i of indices) {
    if (blocks[i] !== -1) continue;
    const info = gl.getActiveUniform(program, i);
    if (!info) continue;
    const isArray = info.name.endsWith('[0]');
    const base = info.name.slice(0, isArray ? -3 : undefined);
    const value: number[] = [];
    for (let k = 0; k < info.size; k++) {
      const loc = gl.getUniformLocation(program, isArray ? `${base}[${k}]` : info.name);
      value.push(...flatten(loc === null ? 0 : gl.getUniform(program, loc)));
    }
    out.push({ name: info.name, type: typeName(info.type), size: info.size, value });
  }
  return out;
}

function readDrawState(gl: WebGL2RenderingContext): ExportDrawState {
  const vp = gl.getParameter(gl.VIEWPORT) as Int32Array;
  const culling = gl.isEnabled(gl.CULL_FACE);
  const mode = gl.getParameter(gl.CULL_FACE_MODE) as number;
  if (culling && mode === gl.FRONT_AND_BACK) throw new Error('gpu capture: a draw culls both faces');
  return {
    depthTest: gl.isEnabled(gl.DEPTH_TEST),
    depthFunc: DEPTH_FUNCS[gl.getParameter(gl.DEPTH_FUNC) as number] ?? 'lequal',
    depthMask: gl.getParameter(gl.DEPTH_WRITEMASK) as boolean,
    cull: !culling ? 'none' : mode === gl.FRONT ? 'front' : 'back',
    frontFace: (gl.getParameter(gl.FRONT_FACE) as number) === gl.CW ? 'cw' : 'ccw',
    blend: gl.isEnabled(gl.BLEND),
    viewport: [vp[0]!, vp[1]!, vp[2]!, vp[3]!],
  };
}

/** Indices (or vertices) three draws for `geometry` and `group`: its draw range cut to the group. */
function drawRange(geometry: THREE.BufferGeometry, group: { start: number; count: number } | null): { first: number; count: number } {
  const total = geometry.index ? geometry.index.count : geometry.attributes.position!.count;
  let first = Math.max(0, geometry.drawRange.start);
  let end = Math.min(total, first + geometry.drawRange.count);
  if (group && typeof group.start === 'number') {
    first = Math.max(first, group.start);
    end = Math.min(end, group.start + group.count);
  }
  return { first, count: Math.max(0, end - first) };
}

interface TextureRef {
  texture: THREE.Texture;
  gl: WebGLTexture;
}

type PropertiesOf = (object: unknown) => { uniforms?: Record<string, { value: unknown } | undefined>; __webglTexture?: WebGLTexture };

/** Collects programs, geometries and textures by identity while draws are recorded. */
class FrameRecorder {
  readonly programs = new Map<WebGLProgram, ExportProgram>();
  readonly geometries = new Map<THREE.BufferGeometry, ExportGeometry>();
  readonly textures = new Map<WebGLTexture, { id: string; ref: TextureRef | null }>();
  private readonly known = new Map<WebGLTexture, THREE.Texture>();
  private readonly gl: WebGL2RenderingContext;
  private readonly props: PropertiesOf;

  constructor(renderer: THREE.WebGLRenderer) {
    this.gl = renderer.getContext() as WebGL2RenderingContext;
    this.props = (o) => renderer.properties.get(o) as ReturnType<PropertiesOf>;
  }

  private learn(t: THREE.Texture | null | undefined): void {
    if (!t || !t.isTexture) return;
    const glTex = this.props(t).__webglTexture;
    if (glTex) this.known.set(glTex, t);
  }

  /** Learn the shadow maps, which three binds from its light state rather than from a material's uniforms. */
  learnShadowMaps(scene: THREE.Scene): void {
    scene.traverse((o) => {
      const map = (o as THREE.DirectionalLight).shadow?.map;
      if (!(o as THREE.Light).isLight || !map) return;
      this.learn(map.depthTexture);
      this.learn(map.texture);
    });
  }

  /** Learn the GL textures of `material`'s uniforms (three's own: maps, envMap, shadow maps, LUTs, the fabric's). */
  private learnTextures(material: THREE.Material): void {
    const uniforms = this.props(material).uniforms ?? {};
    for (const u of Object.values(uniforms)) {
      const values = Array.isArray(u?.value) ? (u.value as unknown[]) : [u?.value];
      for (const v of values) this.learn(v as THREE.Texture | null | undefined);
    }
  }

  private program(glProgram: WebGLProgram, material: THREE.Material): ExportProgram {
    let p = this.programs.get(glProgram);
    if (p) return p;
    const gl = this.gl;
    const shaders = gl.getAttachedShaders(glProgram) ?? [];
    const source = (type: number) => {
      const s = shaders.find((sh) => gl.getShaderParameter(sh, gl.SHADER_TYPE) === type);
      const src = s ? gl.getShaderSource(s) : null;
      if (!src) throw new Error('gpu capture: a program has no shader source attached');
      return src;
    };
    const nAttr = gl.getProgramParameter(glProgram, gl.ACTIVE_ATTRIBUTES) as number;
    const attributes: ExportProgram['attributes'] = [];
    for (let i = 0; i < nAttr; i++) {
      const a = gl.getActiveAttrib(glProgram, i);
      if (a && !a.name.startsWith('gl_')) attributes.push({ name: a.name, type: typeName(a.type) });
    }
    const fabric = material as WovenFabricMaterial;
    const name = fabric.isWovenFabricMaterial ? `WovenFabricMaterial (aaMode ${fabric.aaMode})` : material.type;
    p = { id: `p${this.programs.size}`, name, vertex: source(gl.VERTEX_SHADER), fragment: source(gl.FRAGMENT_SHADER), attributes };
    this.programs.set(glProgram, p);
    return p;
  }

  private geometry(g: THREE.BufferGeometry): ExportGeometry {
    let e = this.geometries.get(g);
    if (e) return e;
    const attributes: ExportGeometry['attributes'] = {};
    for (const [name, attr] of Object.entries(g.attributes)) {
      const a = attr as THREE.BufferAttribute;
      if (!a.isBufferAttribute) throw new Error(`gpu capture: attribute ${name} of ${g.name || g.uuid} is interleaved`);
      const data = a.array instanceof Float32Array ? a.array : Float32Array.from(a.array as ArrayLike<number>);
      attributes[name] = { components: a.itemSize, data: toBase64(data) };
    }
    const index = g.index;
    e = {
      id: `g${this.geometries.size}`,
      name: g.name || 'geometry',
      attributes,
      vertices: g.attributes.position!.count,
      ...(index
        ? { index: { dtype: index.array instanceof Uint16Array ? ('u2' as const) : ('u4' as const), count: index.count, data: toBase64(index.array instanceof Uint16Array ? index.array : Uint32Array.from(index.array as ArrayLike<number>)) } }
        : {}),
    };
    this.geometries.set(g, e);
    return e;
  }

  private textureId(glTex: WebGLTexture | null, what = ""): string | null {
    if (!glTex) return null;
    let t = this.textures.get(glTex);
    if (!t) {
      const texture = this.known.get(glTex);
      if (!texture) throw new Error(`gpu capture: ${what} is bound to a texture no uniform of the material names`);
      t = { id: `t${this.textures.size}`, ref: { texture, gl: glTex } };
      this.textures.set(glTex, t);
    }
    return t.id;
  }

  /** The texture bound at each sampler's unit (2D, 2D-array and cube textures: all the fabric scenes use). */
  private boundTextures(uniforms: ExportUniform[]): ExportDraw['textures'] {
    const gl = this.gl;
    const saved = gl.getParameter(gl.ACTIVE_TEXTURE) as number;
    const out: ExportDraw['textures'] = [];
    try {
      for (const u of uniforms) {
        if (!isSampler(u.type)) continue;
        const cube = u.type.includes('Cube');
        const array = /^[iu]?sampler2DArray$/.test(u.type);
        if (!cube && !array && !/^[iu]?sampler2D(Shadow)?$/.test(u.type)) throw new Error(`gpu capture: ${u.name} is a ${u.type}; the export handles 2D, 2D-array and cube textures only`);
        const binding = cube ? gl.TEXTURE_BINDING_CUBE_MAP : array ? gl.TEXTURE_BINDING_2D_ARRAY : gl.TEXTURE_BINDING_2D;
        for (const unit of u.value) {
          gl.activeTexture(gl.TEXTURE0 + unit);
          out.push({ unit, texture: this.textureId(gl.getParameter(binding) as WebGLTexture | null, `${u.name} (${u.type})`) });
        }
      }
    } finally {
      // three caches the active unit; leave it as three set it.
      gl.activeTexture(saved);
    }
    return out;
  }

  record(object: THREE.Object3D, geometry: THREE.BufferGeometry, material: THREE.Material, group: unknown): ExportDraw {
    const gl = this.gl;
    const glProgram = gl.getParameter(gl.CURRENT_PROGRAM) as WebGLProgram | null;
    if (!glProgram) throw new Error(`gpu capture: no program after drawing ${object.name}`);
    this.learnTextures(material);
    const uniforms = readUniforms(gl, glProgram);
    return {
      object: object.name || object.type,
      program: this.program(glProgram, material).id,
      geometry: this.geometry(geometry).id,
      ...drawRange(geometry, group as { start: number; count: number } | null),
      state: readDrawState(gl),
      uniforms,
      textures: this.boundTextures(uniforms),
    };
  }

  /** One level (and cube face) of a colour texture through a temporary framebuffer, as half floats. */
  private readLevel(glTex: WebGLTexture, faceTarget: number, level: number, width: number, height: number): Uint16Array {
    const gl = this.gl;
    const fb = gl.createFramebuffer();
    try {
      gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, faceTarget, glTex, level);
      if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error('gpu capture: cannot read a render-target texture back');
      const px = new Float32Array(width * height * 4);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, px);
      const half = new Uint16Array(px.length);
      for (let i = 0; i < px.length; i++) half[i] = THREE.DataUtils.toHalfFloat(px[i]!);
      return half;
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.deleteFramebuffer(fb);
    }
  }

  /** A rendered texture (three's PMREM cube map, a 2D render target): every level and face, RGBA half float. */
  private readRendered(ref: TextureRef, cube: boolean, width: number, height: number, levels: number): string {
    const gl = this.gl;
    const parts: Uint16Array[] = [];
    for (let level = 0; level < levels; level++) {
      const w = Math.max(1, width >> level);
      const h = Math.max(1, height >> level);
      if (cube) for (let face = 0; face < 6; face++) parts.push(this.readLevel(ref.gl, gl.TEXTURE_CUBE_MAP_POSITIVE_X + face, level, w, h));
      else parts.push(this.readLevel(ref.gl, gl.TEXTURE_2D, level, w, h));
    }
    const all = new Uint16Array(parts.reduce((n, p) => n + p.length, 0));
    let o = 0;
    for (const p of parts) {
      all.set(p, o);
      o += p.length;
    }
    return toBase64(all);
  }

  /** Every texture seen, with its texels (DataTextures as stored; rendered ones read back as half floats). */
  exportTextures(): ExportTexture[] {
    const out: ExportTexture[] = [];
    for (const { id, ref } of this.textures.values()) {
      if (!ref) continue;
      const t = ref.texture;
      const cube = (t as THREE.CubeTexture).isCubeTexture === true;
      const array = (t as THREE.DataArrayTexture).isDataArrayTexture === true;
      const image = (cube ? (t.image as Array<{ width: number; height: number }>)[0] : t.image) as { width: number; height: number; depth?: number; data?: ArrayBufferView };
      const levels = Math.max(1, t.mipmaps?.length ?? 0);
      const common = {
        id,
        name: t.name || 'texture',
        target: cube ? ('cube' as const) : array ? ('2d_array' as const) : ('2d' as const),
        width: image.width,
        height: image.height,
        levels,
        minFilter: minFilterName(t.minFilter, levels),
        magFilter: t.magFilter === THREE.NearestFilter ? ('nearest' as const) : ('linear' as const),
        wrap: [wrapName(t.wrapS), wrapName(t.wrapT)] as ExportTexture['wrap'],
      };
      if ((t as THREE.DepthTexture).isDepthTexture) {
        out.push({ ...common, levels: 1, components: 1, dtype: 'f4', integer: false, role: 'shadow' });
      } else if (array && image.data && ArrayBuffer.isView(image.data)) {
        // Level 0 of every layer as stored; the GPU built the rest (generateMipmap), as the harness does.
        out.push({ ...common, levels: 1, layers: image.depth ?? 1, generateMipmaps: t.generateMipmaps, minFilter: t.generateMipmaps ? 'linear_mipmap_linear' : common.minFilter, ...texelLayout(t), role: 'data', data: toBase64(image.data) });
      } else if (!cube && !array && image.data && ArrayBuffer.isView(image.data)) {
        out.push({ ...common, levels: 1, ...texelLayout(t), role: 'data', data: toBase64(image.data) });
      } else {
        out.push({ ...common, components: 4, dtype: 'f2', integer: false, role: 'data', data: this.readRendered(ref, cube, image.width, image.height, levels) });
      }
    }
    return out;
  }

  /** The id of a recorded texture. */
  idOf(texture: THREE.Texture): string | null {
    const glTex = this.props(texture).__webglTexture;
    return glTex ? (this.textures.get(glTex)?.id ?? null) : null;
  }
}

function minFilterName(f: THREE.TextureFilter, levels: number): ExportTexture['minFilter'] {
  if (f === THREE.NearestFilter) return 'nearest';
  return levels > 1 && f !== THREE.LinearFilter ? 'linear_mipmap_linear' : 'linear';
}

function wrapName(w: THREE.Wrapping): ExportTexture['wrap'][0] {
  return w === THREE.RepeatWrapping ? 'repeat' : w === THREE.MirroredRepeatWrapping ? 'mirror' : 'clamp';
}

/** Components, dtype and integer-ness of a DataTexture's texels. */
function texelLayout(t: THREE.Texture): Pick<ExportTexture, 'components' | 'dtype' | 'integer'> {
  const components: Partial<Record<THREE.AnyPixelFormat, number>> = {
    [THREE.RGBAFormat]: 4, [THREE.RGBAIntegerFormat]: 4, [THREE.RGFormat]: 2, [THREE.RGIntegerFormat]: 2, [THREE.RedFormat]: 1, [THREE.RedIntegerFormat]: 1,
  };
  const dtypes: Partial<Record<THREE.TextureDataType, ExportTexture['dtype']>> = {
    [THREE.UnsignedByteType]: 'u1', [THREE.UnsignedShortType]: 'u2', [THREE.UnsignedIntType]: 'u4', [THREE.HalfFloatType]: 'f2', [THREE.FloatType]: 'f4',
  };
  const c = components[t.format];
  const dtype = dtypes[t.type];
  if (!c || !dtype) throw new Error(`gpu capture: texture ${t.name} has format ${t.format} / type ${t.type}, which the export does not handle`);
  const integer = t.format === THREE.RGBAIntegerFormat || t.format === THREE.RGIntegerFormat || t.format === THREE.RedIntegerFormat;
  return { components: c, dtype, integer };
}

/** The shadow-casting light's depth map (the fabric scenes have one: the directional "sun"). */
function shadowDepthTexture(scene: THREE.Scene): THREE.Texture | null {
  let tex: THREE.Texture | null = null;
  scene.traverse((o) => {
    const light = o as THREE.DirectionalLight;
    if (light.isDirectionalLight && light.castShadow && light.shadow.map?.depthTexture) tex = light.shadow.map.depthTexture;
  });
  return tex;
}

/**
 * Draw one frame of every variant (the shadow map with the first) and record it. The image of
 * each direct variant is read from the canvas for comparison with the native replay. Leaves the
 * renderer's GL state reset (the texture read-back binds framebuffers behind three's back).
 */
export function captureFrame(renderer: THREE.WebGLRenderer, built: FabricScene, variants: CaptureVariant[]): GpuCapture {
  const { scene, camera, mesh } = built;
  const recorder = new FrameRecorder(renderer);
  const gl = renderer.getContext() as WebGL2RenderingContext;
  let main: ExportDraw[] = [];
  const shadowDraws: ExportDraw[] = [];
  const hooked: Array<{ o: THREE.Object3D; after: THREE.Object3D['onAfterRender']; shadow: THREE.Object3D['onAfterShadow'] }> = [];
  scene.traverse((o) => {
    if (!(o as THREE.Mesh).isMesh) return;
    hooked.push({ o, after: o.onAfterRender, shadow: o.onAfterShadow });
    o.onAfterRender = (_r, _s, _c, geometry, material, group) => {
      recorder.learnShadowMaps(scene); // the shadow pass has run by now
      main.push(recorder.record(o, geometry, material, group));
    };
    o.onAfterShadow = (_r, _o, _c, _sc, geometry, depthMaterial, group) => void shadowDraws.push(recorder.record(o, geometry, depthMaterial, group));
  });
  // ssaa variants replay their base's draws: make sure it is captured.
  const direct = variants.filter((v) => v.ssaa === 1);
  for (const v of variants) {
    if (v.base && !direct.some((d) => d.name === v.base)) direct.push({ name: v.base, material: v.material, ssaa: 1, base: null });
  }
  const captured = new Map<SpeedVariant, ExportDraw[]>();
  const images: GpuCapture['images'] = {};
  let clearColor: GpuCapture['clearColor'] = [0, 0, 0, 1];
  try {
    direct.forEach((v, i) => {
      main = [];
      mesh.material = v.material;
      renderer.shadowMap.needsUpdate = i === 0;
      renderer.setRenderTarget(null);
      renderer.render(scene, camera);
      captured.set(v.name, main);
      images[v.name] = renderer.domElement.toDataURL('image/png').replace(/^data:image\/png;base64,/, '');
      clearColor = Array.from(gl.getParameter(gl.COLOR_CLEAR_VALUE) as Float32Array) as GpuCapture['clearColor'];
    });
  } finally {
    for (const h of hooked) {
      h.o.onAfterRender = h.after;
      h.o.onAfterShadow = h.shadow;
    }
  }
  const depth = shadowDepthTexture(scene);
  const textures = recorder.exportTextures();
  renderer.resetState();
  const shadowId = depth ? recorder.idOf(depth) : null;
  const shadowTex = textures.find((t) => t.id === shadowId);
  return {
    width: renderer.domElement.width,
    height: renderer.domElement.height,
    clearColor,
    programs: [...recorder.programs.values()],
    textures,
    geometries: [...recorder.geometries.values()],
    shadow: shadowTex && shadowDraws.length ? { texture: shadowTex.id, width: shadowTex.width, height: shadowTex.height, draws: shadowDraws } : null,
    variants: [
      ...direct.map((v) => ({ name: v.name, draws: captured.get(v.name)! })),
      ...variants.filter((v) => v.base).map((v) => ({ name: v.name, supersample: v.base!, ssaa: v.ssaa })),
    ],
    images,
  };
}
