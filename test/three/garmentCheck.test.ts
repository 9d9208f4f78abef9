// The checks before three's loaders (src/three/garmentCheck.ts): the garment limits from a scan,
// and each refusal or repair of a truncated or inconsistent OBJ, glTF or GLB, on its exact message.
import { afterEach, describe, expect, it, vi } from 'vitest';
import * as THREE from 'three';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { checkObj, countObj } from '../../src/three/garmentCheck.ts';
import { GarmentError, loadGarment } from '../../src/three/garment.ts';
import { gltfQuad } from '../helpers/gltf.ts';

afterEach(() => {
  vi.restoreAllMocks();
});

/** An n x n quad grid OBJ (one metre square, y up) with uvs and normals: v, vt, vn, then f lines, each ending in a newline. */
function gridObj(n: number): string {
  const lines = ['# grid', 'o grid'];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) lines.push(`v ${i / n} ${j / n} 0`);
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) lines.push(`vt ${i / n} ${j / n}`);
  lines.push('vn 0 0 1');
  const id = (i: number, j: number) => j * (n + 1) + i + 1;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      const c = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
      lines.push(`f ${c.map((k) => `${k}/${k}/1`).join(' ')}`);
    }
  }
  return `${lines.join('\n')}\n`;
}

const QUAD = ['v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'v 0 1 0', 'vt 0 0', 'vt 1 0', 'vt 1 1', 'vt 0 1'];
/** The quad's 8 lines, then these; line numbers of `extra` start at 9. */
const quadWith = (...extra: string[]): string => [...QUAD, ...extra].join('\n') + '\n';

describe('countObj and the limits', () => {
  it('counts v lines and the triangles of polygons (n corners: n - 2)', () => {
    expect(countObj(quadWith('f 1/1 2/2 3/3 4/4', '  f 1 2 3', 'f 1 2', 'vt 0 0', '# f 1 2 3 4 5'))).toEqual({ vertices: 4, triangles: 3 });
    expect(countObj(gridObj(3))).toEqual({ vertices: 16, triangles: 18 });
  });

  it('refuses an OBJ over the triangle limit from the scan, before OBJLoader parses anything', async () => {
    const parse = vi.spyOn(OBJLoader.prototype, 'parse');
    const text = `${QUAD.join('\n')}\n${'f 1/1 2/2 3/3\n'.repeat(1_000_001)}`;
    const started = performance.now();
    await expect(loadGarment(text, 'shirt.obj')).rejects.toThrow(
      new GarmentError("shirt.obj has 1,000,001 triangles, over the limit of 1,000,000; decimate it (e.g. Blender's Decimate modifier) or split it"),
    );
    expect(performance.now() - started).toBeLessThan(3000);
    expect(parse).not.toHaveBeenCalled();
    expect(() => checkObj(`${'v 0 0 0\n'.repeat(1_000_001)}`, 'points.obj')).toThrow('points.obj has 1,000,001 vertices, over the limit of 1,000,000');
  });

  it('refuses a glTF over the vertex limit from its accessors, and a file over the byte limit', async () => {
    const { json } = gltfQuad({ uri: 'data:application/octet-stream;base64,' });
    (json.accessors as Array<{ count: number }>)[0].count = 2_000_000;
    await expect(loadGarment(JSON.stringify(json), 'big.gltf')).rejects.toThrow('big.gltf has 2,000,000 vertices, over the limit of 1,000,000; decimate it');
    // Each node that uses a mesh counts it again.
    const { json: twice } = gltfQuad({ uri: 'data:application/octet-stream;base64,' });
    (twice.accessors as Array<{ count: number }>)[2].count = 1_500_003;
    twice.nodes = [{ mesh: 0 }, { mesh: 0 }];
    await expect(loadGarment(JSON.stringify(twice), 'twice.gltf')).rejects.toThrow('twice.gltf has 1,000,002 triangles, over the limit of 1,000,000');
    const huge = new Uint8Array(129 * 1024 * 1024);
    huge.set([0x67, 0x6c, 0x54, 0x46]); // "glTF": a GLB
    await expect(loadGarment(huge, 'huge.glb')).rejects.toThrow('huge.glb is 129 MiB, over the limit of 128 MiB; decimate it');
  });
});

describe('checkObj: refused, naming the line', () => {
  const refuses = (text: string, message: string) => expect(() => checkObj(text, 'q.obj')).toThrow(new GarmentError(message));

  it('a face corner past the vertices, texture coordinates or normals defined before it', () => {
    refuses(quadWith('f 1/1 2/2 9/3'), 'q.obj: line 9: face corner "9/3" refers to vertex 9, but only 4 vertices are defined before it (the file is cut short or corrupt)');
    refuses(quadWith('f -1/-1 -2/-2 -5/-3'), 'q.obj: line 9: face corner "-5/-3" refers to vertex -5, but only 4 vertices are defined before it (the file is cut short or corrupt)');
    refuses(quadWith('f 1/1 2/2 3/7'), 'q.obj: line 9: face corner "3/7" refers to texture coordinate 7, but only 4 texture coordinates are defined before it (the file is cut short or corrupt)');
    refuses(quadWith('vn 0 0 1', 'f 1/1/1 2/2/1 3/3/2'), 'q.obj: line 10: face corner "3/3/2" refers to normal 2, but only 1 normal is defined before it (the file is cut short or corrupt)');
    refuses(quadWith('f 0/1 2/2 3/3'), 'q.obj: line 9: face corner "0/1" refers to vertex 0; OBJ indices start at 1');
    // A face before the vertices it names: OBJLoader resolves indices against those read so far.
    refuses(['vt 0 0', 'f 1/1 1/1 1/1', 'v 0 0 0'].join('\n'), 'q.obj: line 2: face corner "1/1" refers to vertex 1, but only 0 vertices are defined before it (the file is cut short or corrupt)');
  });

  it('tokens that are not numbers, short statements, corners that disagree', () => {
    refuses(quadWith('v 1 abc 0'), 'q.obj: line 9: vertex "v 1 abc 0": "abc" is not a number');
    refuses(quadWith('v nan 0 0'), 'q.obj: line 9: vertex "v nan 0 0": "nan" is not a number');
    refuses(quadWith('v 1 2', 'f 1/1 2/2 3/3'), 'q.obj: line 9: vertex "v 1 2" has 2 of the 3 numbers it needs');
    refuses(quadWith('vt 0.5', 'f 1/1 2/2 3/3'), 'q.obj: line 9: texture coordinate "vt 0.5" has 1 of the 2 numbers it needs');
    refuses(quadWith('f 1/x 2/2 3/3'), 'q.obj: line 9: face corner "1/x": "x" is not a texture coordinate index');
    refuses(quadWith('f 1/1 2 3/3'), 'q.obj: line 9: face corner "2" has no texture coordinate, unlike the face\'s first corner "1/1"');
    refuses(quadWith('f 1/1 2/ 3/3', 'f 1/1 2/2 3/3'), 'q.obj: line 9: face corner "2/" ends in "/"');
    refuses(quadWith('vn 0 0 1', 'f 1/1 2/2/1 3/3'), 'q.obj: line 10: face corner "2/2/1" has a normal, unlike the face\'s first corner "1/1"');
  });
});

describe('checkObj: repaired, with a warning', () => {
  it('drops the incomplete last statement of a file cut mid-line, keeping the faces before it', async () => {
    const full = gridObj(20); // 400 faces, the first face at line 2 + 441 + 441 + 1 + 1 = 886
    const half = full.slice(0, full.indexOf('\n', full.length / 2) + 12); // 11 characters into a face line
    const lastLine = half.split('\n').length;
    const cut = half.split('\n').at(-1)!;
    expect(cut).toMatch(/^f \d+\/\d+\/1 \d/);
    const checked = checkObj(half, 'shirt.obj');
    expect(checked.warnings).toEqual([`shirt.obj: the file ends mid-line at line ${lastLine} (truncated?); dropped the incomplete statement "${cut.trim()}"`]);
    const g = await loadGarment(half, 'shirt.obj');
    expect(g.warnings).toEqual(checked.warnings);
    expect(g.geometry.getIndex()!.count / 6).toBe(lastLine - 886); // the complete faces, two triangles each
    // A complete last line without a newline is no cut.
    expect(checkObj(quadWith('f 1/1 2/2 3/3').trimEnd(), 'q.obj').warnings).toEqual([]);
    expect(checkObj(quadWith('f 1/1 2/2 3/3', 'f 1/1 2/').trimEnd(), 'q.obj').warnings).toEqual(['q.obj: the file ends mid-line at line 10 (truncated?); dropped the incomplete statement "f 1/1 2/"']);
    expect(checkObj(quadWith('f 1/1 2/2 3/3', 'f 1/1 2/2').trimEnd(), 'q.obj').warnings).toEqual(['q.obj: the file ends mid-line at line 10 (truncated?); dropped the incomplete statement "f 1/1 2/2"']);
  });

  it('warns of vertices after the last face', () => {
    expect(checkObj(quadWith('f 1/1 2/2 3/3', 'v 2 2 0', 'v 3 3 0'), 'q.obj').warnings).toEqual([
      'q.obj: 2 vertices from line 10 on come after the last face (line 9) and no face uses them; is the file cut short?',
    ]);
  });

  it('drops faces of fewer than 3 corners, and faces without uvs among faces with them', async () => {
    const text = quadWith('f 1/1 2/2 3/3', 'f 1/1 2/2', 'f 1/1', 'f 1 3 4', 'f 1 2 3', 'f 1/1 3/3 4/4');
    const checked = checkObj(text, 'q.obj');
    expect(checked.warnings).toEqual([
      'q.obj: dropped 2 faces of fewer than 3 corners, the first at line 10: "f 1/1 2/2"',
      'q.obj: 2 of 4 faces have no texture coordinates (vt), the first at line 12; dropped them (Weft needs uvs on every face)',
    ]);
    expect(checked.text).toBe(quadWith('f 1/1 2/2 3/3', 'f 1/1 3/3 4/4'));
    const g = await loadGarment(text, 'q.obj');
    expect(g.geometry.getIndex()!.count).toBe(6);
    expect(g.uvBounds).toEqual({ uMin: 0, uMax: 1, vMin: 0, vMax: 1 }); // no (0, 0) uvs smeared over the dropped faces
  });
});

/** gltfQuad with its buffer embedded, after `edit` changed the JSON or the binary. */
function brokenGltf(edit: (json: Record<string, any>, bin: Uint8Array) => Uint8Array | void): string {
  const { json, bin } = gltfQuad();
  const out = edit(json, bin) ?? bin;
  (json.buffers as Array<Record<string, unknown>>)[0]!.uri = `data:application/octet-stream;base64,${Buffer.from(out).toString('base64')}`;
  return JSON.stringify(json);
}

describe('checkGltf and readGlb: refused, naming the accessor', () => {
  it('an index past the POSITION count', async () => {
    const text = brokenGltf((_, bin) => void new DataView(bin.buffer).setUint16(80 + 10, 7, true));
    await expect(loadGarment(text, 'q.gltf')).rejects.toThrow(
      'q.gltf: mesh "Quad" primitive 0: index accessor 2 holds index 7 (element 5), past the 4 vertices of POSITION accessor 0 (the file is corrupt)',
    );
  });

  it('an accessor past its bufferView, a bufferView past its buffer, a buffer cut short', async () => {
    await expect(loadGarment(brokenGltf((j) => void (j.accessors[0].count = 5)), 'q.gltf')).rejects.toThrow(
      'q.gltf: mesh "Quad" primitive 0: POSITION accessor 0 (5 elements) ends at byte 60 of bufferView 0, which has 48 bytes (the file is cut short or corrupt)',
    );
    await expect(loadGarment(brokenGltf((j) => void (j.bufferViews[2].byteLength = 20)), 'q.gltf')).rejects.toThrow(
      'q.gltf: bufferView 2 ends at byte 100, past the end of buffer 0 (92 bytes; the file is cut short or corrupt)',
    );
    await expect(loadGarment(brokenGltf((_, bin) => bin.slice(0, 60)), 'q.gltf')).rejects.toThrow(
      'q.gltf: bufferView 1 ends at byte 80, past the end of buffer 0 (60 bytes; the file is cut short or corrupt)',
    );
    await expect(loadGarment(brokenGltf((j) => void (j.meshes[0].primitives[0].attributes.TEXCOORD_0 = 9)), 'q.gltf')).rejects.toThrow('q.gltf: mesh "Quad" primitive 0: TEXCOORD_0 accessor 9 does not exist');
  });

  it('a GLB cut short', async () => {
    const text = new TextEncoder().encode(JSON.stringify(gltfQuad().json));
    const glb = new Uint8Array(12 + 8 + text.length + 8 + 92);
    const view = new DataView(glb.buffer);
    view.setUint32(0, 0x46546c67, true);
    view.setUint32(4, 2, true);
    view.setUint32(8, glb.length, true);
    view.setUint32(12, text.length, true);
    view.setUint32(16, 0x4e4f534a, true);
    glb.set(text, 20);
    await expect(loadGarment(glb.slice(0, 200), 'q.glb')).rejects.toThrow(`q.glb is cut short: its GLB header says ${glb.length} bytes, the file has 200 (truncated?)`);
  });

  it('drops primitives without TEXCOORD_0 beside others with it, with a warning', async () => {
    const text = brokenGltf((j) => void j.meshes[0].primitives.push({ attributes: { POSITION: 0 }, indices: 2 }));
    const g = await loadGarment(text, 'two.gltf');
    expect(g.warnings).toEqual(['two.gltf: dropped 1 of 2 meshes without texture coordinates (TEXCOORD_0): mesh "Quad_2" (2 triangles)']);
    expect(g.meshCount).toBe(1);
  });
});

/** A GLB of `jsonText` (padded with spaces) and `bin` (padded with zeros). */
function glbOf(jsonText: string, bin: Uint8Array): Uint8Array {
  const text = new TextEncoder().encode(jsonText + ' '.repeat((4 - (new TextEncoder().encode(jsonText).length % 4)) % 4));
  const binLength = Math.ceil(bin.length / 4) * 4;
  const glb = new Uint8Array(12 + 8 + text.length + 8 + binLength);
  const view = new DataView(glb.buffer);
  view.setUint32(0, 0x46546c67, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, glb.length, true);
  view.setUint32(12, text.length, true);
  view.setUint32(16, 0x4e4f534a, true);
  glb.set(text, 20);
  view.setUint32(20 + text.length, binLength, true);
  view.setUint32(24 + text.length, 0x004e4942, true);
  glb.set(bin, 28 + text.length);
  return glb;
}

/** Rejects with a one-line GarmentError whose message is `message` (a string: exactly; a RegExp: matching). */
async function refused(load: Promise<unknown>, message: string | RegExp): Promise<void> {
  const e = await load.then(
    () => undefined,
    (error: unknown) => error,
  );
  expect(e).toBeInstanceOf(GarmentError);
  const text = (e as GarmentError).message;
  expect(text).not.toMatch(/[\r\n\u2028\u2029]/);
  if (typeof message === 'string') expect(text).toBe(message);
  else expect(text).toMatch(message);
}

describe("checkGltfStructure: the JSON's structure, before GLTFLoader (the fuzzer's reproducers)", () => {
  it('a file without scenes, as glTF and as GLB', async () => {
    await refused(loadGarment(brokenGltf((j) => void delete j.scenes), 'q.gltf'), 'q.gltf has no scene (its scenes array is missing or empty): nothing to draw');
    const { json, bin } = gltfQuad();
    delete json.scenes;
    await refused(loadGarment(glbOf(JSON.stringify(json), bin), 'q.glb'), 'q.glb has no scene (its scenes array is missing or empty): nothing to draw');
  });

  it('an object where an array belongs, a primitive that is not an object', async () => {
    await refused(loadGarment(brokenGltf((j) => void (j.meshes = {})), 'q.gltf'), 'q.gltf: meshes must be an array, got {}');
    await refused(loadGarment(brokenGltf((j) => void (j.bufferViews = {})), 'q.gltf'), 'q.gltf: bufferViews must be an array, got {}');
    await refused(loadGarment(brokenGltf((j) => void (j.meshes[0].primitives = {})), 'q.gltf'), 'q.gltf: meshes[0].primitives must be an array, got {}');
    await refused(loadGarment(brokenGltf((j) => void (j.meshes[0].primitives = [null])), 'q.gltf'), 'q.gltf: meshes[0].primitives[0] must be an object, got null');
  });

  it('a uri that is not a string', async () => {
    for (const uri of [1, null]) {
      const { json } = gltfQuad({ uri: 'data:application/octet-stream;base64,' });
      (json.buffers as Array<Record<string, unknown>>)[0]!.uri = uri;
      await refused(loadGarment(JSON.stringify(json), 'q.gltf'), `q.gltf: buffers[0].uri must be a string, got ${uri}`);
    }
  });

  it('an accessor of no elements', async () => {
    await refused(loadGarment(brokenGltf((j) => void (j.accessors[1].count = 0)), 'q.gltf'), 'q.gltf: accessors[1].count must be an integer from 1 to 3,000,000, got 0');
    // Spec: every attribute of a primitive has POSITION's count.
    await refused(loadGarment(brokenGltf((j) => void (j.accessors[1].count = 3)), 'q.gltf'), 'q.gltf: mesh "Quad" primitive 0: TEXCOORD_0 accessor 1 has 3 elements, POSITION accessor 0 has 4 (the file is corrupt)');
  });

  it('an index nested 20,000 arrays deep, without overflowing the stack', async () => {
    const text = brokenGltf(() => undefined).replace('"buffer":0', `"buffer":${'['.repeat(20_000)}${']'.repeat(20_000)}`);
    await refused(loadGarment(text, 'shirt.gltf'), 'shirt.gltf: bufferViews[0].buffer must be an index into buffers (0..0), got [[[[...]]]]');
  });

  it('refuses a file that made the loader fail twice, leaving no rejection unhandled', async () => {
    const escaped: unknown[] = [];
    const onEscape = (reason: unknown): void => void escaped.push(reason);
    process.on('unhandledRejection', onEscape);
    try {
      const text = brokenGltf((j) => {
        j.bufferViews[0].byteOffset = 'x';
        j.meshes[0].primitives[0].attributes.TEXCOORD_0 = '__proto__';
      });
      await refused(loadGarment(text, 'q.gltf'), 'q.gltf: bufferViews[0].byteOffset must be an integer of at least 0, got "x"');
      await new Promise((resolve) => setImmediate(resolve));
      expect(escaped).toEqual([]);
    } finally {
      process.off('unhandledRejection', onEscape);
    }
    await refused(loadGarment(brokenGltf((j) => void (j.meshes[0].primitives[0].attributes.TEXCOORD_0 = '__proto__')), 'q.gltf'), 'q.gltf: meshes[0].primitives[0].attributes.TEXCOORD_0 must be an index into accessors (0..2), got "__proto__"');
  });

  it('quotes file content escaped, in one line: an OBJ line with a carriage return, broken JSON', async () => {
    await refused(loadGarment('v 0 0 0\nv =\r1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/1 3/1\n', 'q.obj'), 'q.obj: line 2: vertex "v =\\r1 0 0": "=" is not a number');
    const broken = '{"asset": {"version": "2.0"},\n"scenes": [\n,]\n}';
    await refused(loadGarment(broken, 'q.gltf'), /^q\.gltf: not a readable glTF file \(.+\)$/);
    await refused(loadGarment(glbOf(broken, new Uint8Array(4)), 'q.glb'), /^q\.glb: the GLB's JSON chunk is not valid JSON \(.+\)$/);
  });

  it('refuses an array over GLTF_MAX_ENTRIES from its length, quickly', async () => {
    for (const key of ['scenes', 'bufferViews'] as const) {
      const text = brokenGltf((j) => void (j[key] = Array.from({ length: 100_000 }, () => ({ count: 1, diffuse: '#000000' }))));
      const started = performance.now();
      await refused(loadGarment(text, 'q.gltf'), `q.gltf: ${key} has 100,000 entries, over the limit of 65,536`);
      expect(performance.now() - started).toBeLessThan(500);
    }
  });

  it('refuses a cycle of nodes, and a node with two parents', async () => {
    await refused(loadGarment(brokenGltf((j) => void (j.nodes[0].children = [0])), 'q.gltf'), 'q.gltf: nodes[0] is its own ancestor (the nodes\' children form a cycle)');
    await refused(
      loadGarment(brokenGltf((j) => void j.nodes.push({ children: [0] }, { children: [0] })), 'q.gltf'),
      'q.gltf: nodes[2].children[0] names nodes[0], already a child of nodes[1] (a node has one parent at most)',
    );
  });

  it('turns any other error into a one-line GarmentError naming the file', async () => {
    vi.spyOn(THREE.BufferGeometry.prototype, 'computeTangents').mockImplementation(() => {
      throw new TypeError('broken\nin two lines');
    });
    await refused(loadGarment(quadWith('f 1/1 2/2 3/3'), 'q.obj'), 'q.obj: cannot be loaded (TypeError: broken\\nin two lines)');
  });
});
