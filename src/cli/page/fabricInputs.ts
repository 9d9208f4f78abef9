/**
 * The fabric page scene's file inputs (FabricRenderParams in api.ts): an explicit wash map and a
 * garment file, sent by `weft render --wash file.png` / `--garment file.glb`.
 */
import type { GarmentFileJson, WashMapJson } from './api.ts';
import { checkUvBounds, type WashMap } from '../../model/wash.ts';
import { scaleWash } from '../../model/washImage.ts';
import { loadGarment, type Garment } from '../../three/garment.ts';

function fromBase64(text: string): Uint8Array {
  return Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
}

/** The wash map of WashMapJson, scaled by its strength; throws when its size and data disagree. */
export function washMapFromJson(w: WashMapJson): WashMap {
  const bytes = fromBase64(w.data);
  const { width, height } = w;
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1 || bytes.length !== width * height) {
    throw new RangeError(`wash map: a ${width} x ${height} map needs ${width * height} values, got ${bytes.length}`);
  }
  checkUvBounds(w.bounds, 'wash map');
  return scaleWash({ width, height, data: Float32Array.from(bytes, (b) => b / 255), bounds: w.bounds }, w.strength ?? 1);
}

/** The bytes of GarmentFileJson: fetched from its URL, or decoded from base64. */
async function garmentBytes(g: GarmentFileJson): Promise<Uint8Array> {
  if (g.url !== undefined) {
    const response = await fetch(g.url);
    if (!response.ok) throw new Error(`garment ${g.fileName}: the page could not fetch it (HTTP ${response.status})`);
    return new Uint8Array(await response.arrayBuffer());
  }
  if (g.base64 !== undefined) return fromBase64(g.base64);
  throw new Error(`garment ${g.fileName}: neither its contents (base64) nor a URL was given`);
}

/** Loads the garment of GarmentFileJson (throws GarmentError for a file Weft cannot use). */
export async function loadGarmentFile(g: GarmentFileJson): Promise<Garment> {
  return loadGarment(await garmentBytes(g), g.fileName, { ...(g.up ? { up: g.up } : {}), ...(g.units ? { units: g.units } : {}) });
}
