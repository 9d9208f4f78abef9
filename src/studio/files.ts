// The studio's files in and out: a garment file (glTF, GLB or OBJ, a .gltf with the buffers beside
// it) read into a geometry, a wash map image read into pixels as stored, and a download of what the
// studio writes (a picture, the fabric's JSON, its WIF). Every reader throws an Error whose message
// names the file and what is wrong with it; none of them changes the studio's state.
import type * as THREE from 'three';
import type { UvBounds } from '../model/index.ts';
import { byteLimitProblem, GARMENT_MAX_BYTES, IMAGE_MAX_BYTES, JSON_MAX_BYTES, WIF_MAX_BYTES } from '../model/limits.ts';
import { checkWashImageHeader, type WashPixels } from '../model/washImage.ts';
import { embedGltfBuffers, loadGarment } from '../three/garment.ts';

/** A file as the studio keeps it: its name and bytes (what IndexedDB stores for a reload). */
export interface NamedBytes {
  name: string;
  bytes: Uint8Array;
}

export interface LoadedGarment {
  name: string;
  geometry: THREE.BufferGeometry;
  uvBounds: UvBounds;
  /** "1 mesh, computed vertex normals", then loadGarment's warnings: what the status line says after loading. */
  summary: string;
}

/** Throws naming the file when it is over `limit` bytes: checked before any byte is read. */
function checkFileSize(file: File, limit: number): void {
  const problem = byteLimitProblem(file.name, file.size, limit);
  if (problem) throw new Error(problem);
}

/** The garment files' bytes (a garment and its buffers), refused before reading when over GARMENT_MAX_BYTES together. */
export async function fileBytes(files: readonly File[]): Promise<NamedBytes[]> {
  const total = files.reduce((sum, f) => sum + f.size, 0);
  const problem = byteLimitProblem(files.length === 1 ? files[0]!.name : `${files.length} garment files together`, total, GARMENT_MAX_BYTES);
  if (problem) throw new Error(problem);
  return Promise.all(files.map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
}

/**
 * The garment among `files` (the first .glb, .gltf or .obj; a .gltf's buffers are the other files,
 * found by the last part of their uri).
 */
export async function readGarment(files: readonly NamedBytes[]): Promise<LoadedGarment> {
  if (files.length === 0) throw new Error('no garment file was chosen');
  const file = files.find((f) => /\.(glb|gltf|obj)$/i.test(f.name)) ?? files[0]!;
  const others = new Map(files.filter((f) => f !== file).map((f) => [f.name, f.bytes] as const));
  const data = embedGltfBuffers(file.bytes, file.name, (name) => others.get(name.split('/').pop()!));
  const loaded = await loadGarment(data, file.name);
  const meshes = `${loaded.meshCount} mesh${loaded.meshCount > 1 ? 'es' : ''}`;
  return { name: file.name, geometry: loaded.geometry, uvBounds: loaded.uvBounds, summary: [[meshes, ...loaded.notes].join(', '), ...loaded.warnings].join('; ') };
}

/** A wash map file's pixels, decoded by the browser as stored (no colour management). */
export async function readWashImage(file: File): Promise<WashPixels> {
  checkFileSize(file, IMAGE_MAX_BYTES);
  const bytes = new Uint8Array(await file.arrayBuffer());
  if (bytes.length === 0) throw new Error(`${file.name} is empty (0 bytes)`);
  checkWashImageHeader(bytes, file.name);
  let bitmap: ImageBitmap;
  try {
    bitmap = await createImageBitmap(file, { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
  } catch {
    throw new Error(`${file.name}: not a readable PNG or JPEG (the browser cannot decode it)`);
  }
  const { width, height } = bitmap;
  const context = new OffscreenCanvas(width, height).getContext('2d');
  if (!context) throw new Error('this browser has no 2D canvas to read the wash map with');
  context.drawImage(bitmap, 0, 0);
  bitmap.close();
  return { width, height, data: context.getImageData(0, 0, width, height).data };
}

/** A text file's contents, with a message naming the file when it is not text. */
export async function readText(file: File): Promise<string> {
  checkFileSize(file, /\.wif$/i.test(file.name) ? WIF_MAX_BYTES : JSON_MAX_BYTES);
  const bytes = new Uint8Array(await file.arrayBuffer());
  if (bytes.length === 0) throw new Error(`${file.name} is empty (0 bytes)`);
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    // WIF files from older programs are often Windows-1252: read them as such.
    if (/\.wif$/i.test(file.name)) return new TextDecoder('windows-1252').decode(bytes);
    throw new Error(`${file.name} is not a text file (it is not valid UTF-8)`);
  }
}

/** A file name from a fabric's name: letters, digits, dashes; "fabric" when nothing is left. */
export function fileStem(name: string): string {
  const stem = name.trim().replace(/[^\p{L}\p{N}]+/gu, '-').replace(/^-+|-+$/g, '').slice(0, 60);
  return stem || 'fabric';
}

/** Offers `blob` to the user as a download named `name`. */
export function download(blob: Blob, name: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.style.display = 'none';
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
}
