/**
 * The checks of a garment file before three's loaders parse it (src/three/garment.ts): the limits
 * of src/model/limits.ts from a cheap scan of the file's counts, then the consistency that the
 * loaders do not check and would draw silently wrong (shards, holes, NaN). Every problem is either
 * refused with a GarmentError naming the file and the line or accessor that is wrong, or repaired
 * with a warning saying what was dropped:
 *
 * OBJ (`checkObj`; lines are counted from 1, after joining `\`-continued lines as OBJLoader does)
 * - a face corner refers to a vertex, texture coordinate or normal past the end of those defined
 *   before it (positive or negative index), or to index 0: refused, naming the line, the index
 *   and the count: the file is cut short or corrupt, and any repair would guess the geometry;
 * - a token that is not a number (`v 1 abc 0`, `nan`, `inf`, `f 1/x 2/y 3/z`), a vertex with fewer
 *   than 3 coordinates, a texture coordinate without v, a face whose corners disagree on having
 *   a texture coordinate or normal (`f 1/1 2 3/3`), or a corner ending in `/`: refused, naming
 *   the line and the token;
 * - except on the last line of a file that does not end with a newline: a file cut mid-line (a
 *   truncated download or copy). That statement is dropped with a warning, "the file ends
 *   mid-line at line N (truncated?); dropped ...";
 * - vertices after the last face (no face uses them; what a file cut between an object's vertices
 *   and its faces leaves): kept, with a warning that the file may be cut short;
 * - a face of fewer than 3 corners: dropped with a warning (it has no area, nothing is lost);
 * - faces without texture coordinates in a file where other faces have them (OBJLoader would give
 *   them uv 0, 0, a smear of one thread): dropped with a warning naming how many and the first
 *   line. A file where no face has them is left to loadGarment's "no texture coordinates".
 *
 * glTF and GLB (`checkGltf`, `readGlb`; the JSON's structure is gltfCheck.ts's, checked first)
 * - a GLB shorter than its header's length or whose chunks run past the end: refused (truncated);
 * - a bufferView past the end of its buffer (or of the bytes the buffer really has), an accessor
 *   of a mesh primitive past the end of its bufferView (or whose elements overlap in it), an index
 *   past its POSITION count, a primitive without POSITION or naming an accessor that does not
 *   exist, an attribute of another count than POSITION's or of the wrong type (POSITION not VEC3,
 *   ...), indices that are not unsigned integers: refused, naming the mesh, the primitive and the
 *   accessor;
 * - primitives without TEXCOORD_0 beside others with it: dropped with a warning, after loading
 *   (garment.ts, garmentFromObject), since three splits primitives into meshes of their own.
 */
import { byteLimitProblem, formatCount, GARMENT_MAX_BYTES, GARMENT_MAX_TRIANGLES, GARMENT_MAX_VERTICES } from '../model/limits.ts';

/** A garment file that Weft cannot use; the message names the file and what is wrong (re-exported by garment.ts). */
export class GarmentError extends Error {
  override readonly name = 'GarmentError';
}

/** `text` with line breaks and other control characters escaped as JSON writes them (\n, \r, \u0000), so that a message quoting it stays one line. */
export function oneLine(text: string): string {
  return text.replace(/[\u0000-\u001f\u007f\u2028\u2029]/g, (c) => NAMED_ESCAPES[c] ?? `\\u${c.charCodeAt(0).toString(16).padStart(4, '0')}`);
}

const NAMED_ESCAPES: Record<string, string> = { '\n': '\\n', '\r': '\\r', '\t': '\\t' };

/** A piece of a file quoted in a message: in double quotes, escaped as JSON.stringify does and to one line, cut at 120 characters. */
export function quote(text: string): string {
  return oneLine(JSON.stringify(text.length > 120 ? `${text.slice(0, 120)}...` : text));
}

/** What a garment file holds, as the limits count it. */
export interface GarmentCounts {
  vertices: number;
  triangles: number;
}

const LIMIT_ADVICE = "decimate it (e.g. Blender's Decimate modifier) or split it";

/** Throws when `bytes` is over GARMENT_MAX_BYTES: "shirt.obj is 130 MiB, over the limit of 128 MiB". */
export function checkGarmentBytes(bytes: number, fileName: string): void {
  const problem = byteLimitProblem(fileName, bytes, GARMENT_MAX_BYTES);
  if (problem) throw new GarmentError(`${problem}; ${LIMIT_ADVICE}`);
}

