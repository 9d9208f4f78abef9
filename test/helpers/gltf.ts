// Garment fixtures shared by the loader's tests (test/three) and the CLI's (test/cli).

/** A one-quad glTF 2.0 (positions, optional uvs, indices) whose buffer is a data URI or external. */
export function gltfQuad(opts: { uv?: boolean; nodes?: object[]; uri?: string } = {}): { json: Record<string, unknown>; bin: Uint8Array } {
  const positions = new Float32Array([0, 0, 0, 1, 0, 0, 1, 2, 0, 0, 2, 0]);
  const uvs = new Float32Array([0, 0, 0.5, 0, 0.5, 1, 0, 1]);
  const indices = new Uint16Array([0, 1, 2, 0, 2, 3]);
  const bin = new Uint8Array(48 + 32 + 12);
  bin.set(new Uint8Array(positions.buffer), 0);
  bin.set(new Uint8Array(uvs.buffer), 48);
  bin.set(new Uint8Array(indices.buffer), 80);
  const attributes: Record<string, number> = { POSITION: 0 };
  if (opts.uv !== false) attributes.TEXCOORD_0 = 1;
  const json = {
    asset: { version: '2.0' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: opts.nodes ?? [{ name: 'Quad', mesh: 0, translation: [0, 1, 0] }],
    meshes: [{ name: 'Quad', primitives: [{ attributes, indices: 2 }] }],
    buffers: [{ byteLength: bin.length, ...(opts.uri !== undefined ? { uri: opts.uri } : {}) }],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: 48 },
      { buffer: 0, byteOffset: 48, byteLength: 32 },
      { buffer: 0, byteOffset: 80, byteLength: 12 },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 4, type: 'VEC3', min: [0, 0, 0], max: [1, 2, 0] },
      { bufferView: 1, componentType: 5126, count: 4, type: 'VEC2' },
      { bufferView: 2, componentType: 5123, count: 6, type: 'SCALAR' },
    ],
  };
  return { json, bin };
}

/** The quad as a GLB: a 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded with zeros. */
export function glbQuad(): Uint8Array {
  const { json, bin } = gltfQuad();
  const pad = (n: number): number => (4 - (n % 4)) % 4;
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonChunk = new Uint8Array(text.length + pad(text.length)).fill(0x20);
  jsonChunk.set(text);
  const binChunk = new Uint8Array(bin.length + pad(bin.length));
  binChunk.set(bin);
  const out = new Uint8Array(12 + 8 + jsonChunk.length + 8 + binChunk.length);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, out.length, true);
  view.setUint32(12, jsonChunk.length, true);
  view.setUint32(16, 0x4e4f534a, true);
  out.set(jsonChunk, 20);
  view.setUint32(20 + jsonChunk.length, binChunk.length, true);
  view.setUint32(24 + jsonChunk.length, 0x004e4942, true);
  out.set(binChunk, 28 + jsonChunk.length);
  return out;
}
