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

