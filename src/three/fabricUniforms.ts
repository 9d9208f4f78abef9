// Fabric parameters -> GPU state: the FabricParams uniform struct and the weave-table texture.
// Both are derived from the model (prepareFabric, buildWeaveTable), never retyped.
import * as THREE from 'three';
import { BAKED_CHANNELS, bakeLevel0, buildWeaveTable, fabricBack, fabricStatistics, hexToLinear, noisePrefixTable, packWeaveSat, patternSize, type BakedLevel, type FabricParams, type WeaveTable } from '../model/index.ts';

export interface FabricUniformStruct {
  threadsPerUnit: THREE.Vector2;
  exponentAlong: number;
  exponentAcross: number;
  fresnelF0: number;
  fibresPerYarn: number;
  fibreCurvature: number;
  yarnCurvature: number;
  fibreSlope: number;
  yarnCrimp: number;
  warpDiffuse: THREE.Vector3;
  warpSpecular: THREE.Vector3;
  weftDiffuse: THREE.Vector3;
  weftSpecular: THREE.Vector3;
  noiseAmount: number;
  crimpRampShare: THREE.Vector2;
  crimpRampShareBack: THREE.Vector2;
}

export function createFabricUniformStruct(): FabricUniformStruct {
  return {
    threadsPerUnit: new THREE.Vector2(1, 1),
    exponentAlong: 1,
    exponentAcross: 1,
    fresnelF0: 0.04,
    fibresPerYarn: 1,
    fibreCurvature: 0,
    yarnCurvature: 0,
    fibreSlope: 0,
    yarnCrimp: 0,
    warpDiffuse: new THREE.Vector3(),
    warpSpecular: new THREE.Vector3(),
    weftDiffuse: new THREE.Vector3(),
    weftSpecular: new THREE.Vector3(),
    noiseAmount: 0,
    crimpRampShare: new THREE.Vector2(),
    crimpRampShareBack: new THREE.Vector2(),
  };
}

/** Write params into an existing struct (no allocation beyond the colour conversions). */
export function writeFabricUniforms(u: FabricUniformStruct, p: FabricParams): void {
  u.threadsPerUnit.set(p.threadsPerUnitU, p.threadsPerUnitV);
  u.exponentAlong = p.exponentAlong;
  u.exponentAcross = p.exponentAcross;
  u.fresnelF0 = p.fresnelF0;
  u.fibresPerYarn = p.fibresPerYarn;
  u.fibreCurvature = p.fibreCurvature;
  u.yarnCurvature = p.yarnCurvature;
  u.fibreSlope = p.fibreSlope;
  u.yarnCrimp = p.yarnCrimp;
  u.warpDiffuse.fromArray(hexToLinear(p.warpDiffuse));
  u.warpSpecular.fromArray(hexToLinear(p.warpSpecular));
  u.weftDiffuse.fromArray(hexToLinear(p.weftDiffuse));
  u.weftSpecular.fromArray(hexToLinear(p.weftSpecular));
  u.noiseAmount = p.noiseAmount;
  u.crimpRampShare.fromArray(fabricStatistics(p).crimpRampShare);
  u.crimpRampShareBack.fromArray(fabricStatistics(fabricBack(p)).crimpRampShare);
}

/** A data texture read with texelFetch only: nearest, no mipmaps, rows as given. */
function texelFetchTexture(
  data: Uint16Array | Uint32Array | Float32Array, width: number, height: number,
  format: THREE.PixelFormat, type: THREE.TextureDataType, internalFormat: THREE.PixelFormatGPU,
): THREE.DataTexture {
  const tex = new THREE.DataTexture(data, width, height, format, type);
  tex.internalFormat = internalFormat;
  tex.minFilter = THREE.NearestFilter;
  tex.magFilter = THREE.NearestFilter;
  tex.generateMipmaps = false;
  tex.flipY = false;
  tex.unpackAlignment = 1;
  tex.needsUpdate = true;
  return tex;
}

/**
 * The face's and the back's weave tables stacked in one table of twice the height: face rows
 * first, then the back's (src/shaders/weave.glsl.ts reads the half that gl_FrontFacing picks).
 */
export function stackedWeaveTable(p: FabricParams): WeaveTable {
  const face = buildWeaveTable(p.pattern);
  const back = buildWeaveTable(fabricBack(p).pattern);
  const texels = new Uint16Array(face.texels.length * 2);
  texels.set(face.texels);
  texels.set(back.texels, face.texels.length);
  return { width: face.width, height: face.height * 2, texels };
}

/** A (stacked) weave table as an RGBA16UI texture, one texel a cell, sampled with texelFetch. */
export function createWeaveTexture(table: WeaveTable): THREE.DataTexture {
  return texelFetchTexture(table.texels, table.width, table.height, THREE.RGBAIntegerFormat, THREE.UnsignedShortType, 'RGBA16UI');
}

/** Upload a pattern: reuse the texture's storage when the size is unchanged, else make a new one. */
export function updateWeaveTexture(tex: THREE.DataTexture | null, p: FabricParams): THREE.DataTexture {
  const table = stackedWeaveTable(p);
  if (tex && tex.image.width === table.width && tex.image.height === table.height) {
    (tex.image.data as Uint16Array).set(table.texels);
    tex.needsUpdate = true;
    return tex;
  }
  tex?.dispose();
  return createWeaveTexture(table);
}