/** Throws when the counts are over GARMENT_MAX_VERTICES or GARMENT_MAX_TRIANGLES. */
export function checkGarmentCounts(counts: GarmentCounts, fileName: string): void {
  const over = (n: number, what: string, limit: number) => new GarmentError(`${fileName} has ${formatCount(n)} ${what}, over the limit of ${formatCount(limit)}; ${LIMIT_ADVICE}`);
  if (counts.triangles > GARMENT_MAX_TRIANGLES) throw over(counts.triangles, 'triangles', GARMENT_MAX_TRIANGLES);
  if (counts.vertices > GARMENT_MAX_VERTICES) throw over(counts.vertices, 'vertices', GARMENT_MAX_VERTICES);
}

// ---------------------------------------------------------------------------------------------
// OBJ

const SPACE = 32;
const TAB = 9;
const CR = 13;
const LF = 10;
const V = 118; // 'v'
const F = 102; // 'f'

const isBlank = (c: number): boolean => c === SPACE || c === TAB || c === CR;

/**
 * The `v` lines and the triangles of the `f` lines of an OBJ (a face of n corners is n - 2), by a
 * scan of character codes that tokenizes nothing: cheap enough to run before anything else.
 */
export function countObj(text: string): GarmentCounts {
  let vertices = 0;
  let triangles = 0;
  const n = text.length;
  let i = 0;
  while (i < n) {
    let c = text.charCodeAt(i);
    while (c === SPACE || c === TAB) c = text.charCodeAt(++i);
    const next = text.charCodeAt(i + 1);
    if (c === V && (next === SPACE || next === TAB)) vertices++;
    else if (c === F && (next === SPACE || next === TAB)) {
      let corners = 0;
      let inToken = false;
      for (i++; i < n; i++) {
        c = text.charCodeAt(i);
        if (c === LF) break;
        const blank = isBlank(c);
        if (!blank && !inToken) corners++;
        inToken = !blank;
      }
      if (corners > 2) triangles += corners - 2;
      if (i >= n) break;
    }
    const eol = text.indexOf('\n', i);
    if (eol < 0) break;
    i = eol + 1;
  }
  return { vertices, triangles };
}

/** An OBJ's text as OBJLoader is to read it, and what was dropped from it. */
export interface CheckedObj {
  /** The file's text, or a copy without the dropped statements. */
  text: string;
  /** One line each, naming the file: what was repaired. */
  warnings: string[];
}

const NUMBER = /^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;
const INDEX = /^[+-]?\d+$/;

/** A statement that cannot be used: refused, or dropped when the file ends mid-line in it. */
class BadStatement extends Error {}

interface FaceShape {
  hasUv: boolean;
  hasNormal: boolean;
}

/**
 * Checks an OBJ against the garment limits, then line by line as the file's doc comment says:
 * refuses what is corrupt, returns the text with what it repaired dropped. Never calls OBJLoader.
 */
