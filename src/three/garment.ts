/**
 * Garments from files: any glTF (JSON or binary GLB) or OBJ with its own uvs, through three's
 * loaders, merged into one indexed geometry with position, normal, uv and tangent, ready for
 * WovenFabricMaterial (u along the weft, v along the warp). Works on bytes or text, so the same
 * code runs in the render page and in Node; reading the file is the caller's business.
 *
 *   const { geometry, uvBounds } = await loadGarment(readFileSync('jeans.glb'), 'jeans.glb');
 *
 * Textures and materials in the file are ignored (Weft brings its own material); images are never
 * decoded, which also keeps Node free of image loaders.
 *
 * Before the loaders parse anything, gltfCheck.ts checks a glTF's JSON against the schema (the
 * loader gets only its checked copy of what Weft draws), garmentCheck.ts checks the file against the
 * garment limits of src/model/limits.ts and refuses or repairs (with a warning) what is truncated
 * or inconsistent; whatever fails all the same comes out as a one-line GarmentError naming the file;
 * after, garmentFrame.ts turns the geometry y-up and into metres (an OBJ's units and up axis
 * guessed unless given) and re-centres its uvs by whole units.
 */
import * as THREE from 'three';
import { GLTFLoader, type GLTFLoaderPlugin, type GLTFParser } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { mergeGeometries, mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import type { UvBounds } from '../model/wash.ts';
import { bytesToBase64 } from './base64.ts';
import { GARMENT_MAX_BYTES } from '../model/limits.ts';
import { checkGarmentBytes, checkGltf, checkObj, GarmentError, gltfByteSize, oneLine, quote, readGlb } from './garmentCheck.ts';
import { checkGltfStructure, type CheckedGltf } from './gltfCheck.ts';
import { applyFrame, chooseFrame, recentreUvs, uvBounds, uvIslandWarning, type GarmentFrameOptions, type GarmentUnits, type GarmentUp } from './garmentFrame.ts';

export { GarmentError, uvBounds };
export { garmentUnits, garmentUps, type GarmentFrameOptions, type GarmentUnits, type GarmentUp } from './garmentFrame.ts';

export type GarmentFormat = 'glb' | 'gltf' | 'obj';

export interface Garment {
  /** Indexed; position, normal, uv, tangent (w: handedness), y-up, in metres. */
  geometry: THREE.BufferGeometry;
  format: GarmentFormat;
  /** Meshes merged into the geometry. */
  meshCount: number;
  /** The uv range of the garment (what a wash map covers), after the uvs were re-centred. */
  uvBounds: UvBounds;
  /** The whole uv units subtracted from the file's uvs (so that uvBounds' minimum lies in [0, 1)). */
  uvShift: { u: number; v: number };
  /** The file's up axis and units, as given, as glTF's specification says, or as guessed for an OBJ. */
  up: GarmentUp;
  units: GarmentUnits;
  /** What was computed because the file lacked it, e.g. "computed vertex normals". */
  notes: string[];
  /** One line each, naming the file: what was repaired or dropped, and the guesses of units and up axis. */
  warnings: string[];
}

const GLB_MAGIC = 0x46546c67; // "glTF", little-endian

type GarmentData = ArrayBuffer | Uint8Array | string;

function asBytes(data: GarmentData): Uint8Array | null {
  if (typeof data === 'string') return null;
  return data instanceof Uint8Array ? data : new Uint8Array(data);
}

/** The first bytes, in hex and as text, for "this is not a garment" messages. */
function describeStart(data: GarmentData): string {
  const bytes = typeof data === 'string' ? new TextEncoder().encode(data.slice(0, 8)) : asBytes(data)!;
  const head = bytes.subarray(0, 8);
  const hex = Array.from(head, (b) => b.toString(16).padStart(2, '0')).join(' ');
  const text = Array.from(head, (b) => (b >= 0x20 && b < 0x7f ? String.fromCharCode(b) : '.')).join('');
  return head.length ? `${hex} "${text}"` : 'nothing (empty)';
}

function asText(data: GarmentData): string | null {
  if (typeof data === 'string') return data;
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(asBytes(data)!);
  } catch {
    return null;
  }
}

/** OBJ statements; a file whose first statements are all of these is taken for an OBJ. */
const OBJ_STATEMENT = /^(v|vt|vn|vp|f|l|p|o|g|s|usemtl|mtllib|cstype|deg|curv|surf)\s/;