/**
 * Roughness for image-based lighting. The Ashikhmin-Shirley lobe has slope variances 1/x and 1/y
 * (shared/reference/PREFILTER_NOTES.md, section 1); IBL gets one isotropic lobe with their mean
 * variance, mapped to Beckmann alpha^2 = 2 / (e + 2) and three's roughness = sqrt(alpha).
 */
export function iblRoughness(p: FabricParams): number {
  const e = 2 / (1 / p.exponentAlong + 1 / p.exponentAcross);
  return Math.min(Math.max(Math.pow(2 / (e + 2), 0.25), 0.045), 1);
}

/**
 * The pattern's summed-area table (src/model/filtered.ts buildWeaveSat) as an RGBA32UI texture of
 * W x (2 H + 1), packed for the shader's corner lookups (packWeaveSat).
 */
export function createWeaveSatTexture(p: FabricParams): THREE.DataTexture {
  const { width, height } = patternSize(p.pattern);
  const packed = packWeaveSat(fabricStatistics(p).sat, width, height);
  return texelFetchTexture(packed, width, 2 * height + 1, THREE.RGBAIntegerFormat, THREE.UnsignedIntType, 'RGBA32UI');
}

/**
 * The running sums of the per-yarn noise (src/model/filtered.ts noisePrefixTable) as an R32F
 * texture, read with texelFetch. The same for every fabric: noiseAmount scales it in the shader.
 */
export function createNoisePrefixTexture(): THREE.DataTexture {
  const t = noisePrefixTable();
  return texelFetchTexture(t.data, t.width, t.height, THREE.RedFormat, THREE.FloatType, 'R32F');
}

/**
 * Where the pattern's floats end, per column and row (src/model/filtered.ts fabricStatistics
 * crimpEnds), as an RG32F texture of W + H texels a row, read with texelFetch: the face's in row
 * 0, the back's in row 1.
 */
export function createCrimpEndsTexture(p: FabricParams): THREE.DataTexture {
  const face = fabricStatistics(p).crimpEnds;
  const back = fabricStatistics(fabricBack(p)).crimpEnds;
  const data = new Float32Array(face.length * 2);
  data.set(face);
  data.set(back, face.length);
  return texelFetchTexture(data, face.length / 2, 2, THREE.RGFormat, THREE.FloatType, 'RG32F');
}

/** Textures of the baked mode (src/model/baked.ts): four RGBA channels each. */
export const BAKED_TEXTURES = BAKED_CHANNELS / 4;

/**
 * The baked mode's statistics (bakeFabricStatistics) as BAKED_TEXTURES RGBA 2D-array textures of
 * two layers (the face, the back), texture k holding channels 4k to 4k + 3. Level 0 is uploaded;
 * the GPU builds the mip chain (generateMipmap: a 2 x 2 box filter on these power-of-two sizes,
 * as bakedMipChain), which needs a colour-renderable format (EXT_color_buffer_float). RGBA32F by
 * default, which linear filtering needs OES_texture_float_linear for; `half` gives RGBA16F,
 * filterable everywhere, whose 11-bit mantissa leaves the moments' variances an absolute error
 * near 1e-4 (the material picks it where the extension is missing).
 */
export function createBakedTextures(p: FabricParams, half = false): THREE.DataArrayTexture[] {
  // Level 0 alone, not kept: the GPU builds the chain, and the material keeps the textures.
  return bakedTexturesOf(bakeLevel0(p), half);
}

/** The four textures of a baked level 0 (bakeLevel0's, made here or in the bake worker). */
export function bakedTexturesOf(level0: BakedLevel, half = false): THREE.DataArrayTexture[] {
  const texels = level0.width * level0.height * 2;
  const out: THREE.DataArrayTexture[] = [];
  for (let k = 0; k < BAKED_TEXTURES; k++) {
    const data = half ? new Uint16Array(texels * 4) : new Float32Array(texels * 4);
    for (let i = 0; i < texels; i++) {
      for (let c = 0; c < 4; c++) {
        const v = level0.data[i * BAKED_CHANNELS + 4 * k + c];
        data[i * 4 + c] = half ? THREE.DataUtils.toHalfFloat(v) : v;
      }
    }
    const tex = new THREE.DataArrayTexture(data, level0.width, level0.height, 2);
    tex.format = THREE.RGBAFormat;
    tex.type = half ? THREE.HalfFloatType : THREE.FloatType;
    tex.internalFormat = half ? 'RGBA16F' : 'RGBA32F';
    tex.wrapS = THREE.RepeatWrapping;
    tex.wrapT = THREE.RepeatWrapping;
    tex.minFilter = THREE.LinearMipmapLinearFilter;
    tex.magFilter = THREE.LinearFilter;
    tex.generateMipmaps = true;
    tex.flipY = false;
    tex.unpackAlignment = 1;
    tex.needsUpdate = true;
    out.push(tex);
  }
  return out;
}