export function checkObj(source: string, fileName: string): CheckedObj {
  checkGarmentCounts(countObj(source), fileName);
  const text = source.includes('\\\n') || source.includes('\\\r\n') ? source.replace(/\\\r?\n/g, '') : source;
  const warnings: string[] = [];
  const dropped: Array<[number, number]> = []; // [start, end) character ranges of dropped lines
  const counts = { v: 0, vt: 0, vn: 0 };
  const withoutUv: Array<{ start: number; end: number; line: number }> = [];
  let facesWithUv = 0;
  let faces = 0;
  const short = { count: 0, first: '' };
  let lastFaceLine = 0;
  const verticesAfterLastFace = { count: 0, firstLine: 0 };

  const resolve = (token: string, kind: 'v' | 'vt' | 'vn', corner: string): void => {
    const noun = { v: 'vertex', vt: 'texture coordinate', vn: 'normal' }[kind];
    if (!INDEX.test(token)) throw new BadStatement(`face corner ${quote(corner)}: ${quote(token)} is not a ${noun} index`);
    const index = Number(token);
    const count = counts[kind];
    if (index === 0) throw new BadStatement(`face corner ${quote(corner)} refers to ${noun} 0; OBJ indices start at 1`);
    if (index > count || -index > count) {
      const defined = `only ${formatCount(count)} ${count === 1 ? `${noun} is` : `${kind === 'v' ? 'vertices' : `${noun}s`} are`} defined before it`;
      throw new BadStatement(`face corner ${quote(corner)} refers to ${noun} ${index}, but ${defined} (the file is cut short or corrupt)`);
    }
  };

  const numbers = (tokens: string[], least: number, what: string, statement: string): void => {
    if (tokens.length < least) throw new BadStatement(`${what} ${quote(statement)} has ${tokens.length} of the ${least} numbers it needs`);
    for (const t of tokens) if (!NUMBER.test(t)) throw new BadStatement(`${what} ${quote(statement)}: ${quote(t)} is not a number`);
  };

  /** Checks one face; returns its shape, or null when it has fewer than 3 corners. */
  const face = (corners: string[]): FaceShape | null => {
    let shape: FaceShape | null = null;
    for (const corner of corners) {
      const parts = corner.split('/');
      if (parts.length > 3) throw new BadStatement(`face corner ${quote(corner)} has more than 3 parts`);
      const hasUv = parts.length >= 2 && parts[1] !== '';
      const hasNormal = parts.length === 3 && parts[2] !== '';
      if ((parts.length === 2 && !hasUv) || (parts.length === 3 && !hasNormal)) throw new BadStatement(`face corner ${quote(corner)} ends in "/"`);
      if (shape && (shape.hasUv !== hasUv || shape.hasNormal !== hasNormal)) {
        const part = hasUv !== shape.hasUv ? ['a texture coordinate', hasUv] as const : ['a normal', hasNormal] as const;
        throw new BadStatement(`face corner ${quote(corner)} has ${part[1] ? '' : 'no '}${part[1] ? part[0] : part[0].replace(/^an? /, '')}, unlike the face's first corner ${quote(corners[0]!)}`);
      }
      shape ??= { hasUv, hasNormal };
      resolve(parts[0]!, 'v', corner);
      if (hasUv) resolve(parts[1]!, 'vt', corner);
      if (hasNormal) resolve(parts[2]!, 'vn', corner);
    }
    return corners.length >= 3 ? shape : null;
  };

  const endsMidLine = text.length > 0 && !text.endsWith('\n');
  let start = 0;
  for (let line = 1; start < text.length; line++) {
    const newline = text.indexOf('\n', start);
    const end = newline < 0 ? text.length : newline + 1;
    const lineStart = start;
    start = end;
    const fast = fastStatement(text, lineStart, newline < 0 ? text.length : newline, counts);
    if (fast === FAST_OTHER) continue;
    if (fast === FAST_V) {
      counts.v++;
      if (lastFaceLine > 0 && verticesAfterLastFace.count++ === 0) verticesAfterLastFace.firstLine = line;
      continue;
    }
    if (fast === FAST_VT || fast === FAST_VN) {
      counts[fast === FAST_VT ? 'vt' : 'vn']++;
      continue;
    }
    if (fast >= FAST_FACE) {
      faces++;
      lastFaceLine = line;
      verticesAfterLastFace.count = 0;
      if (fast & FACE_HAS_UV) facesWithUv++;
      else withoutUv.push({ start: lineStart, end, line });
      continue;
    }
    // FAST_UNSURE: the token-by-token path below says what is wrong, or takes it.
    const statement = text.slice(lineStart, newline < 0 ? text.length : newline).trim();
    const tokens = statement.split(/\s+/);
    const keyword = tokens.shift()!;
    try {
      if (keyword === 'v') {
        numbers(tokens, 3, 'vertex', statement);
        counts.v++;
        if (lastFaceLine > 0 && verticesAfterLastFace.count++ === 0) verticesAfterLastFace.firstLine = line;
      } else if (keyword === 'vt') {
        numbers(tokens, 2, 'texture coordinate', statement);
        counts.vt++;
      } else if (keyword === 'vn') {
        numbers(tokens, 3, 'normal', statement);
        counts.vn++;
      } else if (keyword === 'f') {
        const shape = face(tokens);
        if (!shape && endsMidLine && end === text.length) throw new BadStatement('a face of fewer than 3 corners');
        if (!shape) {
          if (short.count++ === 0) short.first = `line ${line}: ${quote(statement)}`;
          dropped.push([lineStart, end]);
          continue;
        }
        faces++;
        lastFaceLine = line;
        verticesAfterLastFace.count = 0;
        if (shape.hasUv) facesWithUv++;
        else withoutUv.push({ start: lineStart, end, line });
      }
    } catch (e) {
      if (!(e instanceof BadStatement)) throw e;
      if (endsMidLine && end === text.length) {
        warnings.push(`${fileName}: the file ends mid-line at line ${line} (truncated?); dropped the incomplete statement ${quote(statement)}`);
        dropped.push([lineStart, end]);
        continue;
      }
      throw new GarmentError(`${fileName}: line ${line}: ${e.message}`);
    }
  }
  if (short.count > 0) warnings.push(`${fileName}: dropped ${formatCount(short.count)} face${short.count > 1 ? 's' : ''} of fewer than 3 corners, the first at ${short.first}`);
  if (facesWithUv > 0 && withoutUv.length > 0) {
    for (const f of withoutUv) dropped.push([f.start, f.end]);
    warnings.push(`${fileName}: ${formatCount(withoutUv.length)} of ${formatCount(faces)} faces have no texture coordinates (vt), the first at line ${withoutUv[0]!.line}; dropped them (Weft needs uvs on every face)`);
  }
  if (verticesAfterLastFace.count > 0) {
    const n = verticesAfterLastFace.count;
    warnings.push(`${fileName}: ${formatCount(n)} vert${n > 1 ? 'ices' : 'ex'} from line ${verticesAfterLastFace.firstLine} on come after the last face (line ${lastFaceLine}) and no face uses them; is the file cut short?`);
  }
  return { text: dropped.length ? withoutRanges(text, dropped) : text, warnings };
}

