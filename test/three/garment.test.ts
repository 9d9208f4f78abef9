import { describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { detectGarmentFormat, embedGltfBuffers, GarmentError, loadGarment, uvBounds, type Garment } from '../../src/three/garment.ts';
import { createJeansGeometry, jeansRegions } from '../../src/three/scenes/jeans/index.ts';
import { glbQuad, gltfQuad } from '../helpers/gltf.ts';

const QUAD_V = ['v 0 0 0', 'v 1 0 0', 'v 1 2 0', 'v 0 2 0'];
const QUAD_VT = ['vt 0 0', 'vt 0.5 0', 'vt 0.5 1', 'vt 0 1'];

function objQuad(opts: { vt?: boolean; vn?: boolean; name?: string; offset?: number } = {}): string {
  const o = opts.offset ?? 0;
  const corner = (k: number): string => `${k + o}${opts.vt === false ? (opts.vn ? '//1' : '') : `/${k + o}${opts.vn ? '/1' : ''}`}`;
  return [
    `o ${opts.name ?? 'quad'}`,
    ...QUAD_V,
    ...(opts.vt === false ? [] : QUAD_VT),
    ...(opts.vn ? ['vn 0 0 1'] : []),
    `f ${corner(1)} ${corner(2)} ${corner(3)}`,
    `f ${corner(1)} ${corner(3)} ${corner(4)}`,
  ].join('\n');
}

function gltfText(opts: Parameters<typeof gltfQuad>[0] = {}): string {
  const { json, bin } = gltfQuad(opts);
  const uri = opts.uri ?? `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}`;
  (json.buffers as Array<Record<string, unknown>>)[0].uri = uri;
  return JSON.stringify(json);
}


/** The garment is ready for the material: indexed, finite, unit normals facing +z (the quad's front), tangents along +u. */
function expectReadyQuad(g: Garment): void {
  const geometry = g.geometry;
  expect(geometry.getIndex()).not.toBeNull();
  for (const name of ['position', 'normal', 'uv', 'tangent']) expect(geometry.hasAttribute(name)).toBe(true);
  const normal = geometry.getAttribute('normal');
  const tangent = geometry.getAttribute('tangent');
  expect(tangent.itemSize).toBe(4);
  for (let i = 0; i < normal.count; i++) {
    expect(normal.getZ(i)).toBeCloseTo(1, 5);
    expect(tangent.getX(i)).toBeCloseTo(1, 5);
    expect(tangent.getW(i)).toBe(1);
  }
  expect(g.uvBounds).toEqual({ uMin: 0, uMax: 0.5, vMin: 0, vMax: 1 });
}

describe('loadGarment: OBJ', () => {
  it('loads an OBJ with texture coordinates, computing smooth normals and tangents', async () => {
    const g = await loadGarment(objQuad(), 'quad.obj');
    expect(g.format).toBe('obj');
    expect(g.meshCount).toBe(1);
    expect(g.geometry.getAttribute('position').count).toBe(4); // welded
    expect(g.geometry.getIndex()!.count).toBe(6);
    expect(g.notes).toEqual(['computed vertex normals', 'computed tangents']);
    expectReadyQuad(g);
    expect(g.geometry.userData.uvBounds).toEqual(g.uvBounds);
  });

  it('keeps the file\'s normals and merges several objects', async () => {
    const g = await loadGarment(objQuad({ vn: true }), 'quad.obj');
    expect(g.notes).toEqual(['computed tangents']);
    expectReadyQuad(g);
    const two = await loadGarment(`${objQuad({ name: 'a' })}\n${objQuad({ name: 'b', offset: 4 })}`, 'two.obj');
    expect(two.meshCount).toBe(2);
    expect(two.geometry.getIndex()!.count).toBe(12);
  });

  it('says so when the OBJ has no texture coordinates', async () => {
    await expect(loadGarment(objQuad({ vt: false }), 'garment.obj')).rejects.toThrow(
      new GarmentError('garment.obj has no texture coordinates (vt); Weft needs uvs along the warp'),
    );
    // vt lines, but faces that do not use them.
    const unused = [...QUAD_V, ...QUAD_VT, 'f 1 2 3', 'f 1 3 4'].join('\n');
    await expect(loadGarment(unused, 'garment.obj')).rejects.toThrow('garment.obj: mesh 1 has no texture coordinates (uv); Weft needs uvs along the warp');
  });

  it('rejects NaN positions, naming the line (OBJ) or the mesh and the vertex (glTF)', async () => {
    const text = objQuad({ name: 'leg' }).replace('v 1 0 0', 'v nan 0 0');
    await expect(loadGarment(text, 'nan.obj')).rejects.toThrow(/^nan\.obj: line 3: vertex "v nan 0 0": "nan" is not a number$/);
    const { json, bin } = gltfQuad({ uri: '' });
    new DataView(bin.buffer).setFloat32(12, NaN, true);
    (json.buffers as Array<Record<string, unknown>>)[0].uri = `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}`;
    await expect(loadGarment(JSON.stringify(json), 'nan.gltf')).rejects.toThrow(/^nan\.gltf: mesh "Quad": 1 vertex has non-finite \(NaN or infinite\) positions, the first is vertex 1$/);
  });

  it('rejects non-finite normals, and computes tangents instead of using non-finite ones', async () => {
    /** The quad with a second buffer holding its normals (and tangents), `bad` set at vertex 2. */
    const withFrame = (bad: 'normal' | 'tangent'): string => {
      const { json, bin } = gltfQuad({ uri: '' });
      (json.buffers as Array<Record<string, unknown>>)[0].uri = `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}`;
      const normals = new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]);
      const tangents = new Float32Array([1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1]);
      (bad === 'normal' ? normals : tangents)[bad === 'normal' ? 6 : 8] = Infinity;
      const frame = new Uint8Array(48 + 64);
      frame.set(new Uint8Array(normals.buffer), 0);
      frame.set(new Uint8Array(tangents.buffer), 48);
      (json.buffers as object[]).push({ byteLength: frame.length, uri: `data:application/octet-stream;base64,${Buffer.from(frame).toString('base64')}` });
      (json.bufferViews as object[]).push({ buffer: 1, byteOffset: 0, byteLength: 48 }, { buffer: 1, byteOffset: 48, byteLength: 64 });
      (json.accessors as object[]).push({ bufferView: 3, componentType: 5126, count: 4, type: 'VEC3' }, { bufferView: 4, componentType: 5126, count: 4, type: 'VEC4' });
      const primitive = (json.meshes as Array<{ primitives: Array<{ attributes: Record<string, number> }> }>)[0].primitives[0];
      Object.assign(primitive.attributes, { NORMAL: 3, TANGENT: 4 });
      return JSON.stringify(json);
    };
    await expect(loadGarment(withFrame('normal'), 'n.gltf')).rejects.toThrow(/^n\.gltf: mesh "Quad": 1 vertex has non-finite \(NaN or infinite\) normals, the first is vertex 2$/);
    const garment = await loadGarment(withFrame('tangent'), 't.gltf');
    expect(garment.notes).toContain('computed tangents');
    const tangent = garment.geometry.getAttribute('tangent');
    for (let i = 0; i < tangent.count * 4; i++) expect(Number.isFinite(tangent.array[i])).toBe(true);
  });
});

