// Wash maps (src/model/wash.ts) as textures for WovenFabricMaterial.setWash, and the material's
// wash as bound to its shader: the texture, or a copy scaled to fit a GPU whose MAX_TEXTURE_SIZE
// is smaller than the map.
import * as THREE from 'three';
import type { WashMap } from '../model/wash.ts';

/**
 * A wash map as an R8 texture (filterable everywhere, unlike float), bottom row first as WebGL
 * wants it (the map's rows run top to bottom like an image), linearly filtered with mipmaps so a
 * far garment sees the wash averaged like the weave.
 */
export function createWashTexture(map: WashMap): THREE.DataTexture {
  const { width, height } = map;
  const data = new Uint8Array(width * height);
  for (let y = 0; y < height; y++) {
    const src = (height - 1 - y) * width;
    for (let x = 0; x < width; x++) data[y * width + x] = Math.round(255 * Math.min(Math.max(map.data[src + x], 0), 1));
  }
  const tex = new THREE.DataTexture(data, width, height, THREE.RedFormat, THREE.UnsignedByteType);
  tex.minFilter = THREE.LinearMipmapLinearFilter;
  tex.magFilter = THREE.LinearFilter;
  tex.generateMipmaps = true;
  tex.wrapS = THREE.ClampToEdgeWrapping;
  tex.wrapT = THREE.ClampToEdgeWrapping;
  tex.unpackAlignment = 1;
  tex.needsUpdate = true;
  return tex;
}

/**
 * A copy of a wash texture made by createWashTexture, box-filtered down to at most `maxSize` texels
 * a side (a GPU's MAX_TEXTURE_SIZE: a wash map may be up to WASH_MAX_SIZE = 8192 across, WebGL 2
 * promises 2048), with its sampling settings; null where it fits already or is not such a texture
 * (an image texture: three scales those itself).
 */
export function fitWashTexture(tex: THREE.Texture, maxSize: number): THREE.DataTexture | null {
  const image = tex.image as { width?: number; height?: number; data?: unknown } | null;
  const { width = 0, height = 0, data } = image ?? {};
  if (!(tex as THREE.DataTexture).isDataTexture || !(data instanceof Uint8Array) || data.length !== width * height) return null;
  if (width <= maxSize && height <= maxSize) return null;
  const scale = Math.max(width, height) / maxSize;
  const w = Math.max(1, Math.min(maxSize, Math.round(width / scale)));
  const h = Math.max(1, Math.min(maxSize, Math.round(height / scale)));
  const out = new Uint8Array(w * h);
  for (let y = 0; y < h; y++) {
    const y0 = Math.floor((y * height) / h);
    const y1 = Math.max(y0 + 1, Math.floor(((y + 1) * height) / h));
    for (let x = 0; x < w; x++) {
      const x0 = Math.floor((x * width) / w);
      const x1 = Math.max(x0 + 1, Math.floor(((x + 1) * width) / w));
      let sum = 0;
      for (let j = y0; j < y1; j++) for (let i = x0; i < x1; i++) sum += data[j * width + i]!;
      out[y * w + x] = Math.round(sum / ((y1 - y0) * (x1 - x0)));
    }
  }
  const fitted = new THREE.DataTexture(out, w, h, THREE.RedFormat, THREE.UnsignedByteType);
  for (const key of ['minFilter', 'magFilter', 'generateMipmaps', 'wrapS', 'wrapT', 'unpackAlignment', 'flipY'] as const) (fitted as unknown as Record<string, unknown>)[key] = tex[key];
  fitted.needsUpdate = true;
  return fitted;
}

/**
 * A material's wash as its shader reads it (`uniform`): the caller's texture, or where that
 * exceeds the GPU's MAX_TEXTURE_SIZE a copy scaled to fit (fitWashTexture), made once per texture,
 * version and limit and freed with the next wash or dispose(). The caller's texture stays theirs.
 */
export class BoundWash {
  /** The caller's texture (setWash's). */
  texture: THREE.Texture | null = null;
  private fitted: { copy: THREE.DataTexture | null; source: THREE.Texture; version: number; maxSize: number } | null = null;

  constructor(private readonly uniform: { value: THREE.Texture | null }) {}

  set(texture: THREE.Texture | null): void {
    if (texture !== this.texture) this.dropCopy();
    this.texture = texture;
    this.uniform.value = this.fitted?.copy ?? texture;
  }

  /** Bind the texture, or its copy scaled to `maxSize` where it exceeds it (says so once). */
  fit(maxSize: number): void {
    const wash = this.texture;
    if (!wash) return;
    const { width, height } = wash.image as { width: number; height: number };
    const over = width > maxSize || height > maxSize;
    const fitted = this.fitted;
    if (fitted ? fitted.source === wash && fitted.version === wash.version && fitted.maxSize === maxSize : !over) return;
    this.dropCopy();
    const copy = over ? fitWashTexture(wash, maxSize) : null;
    this.fitted = { copy, source: wash, version: wash.version, maxSize };
    this.uniform.value = copy ?? wash;
    if (copy) {
      console.warn(`WovenFabricMaterial: the wash map's ${width} x ${height} texels exceed this GPU's MAX_TEXTURE_SIZE ${maxSize}; drawing it from a copy scaled to ${copy.image.width} x ${copy.image.height}.`);
    } else if (over) {
      console.warn(`WovenFabricMaterial: the wash texture's ${width} x ${height} texels exceed this GPU's MAX_TEXTURE_SIZE ${maxSize}; make it with createWashTexture so that the material can scale it.`);
    }
  }

  dispose(): void {
    this.dropCopy();
  }

  private dropCopy(): void {
    this.fitted?.copy?.dispose();
    this.fitted = null;
    this.uniform.value = this.texture;
  }
}