function looksLikeObj(text: string): boolean {
  // The head only: splitting a whole file of a million lines would cost more than the limit check after it.
  const head = text.slice(0, 65536).split('\n');
  if (text.length > 65536) head.pop(); // a line the slice cut
  const lines = head.map((l) => l.trim()).filter((l) => l && !l.startsWith('#')).slice(0, 50);
  return lines.length > 0 && lines.every((l) => OBJ_STATEMENT.test(l)) && /^v\s/m.test(text);
}

/** Which loader reads `data`: decided by the content, not the file name. */
export function detectGarmentFormat(data: GarmentData, fileName: string): GarmentFormat {
  const bytes = asBytes(data);
  if (bytes && bytes.length >= 4 && new DataView(bytes.buffer, bytes.byteOffset, 4).getUint32(0, true) === GLB_MAGIC) return 'glb';
  const text = asText(data);
  if (text !== null) {
    const start = text.trimStart();
    if (start.startsWith('{') && /"asset"\s*:/.test(start)) return 'gltf';
    if (looksLikeObj(text)) return 'obj';
  }
  throw new GarmentError(`${fileName} is not a glTF, GLB or OBJ file: it starts with ${describeStart(data)}`);
}

/** A GLTFLoader plugin that resolves every texture to null, so no image is ever decoded. */
function skipTextures(): GLTFLoaderPlugin {
  // GLTFParser.assignTexture treats a null texture as none; the plugin type asks for a Texture.
  return { name: 'WEFT_skip_textures', loadTexture: () => Promise.resolve(null) as unknown as Promise<THREE.Texture> };
}

/**
 * A GLTFLoader plugin that serves every buffer view itself, from `bufferBytes` (base64 data: URIs
 * decoded, and a GLB's binary chunk), so that the loader never fetches anything: three's
 * FileLoader needs ProgressEvent, which Node lacks (its promise never settles there), and a
 * garment given as bytes has no folder to resolve a relative file in. Each view is a copy padded
 * by its byteStride: three reads an interleaved accessor's last element with its whole stride,
 * which a valid file need not have.
 */
function servedBufferViews(json: CheckedGltf, bufferBytes: (index: number) => Uint8Array | undefined, fileName: string): () => GLTFLoaderPlugin {
  return () => ({
    name: 'WEFT_buffer_views',
    loadBufferView: (viewIndex) => {
      try {
        const view = json.bufferViews[viewIndex];
        if (!view) throw new GarmentError(`${fileName}: bufferView ${viewIndex} does not exist`);
        const bytes = bufferBytes(view.buffer);
        if (!bytes) throw new GarmentError(`${fileName}: buffer ${view.buffer} is not in the file`);
        const start = view.byteOffset ?? 0;
        const out = new Uint8Array(view.byteLength + (view.byteStride ?? 0));
        out.set(bytes.subarray(start, start + view.byteLength));
        return Promise.resolve(out.buffer);
      } catch (e) {
        return Promise.reject(e);
      }
    },
  });
}

/**
 * Reads a file that a .gltf names (its uri, percent-escapes decoded): its bytes, or undefined
 * when there is no such file; it may throw an Error whose message says why it could not read one.
 */
export type GltfFileReader = (name: string) => Uint8Array | undefined;

/**
 * A .gltf whose buffers are files beside it (the usual export of Blender and others) with those
 * files' bytes, from `read`, embedded as base64 data: URIs, so that it loads like a self-contained
 * one. A URL with a scheme, a file that `read` lacks or cannot read, or one shorter than the
 * buffer's byteLength throws a GarmentError naming the buffer and the file. Anything else (GLB,
 * OBJ, a .gltf already self-contained, one that does not parse) comes back unchanged, for
 * loadGarment to judge. Images are left alone: the garment's textures are never read.
 */
