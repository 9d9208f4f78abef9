/**
 * The documented limits on what Weft reads: garment files, wash maps, weaving drafts and
 * parameter files. Each is checked before the work it bounds (a file's size before it is read, an
 * image's pixels from its header before it is decoded, a mesh's counts from a scan before it is
 * parsed), by the CLI, the studio and the render page alike, and each message names the limit.
 * docs/RELIABILITY.md lists them with the reason for each value.
 *
 * The garment limits sit below what a page of headless Chromium on SwiftShader survives, with
 * room for a real garment many times over (docs/RELIABILITY.md gives the sizes behind them).
 */

/** A garment file (OBJ, glTF or GLB, with its buffers): bytes. */
export const GARMENT_MAX_BYTES = 128 * 1024 * 1024;
/** A garment's triangles, all meshes together. */
export const GARMENT_MAX_TRIANGLES = 1_000_000;
/** A garment's vertices, all meshes together (as the file counts them: OBJ `v` lines, glTF POSITION counts). */
export const GARMENT_MAX_VERTICES = 1_000_000;

/**
 * Entries of any glTF array Weft reads (scenes, nodes, meshes, accessors, bufferViews, buffers, a
 * scene's nodes, a node's children, a mesh's primitives): far above a real garment's hundreds,
 * and low enough that checking and loading every entry stays quick.
 */
export const GLTF_MAX_ENTRIES = 65_536;
/** Levels of a glTF's node hierarchy: deeper than any rig, shallower than three's recursive loader and traversals overflow. */
export const GLTF_MAX_NODE_DEPTH = 256;
/** Elements of one glTF accessor: the indices of GARMENT_MAX_TRIANGLES triangles, the most a garment within the limits needs. */
export const GLTF_MAX_ACCESSOR_COUNT = 3 * GARMENT_MAX_TRIANGLES;

/** A wash map or any other image Weft decodes: pixels (width x height), read from the header. */
export const IMAGE_MAX_PIXELS = 8192 * 8192;
/** An image file: bytes. */
export const IMAGE_MAX_BYTES = 64 * 1024 * 1024;

/** A WIF file: bytes (a 1024 x 1024 liftplan with colours stays far below). */
export const WIF_MAX_BYTES = 16 * 1024 * 1024;

/** A JSON file of fabric parameters or a studio fabric document: bytes. */
export const JSON_MAX_BYTES = 32 * 1024 * 1024;

/** "128 MiB", "64 MiB", "16 KiB": a byte count as a message states a limit. */
export function formatBytes(bytes: number): string {
  if (bytes >= 1024 * 1024) return `${+(bytes / (1024 * 1024)).toFixed(1)} MiB`;
  if (bytes >= 1024) return `${+(bytes / 1024).toFixed(1)} KiB`;
  return `${bytes} bytes`;
}

/** "1,000,000": a count as a message states it. */
export function formatCount(n: number): string {
  return n.toLocaleString('en-GB');
}

/**
 * Why a file of `bytes` bytes is over `limit`, naming `what` (e.g. `garment file "shirt.obj"`),
 * or undefined when it is within it.
 */
export function byteLimitProblem(what: string, bytes: number, limit: number): string | undefined {
  if (bytes <= limit) return undefined;
  const size = formatBytes(bytes) === formatBytes(limit) ? `${formatCount(bytes)} bytes` : formatBytes(bytes);
  return `${what} is ${size}, over the limit of ${formatBytes(limit)}`;
}
