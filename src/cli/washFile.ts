/**
 * Wash maps as files (Node side): read a PNG or JPEG into a WashMap (src/model/wash.ts) for a
 * garment's uv range, and write a WashMap as a PNG for figures and inspection.
 *
 * A file's pixels are data, not colour: the wash is the Rec. 709 luma of the stored (sRGB-encoded)
 * bytes, / 255, with no gamma decoding, so white (255) is fully washed and black raw indigo, as
 * an artist paints it, and a PNG written here reads back to the same values (to 1/255). Alpha is
 * ignored. Row 0 of the file is the top of the map (v = vMax).
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { decode as decodeJpeg } from 'jpeg-js';
import { PNG } from 'pngjs';
import { washPreviewColour, type WashMap } from '../model/wash.ts';
import { inflateSync } from 'node:zlib';
import { formatCount, IMAGE_MAX_PIXELS } from '../model/limits.ts';
import { checkWashImageHeader, checkWashImageOptions, washFromPixels, type ImageHeader, type LoadedWash, type WashImageOptions } from '../model/washImage.ts';

const MIB = 1024 * 1024;

export { DEFAULT_ASPECT_TOLERANCE, type LoadedWash } from '../model/washImage.ts';
export type WashFileOptions = WashImageOptions;

interface Rgba {
  width: number;
  height: number;
  data: Uint8Array;
}

/**
 * The most working memory jpeg-js may take for one JPEG. It keeps each component as 8 x 8 blocks
 * of 32-bit integers and a line buffer of bytes, besides the RGBA result: 5 bytes a component and
 * 4 a pixel, so this admits some 28 megapixels of colour and 56 of grey, and a larger JPEG (up to
 * IMAGE_MAX_PIXELS) is refused from its header with a message saying so. jpeg-js's own
 * maxMemoryUsageInMB is set to it too, a second guard for a frame header the check did not read;
 * alone it is no guard, as jpeg-js allocates a component's blocks before it counts the next's.
 */
export const JPEG_DECODE_MAX_MB = 512;

/** Bytes jpeg-js takes to decode a JPEG of this header (see JPEG_DECODE_MAX_MB). */
function jpegDecodeBytes({ width, height, channels }: ImageHeader): number {
  return width * height * (5 * Math.max(1, channels) + 4);
}

/** A decoder's message on one line and not too long: pngjs and jpeg-js messages are quoted in ours. */
function decoderMessage(e: unknown): string {
  const text = (e instanceof Error ? e.message : String(e)).replace(/\s+/g, ' ').trim();
  return text.length > 120 ? `${text.slice(0, 117)}...` : text;
}

/** The seven passes of Adam7 interlacing: first column and row, then the step between them. */
const ADAM7: readonly (readonly [number, number, number, number])[] = [[0, 0, 8, 8], [4, 0, 8, 8], [0, 4, 4, 8], [2, 0, 4, 4], [0, 2, 2, 4], [1, 0, 2, 2], [0, 1, 1, 2]];

/** Bytes of a PNG's inflated image data: a filter byte and the packed pixels a row, row by row of each pass when interlaced. */
function pngDataBytes(width: number, height: number, bitsPerPixel: number, interlaced: boolean): number {
  const rows = (w: number, h: number): number => (w > 0 && h > 0 ? h * (1 + Math.ceil((w * bitsPerPixel) / 8)) : 0);
  if (!interlaced) return rows(width, height);
  return ADAM7.reduce((sum, [x0, y0, dx, dy]) => sum + rows(Math.ceil((width - x0) / dx), Math.ceil((height - y0) / dy)), 0);
}

/**
 * Checks that a PNG's image data inflates to exactly what its header's size needs, before pngjs
 * decodes it. pngjs fills data that is cut short from uninitialised memory (so a truncated file
 * decodes to garbage, differently each time), allocates the whole bitmap first (so a few bytes
 * claiming 8192 x 8192 take a quarter of a gigabyte), and inflates interlaced data with no bound
 * (a zlib bomb). Here the inflate stops one byte past the size the header allows.
 */