export function embedGltfBuffers<T extends GarmentData>(data: T, fileName: string, read: GltfFileReader): T | Uint8Array {
  let format: GarmentFormat;
  try {
    format = detectGarmentFormat(data, fileName);
  } catch {
    return data;
  }
  if (format !== 'gltf') return data;
  let json: { buffers?: Array<{ uri?: unknown; byteLength?: unknown }> };
  try {
    json = JSON.parse(asText(data)!) as typeof json;
  } catch {
    return data;
  }
  let changed = false;
  (Array.isArray(json.buffers) ? json.buffers : []).forEach((buffer, k) => {
    const uri = buffer?.uri;
    if (typeof uri !== 'string' || uri.startsWith('data:')) return;
    if (/^[a-z][a-z0-9+.-]*:/i.test(uri)) throw new GarmentError(`${fileName}: buffer ${k} is a URL (${quote(uri)}); only files beside the .gltf, or data: URIs, can be read`);
    let name: string;
    try {
      name = decodeURIComponent(uri);
    } catch {
      throw new GarmentError(`${fileName}: buffer ${k}'s file name ${quote(uri)} is not a valid URI`);
    }
    let bytes: Uint8Array | undefined;
    try {
      bytes = read(name);
    } catch (e) {
      throw new GarmentError(`${fileName}: cannot read buffer ${k}'s file ${quote(uri)}: ${oneLine(e instanceof Error ? e.message : String(e))}`);
    }
    if (!bytes) throw new GarmentError(`${fileName}: buffer ${k}'s file ${quote(name)} is missing; open it together with the .gltf`);
    const need = buffer.byteLength;
    if (typeof need === 'number' && bytes.length < need) throw new GarmentError(`${fileName}: buffer ${k}'s file ${quote(uri)} has ${bytes.length} bytes, the glTF says ${need}`);
    buffer.uri = `data:application/octet-stream;base64,${bytesToBase64(bytes)}`;
    changed = true;
  });
  if (!changed) return data;
  try {
    return new TextEncoder().encode(JSON.stringify(json));
  } catch (e) {
    // JSON.stringify recurses: a value nested thousands deep (which loadGarment would refuse) overflows it.
    throw new GarmentError(`${fileName}: cannot embed its buffers (${oneLine(e instanceof Error ? e.message : String(e))})`);
  }
}

/**
 * Buffer k's bytes from its base64 data: URI, decoded once (for the checks and the loader alike);
 * throws for a uri that is not one.
 */
function dataUriBuffers(json: CheckedGltf, fileName: string): (index: number) => Uint8Array {
  const decoded = new Map<number, Uint8Array>();
  return (index) => {
    let bytes = decoded.get(index);
    if (!bytes) {
      const uri = json.buffers[index]?.uri ?? '';
      const comma = uri.indexOf(',');
      if (!/^data:[^,]*;base64$/.test(uri.slice(0, comma))) throw new GarmentError(`${fileName}: buffer ${index} is not a base64 data: URI`);
      try {
        bytes = Uint8Array.from(atob(uri.slice(comma + 1)), (c) => c.charCodeAt(0));
      } catch {
        throw new GarmentError(`${fileName}: buffer ${index}'s data: URI is not valid base64 (cut short?)`);
      }
      decoded.set(index, bytes);
    }
    return bytes;
  };
}

/**
 * Checks a glTF or GLB (gltfCheck.ts: its JSON's structure; garmentCheck.ts: limits, accessor
 * ranges, indices), then parses the checked copy of its JSON with GLTFLoader, serving the buffers.
 */
async function parseGltf(data: GarmentData, format: 'glb' | 'gltf', fileName: string): Promise<THREE.Object3D> {
  let raw: unknown;
  let bin: Uint8Array | undefined;
  if (format === 'gltf') {
    const text = asText(data)!;
    try {
      raw = JSON.parse(text);
    } catch (e) {
      throw new GarmentError(`${fileName}: not a readable glTF file (${oneLine(e instanceof Error ? e.message : String(e))})`);
    }
    const json = checkGltfStructure(raw, fileName, false);
    checkGarmentBytes(gltfByteSize(json, text.length), fileName);
    return loadCheckedGltf(json, undefined, format, fileName);
  }
  ({ json: raw, bin } = readGlb(asBytes(data)!, fileName));
  return loadCheckedGltf(checkGltfStructure(raw, fileName, bin !== undefined), bin, format, fileName);
}

