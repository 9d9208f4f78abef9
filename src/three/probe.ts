// GPU probe: evaluates a GLSL function of (uv, wi, wo) for a list of cases into a float render
// target and reads the values back, so tests can compare the shader with the float64 reference
// (the twgl/ogl style of WebGL testing). For tests and benches: src/three/testing.ts exports it,
// weft/three does not.
import * as THREE from 'three';
import type { FabricParams } from '../model/index.ts';
import { fabricGlsl } from '../shaders/index.ts';
import { fabricBakedTexturesPars, fabricTexturesPars } from '../shaders/chunks/fabric_pars_fragment.glsl.ts';
import { createBakedTextures, createCrimpEndsTexture, createFabricUniformStruct, createNoisePrefixTexture, createWeaveSatTexture, updateThreadColourTexture, updateWeaveTexture, writeFabricUniforms } from './fabricUniforms.ts';

export interface ProbeCase {
  uv: [number, number];
  wi: [number, number, number];
  wo: [number, number, number];
  /** The pixel footprint (uv derivatives), for the filtered modes; zero when absent. */
  dUVdx?: [number, number];
  dUVdy?: [number, number];
}

/**
 * `body` is the body of `vec3 probe(vec2 uv, vec3 wi, vec3 wo, vec2 dUVdx, vec2 dUVdy)`, with the
 * fabric GLSL, the `fabric` uniform struct and the `fabricWeave` and `fabricWeaveSat` samplers in
 * scope.
 * Returns three floats per case (rgb).
 */
export function runProbe(renderer: THREE.WebGLRenderer, params: FabricParams, cases: ProbeCase[], body: string): Float32Array {
  const gl = renderer.getContext();
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('GPU probe: EXT_color_buffer_float is not available, cannot read float results');
  const n = cases.length;
  const width = Math.min(n, 1024);
  const rows = Math.ceil(n / width);
  // Inputs: four texels per case (uv, wi, wo, footprint), laid out as four bands of `rows` rows.
  const input = new Float32Array(width * rows * 4 * 4);
  cases.forEach((c, k) => {
    const x = k % width;
    const y = Math.floor(k / width);
    const put = (band: number, v: number[]) => input.set([v[0], v[1], v[2] ?? 0, 0], ((band * rows + y) * width + x) * 4);
    put(0, c.uv);
    put(1, c.wi);
    put(2, c.wo);
    const dx = c.dUVdx ?? [0, 0];
    const dy = c.dUVdy ?? [0, 0];
    input.set([dx[0], dx[1], dy[0], dy[1]], ((3 * rows + y) * width + x) * 4);
  });
  const inputTex = new THREE.DataTexture(input, width, rows * 4, THREE.RGBAFormat, THREE.FloatType);
  inputTex.needsUpdate = true;
  const fabric = createFabricUniformStruct();
  writeFabricUniforms(fabric, params);
  const weave = updateWeaveTexture(null, params);
  const sat = createWeaveSatTexture(params);
  const noiseSums = createNoisePrefixTexture();
  const crimpEnds = createCrimpEndsTexture(params);
  const threadColours = updateThreadColourTexture(null, params);
  // The baked mode's textures only for a body that reads them (a bake is tens of milliseconds).
  const baked = /fabricBaked/.test(body) ? createBakedTextures(params) : [];
  const material = probeMaterial(renderer, body);
  Object.assign(material.uniforms, { fabric: { value: fabric }, fabricWeave: { value: weave }, fabricWeaveSat: { value: sat }, fabricNoiseSums: { value: noiseSums }, fabricCrimpEnds: { value: crimpEnds }, fabricThreadColours: { value: threadColours }, fabricBaked0: { value: baked[0] ?? null }, fabricBaked1: { value: baked[1] ?? null }, fabricBaked2: { value: baked[2] ?? null }, fabricBaked3: { value: baked[3] ?? null }, probeInput: { value: inputTex }, probeRows: { value: rows } });
  // One triangle covering the target.
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array([-1, -1, 0, 3, -1, 0, -1, 3, 0]), 3));
  const mesh = new THREE.Mesh(geometry, material);
  mesh.frustumCulled = false;
  const scene = new THREE.Scene();
  scene.add(mesh);
  const camera = new THREE.Camera();
  const target = new THREE.WebGLRenderTarget(width, rows, { type: THREE.FloatType, format: THREE.RGBAFormat, depthBuffer: false });
  const prevTarget = renderer.getRenderTarget();
  try {
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    const out = new Float32Array(width * rows * 4);
    renderer.readRenderTargetPixels(target, 0, 0, width, rows, out);
    const result = new Float32Array(n * 3);
    for (let k = 0; k < n; k++) result.set(out.subarray(k * 4, k * 4 + 3), k * 3);
    return result;
  } finally {
    renderer.setRenderTarget(prevTarget);
    target.dispose();
    geometry.dispose();
    inputTex.dispose();
    weave.dispose();
    sat.dispose();
    noiseSums.dispose();
    for (const t of baked) t.dispose();
    crimpEnds.dispose();
    threadColours.dispose();
  }
}

/** How many probe programs a renderer keeps compiled (the parity tests use a few dozen bodies). */
const PROBE_MATERIALS_KEPT = 48;
const probeMaterials = new WeakMap<THREE.WebGLRenderer, Map<string, THREE.RawShaderMaterial>>();

/**
 * The probe's material for `body`, kept per renderer so that probing the same GLSL again (every
 * preset and mode of a parity test) reuses its compiled program: only the uniforms change.
 */
function probeMaterial(renderer: THREE.WebGLRenderer, body: string): THREE.RawShaderMaterial {
  let kept = probeMaterials.get(renderer);
  if (!kept) probeMaterials.set(renderer, (kept = new Map()));
  const found = kept.get(body);
  if (found) {
    kept.delete(body); // most recently used last
    kept.set(body, found);
    return found;
  }
  const material = new THREE.RawShaderMaterial({
    glslVersion: THREE.GLSL3,
    uniforms: {},
    vertexShader: /* glsl */ `
      in vec3 position;
      void main() { gl_Position = vec4(position.xy, 0.0, 1.0); }`,
    fragmentShader: /* glsl */ `
      precision highp float;
      precision highp int;
      precision highp usampler2D;
      ${fabricGlsl}
      ${fabricTexturesPars}
      ${fabricBakedTexturesPars}
      uniform highp sampler2D probeInput;
      uniform int probeRows;
      out vec4 outColor;
      vec3 probe(vec2 uv, vec3 wi, vec3 wo, vec2 dUVdx, vec2 dUVdy) {
        ${body}
      }
      void main() {
        ivec2 p = ivec2(gl_FragCoord.xy);
        vec2 uv = texelFetch(probeInput, ivec2(p.x, p.y), 0).xy;
        vec3 wi = texelFetch(probeInput, ivec2(p.x, p.y + probeRows), 0).xyz;
        vec3 wo = texelFetch(probeInput, ivec2(p.x, p.y + 2 * probeRows), 0).xyz;
        vec4 fp = texelFetch(probeInput, ivec2(p.x, p.y + 3 * probeRows), 0);
        outColor = vec4(probe(uv, wi, wo, fp.xy, fp.zw), 1.0);
      }`,
    depthTest: false,
    depthWrite: false,
  });
  kept.set(body, material);
  if (kept.size > PROBE_MATERIALS_KEPT) {
    const [oldest, old] = kept.entries().next().value as [string, THREE.RawShaderMaterial];
    kept.delete(oldest);
    old.dispose();
  }
  return material;
}
