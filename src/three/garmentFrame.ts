/**
 * A loaded garment's geometry put in Weft's frame (src/three/garment.ts calls these): y up and
 * metres, and its uvs re-centred for the shader's precision.
 *
 * Units and up axis. glTF is y-up metres by its specification; an OBJ says neither, so unless the
 * caller gives them (`weft render --up`, `--units`), they are guessed, and a guess that changes the
 * geometry comes with a warning saying what was guessed and how to override it:
 * - units from the largest extent of the bounding box in file units: a garment is 0.1 to about
 *   3 m, so up to CM_ABOVE (10) it is metres, up to MM_ABOVE (500) centimetres (0.1 to 5 m), beyond
 *   that millimetres (0.5 m and more). Inches are never guessed (they overlap centimetres);
 * - up axis: y (the OBJ convention, and the default of Blender, Maya, 3ds Max's exporter, ZBrush,
 *   Houdini, Cinema 4D, Marvelous Designer and CLO), unless no such exporter's comment heads the
 *   file and either the garment is much taller in z than in y (z extent > Z_UP_RATIO x y extent,
 *   z the largest) or its warp (the uvs' v direction, which runs down a garment's length) runs
 *   along z rather than y (WARP_Z_RATIO): a simulation or CAD mesh in z-up. A skirt as wide as it
 *   is long has only the warp to tell.
 *
 * Uvs. The shader weaves `fract(uv * threads)` in float32: uvs in the thousands (a uv offset by
 * 1000, a UDIM tile) leave a few bits for the weave and quantize its derivatives. The uvs are
 * shifted by whole uv units (floor of the minimum), which keeps the weave's phase, and a uv island
 * spanning more than MAX_UV_ISLAND_SPAN units (a 100 m piece of cloth at a metre a uv unit: uvs in
 * pixels or centimetres) is warned about, since no shift helps it.
 */
import * as THREE from 'three';
import { formatCount } from '../model/limits.ts';
import type { UvBounds } from '../model/wash.ts';

export const garmentUps = ['y', 'z'] as const;
/** The axis a garment file has up. */
export type GarmentUp = (typeof garmentUps)[number];
export const garmentUnits = ['m', 'cm', 'mm', 'in'] as const;
/** The length a garment file's coordinates count in. */
export type GarmentUnits = (typeof garmentUnits)[number];

export const METRES_PER_UNIT: Readonly<Record<GarmentUnits, number>> = Object.freeze({ m: 1, cm: 0.01, mm: 0.001, in: 0.0254 });
const UNIT_NAMES: Readonly<Record<GarmentUnits, string>> = Object.freeze({ m: 'metres', cm: 'centimetres', mm: 'millimetres', in: 'inches' });

/** Largest extent (file units) above which an OBJ is taken for centimetres. */
export const CM_ABOVE = 10;
/** Largest extent (file units) above which an OBJ is taken for millimetres. */
export const MM_ABOVE = 500;
/** How much taller in z than in y an OBJ must be to be taken for z-up. */
export const Z_UP_RATIO = 1.5;
/** How much more of the warp (area-weighted |dP/dv|) must run along z than along y for z-up. */
export const WARP_Z_RATIO = 2;
/** The uv span of one island (uv units) beyond which the weave loses precision in the shader. */
export const MAX_UV_ISLAND_SPAN = 100;

/** Exporters whose OBJ files are y-up by default, as their header comment names them. */
const Y_UP_EXPORTER = /^#.*\b(blender|maya|3ds ?max|zbrush|houdini|cinema ?4d|marvelous|clo ?3d|clo\b)/im;

export interface GarmentFrameOptions {
  /** The file's up axis; absent: y for glTF, guessed for OBJ. */
  up?: GarmentUp;
  /** The file's units; absent: metres for glTF, guessed for OBJ. */
  units?: GarmentUnits;
}

export interface GarmentFrame {
  up: GarmentUp;
  units: GarmentUnits;
  /** One line each: the guesses that changed the geometry, and how to override them. */
  warnings: string[];
}