async function loadCheckedGltf(json: CheckedGltf, bin: Uint8Array | undefined, format: 'glb' | 'gltf', fileName: string): Promise<THREE.Object3D> {
  const fromUri = dataUriBuffers(json, fileName);
  const bufferBytes = (k: number): Uint8Array | undefined => {
    const uri = json.buffers[k]?.uri;
    if (uri === undefined) return k === 0 ? bin : undefined;
    return uri.startsWith('data:') ? fromUri(k) : undefined;
  };
  checkGltf(json, fileName, bufferBytes);
  // Refused here rather than inside the loader, so that no load starts for a buffer it cannot have.
  for (const view of json.bufferViews) {
    const uri = json.buffers[view.buffer]?.uri;
    if (uri !== undefined && !uri.startsWith('data:')) throw new GarmentError(`${fileName} refers to an external file ${quote(uri)}; embed its buffers (GLB, or base64 data: URIs)`);
  }
  // The loader gets the checked copy without the data: URIs (the plugin serves their bytes).
  const loaderJson = { ...json, buffers: json.buffers.map((b) => ({ byteLength: b.byteLength })) };
  const loader = new GLTFLoader().register(skipTextures).register(servedBufferViews(json, bufferBytes, fileName));
  try {
    const gltf = await loader.parseAsync(JSON.stringify(loaderJson), '');
    return gltf.scene;
  } catch (e) {
    if (e instanceof GarmentError) throw e;
    throw new GarmentError(`${fileName}: not a readable ${format === 'glb' ? 'GLB' : 'glTF'} file (${oneLine(e instanceof Error ? e.message : String(e))})`);
  }
}

function parseObj(text: string, fileName: string): THREE.Object3D {
  try {
    return new OBJLoader().parse(text);
  } catch (e) {
    throw new GarmentError(`${fileName}: not a readable OBJ file (${oneLine(e instanceof Error ? e.message : String(e))})`);
  }
}

function meshLabel(mesh: THREE.Mesh, k: number): string {
  return mesh.name ? `mesh ${quote(mesh.name)}` : `mesh ${k + 1}`;
}

/** Throws naming the first non-finite value of an attribute. */
function checkFinite(attr: THREE.BufferAttribute | THREE.InterleavedBufferAttribute, what: string, where: string): void {
  let bad = 0;
  let first = -1;
  for (let i = 0; i < attr.count; i++) {
    for (let c = 0; c < attr.itemSize; c++) {
      if (!Number.isFinite(attr.getComponent(i, c))) {
        if (first < 0) first = i;
        bad++;
        break;
      }
    }
  }
  if (bad) throw new GarmentError(`${where}: ${bad} ${bad === 1 ? 'vertex has' : 'vertices have'} non-finite (NaN or infinite) ${what}, the first is vertex ${first}`);
}

/** Whether every component of an attribute is finite. */
function allFinite(attr: THREE.BufferAttribute | THREE.InterleavedBufferAttribute): boolean {
  for (let i = 0; i < attr.count; i++) for (let c = 0; c < attr.itemSize; c++) if (!Number.isFinite(attr.getComponent(i, c))) return false;
  return true;
}

/** A copy of an attribute as plain float32 (glTF's may be interleaved or quantized). */
function toFloat32(attr: THREE.BufferAttribute | THREE.InterleavedBufferAttribute): THREE.BufferAttribute {
  const out = new Float32Array(attr.count * attr.itemSize);
  for (let i = 0; i < attr.count; i++) for (let c = 0; c < attr.itemSize; c++) out[i * attr.itemSize + c] = attr.getComponent(i, c);
  return new THREE.BufferAttribute(out, attr.itemSize);
}

interface Prepared {
  geometry: THREE.BufferGeometry;
  hadNormals: boolean;
  hadTangents: boolean;
}

/**
 * One mesh's geometry in world space with only position, normal (when present), uv and tangent,
 * indexed, its winding kept outward when the world matrix mirrors.
 */
function prepareMesh(mesh: THREE.Mesh, where: string, useFileNormals: boolean): Prepared {
  const source = mesh.geometry;
  const position = source.getAttribute('position');
  const uv = source.getAttribute('uv');
  if (!position || position.count === 0) throw new GarmentError(`${where} has no vertices`);
  if (!uv) throw new GarmentError(`${where} has no texture coordinates (uv); Weft needs uvs along the warp`);
  checkFinite(position, 'positions', where);
  checkFinite(uv, 'uvs', where);
  if (source.index) checkIndexRange(source.index, position.count, where);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', toFloat32(position));
  geometry.setAttribute('uv', toFloat32(uv));
  const normal = useFileNormals ? source.getAttribute('normal') : undefined;
  if (normal) {
    checkFinite(normal, 'normals', where);
    geometry.setAttribute('normal', toFloat32(normal));
  }
  // A file's tangents are used only when every one is finite; otherwise they are computed (a note says so).
  const tangent = source.getAttribute('tangent');
  if (tangent && normal && tangent.itemSize === 4 && allFinite(tangent)) geometry.setAttribute('tangent', toFloat32(tangent));
  if (source.index) geometry.setIndex(Array.from(source.index.array));
  mesh.updateWorldMatrix(true, false);
  geometry.applyMatrix4(mesh.matrixWorld);
  const indexed = geometry.index ? geometry : mergeVertices(geometry);
  if (indexed !== geometry) geometry.dispose();
  if (mesh.matrixWorld.determinant() < 0) flipWinding(indexed);
  return { geometry: indexed, hadNormals: !!normal, hadTangents: indexed.hasAttribute('tangent') };
}

