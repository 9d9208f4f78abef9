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
 */
import * as THREE from 'three';
import { GLTFLoader, type GLTFLoaderPlugin, type GLTFParser } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { mergeGeometries, mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import type { UvBounds } from '../model/wash.ts';
import { bytesToBase64 } from './base64.ts';

export type GarmentFormat = 'glb' | 'gltf' | 'obj';

/** A garment file that Weft cannot use; the message names the file and what is wrong. */
export class GarmentError extends Error {
  override readonly name = 'GarmentError';
}

export interface Garment {
  /** Indexed; position, normal, uv, tangent (w: handedness), in the file's units (metres for glTF). */
  geometry: THREE.BufferGeometry;
  format: GarmentFormat;
  /** Meshes merged into the geometry. */
  meshCount: number;
  /** The uv range of the garment (what a wash map covers). */
  uvBounds: UvBounds;
  /** What was computed because the file lacked it, e.g. "computed vertex normals". */
  notes: string[];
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
  const lines = text.split('\n').map((l) => l.trim()).filter((l) => l && !l.startsWith('#')).slice(0, 50);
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

interface GltfBuffers {
  buffers?: Array<{ uri?: string }>;
  bufferViews?: Array<{ buffer: number; byteOffset?: number; byteLength: number }>;
}

/**
 * A GLTFLoader plugin that serves buffer views from base64 data: URIs itself and refuses
 * external files: three's FileLoader needs ProgressEvent, which Node lacks (its promise never
 * settles there), and a garment given as bytes has no folder to resolve a relative file in.
 * GLB's own binary chunk (a buffer without a uri) takes the loader's usual path.
 */
function embeddedBuffers(fileName: string): (parser: GLTFParser) => GLTFLoaderPlugin {
  return (parser) => {
    const json = parser.json as GltfBuffers;
    const decoded = new Map<number, Uint8Array>();
    const bufferBytes = (index: number): Uint8Array => {
      let bytes = decoded.get(index);
      if (!bytes) {
        const uri = json.buffers?.[index]?.uri ?? '';
        const comma = uri.indexOf(',');
        if (!/^data:[^,]*;base64$/.test(uri.slice(0, comma))) throw new GarmentError(`${fileName}: buffer ${index} is not a base64 data: URI`);
        bytes = Uint8Array.from(atob(uri.slice(comma + 1)), (c) => c.charCodeAt(0));
        decoded.set(index, bytes);
      }
      return bytes;
    };
    return {
      name: 'WEFT_embedded_buffers',
      loadBufferView: (viewIndex) => {
        const view = json.bufferViews?.[viewIndex];
        const uri = view ? json.buffers?.[view.buffer]?.uri : undefined;
        if (!view || uri === undefined) return null;
        if (!uri.startsWith('data:')) {
          return Promise.reject(new GarmentError(`${fileName} refers to an external file "${uri}"; embed its buffers (GLB, or base64 data: URIs)`));
        }
        try {
          const start = view.byteOffset ?? 0;
          return Promise.resolve(bufferBytes(view.buffer).slice(start, start + view.byteLength).buffer);
        } catch (e) {
          return Promise.reject(e);
        }
      },
    };
  };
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
    if (/^[a-z][a-z0-9+.-]*:/i.test(uri)) throw new GarmentError(`${fileName}: buffer ${k} is a URL ("${uri}"); only files beside the .gltf, or data: URIs, can be read`);
    let name: string;
    try {
      name = decodeURIComponent(uri);
    } catch {
      throw new GarmentError(`${fileName}: buffer ${k}'s file name "${uri}" is not a valid URI`);
    }
    let bytes: Uint8Array | undefined;
    try {
      bytes = read(name);
    } catch (e) {
      throw new GarmentError(`${fileName}: cannot read buffer ${k}'s file "${uri}": ${e instanceof Error ? e.message : String(e)}`);
    }
    if (!bytes) throw new GarmentError(`${fileName}: buffer ${k}'s file "${name}" is missing; open it together with the .gltf`);
    const need = buffer.byteLength;
    if (typeof need === 'number' && bytes.length < need) throw new GarmentError(`${fileName}: buffer ${k}'s file "${uri}" has ${bytes.length} bytes, the glTF says ${need}`);
    buffer.uri = `data:application/octet-stream;base64,${bytesToBase64(bytes)}`;
    changed = true;
  });
  return changed ? new TextEncoder().encode(JSON.stringify(json)) : data;
}