const FAST_UNSURE = -1;
const FAST_OTHER = 0;
const FAST_V = 1;
const FAST_VT = 2;
const FAST_VN = 3;
/** A well-formed face: FAST_FACE, plus FACE_HAS_UV and FACE_HAS_NORMAL. */
const FAST_FACE = 4;
const FACE_HAS_UV = 1;
const FACE_HAS_NORMAL = 2;
const SLASH = 47;
const HASH = 35;
const T = 116; // 't'
const N = 110; // 'n'
const V_LINE = /^v(?:[ \t]+[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?){3,}[ \t\r]*$/;
const VT_LINE = /^vt(?:[ \t]+[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?){2,}[ \t\r]*$/;
const VN_LINE = /^vn(?:[ \t]+[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?){3}[ \t\r]*$/;

/**
 * What the line text[from, to) is when it is well formed, by character codes (no tokens, no
 * allocation for faces): FAST_OTHER for a blank line, a comment or a statement the checks ignore,
 * FAST_V / FAST_VT / FAST_VN, FAST_FACE plus its shape for a face of 3 or more corners whose
 * positive indices are all within `counts`, and FAST_UNSURE for anything else (negative indices
 * included), which checkObj's token-by-token path judges and names.
 */
function fastStatement(text: string, from: number, to: number, counts: { v: number; vt: number; vn: number }): number {
  let i = from;
  let c = text.charCodeAt(i);
  while (i < to && (c === SPACE || c === TAB)) c = text.charCodeAt(++i);
  if (i >= to || c === HASH || c === CR) return FAST_OTHER;
  const c1 = text.charCodeAt(i + 1);
  if (i + 1 >= to || c1 === CR) return c === V || c === F ? FAST_UNSURE : FAST_OTHER; // a bare "v" or "f"
  if (c === V) {
    const c2 = text.charCodeAt(i + 2);
    if (c1 === SPACE || c1 === TAB) return V_LINE.test(text.slice(i, to)) ? FAST_V : FAST_UNSURE;
    if (c1 === T && (c2 === SPACE || c2 === TAB)) return VT_LINE.test(text.slice(i, to)) ? FAST_VT : FAST_UNSURE;
    if (c1 === N && (c2 === SPACE || c2 === TAB)) return VN_LINE.test(text.slice(i, to)) ? FAST_VN : FAST_UNSURE;
    return FAST_OTHER; // vp and the like: OBJLoader ignores them
  }
  if (c !== F || !(c1 === SPACE || c1 === TAB)) return FAST_OTHER;
  const limits = [counts.v, counts.vt, counts.vn];
  let corners = 0;
  let shape = -1;
  i++;
  while (true) {
    c = text.charCodeAt(i);
    while (i < to && isBlank(c)) c = text.charCodeAt(++i);
    if (i >= to) break;
    let slot = 0;
    let present = 0;
    while (i < to && !isBlank(c)) {
      if (c === SLASH) {
        if (++slot > 2) return FAST_UNSURE;
      } else if (c >= 48 && c <= 57) {
        let value = 0;
        while (i < to && c >= 48 && c <= 57) {
          value = value * 10 + (c - 48);
          c = text.charCodeAt(++i);
        }
        if (value < 1 || value > limits[slot]! || present & (1 << slot)) return FAST_UNSURE;
        present |= 1 << slot;
        continue;
      } else return FAST_UNSURE;
      c = text.charCodeAt(++i);
    }
    // v, v/vt, v//vn or v/vt/vn, and the same as the first corner's.
    const ok = present & 1 && (slot === 0 || (slot === 1 && present & 2) || (slot === 2 && present & 4));
    if (!ok) return FAST_UNSURE;
    const cornerShape = (present & 2 ? FACE_HAS_UV : 0) | (present & 4 ? FACE_HAS_NORMAL : 0);
    if (shape >= 0 && shape !== cornerShape) return FAST_UNSURE;
    shape = cornerShape;
    corners++;
  }
  return corners >= 3 ? FAST_FACE + shape : FAST_UNSURE;
}

/** `text` without the [start, end) ranges (in any order, never overlapping). */
function withoutRanges(text: string, ranges: Array<[number, number]>): string {
  ranges.sort((a, b) => a[0] - b[0]);
  const pieces: string[] = [];
  let at = 0;
  for (const [s, e] of ranges) {
    pieces.push(text.slice(at, s));
    at = e;
  }
  pieces.push(text.slice(at));
  return pieces.join('');
}

// ---------------------------------------------------------------------------------------------
// glTF and GLB

/** The parts of a glTF's JSON these checks read (anything may be missing in a broken file). */
export interface GltfJson {
  buffers?: Array<{ uri?: string; byteLength?: number }>;
  bufferViews?: Array<{ buffer?: number; byteOffset?: number; byteLength?: number; byteStride?: number }>;
  accessors?: Array<{ bufferView?: number; byteOffset?: number; componentType?: number; count?: number; type?: string; sparse?: unknown }>;
  meshes?: Array<{ name?: string; primitives?: Array<{ attributes?: Record<string, number>; indices?: number; mode?: number }> }>;
  nodes?: Array<{ mesh?: number }>;
}

const GLB_HEADER = 12;
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;

/** A GLB's JSON and its binary chunk, refusing a file cut short. */
export function readGlb(bytes: Uint8Array, fileName: string): { json: unknown; bin?: Uint8Array } {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const cut = (what: string) => new GarmentError(`${fileName} is cut short: ${what} (truncated?)`);
  if (bytes.length < GLB_HEADER + 8) throw cut(`${bytes.length} bytes is less than a GLB header`);
  const declared = view.getUint32(8, true);
  if (declared > bytes.length) throw cut(`its GLB header says ${formatCount(declared)} bytes, the file has ${formatCount(bytes.length)}`);
  const jsonLength = view.getUint32(12, true);
  if (view.getUint32(16, true) !== CHUNK_JSON) throw new GarmentError(`${fileName}: the GLB's first chunk is not JSON`);
  if (20 + jsonLength > bytes.length) throw cut(`its JSON chunk of ${formatCount(jsonLength)} bytes runs past the end of the file`);
  let json: unknown;
  try {
    json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength)));
  } catch (e) {
    throw new GarmentError(`${fileName}: the GLB's JSON chunk is not valid JSON (${oneLine(e instanceof Error ? e.message : String(e))})`);
  }
  const binAt = 20 + jsonLength;
  if (binAt + 8 > Math.min(declared, bytes.length)) return { json };
  const binLength = view.getUint32(binAt, true);
  if (view.getUint32(binAt + 4, true) !== CHUNK_BIN) return { json };
  if (binAt + 8 + binLength > bytes.length) throw cut(`its binary chunk of ${formatCount(binLength)} bytes runs past the end of the file`);
  return { json, bin: bytes.subarray(binAt + 8, binAt + 8 + binLength) };
}