/** Throws naming the first index past `count` (what a loader leaves of a corrupt index buffer). */
function checkIndexRange(index: THREE.BufferAttribute, count: number, where: string): void {
  const a = index.array;
  for (let i = 0; i < a.length; i++) {
    if (a[i]! >= count) throw new GarmentError(`${where}: index ${i} is ${a[i]}, past its ${count} vertices`);
  }
}

function flipWinding(geometry: THREE.BufferGeometry): void {
  const index = geometry.index!;
  for (let i = 0; i + 2 < index.count; i += 3) {
    const b = index.getX(i + 1);
    index.setX(i + 1, index.getX(i + 2));
    index.setX(i + 2, b);
  }
  index.needsUpdate = true;
}

function triangleMeshes(root: THREE.Object3D): THREE.Mesh[] {
  const meshes: THREE.Mesh[] = [];
  root.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (mesh.isMesh && !(o as THREE.Points).isPoints && !(o as THREE.Line).isLine) meshes.push(mesh);
  });
  return meshes;
}

/** What garmentFromObject needs beyond the loader's result. */
export interface GarmentFromObjectOptions extends GarmentFrameOptions {
  /** Use the file's normals where it has them (default true). */
  useFileNormals?: boolean;
  /** An OBJ's text, whose header comment and extent hint at its units and up axis; absent: glTF. */
  objText?: string;
  /** Warnings already found (garmentCheck.ts's repairs), to come first in the result. */
  warnings?: string[];
}

/**
 * Merges the triangle meshes under `root` (a loader's result) into one garment geometry: world
 * transforms applied, meshes without uvs dropped with a warning when others have them, normals
 * computed where the file has none, tangents computed unless every mesh brought its own; then
 * turned y-up in metres and its uvs re-centred (garmentFrame.ts).
 */
export function garmentFromObject(root: THREE.Object3D, fileName: string, format: GarmentFormat, opts: GarmentFromObjectOptions = {}): Garment {
  root.updateWorldMatrix(true, true);
  const found = triangleMeshes(root);
  if (found.length === 0) throw new GarmentError(`${fileName} has no triangle mesh`);
  const notes: string[] = [];
  const warnings: string[] = [...(opts.warnings ?? [])];
  const labelled = found.map((mesh, k) => ({ mesh, name: meshLabel(mesh, k), label: `${fileName}: ${meshLabel(mesh, k)}` }));
  const withUv = labelled.filter(({ mesh }) => mesh.geometry.hasAttribute('uv'));
  const meshes = withUv.length > 0 ? withUv : labelled; // none with uvs: prepareMesh says so
  if (meshes.length < labelled.length) {
    const triangles = (g: THREE.BufferGeometry): number => Math.floor((g.index ? g.index.count : g.getAttribute('position').count) / 3);
    const without = labelled.filter((m) => !withUv.includes(m)).map(({ mesh, name }) => `${name} (${triangles(mesh.geometry)} triangles)`);
    warnings.push(`${fileName}: dropped ${without.length} of ${labelled.length} meshes without texture coordinates (${format === 'obj' ? 'vt' : 'TEXCOORD_0'}): ${without.join(', ')}`);
  }
  const prepared = meshes.map(({ mesh, label }) => prepareMesh(mesh, label, opts.useFileNormals ?? true));
  if (prepared.some((p) => !p.hadNormals)) notes.push('computed vertex normals');
  for (const p of prepared) if (!p.hadNormals) p.geometry.computeVertexNormals();
  const allTangents = prepared.every((p) => p.hadTangents);
  if (!allTangents) for (const p of prepared) p.geometry.deleteAttribute('tangent');
  const geometry = prepared.length === 1 ? prepared[0].geometry : mergeGeometries(prepared.map((p) => p.geometry));
  if (!geometry) throw new GarmentError(`${fileName}: its meshes could not be merged`);
  if (prepared.length > 1) for (const p of prepared) p.geometry.dispose();
  if (!allTangents) {
    geometry.computeTangents();
    notes.push('computed tangents');
  }
  const frame = chooseFrame(geometry, fileName, opts.objText, opts);
  warnings.push(...frame.warnings);
  applyFrame(geometry, frame);
  // Finite in the file, yet out of float range once transformed (a node scaled by 1e38), or too large to compute normals from.
  for (const [name, what] of [['position', 'positions once its node transforms and units are applied'], ['normal', 'normals'], ['tangent', 'tangents']] as const) {
    const attr = geometry.getAttribute(name);
    if (attr) checkFinite(attr, what, fileName);
  }
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  geometry.name = fileName;
  const { shift, bounds } = recentreUvs(geometry);
  const island = uvIslandWarning(geometry, fileName);
  if (island) warnings.push(island);
  geometry.userData.source = fileName;
  geometry.userData.uvBounds = bounds;
  return { geometry, format, meshCount: meshes.length, uvBounds: bounds, uvShift: shift, up: frame.up, units: frame.units, notes, warnings };
}