async function parseGltf(data: GarmentData, format: 'glb' | 'gltf', fileName: string): Promise<THREE.Object3D> {
  const loader = new GLTFLoader().register(skipTextures).register(embeddedBuffers(fileName));
  let input: ArrayBuffer | string;
  if (format === 'gltf') input = asText(data)!;
  else {
    const bytes = asBytes(data)!;
    input = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  }
  try {
    const gltf = await loader.parseAsync(input, '');
    return gltf.scene;
  } catch (e) {
    if (e instanceof GarmentError) throw e;
    throw new GarmentError(`${fileName}: not a readable ${format === 'glb' ? 'GLB' : 'glTF'} file (${e instanceof Error ? e.message : String(e)})`);
  }
}

function parseObj(data: GarmentData, fileName: string): THREE.Object3D {
  const text = asText(data)!;
  try {
    return new OBJLoader().parse(text);
  } catch (e) {
    throw new GarmentError(`${fileName}: not a readable OBJ file (${e instanceof Error ? e.message : String(e)})`);
  }
}

function meshLabel(mesh: THREE.Mesh, k: number): string {
  return mesh.name ? `mesh "${mesh.name}"` : `mesh ${k + 1}`;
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
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', toFloat32(position));
  geometry.setAttribute('uv', toFloat32(uv));
  const normal = useFileNormals ? source.getAttribute('normal') : undefined;
  if (normal) geometry.setAttribute('normal', toFloat32(normal));
  const tangent = source.getAttribute('tangent');
  if (tangent && normal && tangent.itemSize === 4) geometry.setAttribute('tangent', toFloat32(tangent));
  if (source.index) geometry.setIndex(Array.from(source.index.array));
  mesh.updateWorldMatrix(true, false);
  geometry.applyMatrix4(mesh.matrixWorld);
  const indexed = geometry.index ? geometry : mergeVertices(geometry);
  if (indexed !== geometry) geometry.dispose();
  if (mesh.matrixWorld.determinant() < 0) flipWinding(indexed);
  return { geometry: indexed, hadNormals: !!normal, hadTangents: indexed.hasAttribute('tangent') };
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

/** The uv range of a geometry's `uv` attribute. */
export function uvBounds(geometry: THREE.BufferGeometry): UvBounds {
  const uv = geometry.getAttribute('uv');
  if (!uv || uv.count === 0) throw new RangeError('uvBounds: the geometry has no uv attribute');
  const b: UvBounds = { uMin: Infinity, uMax: -Infinity, vMin: Infinity, vMax: -Infinity };
  for (let i = 0; i < uv.count; i++) {
    const u = uv.getX(i);
    const v = uv.getY(i);
    b.uMin = Math.min(b.uMin, u);
    b.uMax = Math.max(b.uMax, u);
    b.vMin = Math.min(b.vMin, v);
    b.vMax = Math.max(b.vMax, v);
  }
  return b;
}

/**
 * Merges the triangle meshes under `root` (a loader's result) into one garment geometry: world
 * transforms applied, normals computed where the file has none, tangents computed unless every
 * mesh brought its own.
 */
export function garmentFromObject(root: THREE.Object3D, fileName: string, format: GarmentFormat, useFileNormals = true): Garment {
  root.updateWorldMatrix(true, true);
  const meshes = triangleMeshes(root);
  if (meshes.length === 0) throw new GarmentError(`${fileName} has no triangle mesh`);
  const notes: string[] = [];
  const prepared = meshes.map((mesh, k) => prepareMesh(mesh, `${fileName}: ${meshLabel(mesh, k)}`, useFileNormals));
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
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  geometry.name = fileName;
  const bounds = uvBounds(geometry);
  geometry.userData.source = fileName;
  geometry.userData.uvBounds = bounds;
  return { geometry, format, meshCount: meshes.length, uvBounds: bounds, notes };
}

/**
 * Loads a garment from a glTF, GLB or OBJ file's contents; `fileName` names it in messages.
 * Throws GarmentError when the file is none of these, has no mesh, a mesh without uvs, or
 * non-finite positions or uvs.
 */
export async function loadGarment(data: GarmentData, fileName: string): Promise<Garment> {
  const format = detectGarmentFormat(data, fileName);
  if (format === 'obj') {
    const text = asText(data)!;
    if (!/^\s*vt\s/m.test(text)) throw new GarmentError(`${fileName} has no texture coordinates (vt); Weft needs uvs along the warp`);
    // OBJ normals are per face corner; without "vn" lines there are none and smooth ones are computed.
    return garmentFromObject(parseObj(text, fileName), fileName, format, /^\s*vn\s/m.test(text));
  }
  return garmentFromObject(await parseGltf(data, format, fileName), fileName, format);
}
