// Fuzzing garment import (src/three/garment.ts loadGarment, which runs in Node): an OBJ grid with
// uvs and normals mutated as text, a self-contained glTF mutated as a JSON tree and as text, and a
// GLB mutated as bytes. loadGarment may refuse with a GarmentError whose message is one line
// naming the file; a garment it returns must be ready for the material (indexed, with finite
// positions and uvs and finite uv bounds).
import fc from 'fast-check';
import type * as THREE from 'three';
import { describe, it } from 'vitest';
import { GarmentError, loadGarment, type Garment } from '../../src/three/garment.ts';
import { byteMutations, jsonTextMutation, mutateBytes, mutateJsonText, mutateText, textMutations } from './mutate.ts';
import { fuzz, fuzzTimeoutMs, notOneLineNaming, type FuzzTarget } from './runFuzz.ts';
import { glbQuad } from '../helpers/gltf.ts';
import { gltfJson, objGrid } from './seeds.ts';

/** The short run's cases per format (the long run takes LONG_FACTOR times as many). */
const CASES = { obj: 600, gltf: 500, glb: 500 } as const;

function garmentRefusal(file: string): (e: unknown) => string | undefined {
  return (e) => {
    if (!(e instanceof GarmentError)) return `threw ${e instanceof Error ? `${e.constructor.name}: ${e.message.slice(0, 300)}` : String(e)}, not a GarmentError`;
    return notOneLineNaming(e, file);
  };
}

function allFinite(attr: THREE.BufferAttribute | THREE.InterleavedBufferAttribute, what: string): void {
  for (let i = 0; i < attr.count; i++) {
    for (let c = 0; c < attr.itemSize; c++) if (!Number.isFinite(attr.getComponent(i, c))) throw new Error(`a loaded garment has a non-finite ${what} at vertex ${i}`);
  }
}

/** A garment loadGarment returned is indexed, with finite positions and uvs and finite uv bounds. */
function wholeGarment(result: unknown): void {
  const g = result as Garment;
  if (!g.geometry.getIndex()) throw new Error('a loaded garment has no index');
  allFinite(g.geometry.getAttribute('position'), 'position');
  allFinite(g.geometry.getAttribute('uv'), 'uv');
  const b = g.uvBounds;
  if (![b.uMin, b.uMax, b.vMin, b.vMax].every(Number.isFinite)) throw new Error(`a loaded garment has uv bounds ${JSON.stringify(b)}`);
  g.geometry.dispose();
}

function garmentTarget<T>(format: string, file: string, cases: number, input: fc.Arbitrary<T>): FuzzTarget<T> {
  return { format, cases, input, parse: (data) => loadGarment(data as string | Uint8Array, file), refusal: garmentRefusal(file), accepted: wholeGarment };
}

describe('fuzz: garments', () => {
  it('mutated OBJ files load, or are refused with a one-line GarmentError naming the file', { timeout: fuzzTimeoutMs(CASES.obj) }, async () => {
    const seed = objGrid();
    await fuzz(garmentTarget('OBJ garment', 'fuzzed.obj', CASES.obj, textMutations(6).map((m) => mutateText(seed, m))));
  });

  it('mutated glTF files load, or are refused with a one-line GarmentError naming the file', { timeout: fuzzTimeoutMs(CASES.gltf) }, async () => {
    const seed = gltfJson();
    await fuzz(garmentTarget('glTF garment', 'fuzzed.gltf', CASES.gltf, jsonTextMutation.map((m) => mutateJsonText(seed, m))));
  });

  it('mutated GLB files load, or are refused with a one-line GarmentError naming the file', { timeout: fuzzTimeoutMs(CASES.glb) }, async () => {
    const seed = glbQuad();
    await fuzz(garmentTarget('GLB garment', 'fuzzed.glb', CASES.glb, byteMutations(6).map((m) => mutateBytes(seed, m))));
  });
});
