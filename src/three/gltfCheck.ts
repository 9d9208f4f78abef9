/**
 * The structure of a glTF's JSON (a .gltf, or a GLB's JSON chunk), checked before anything else
 * reads it (src/three/garment.ts): what the glTF 2.0 schema says of the parts Weft draws, so that
 * GLTFLoader never meets a wrong type, an index outside its array or a cycle of nodes.
 * `checkGltfStructure` returns a clean copy of only those parts: the scene drawn, the nodes (name,
 * mesh, children, transform), the meshes (name; primitives with POSITION, NORMAL, TANGENT,
 * TEXCOORD_0, indices and mode), accessors, bufferViews and buffers. Materials, textures, images,
 * cameras, skins, animations, morph targets, other attributes, extensions and extras are left out:
 * Weft brings its own material and draws the mesh at rest, and what the loader never sees cannot
 * trip it. A file that needs a compression extension to be read (Draco, meshopt) is refused.
 *
 * Refused, with a message naming the file and the JSON path (`shirt.gltf: bufferViews[0].buffer
 * must be an index into buffers (0..0), got [[[[...]]]]`): a value of the wrong type; an array
 * with more than GLTF_MAX_ENTRIES entries; an index that is not a non-negative integer, or that
 * is past its array (the accessors', bufferViews' and buffers' ranges are left to checkGltf in
 * garmentCheck.ts, which names the mesh and primitive); a byteOffset, byteLength, byteStride,
 * count, componentType, type or mode that the schema does not allow, a count over
 * GLTF_MAX_ACCESSOR_COUNT, an offset not aligned to its components; a non-finite transform; a node
 * with two parents, in a cycle, or deeper than GLTF_MAX_NODE_DEPTH; no scene; a buffer without a
 * uri other than a GLB's binary chunk. Quoted values are escaped and cut short, so every message
 * is one line.
 */
import { formatCount, GLTF_MAX_ACCESSOR_COUNT, GLTF_MAX_ENTRIES, GLTF_MAX_NODE_DEPTH } from '../model/limits.ts';
import { GarmentError, type GltfJson } from './garmentCheck.ts';

/** The clean copy: GltfJson's parts, checked, with the one scene drawn (as scene 0). */
export interface CheckedGltf extends GltfJson {
  asset: { version: string };
  scene: 0;
  scenes: [{ nodes: number[] }];
  buffers: Array<{ uri?: string; byteLength: number }>;
  bufferViews: Array<{ buffer: number; byteOffset?: number; byteLength: number; byteStride?: number }>;
  nodes: CheckedNode[];
}

interface CheckedNode {
  name?: string;
  mesh?: number;
  children?: number[];
  matrix?: number[];
  translation?: number[];
  rotation?: number[];
  scale?: number[];
}

type JsonObject = Record<string, unknown>;

const COMPONENT_BYTES: Record<number, number> = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const INDEX_COMPONENT_BYTES: Record<number, number> = { 5121: 1, 5123: 2, 5125: 4 };
const TYPE_COMPONENTS: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
/** The attributes Weft reads; the others are left out of the clean copy. */
const KEPT_ATTRIBUTES = ['POSITION', 'NORMAL', 'TANGENT', 'TEXCOORD_0'] as const;
/** Extensions without which the geometry cannot be read: GLTFLoader needs a decoder for them. */
const COMPRESSION = ['KHR_draco_mesh_compression', 'EXT_meshopt_compression'];
const TRANSFORMS = { matrix: 16, translation: 3, rotation: 4, scale: 3 } as const;

const isObject = (v: unknown): v is JsonObject => typeof v === 'object' && v !== null && !Array.isArray(v);

/**
 * A short one-line picture of a JSON value for a message: strings escaped (JSON.stringify) and cut
 * at 40 characters, arrays and objects shown a few levels deep by their first entry, never recursing
 * further (a value nested 20,000 deep must not overflow the stack here either).
 */
export function preview(v: unknown, depth = 0): string {
  if (typeof v === 'string') return JSON.stringify(v.length > 40 ? `${v.slice(0, 40)}...` : v).replace(/[\u2028\u2029]/g, (c) => `\\u${c.charCodeAt(0).toString(16)}`);
  if (v === undefined) return 'nothing';
  if (typeof v !== 'object' || v === null) return String(v);
  if (depth >= 3) return Array.isArray(v) ? '[...]' : '{...}';
  if (Array.isArray(v)) return v.length === 0 ? '[]' : `[${preview(v[0], depth + 1)}${v.length > 1 ? `, ... (${formatCount(v.length)} entries)` : ''}]`;
  const keys = Object.keys(v);
  if (keys.length === 0) return '{}';
  return `{${preview(keys[0])}: ${preview((v as JsonObject)[keys[0]!], depth + 1)}${keys.length > 1 ? ', ...' : ''}}`;
}