/** The comment lines heading an OBJ (before its first statement). */
function headerComments(text: string): string {
  const head = text.slice(0, 4096);
  const firstStatement = head.search(/^\s*[^#\s]/m);
  return firstStatement < 0 ? head : head.slice(0, firstStatement);
}

const fixed = (n: number): string => (n >= 100 ? formatCount(Math.round(n)) : n.toPrecision(3));

/**
 * How much of the warp runs along y and along z: the area-weighted sums of |dP/dv|'s components
 * over the triangles of an indexed `geometry` with positions and uvs.
 */
export function warpAlong(geometry: THREE.BufferGeometry): { y: number; z: number } {
  const p = geometry.getAttribute('position');
  const uv = geometry.getAttribute('uv');
  const index = geometry.getIndex();
  const sum = { y: 0, z: 0 };
  if (!p || !uv || !index) return sum;
  const [a, b, c] = [new THREE.Vector3(), new THREE.Vector3(), new THREE.Vector3()];
  const dPdv = new THREE.Vector3();
  for (let t = 0; t + 2 < index.count; t += 3) {
    const [i, j, k] = [index.getX(t), index.getX(t + 1), index.getX(t + 2)];
    a.fromBufferAttribute(p, i);
    b.fromBufferAttribute(p, j).sub(a);
    c.fromBufferAttribute(p, k).sub(a);
    const du1 = uv.getX(j) - uv.getX(i);
    const dv1 = uv.getY(j) - uv.getY(i);
    const du2 = uv.getX(k) - uv.getX(i);
    const dv2 = uv.getY(k) - uv.getY(i);
    if (du1 * dv2 - du2 * dv1 === 0) continue;
    // dP/dv up to the determinant's scale: (du1 e2 - du2 e1) / det, normalised below.
    dPdv.copy(c).multiplyScalar(du1).addScaledVector(b, -du2);
    const length = dPdv.length();
    if (!(length > 0)) continue;
    const area = a.crossVectors(b, c).length();
    sum.y += (area * Math.abs(dPdv.y)) / length;
    sum.z += (area * Math.abs(dPdv.z)) / length;
  }
  return sum;
}

/**
 * The frame of `geometry` (in file units): the caller's choice, glTF's y-up metres, or for an
 * OBJ (`objText`) the guess the file's doc comment describes.
 */
export function chooseFrame(geometry: THREE.BufferGeometry, fileName: string, objText: string | undefined, opts: GarmentFrameOptions = {}): GarmentFrame {
  const warnings: string[] = [];
  geometry.computeBoundingBox();
  const size = geometry.boundingBox!.getSize(new THREE.Vector3());
  const largest = Math.max(size.x, size.y, size.z);
  let units = opts.units;
  if (!units) {
    units = objText === undefined || largest <= CM_ABOVE ? 'm' : largest <= MM_ABOVE ? 'cm' : 'mm';
    if (units !== 'm') {
      warnings.push(`${fileName}: guessed its units are ${UNIT_NAMES[units]}: it is ${fixed(largest)} units across, too large for a garment in ${units === 'cm' ? 'metres' : 'metres or centimetres'}; --units m|cm|mm|in overrides`);
    }
  }
  let up = opts.up;
  if (!up) {
    const exporter = objText === undefined ? null : Y_UP_EXPORTER.exec(headerComments(objText));
    up = 'y';
    if (objText !== undefined && !exporter) {
      const zTall = size.z > Z_UP_RATIO * size.y && size.z >= largest;
      const warp = zTall ? { y: 0, z: 0 } : warpAlong(geometry);
      const warpZ = warp.z > WARP_Z_RATIO * warp.y;
      if (zTall || warpZ) {
        up = 'z';
        const why = zTall ? `it is ${fixed(size.z)} tall in z and ${fixed(size.y)} in y` : `its warp (the uvs' v) runs along z, ${fixed(warp.z / Math.max(warp.y, 1e-12))} times as much as along y`;
        warnings.push(`${fileName}: guessed it is z-up: ${why}, and no exporter comment says y-up; turned it y-up; --up y|z overrides`);
      }
    }
  }
  return { up, units, warnings };
}

/** Turns `geometry` (in place) from `frame` into y-up metres: positions, normals and tangents. */
export function applyFrame(geometry: THREE.BufferGeometry, frame: Pick<GarmentFrame, 'up' | 'units'>): void {
  const s = METRES_PER_UNIT[frame.units];
  if (frame.up === 'y' && s === 1) return;
  const m = new THREE.Matrix4();
  // z-up to y-up: a rotation of -90 degrees about x, (x, y, z) -> (x, z, -y); no mirror, so the winding stays.
  if (frame.up === 'z') m.set(s, 0, 0, 0, 0, 0, s, 0, 0, -s, 0, 0, 0, 0, 0, 1);
  else m.makeScale(s, s, s);
  geometry.applyMatrix4(m);
  const normal = geometry.getAttribute('normal');
  if (normal) normal.needsUpdate = true;
}

/** The uv range of a geometry's `uv` attribute. */
export function uvBounds(geometry: THREE.BufferGeometry): UvBounds {
  const uv = geometry.getAttribute('uv');
  if (!uv || uv.count === 0) throw new RangeError('uvBounds: the geometry has no uv attribute');
  const b: UvBounds = { uMin: Infinity, uMax: -Infinity, vMin: Infinity, vMax: -Infinity };
  for (let i = 0; i < uv.count; i++) {
    const u = uv.getX(i);
    const v = uv.getY(i);
    if (u < b.uMin) b.uMin = u;
    if (u > b.uMax) b.uMax = u;
    if (v < b.vMin) b.vMin = v;
    if (v > b.vMax) b.vMax = v;
  }
  return b;
}

/**
 * Shifts the uvs of `geometry` (in place) by whole uv units so that their minimum lies in [0, 1):
 * the weave's phase is unchanged. Returns the shift (subtracted) and the uv range after it.
 */
export function recentreUvs(geometry: THREE.BufferGeometry): { shift: { u: number; v: number }; bounds: UvBounds } {
  const before = uvBounds(geometry);
  const shift = { u: Math.floor(before.uMin), v: Math.floor(before.vMin) };
  if (shift.u === 0 && shift.v === 0) return { shift, bounds: before };
  const uv = geometry.getAttribute('uv') as THREE.BufferAttribute;
  const a = uv.array;
  for (let i = 0; i < a.length; i += 2) {
    a[i] = a[i]! - shift.u;
    a[i + 1] = a[i + 1]! - shift.v;
  }
  uv.needsUpdate = true;
  return { shift, bounds: uvBounds(geometry) };
}

/**
 * The largest uv extent (u and v spans) of one island of an indexed geometry: triangles joined by
 * shared vertices (whose uvs are shared by construction).
 */
export function largestUvIsland(geometry: THREE.BufferGeometry): { uSpan: number; vSpan: number } {
  const index = geometry.getIndex();
  const uv = geometry.getAttribute('uv');
  if (!index || !uv) return { uSpan: 0, vSpan: 0 };
  const parent = new Int32Array(uv.count).map((_, i) => i);
  const root = (i: number): number => {
    while (parent[i] !== i) i = parent[i] = parent[parent[i]!]!;
    return i;
  };
  const ix = index.array;
  for (let t = 0; t + 2 < ix.length; t += 3) {
    const a = root(ix[t]!);
    const b = root(ix[t + 1]!);
    const c = root(ix[t + 2]!);
    parent[b] = a;
    parent[c] = a;
  }
  const min = new Float64Array(2 * uv.count).fill(Infinity);
  const max = new Float64Array(2 * uv.count).fill(-Infinity);
  for (let i = 0; i < uv.count; i++) {
    const r = 2 * root(i);
    const u = uv.getX(i);
    const v = uv.getY(i);
    if (u < min[r]!) min[r] = u;
    if (u > max[r]!) max[r] = u;
    if (v < min[r + 1]!) min[r + 1] = v;
    if (v > max[r + 1]!) max[r + 1] = v;
  }
  let best = { uSpan: 0, vSpan: 0 };
  for (let r = 0; r < uv.count; r++) {
    if (parent[r] !== r) continue;
    const span = { uSpan: max[2 * r]! - min[2 * r]!, vSpan: max[2 * r + 1]! - min[2 * r + 1]! };
    if (Math.max(span.uSpan, span.vSpan) > Math.max(best.uSpan, best.vSpan)) best = span;
  }
  return best;
}

/** A warning when one uv island spans more than MAX_UV_ISLAND_SPAN, else undefined. */
export function uvIslandWarning(geometry: THREE.BufferGeometry, fileName: string): string | undefined {
  const { uSpan, vSpan } = largestUvIsland(geometry);
  if (Math.max(uSpan, vSpan) <= MAX_UV_ISLAND_SPAN) return undefined;
  return `${fileName}: one uv island spans ${fixed(uSpan)} x ${fixed(vSpan)} uv units, over the ${MAX_UV_ISLAND_SPAN} that the shader's weave keeps precise at (a uv unit is a metre of cloth); are its uvs in pixels or centimetres? scale them to metres or 0..1`;
}