/** A w x h x d box's four side walls (a tube, open at both ends) along `up`, with uvs whose v runs along `up`, as OBJ text. */
function tubeObj(opts: { w: number; h: number; d: number; up: 'y' | 'z'; header?: string; uvOffset?: number; uvScale?: number }): string {
  const { w, h, d } = opts;
  const o = opts.uvOffset ?? 0;
  const k = opts.uvScale ?? 1;
  const ring = [[0, 0], [w, 0], [w, d], [0, d], [0, 0]]; // x, depth
  const point = (x: number, depth: number, height: number): string => (opts.up === 'y' ? `v ${x} ${height} ${depth}` : `v ${x} ${-depth} ${height}`);
  const lines = [opts.header ?? '# a tube'];
  let s = 0;
  for (const [x, depth] of ring) {
    lines.push(point(x!, depth!, 0), point(x!, depth!, h));
    lines.push(`vt ${o + k * s} ${o}`, `vt ${o + k * s} ${o + k * h}`);
    s += 1;
  }
  for (let i = 0; i < 4; i++) {
    const [a, b, c, e] = [2 * i + 1, 2 * i + 3, 2 * i + 4, 2 * i + 2];
    lines.push(`f ${a}/${a} ${b}/${b} ${c}/${c} ${e}/${e}`);
  }
  return `${lines.join('\n')}\n`;
}