function checkPngData(bytes: Uint8Array, name: string, { width, height, channels }: ImageHeader): void {
  const depth = bytes[24]!;
  if (channels === 0) throw new Error(`${name}: not a readable PNG (colour type ${bytes[25]} is none of 0, 2, 3, 4 and 6)`);
  if (![1, 2, 4, 8, 16].includes(depth)) throw new Error(`${name}: not a readable PNG (bit depth ${depth} is none of 1, 2, 4, 8 and 16)`);
  const expected = pngDataBytes(width, height, channels * depth, bytes[28] !== 0);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const data: Uint8Array[] = [];
  for (let at = 8; at + 8 <= bytes.length; ) {
    const end = at + 8 + view.getUint32(at);
    if (end > bytes.length) break;
    const type = String.fromCharCode(...bytes.subarray(at + 4, at + 8));
    if (type === 'IDAT') data.push(bytes.subarray(at + 8, end));
    if (type === 'IEND') break;
    at = end + 4;
  }
  let inflated: number;
  try {
    inflated = inflateSync(Buffer.concat(data), { maxOutputLength: expected + 1 }).length;
  } catch (e) {
    if ((e as NodeJS.ErrnoException).code === 'ERR_BUFFER_TOO_LARGE') {
      throw new Error(`${name}: not a readable PNG (its image data inflates to more than the ${formatCount(expected)} bytes a ${width} x ${height} image needs)`);
    }
    throw new Error(`${name}: not a readable PNG (its image data does not inflate: ${decoderMessage(e)})`);
  }
  if (inflated !== expected) {
    const how = inflated < expected ? 'is cut short' : 'is too long';
    throw new Error(`${name}: not a readable PNG (its image data ${how}: ${formatCount(inflated)} of the ${formatCount(expected)} bytes a ${width} x ${height} image needs)`);
  }
}

function decodeImage(bytes: Uint8Array, name: string): Rgba {
  const buffer = Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const header = checkWashImageHeader(bytes, name);
  if (header.format === 'png') {
    checkPngData(bytes, name, header);
    try {
      const png = PNG.sync.read(buffer);
      return { width: png.width, height: png.height, data: png.data };
    } catch (e) {
      throw new Error(`${name}: not a readable PNG (${decoderMessage(e)})`);
    }
  }
  const needs = jpegDecodeBytes(header);
  if (needs > JPEG_DECODE_MAX_MB * MIB) {
    throw new Error(
      `${name} is ${header.width} x ${header.height} pixels: decoding this JPEG takes about ${Math.ceil(needs / MIB)} MiB, ` +
        `over the ${JPEG_DECODE_MAX_MB} MiB a JPEG may take; use a smaller image, or a PNG`,
    );
  }
  try {
    return decodeJpeg(buffer, {
      useTArray: true,
      formatAsRGBA: true,
      maxResolutionInMP: IMAGE_MAX_PIXELS / 1e6,
      maxMemoryUsageInMB: JPEG_DECODE_MAX_MB,
    });
  } catch (e) {
    const why = decoderMessage(e);
    if (/maxMemoryUsageInMB|maxResolutionInMP|allocate enough memory/.test(why)) {
      throw new Error(`${name}: decoding this JPEG needs more than ${JPEG_DECODE_MAX_MB} MiB (${why}); use a smaller image, or a PNG`);
    }
    throw new Error(`${name}: not a readable JPEG (${why})`);
  }
}

/**
 * Decodes PNG or JPEG bytes into a wash map over `opts.uvBounds`; `name` is the file's name in
 * messages. The header is checked first (checkWashImageHeader): an image too large to decode is
 * refused before any pixel is allocated. Every failure is an Error with a one-line message naming
 * the file.
 */
export function decodeWashImage(bytes: Uint8Array, name: string, opts: WashFileOptions): LoadedWash {
  checkWashImageOptions(name, opts);
  if (bytes.length === 0) throw new Error(`${name} is empty (0 bytes)`);
  return washFromPixels(decodeImage(bytes, name), name, opts);
}

/** Reads a PNG or JPEG wash map file. */
export function readWashFile(path: string, opts: WashFileOptions): LoadedWash {
  let bytes: Buffer;
  try {
    bytes = readFileSync(path);
  } catch (e) {
    throw new Error(`cannot read wash map ${path}: ${e instanceof Error ? e.message : String(e)}`);
  }
  return decodeWashImage(bytes, basename(path), opts);
}

export interface WashPngOptions {
  /** Write colours from raw indigo to washed denim (washPreviewColour) instead of greys. */
  preview?: boolean;
}

/** A wash map as a PNG: 8-bit grey (value * 255, rounded), or the denim preview colours. */
export function encodeWashPng(map: WashMap, opts: WashPngOptions = {}): Buffer {
  const { width, height, data } = map;
  if (!Number.isInteger(width) || !Number.isInteger(height) || width < 1 || height < 1 || data.length !== width * height) {
    throw new RangeError(`encodeWashPng: a ${width} x ${height} map needs ${width * height} values, got ${data.length}`);
  }
  const png = new PNG({ width, height });
  for (let i = 0; i < data.length; i++) {
    const w = Math.min(1, Math.max(0, data[i]));
    const grey = Math.round(255 * w);
    const [r, g, b] = opts.preview ? washPreviewColour(w) : [grey, grey, grey];
    png.data[4 * i] = r;
    png.data[4 * i + 1] = g;
    png.data[4 * i + 2] = b;
    png.data[4 * i + 3] = 255;
  }
  return PNG.sync.write(png, opts.preview ? {} : { colorType: 0 });
}

/** Writes `map` to `path` as a PNG (see encodeWashPng). */
export function writeWashPng(map: WashMap, path: string, opts: WashPngOptions = {}): void {
  writeFileSync(path, encodeWashPng(map, opts));
}