/** Anything above this many bytes is over GARMENT_MAX_BYTES whatever it is (base64 data: URIs included). */
const CERTAINLY_TOO_LARGE = Math.ceil((GARMENT_MAX_BYTES * 4) / 3) + 65536;

/**
 * Loads a garment from a glTF, GLB or OBJ file's contents; `fileName` names it in messages, `opts`
 * gives the file's up axis and units (absent: glTF's y-up metres, or an OBJ's guessed).
 * Checks the garment limits before parsing; throws GarmentError when the file is over them, is
 * none of these formats, is truncated or inconsistent beyond repair (garmentCheck.ts), has no mesh,
 * no mesh with uvs, or non-finite positions or uvs. What was repaired is in `warnings`.
 */
export async function loadGarment(data: GarmentData, fileName: string, opts: GarmentFrameOptions = {}): Promise<Garment> {
  try {
    return await readGarment(data, fileName, opts);
  } catch (e) {
    throw asGarmentError(e, fileName);
  }
}

/**
 * The net under the checks: any error as a one-line GarmentError naming the file. A GarmentError
 * passes as it is (escaped, should it quote a line break); anything else is a loader's failure the
 * checks did not foresee, and says so.
 */
function asGarmentError(e: unknown, fileName: string): GarmentError {
  if (e instanceof GarmentError) {
    const message = oneLine(e.message);
    if (message === e.message && message.includes(fileName)) return e;
    return new GarmentError(message.includes(fileName) ? message : `${fileName}: ${message}`);
  }
  const what = e instanceof Error ? `${e.name}: ${e.message}` : String(e);
  return new GarmentError(`${fileName}: cannot be loaded (${oneLine(what.length > 300 ? `${what.slice(0, 300)}...` : what)})`);
}

async function readGarment(data: GarmentData, fileName: string, opts: GarmentFrameOptions): Promise<Garment> {
  // A string's length counts characters: bytes for the ASCII that OBJ and glTF JSON are.
  const size = typeof data === 'string' ? data.length : data.byteLength;
  if (size > CERTAINLY_TOO_LARGE) checkGarmentBytes(size, fileName);
  const format = detectGarmentFormat(data, fileName);
  if (format === 'obj') {
    checkGarmentBytes(size, fileName);
    const source = asText(data)!;
    const checked = checkObj(source, fileName);
    const text = checked.text;
    if (!/^\s*vt\s/m.test(text)) throw new GarmentError(`${fileName} has no texture coordinates (vt); Weft needs uvs along the warp`);
    // OBJ normals are per face corner; without "vn" lines there are none and smooth ones are computed.
    const useFileNormals = /^\s*vn\s/m.test(text);
    return garmentFromObject(parseObj(text, fileName), fileName, format, { ...opts, useFileNormals, objText: text, warnings: checked.warnings });
  }
  if (format === 'glb') checkGarmentBytes(size, fileName);
  return garmentFromObject(await parseGltf(data, format, fileName), fileName, format, opts);
}