function box(g: Garment): THREE.Vector3 {
  return new THREE.Box3().setFromBufferAttribute(g.geometry.getAttribute('position') as THREE.BufferAttribute).getSize(new THREE.Vector3());
}

describe('loadGarment: units and up axis', () => {
  it('takes a garment-sized OBJ for y-up metres without a word', async () => {
    const g = await loadGarment(tubeObj({ w: 0.5, h: 0.8, d: 0.3, up: 'y' }), 'skirt.obj');
    expect([g.up, g.units, g.warnings]).toEqual(['y', 'm', []]);
    expect(box(g).y).toBeCloseTo(0.8, 6);
  });

  it('guesses centimetres and millimetres from the extent, saying so', async () => {
    const cm = await loadGarment(tubeObj({ w: 50, h: 172, d: 30, up: 'y', uvScale: 0.01 }), 'coat.obj');
    expect(cm.units).toBe('cm');
    expect(cm.warnings).toEqual(['coat.obj: guessed its units are centimetres: it is 172 units across, too large for a garment in metres; --units m|cm|mm|in overrides']);
    expect(box(cm).y).toBeCloseTo(1.72, 5);
    const mm = await loadGarment(tubeObj({ w: 500, h: 1500, d: 300, up: 'y', uvScale: 0.001 }), 'coat.obj');
    expect(mm.units).toBe('mm');
    expect(mm.warnings).toEqual(['coat.obj: guessed its units are millimetres: it is 1,500 units across, too large for a garment in metres or centimetres; --units m|cm|mm|in overrides']);
    expect(box(mm).y).toBeCloseTo(1.5, 5);
    const inches = await loadGarment(tubeObj({ w: 20, h: 60, d: 12, up: 'y', uvScale: 0.0254 }), 'coat.obj', { units: 'in' });
    expect([inches.units, inches.warnings]).toEqual(['in', []]);
    expect(box(inches).y).toBeCloseTo(60 * 0.0254, 5);
  });

  it('guesses z-up from a tall z or a warp along z, unless an exporter comment says y-up, and turns it y-up', async () => {
    const tall = await loadGarment(tubeObj({ w: 0.5, h: 1.2, d: 0.3, up: 'z' }), 'dress.obj');
    expect(tall.up).toBe('z');
    expect(tall.warnings).toEqual(['dress.obj: guessed it is z-up: it is 1.20 tall in z and 0.300 in y, and no exporter comment says y-up; turned it y-up; --up y|z overrides']);
    expect(box(tall).y).toBeCloseTo(1.2, 6);
    // As wide as it is long: only the warp (uv v, along the garment's length) tells.
    const skirt = await loadGarment(tubeObj({ w: 0.6, h: 0.6, d: 0.6, up: 'z' }), 'skirt.obj');
    expect(skirt.up).toBe('z');
    expect(skirt.warnings[0]).toMatch(/^skirt\.obj: guessed it is z-up: its warp \(the uvs' v\) runs along z, \d.* times as much as along y, and no exporter comment says y-up; turned it y-up; --up y\|z overrides$/);
    expect(box(skirt).y).toBeCloseTo(0.6, 6);
    const n = skirt.geometry.getAttribute('normal');
    for (let i = 0; i < n.count; i++) expect(Math.abs(n.getY(i))).toBeLessThan(1e-6); // the walls' normals turned with them
    const blender = await loadGarment(tubeObj({ w: 0.5, h: 1.2, d: 0.3, up: 'z', header: '# Blender 4.2.0\n# www.blender.org' }), 'dress.obj');
    expect([blender.up, blender.warnings]).toEqual(['y', []]);
    const told = await loadGarment(tubeObj({ w: 0.5, h: 1.2, d: 0.3, up: 'z' }), 'dress.obj', { up: 'y' });
    expect([told.up, told.warnings]).toEqual(['y', []]);
    expect(box(told).z).toBeCloseTo(1.2, 6);
  });

  it('takes glTF as y-up metres, or as the caller says', async () => {
    const g = await loadGarment(gltfText(), 'quad.gltf');
    expect([g.up, g.units, g.warnings]).toEqual(['y', 'm', []]);
    const turned = await loadGarment(gltfText(), 'quad.gltf', { up: 'z', units: 'cm' });
    const size = box(turned);
    expect([size.x, size.y, size.z].map((v) => +v.toFixed(6))).toEqual([0.01, 0, 0.02]);
  });
});

describe('loadGarment: uvs far from the origin', () => {
  it('shifts uvs by whole units, keeping the weave phase, and reports the bounds after the shift', async () => {
    const text = tubeObj({ w: 0.5, h: 0.8, d: 0.3, up: 'y', uvOffset: 1000.25 });
    const g = await loadGarment(text, 'udim.obj');
    expect(g.uvShift).toEqual({ u: 1000, v: 1000 });
    expect(g.uvBounds.uMin).toBeCloseTo(0.25, 3);
    expect(g.uvBounds.vMin).toBeCloseTo(0.25, 3);
    expect(g.uvBounds.uMax).toBeCloseTo(4.25, 3);
    expect(g.uvBounds.vMax).toBeCloseTo(1.05, 3);
    expect(g.geometry.userData.uvBounds).toEqual(g.uvBounds);
    const plain = await loadGarment(tubeObj({ w: 0.5, h: 0.8, d: 0.3, up: 'y', uvOffset: 0.25 }), 'plain.obj');
    const [a, b] = [g.geometry.getAttribute('uv'), plain.geometry.getAttribute('uv')];
    for (let i = 0; i < a.count; i++) {
      expect(a.getX(i)).toBeCloseTo(b.getX(i), 3); // float32 at 1000 keeps 6e-5
      expect(a.getY(i)).toBeCloseTo(b.getY(i), 3);
    }
    expect(g.warnings).toEqual([]);
  });

  it('warns when one uv island spans more than the shader keeps precise', async () => {
    const g = await loadGarment(tubeObj({ w: 0.5, h: 0.8, d: 0.3, up: 'y', uvScale: 512 }), 'pixels.obj');
    expect(g.warnings).toEqual([
      "pixels.obj: one uv island spans 2,048 x 410 uv units, over the 100 that the shader's weave keeps precise at (a uv unit is a metre of cloth); are its uvs in pixels or centimetres? scale them to metres or 0..1",
    ]);
  });
});

describe('loadGarment: glTF', () => {
  it('loads a glTF with an embedded buffer, applying the node transform', async () => {
    const g = await loadGarment(gltfText(), 'quad.gltf');
    expect(g.format).toBe('gltf');
    expectReadyQuad(g);
    const box = new THREE.Box3().setFromBufferAttribute(g.geometry.getAttribute('position') as THREE.BufferAttribute);
    expect(box.min.y).toBeCloseTo(1, 6);
    expect(box.max.y).toBeCloseTo(3, 6);
  });

  it('loads the same quad from a GLB, as bytes or as an ArrayBuffer', async () => {
    const bytes = glbQuad();
    expect(detectGarmentFormat(bytes, 'quad.glb')).toBe('glb');
    expectReadyQuad(await loadGarment(bytes, 'quad.glb'));
    expectReadyQuad(await loadGarment(bytes.slice().buffer, 'quad.glb'));
  });

  it('keeps front faces outwards under a mirroring node', async () => {
    const g = await loadGarment(gltfText({ nodes: [{ name: 'Quad', mesh: 0, scale: [-1, 1, 1] }] }), 'mirror.gltf');
    const n = g.geometry.getAttribute('normal');
    for (let i = 0; i < n.count; i++) expect(n.getZ(i)).toBeCloseTo(1, 5);
  });

  it('names what is missing: uvs, meshes, buffers', async () => {
    await expect(loadGarment(gltfText({ uv: false }), 'garment.gltf')).rejects.toThrow('garment.gltf: mesh "Quad" has no texture coordinates (uv); Weft needs uvs along the warp');
    const empty = JSON.stringify({ asset: { version: '2.0' }, scene: 0, scenes: [{ nodes: [0] }], nodes: [{ name: 'empty' }] });
    await expect(loadGarment(empty, 'empty.gltf')).rejects.toThrow('empty.gltf has no triangle mesh');
    await expect(loadGarment(gltfText({ uri: 'missing.bin' }), 'external.gltf')).rejects.toThrow(
      'external.gltf refers to an external file "missing.bin"; embed its buffers (GLB, or base64 data: URIs)',
    );
  });

  it('embeds the files a .gltf names (embedGltfBuffers), and leaves everything else as it is', async () => {
    const { json, bin } = gltfQuad({ uri: 'sub/quad%20data.bin' });
    const asked: string[] = [];
    const embedded = embedGltfBuffers(JSON.stringify(json), 'quad.gltf', (name) => (asked.push(name), bin));
    expect(asked).toEqual(['sub/quad data.bin']);
    expect((await loadGarment(embedded, 'quad.gltf')).uvBounds).toEqual({ uMin: 0, uMax: 0.5, vMin: 0, vMax: 1 });
    const never = () => {
      throw new Error('not asked');
    };
    for (const data of [glbQuad(), objQuad(), gltfText(), '{ not json "asset": 1']) expect(embedGltfBuffers(data, 'x', never)).toBe(data);
    const text = (uri: string) => JSON.stringify(gltfQuad({ uri }).json);
    expect(() => embedGltfBuffers(text('http://x/q.bin'), 'q.gltf', never)).toThrow('q.gltf: buffer 0 is a URL ("http://x/q.bin"); only files beside the .gltf, or data: URIs, can be read');
    expect(() => embedGltfBuffers(text('q.bin'), 'q.gltf', never)).toThrow('q.gltf: cannot read buffer 0\'s file "q.bin": not asked');
    expect(() => embedGltfBuffers(text('q.bin'), 'q.gltf', () => undefined)).toThrow('q.gltf: buffer 0\'s file "q.bin" is missing; open it together with the .gltf');
    expect(() => embedGltfBuffers(text('q.bin'), 'q.gltf', () => bin.slice(0, 10))).toThrow('q.gltf: buffer 0\'s file "q.bin" has 10 bytes, the glTF says 92');
    expect(() => embedGltfBuffers(text('q%E0.bin'), 'q.gltf', never)).toThrow('q.gltf: buffer 0\'s file name "q%E0.bin" is not a valid URI');
  });
});

describe('loadGarment: other files', () => {
  it('rejects files that are no garment, showing how they start', async () => {
    const png = new Uint8Array([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13]);
    await expect(loadGarment(png, 'photo.obj')).rejects.toThrow('photo.obj is not a glTF, GLB or OBJ file: it starts with 89 50 4e 47 0d 0a 1a 0a ".PNG...."');
    await expect(loadGarment('hello world', 'notes.gltf')).rejects.toThrow('notes.gltf is not a glTF, GLB or OBJ file: it starts with 68 65 6c 6c 6f 20 77 6f "hello wo"');
    await expect(loadGarment(new Uint8Array(0), 'nothing.glb')).rejects.toThrow('nothing.glb is not a glTF, GLB or OBJ file: it starts with nothing (empty)');
    await expect(loadGarment('{"hello": 1}', 'data.json')).rejects.toThrow(GarmentError);
  });

  it('gives the uv range of any geometry, e.g. the jeans\' for their wash map', () => {
    const b = uvBounds(createJeansGeometry());
    const r = jeansRegions().bounds;
    expect(b.uMin).toBeCloseTo(r.uMin, 6);
    expect(b.uMax).toBeCloseTo(r.uMax, 6);
    expect(b.vMax).toBeCloseTo(r.vMax, 6);
    expect(() => uvBounds(new THREE.BufferGeometry())).toThrow(/no uv attribute/);
  });
});