/**
 * A glTF's size as the byte limit counts it: the JSON with each base64 data: URI counted as the
 * bytes it decodes to (a GLB's size is its length).
 */
export function gltfByteSize(json: GltfJson, textLength: number): number {
  let size = textLength;
  for (const b of json.buffers ?? []) {
    const uri = b?.uri;
    if (typeof uri !== 'string' || !uri.startsWith('data:')) continue;
    const payload = uri.length - uri.indexOf(',') - 1;
    size -= payload - Math.floor((payload * 3) / 4);
  }
  return size;
}

const COMPONENT_BYTES: Record<number, number> = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_COMPONENTS: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
/** What each attribute Weft reads must be (glTF 2.0's meshes section). */
const ATTRIBUTE_TYPES: Record<string, string> = { POSITION: 'VEC3', NORMAL: 'VEC3', TANGENT: 'VEC4', TEXCOORD_0: 'VEC2' };
const TRIANGLES = 4;
const TRIANGLE_STRIP = 5;
const TRIANGLE_FAN = 6;

/**
 * Checks a glTF's meshes against the garment limits (each mesh counted as often as nodes use it:
 * POSITION counts, and indices / 3 or POSITION / 3 triangles; strips and fans n - 2) and its
 * primitives' accessors against their bufferViews and buffers, and their indices against POSITION.
 * `bufferBytes(k)` gives buffer k's bytes, or undefined where they are not at hand (an external
 * file, which the loader refuses): those buffers' ranges are checked against byteLength only.
 * `json` is gltfCheck.ts's checked copy: every value has its schema's type.
 */