/**
 * Checks a glTF's parsed JSON as the file's doc comment says and returns the clean copy of what
 * Weft draws; `glbBin` says whether a GLB's binary chunk is there to be the buffer without a uri.
 */
export function checkGltfStructure(value: unknown, fileName: string, glbBin: boolean): CheckedGltf {
  const fail = (path: string, what: string, got: unknown): never => {
    throw new GarmentError(`${fileName}: ${path} ${what}, got ${preview(got)}`);
  };
  const object = (v: unknown, path: string): JsonObject => (isObject(v) ? v : fail(path, 'must be an object', v));
  const array = (v: unknown, path: string): unknown[] => {
    if (v === undefined) return [];
    if (!Array.isArray(v)) return fail(path, 'must be an array', v);
    if (v.length > GLTF_MAX_ENTRIES) throw new GarmentError(`${fileName}: ${path} has ${formatCount(v.length)} entries, over the limit of ${formatCount(GLTF_MAX_ENTRIES)}`);
    return v;
  };
  const integer = (v: unknown, path: string, min: number, max = Number.MAX_SAFE_INTEGER): number => {
    if (typeof v === 'number' && Number.isInteger(v) && v >= min && v <= max) return v;
    return fail(path, `must be an integer ${max === Number.MAX_SAFE_INTEGER ? `of at least ${min}` : `from ${min} to ${formatCount(max)}`}`, v);
  };
  const optionalInteger = (v: unknown, path: string, min: number, max?: number): number | undefined => (v === undefined ? undefined : integer(v, path, min, max));
  /** An index into `into` (of `length` entries); past its end is refused only when `inRange`. */
  const index = (v: unknown, path: string, into: string, length: number, inRange = true): number => {
    if (typeof v === 'number' && Number.isInteger(v) && v >= 0 && (!inRange || v < length)) return v;
    return fail(path, `must be an index into ${into} (${length > 0 ? `0..${length - 1}` : `${into} is empty`})`, v);
  };
  const string = (v: unknown, path: string): string => (typeof v === 'string' ? v : fail(path, 'must be a string', v));
  const optionalString = (v: unknown, path: string): string | undefined => (v === undefined ? undefined : string(v, path));
  const finiteNumbers = (v: unknown, path: string, n: number): number[] => {
    if (!Array.isArray(v) || v.length !== n || !v.every((x) => typeof x === 'number' && Number.isFinite(x))) return fail(path, `must be an array of ${n} finite numbers`, v);
    return v as number[];
  };
  const enumerated = <T extends string | number>(v: unknown, path: string, allowed: Record<T, unknown>): T => {
    if ((typeof v === 'string' || typeof v === 'number') && Object.hasOwn(allowed, v)) return v as T;
    return fail(path, `must be one of ${Object.keys(allowed).join(', ')}`, v);
  };

  const root = isObject(value) ? value : fail('the glTF JSON', 'must be an object', value);
  const asset = object(root.asset, 'asset');
  const version = string(asset.version, 'asset.version');
  if (!/^2\.\d+$/.test(version)) throw new GarmentError(`${fileName} is glTF version ${preview(version)}; Weft reads glTF 2.0`);
  array(root.extensionsUsed, 'extensionsUsed').forEach((name, k) => string(name, `extensionsUsed[${k}]`));
  array(root.extensionsRequired, 'extensionsRequired').forEach((name, k) => {
    if (COMPRESSION.includes(string(name, `extensionsRequired[${k}]`))) {
      throw new GarmentError(`${fileName} needs the ${name as string} extension (compressed geometry), which Weft does not decode; export it without compression`);
    }
  });

  const rawBuffers = array(root.buffers, 'buffers');
  const rawViews = array(root.bufferViews, 'bufferViews');
  const rawAccessors = array(root.accessors, 'accessors');
  const rawMeshes = array(root.meshes, 'meshes');
  const rawNodes = array(root.nodes, 'nodes');
  const rawScenes = array(root.scenes, 'scenes');

  const buffers = rawBuffers.map((b, k) => {
    const at = `buffers[${k}]`;
    const buffer = object(b, at);
    const uri = optionalString(buffer.uri, `${at}.uri`);
    if (uri === undefined && !(k === 0 && glbBin)) fail(`${at}.uri`, glbBin ? "must be given (only a GLB's first buffer, its binary chunk, has none)" : 'must be given (a .gltf has no binary chunk)', uri);
    return { ...(uri === undefined ? {} : { uri }), byteLength: integer(buffer.byteLength, `${at}.byteLength`, 1) };
  });

  const bufferViews = rawViews.map((v, k) => {
    const at = `bufferViews[${k}]`;
    const view = object(v, at);
    const byteOffset = optionalInteger(view.byteOffset, `${at}.byteOffset`, 0);
    const byteStride = optionalInteger(view.byteStride, `${at}.byteStride`, 4, 252);
    if (byteStride !== undefined && byteStride % 4 !== 0) fail(`${at}.byteStride`, 'must be a multiple of 4', byteStride);
    return {
      buffer: index(view.buffer, `${at}.buffer`, 'buffers', buffers.length, false),
      ...(byteOffset === undefined ? {} : { byteOffset }),
      byteLength: integer(view.byteLength, `${at}.byteLength`, 1),
      ...(byteStride === undefined ? {} : { byteStride }),
    };
  });

  /** Throws when `bytes` from `offset` run past bufferView `v` (a sparse accessor's indices or values). */
  const within = (v: number, offset: number, bytes: number, path: string): void => {
    const length = bufferViews[v]!.byteLength;
    if (offset + bytes > length) throw new GarmentError(`${fileName}: ${path} ends at byte ${formatCount(offset + bytes)} of bufferView ${v}, which has ${formatCount(length)} bytes (the file is cut short or corrupt)`);
  };
  const aligned = (offset: number, size: number, path: string): void => {
    if (offset % size !== 0) fail(path, `must be a multiple of ${size}, the size of its components`, offset);
  };

  const accessors = rawAccessors.map((a, k) => {
    const at = `accessors[${k}]`;
    const accessor = object(a, at);
    const componentType = Number(enumerated(accessor.componentType, `${at}.componentType`, COMPONENT_BYTES));
    const type = enumerated<string>(accessor.type, `${at}.type`, TYPE_COMPONENTS);
    const count = integer(accessor.count, `${at}.count`, 1, GLTF_MAX_ACCESSOR_COUNT);
    const size = COMPONENT_BYTES[componentType]!;
    const byteOffset = optionalInteger(accessor.byteOffset, `${at}.byteOffset`, 0);
    if (byteOffset !== undefined) aligned(byteOffset, size, `${at}.byteOffset`);
    const bufferView = accessor.bufferView === undefined ? undefined : index(accessor.bufferView, `${at}.bufferView`, 'bufferViews', bufferViews.length, false);
    if (accessor.normalized !== undefined && typeof accessor.normalized !== 'boolean') fail(`${at}.normalized`, 'must be true or false', accessor.normalized);
    const out: NonNullable<GltfJson['accessors']>[number] & JsonObject = { componentType, type, count };
    if (bufferView !== undefined) out.bufferView = bufferView;
    if (byteOffset !== undefined) out.byteOffset = byteOffset;
    if (accessor.normalized === true) out.normalized = true;
    for (const bound of ['min', 'max'] as const) if (accessor[bound] !== undefined) out[bound] = finiteNumbers(accessor[bound], `${at}.${bound}`, TYPE_COMPONENTS[type]!);
    if (accessor.sparse !== undefined) {
      const sparse = object(accessor.sparse, `${at}.sparse`);
      const n = integer(sparse.count, `${at}.sparse.count`, 1, count);
      const indices = object(sparse.indices, `${at}.sparse.indices`);
      const values = object(sparse.values, `${at}.sparse.values`);
      const indicesView = index(indices.bufferView, `${at}.sparse.indices.bufferView`, 'bufferViews', bufferViews.length);
      const valuesView = index(values.bufferView, `${at}.sparse.values.bufferView`, 'bufferViews', bufferViews.length);
      const indexType = Number(enumerated(indices.componentType, `${at}.sparse.indices.componentType`, INDEX_COMPONENT_BYTES));
      const indexSize = INDEX_COMPONENT_BYTES[indexType]!;
      const indicesOffset = optionalInteger(indices.byteOffset, `${at}.sparse.indices.byteOffset`, 0) ?? 0;
      const valuesOffset = optionalInteger(values.byteOffset, `${at}.sparse.values.byteOffset`, 0) ?? 0;
      aligned(indicesOffset, indexSize, `${at}.sparse.indices.byteOffset`);
      aligned(valuesOffset, size, `${at}.sparse.values.byteOffset`);
      within(indicesView, indicesOffset, n * indexSize, `${at}.sparse.indices`);
      within(valuesView, valuesOffset, n * size * TYPE_COMPONENTS[type]!, `${at}.sparse.values`);
      out.sparse = { count: n, indices: { bufferView: indicesView, byteOffset: indicesOffset, componentType: indexType }, values: { bufferView: valuesView, byteOffset: valuesOffset } };
    }
    return out;
  });

  const meshes = rawMeshes.map((m, k) => {
    const at = `meshes[${k}]`;
    const mesh = object(m, at);
    const name = optionalString(mesh.name, `${at}.name`);
    const rawPrimitives = array(mesh.primitives, `${at}.primitives`);
    if (rawPrimitives.length === 0) fail(`${at}.primitives`, 'must be a non-empty array', mesh.primitives);
    const primitives = rawPrimitives.map((p, j) => {
      const pat = `${at}.primitives[${j}]`;
      const primitive = object(p, pat);
      const rawAttributes = object(primitive.attributes, `${pat}.attributes`);
      const attributes: Record<string, number> = {};
      for (const attribute of KEPT_ATTRIBUTES) {
        const a = rawAttributes[attribute];
        if (Object.hasOwn(rawAttributes, attribute) && a !== undefined) attributes[attribute] = index(a, `${pat}.attributes.${attribute}`, 'accessors', accessors.length, false);
      }
      const indices = primitive.indices === undefined ? undefined : index(primitive.indices, `${pat}.indices`, 'accessors', accessors.length, false);
      const mode = optionalInteger(primitive.mode, `${pat}.mode`, 0, 6);
      return { attributes, ...(indices === undefined ? {} : { indices }), ...(mode === undefined ? {} : { mode }) };
    });
    return { ...(name === undefined ? {} : { name }), primitives };
  });

  const parent = new Int32Array(rawNodes.length).fill(-1);
  const nodes = rawNodes.map((n, k) => {
    const at = `nodes[${k}]`;
    const node = object(n, at);
    const out: CheckedNode = {};
    const name = optionalString(node.name, `${at}.name`);
    if (name !== undefined) out.name = name;
    if (node.mesh !== undefined) out.mesh = index(node.mesh, `${at}.mesh`, 'meshes', meshes.length);
    if (node.children !== undefined) {
      out.children = array(node.children, `${at}.children`).map((c, j) => {
        const child = index(c, `${at}.children[${j}]`, 'nodes', rawNodes.length);
        if (parent[child] !== -1) throw new GarmentError(`${fileName}: ${at}.children[${j}] names nodes[${child}], already a child of nodes[${parent[child]}] (a node has one parent at most)`);
        parent[child] = k;
        return child;
      });
    }
    for (const [key, n] of Object.entries(TRANSFORMS) as Array<[keyof typeof TRANSFORMS, number]>) {
      if (node[key] !== undefined) out[key] = finiteNumbers(node[key], `${at}.${key}`, n);
    }
    return out;
  });
  checkHierarchy(parent, fileName);

  if (rawScenes.length === 0) throw new GarmentError(`${fileName} has no scene (its scenes array is missing or empty): nothing to draw`);
  const scenes = rawScenes.map((s, k) => {
    const at = `scenes[${k}]`;
    const scene = object(s, at);
    return { nodes: array(scene.nodes, `${at}.nodes`).map((n, j) => index(n, `${at}.nodes[${j}]`, 'nodes', nodes.length)) };
  });
  const drawn = root.scene === undefined ? 0 : index(root.scene, 'scene', 'scenes', scenes.length);
  return { asset: { version }, scene: 0, scenes: [scenes[drawn]!], nodes, meshes, accessors, bufferViews, buffers };
}

/** Throws when the nodes' parent links (-1: a root) form a cycle or a hierarchy deeper than GLTF_MAX_NODE_DEPTH. */
function checkHierarchy(parent: Int32Array, fileName: string): void {
  const UNKNOWN = -1;
  const ON_PATH = -2;
  const depth = new Int32Array(parent.length).fill(UNKNOWN);
  const path: number[] = [];
  for (let start = 0; start < parent.length; start++) {
    path.length = 0;
    let at = start;
    while (at >= 0 && depth[at] === UNKNOWN) {
      depth[at] = ON_PATH;
      path.push(at);
      at = parent[at]!;
    }
    if (at >= 0 && depth[at] === ON_PATH) throw new GarmentError(`${fileName}: nodes[${at}] is its own ancestor (the nodes' children form a cycle)`);
    let d = at < 0 ? 1 : depth[at]! + 1;
    for (let i = path.length - 1; i >= 0; i--, d++) {
      if (d > GLTF_MAX_NODE_DEPTH) throw new GarmentError(`${fileName}: nodes[${path[i]}] lies ${formatCount(d)} levels deep in the node hierarchy, over the limit of ${formatCount(GLTF_MAX_NODE_DEPTH)}`);
      depth[path[i]!] = d;
    }
  }
}