export function checkGltf(json: GltfJson, fileName: string, bufferBytes: (index: number) => Uint8Array | undefined): void {
  const uses = new Map<number, number>();
  for (const node of json.nodes ?? []) if (typeof node?.mesh === 'number') uses.set(node.mesh, (uses.get(node.mesh) ?? 0) + 1);
  const counts: GarmentCounts = { vertices: 0, triangles: 0 };
  const meshes = json.meshes ?? [];
  meshes.forEach((mesh, m) => {
    const times = uses.get(m) ?? 0;
    (mesh?.primitives ?? []).forEach((p) => {
      const mode = p.mode ?? TRIANGLES;
      const position = json.accessors?.[p.attributes?.POSITION ?? -1];
      if (!position || times === 0 || ![TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN].includes(mode)) return;
      const n = typeof p.indices === 'number' ? (json.accessors?.[p.indices]?.count ?? 0) : (position.count ?? 0);
      counts.vertices += times * (position.count ?? 0);
      counts.triangles += times * (mode === TRIANGLES ? Math.floor(n / 3) : Math.max(0, n - 2));
    });
  });
  checkGarmentCounts(counts, fileName);

  const bufferLengths = new Map<number, number>();
  const bufferLength = (k: number): number => {
    let length = bufferLengths.get(k);
    if (length === undefined) {
      const declared = json.buffers?.[k]?.byteLength ?? 0;
      const bytes = bufferBytes(k);
      length = bytes ? Math.min(declared, bytes.length) : declared;
      bufferLengths.set(k, length);
    }
    return length;
  };
  (json.bufferViews ?? []).forEach((view, v) => {
    const end = (view?.byteOffset ?? 0) + (view?.byteLength ?? 0);
    const k = view?.buffer ?? -1;
    if (!json.buffers?.[k]) throw new GarmentError(`${fileName}: bufferView ${v} names buffer ${k}, which does not exist`);
    const length = bufferLength(k);
    if (end > length) throw new GarmentError(`${fileName}: bufferView ${v} ends at byte ${formatCount(end)}, past the end of buffer ${k} (${formatCount(length)} bytes; the file is cut short or corrupt)`);
  });

  meshes.forEach((mesh, m) => {
    const meshName = mesh?.name ? `mesh ${quote(mesh.name)}` : `mesh ${m}`;
    (mesh?.primitives ?? []).forEach((p, k) => {
      const where = `${fileName}: ${meshName} primitive ${k}`;
      const attributes = p.attributes ?? {};
      if (attributes.POSITION === undefined) throw new GarmentError(`${where} has no POSITION`);
      for (const [name, a] of Object.entries(attributes)) checkAccessor(json, a, `${where}: ${name} accessor ${a}`);
      const vertices = json.accessors![attributes.POSITION]!.count;
      for (const [name, a] of Object.entries(attributes)) {
        const accessor = json.accessors![a]!;
        const type = ATTRIBUTE_TYPES[name];
        if (type && accessor.type !== type) throw new GarmentError(`${where}: ${name} accessor ${a} is ${quote(String(accessor.type))}; a ${name} is ${type}`);
        // glTF: every attribute of a primitive has one element per vertex.
        if (accessor.count !== vertices) throw new GarmentError(`${where}: ${name} accessor ${a} has ${formatCount(accessor.count ?? 0)} elements, POSITION accessor ${attributes.POSITION} has ${formatCount(vertices ?? 0)} (the file is corrupt)`);
      }
      if (p.indices !== undefined) {
        checkAccessor(json, p.indices, `${where}: index accessor ${p.indices}`);
        const indices = json.accessors![p.indices]!;
        if (indices.type !== 'SCALAR' || ![5121, 5123, 5125].includes(indices.componentType ?? 0)) {
          throw new GarmentError(`${where}: index accessor ${p.indices} must hold unsigned integers (SCALAR, componentType 5121, 5123 or 5125), not ${quote(String(indices.type))} of componentType ${indices.componentType}`);
        }
        checkIndices(json, p.indices, attributes.POSITION, bufferBytes, where);
      }
    });
  });
}

/** Throws when accessor `a` does not exist, or its elements run past its bufferView. */
function checkAccessor(json: GltfJson, a: number, where: string): void {
  const accessor = json.accessors?.[a];
  if (!accessor) throw new GarmentError(`${where} does not exist`);
  if (accessor.bufferView === undefined) return; // all zeros (or sparse only): nothing to overrun
  const view = json.bufferViews?.[accessor.bufferView];
  if (!view) throw new GarmentError(`${where} names bufferView ${accessor.bufferView}, which does not exist`);
  const element = (COMPONENT_BYTES[accessor.componentType ?? 0] ?? 0) * (TYPE_COMPONENTS[accessor.type ?? ''] ?? 0);
  if (element === 0) throw new GarmentError(`${where} has an unknown componentType ${accessor.componentType} or type ${quote(String(accessor.type))}`);
  const count = accessor.count ?? 0;
  if (count === 0) return;
  if (view.byteStride !== undefined && view.byteStride < element) throw new GarmentError(`${where}: its elements of ${element} bytes overlap in bufferView ${accessor.bufferView}, whose byteStride is ${view.byteStride}`);
  const end = (accessor.byteOffset ?? 0) + (view.byteStride ?? element) * (count - 1) + element;
  const length = view.byteLength ?? 0;
  if (end > length) {
    throw new GarmentError(`${where} (${formatCount(count)} elements) ends at byte ${formatCount(end)} of bufferView ${accessor.bufferView}, which has ${formatCount(length)} bytes (the file is cut short or corrupt)`);
  }
}

/** Throws naming the first index of accessor `i` that is past the count of POSITION accessor `p`. */
function checkIndices(json: GltfJson, i: number, p: number, bufferBytes: (index: number) => Uint8Array | undefined, where: string): void {
  const accessor = json.accessors![i]!;
  const vertices = json.accessors![p]!.count ?? 0;
  if (accessor.bufferView === undefined || accessor.sparse !== undefined) return;
  const view = json.bufferViews![accessor.bufferView]!;
  const bytes = bufferBytes(view.buffer ?? 0);
  if (!bytes) return;
  const size = COMPONENT_BYTES[accessor.componentType ?? 0]!;
  const data = new DataView(bytes.buffer, bytes.byteOffset + (view.byteOffset ?? 0) + (accessor.byteOffset ?? 0));
  const stride = view.byteStride ?? size;
  const read = size === 1 ? (o: number) => data.getUint8(o) : size === 2 ? (o: number) => data.getUint16(o, true) : (o: number) => data.getUint32(o, true);
  const count = accessor.count ?? 0;
  for (let e = 0; e < count; e++) {
    const index = read(e * stride);
    if (index >= vertices) {
      throw new GarmentError(`${where}: index accessor ${i} holds index ${formatCount(index)} (element ${formatCount(e)}), past the ${formatCount(vertices)} vertices of POSITION accessor ${p} (the file is corrupt)`);
    }
  }
}
