/**
 * Wash maps from decoded image pixels: the part of reading a wash map file that needs neither
 * Node nor the DOM, shared by `weft render --wash file.png` (src/cli/washFile.ts decodes PNG and
 * JPEG with pngjs / jpeg-js) and the studio (the browser decodes the file), and the check of an
 * image's header (its format, and its size against src/model/limits.ts) that both make before
 * decoding.
 *
 * A file's pixels are data, not colour: the wash is the Rec. 709 luma of the stored (sRGB-encoded)
 * bytes, / 255, with no gamma decoding, so white (255) is fully washed and black raw indigo.
 * Alpha is ignored. Row 0 of the image is the top of the map (v = vMax).
 */
import { byteLimitProblem, formatCount, IMAGE_MAX_BYTES, IMAGE_MAX_PIXELS } from './limits.ts';
import { checkUvBounds, type UvBounds, type WashMap } from './wash.ts';

/** Decoded pixels: width x height RGBA bytes, rows top to bottom. */
export interface WashPixels {
  width: number;
  height: number;
  data: ArrayLike<number>;
}

export interface WashImageOptions {
  /** The garment's uv range (e.g. `uvBounds(geometry)` of src/three/garment.ts); the map covers it. */
  uvBounds: UvBounds;
  /** Largest relative difference allowed between the image's aspect and the uv range's; default 0.02. */
  aspectTolerance?: number;
}

export interface LoadedWash {
  map: WashMap;
  /** Things that are allowed but probably not meant, e.g. a map of one value. */
  warnings: string[];
}

export const DEFAULT_ASPECT_TOLERANCE = 0.02;

const PNG_MAGIC = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
const JPEG_MAGIC = [0xff, 0xd8, 0xff];

function startsWith(bytes: Uint8Array, magic: readonly number[]): boolean {
  return bytes.length >= magic.length && magic.every((b, i) => bytes[i] === b);
}

/** The first bytes of a file, in hex and as text, for "this is not an image" messages. */
function describeStart(bytes: Uint8Array): string {
  const head = bytes.subarray(0, 8);
  const hex = Array.from(head, (b) => b.toString(16).padStart(2, '0')).join(' ');
  const text = Array.from(head, (b) => (b >= 0x20 && b < 0x7f ? String.fromCharCode(b) : '.')).join('');
  return `${hex} "${text}"`;
}

/** Which image a wash map file's first bytes say it is; throws, naming the file, unless PNG or JPEG. */
export function washImageFormat(bytes: Uint8Array, name: string): 'png' | 'jpeg' {
  if (startsWith(bytes, PNG_MAGIC)) return 'png';
  if (startsWith(bytes, JPEG_MAGIC)) return 'jpeg';
  throw new Error(`${name} is not a PNG or JPEG image: it starts with ${describeStart(bytes)}`);
}

/** An image's format and size as its header states them, before any pixel is decoded. */
export interface ImageHeader {
  format: 'png' | 'jpeg';
  width: number;
  height: number;
  /** Channels (PNG: by colour type; a colour type PNG does not define gives 0) or components (JPEG) a pixel. */
  channels: number;
}

/** Channels a pixel by PNG colour type: grey, RGB, palette index, grey and alpha, RGBA. */
export const PNG_CHANNELS: Readonly<Record<number, number>> = { 0: 1, 2: 3, 3: 1, 4: 2, 6: 4 };

/** A PNG's size from its IHDR chunk, which the format puts first, right after the signature. */
function pngHeader(bytes: Uint8Array, name: string): ImageHeader {
  const ihdr = PNG_MAGIC.length;
  const type = String.fromCharCode(...bytes.subarray(ihdr + 4, ihdr + 8));
  if (bytes.length < ihdr + 16 || type !== 'IHDR') throw new Error(`${name}: not a readable PNG (no IHDR header after the signature)`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  return { format: 'png', width: view.getUint32(ihdr + 8), height: view.getUint32(ihdr + 12), channels: PNG_CHANNELS[bytes[ihdr + 17]!] ?? 0 };
}

/** Whether a JPEG marker starts a frame (SOF0 to SOF15; C4, C8 and CC are DHT, JPG and DAC). */
function isFrameMarker(code: number): boolean {
  return code >= 0xc0 && code <= 0xcf && code !== 0xc4 && code !== 0xc8 && code !== 0xcc;
}

/** Frame markers of Huffman-coded JPEGs (baseline, extended, progressive, lossless and their differential forms). */
const HUFFMAN_FRAMES = new Set([0xc0, 0xc1, 0xc2, 0xc3, 0xc5, 0xc6, 0xc7]);

/**
 * Refuses a Huffman-coded JPEG too short to hold the image its header claims. Every 8 x 8 block of
 * the full-resolution component carries at least its DC code, a Huffman code of one bit or more,
 * so a W x H image needs at least ceil(W / 8) x ceil(H / 8) bits. Decoders allocate for the
 * claimed size before they find the data missing: without this a damaged 700-byte file claiming
 * 65296 x 255 pixels takes jpeg-js seconds and over half a gigabyte.
 */
function checkJpegHoldsItsBlocks(bytes: Uint8Array, name: string, header: ImageHeader): void {
  const fewestBytes = Math.ceil((Math.ceil(header.width / 8) * Math.ceil(header.height / 8)) / 8);
  if (bytes.length >= fewestBytes) return;
  throw new Error(
    `${name}: not a readable JPEG (its header says ${header.width} x ${header.height} pixels, which take at least ` +
      `${formatCount(fewestBytes)} bytes of image data, but the file has ${formatCount(bytes.length)} bytes)`,
  );
}

/**
 * A JPEG's size from its first frame header (SOFn). Segments are skipped by their length; bytes
 * between segments (entropy-coded data, or damage) are passed over up to the next marker, so a
 * file the decoder would still read is not refused here.
 */
function jpegHeader(bytes: Uint8Array, name: string): ImageHeader & { huffman: boolean } {
  let at = 2;
  while (at + 1 < bytes.length) {
    if (bytes[at] !== 0xff) { at++; continue; }
    const code = bytes[at + 1]!;
    // 0xff fill bytes, a stuffed 0xff 0x00 in entropy-coded data, and the markers without a length (TEM, RSTn, SOI).
    if (code === 0xff) { at++; continue; }
    if (code === 0x00 || code === 0x01 || (code >= 0xd0 && code <= 0xd8)) { at += 2; continue; }
    if (code === 0xd9 || at + 3 >= bytes.length) break;
    if (isFrameMarker(code)) {
      if (at + 9 >= bytes.length) break;
      const [height, width] = [(bytes[at + 5]! << 8) | bytes[at + 6]!, (bytes[at + 7]! << 8) | bytes[at + 8]!];
      return { format: 'jpeg', height, width, channels: bytes[at + 9]!, huffman: HUFFMAN_FRAMES.has(code) };
    }
    at += 2 + ((bytes[at + 2]! << 8) | bytes[at + 3]!);
  }
  throw new Error(`${name}: not a readable JPEG (no frame header: no SOFn marker before the end of the file)`);
}

/**
 * Reads a PNG's or JPEG's header and refuses, naming the file, what would be too large to decode:
 * a file over IMAGE_MAX_BYTES, an image whose header claims more than IMAGE_MAX_PIXELS (a few
 * bytes can claim 60000 x 60000, which no decoder should be asked to allocate), or a JPEG too
 * short for the size it claims. Call it before decoding; it reads no pixel. Throws as
 * washImageFormat does for a file that is neither format.
 */
export function checkWashImageHeader(bytes: Uint8Array, name: string): ImageHeader {
  const tooLarge = byteLimitProblem(`wash map ${name}`, bytes.length, IMAGE_MAX_BYTES);
  if (tooLarge) throw new Error(tooLarge);
  const isPng = washImageFormat(bytes, name) === 'png';
  const { huffman, ...header } = isPng ? { ...pngHeader(bytes, name), huffman: false } : jpegHeader(bytes, name);
  const pixels = header.width * header.height;
  if (pixels > IMAGE_MAX_PIXELS) {
    const side = Math.sqrt(IMAGE_MAX_PIXELS);
    const square = Number.isInteger(side) ? ` (${side} x ${side})` : '';
    throw new Error(
      `${name} is ${header.width} x ${header.height} pixels (${formatCount(pixels)}), over the limit of ${formatCount(IMAGE_MAX_PIXELS)} pixels${square}; use a smaller image`,
    );
  }
  if (huffman) checkJpegHoldsItsBlocks(bytes, name, header);
  return header;
}

/** Throws unless the bounds and the tolerance are usable; `name` is the file's name in messages. */
export function checkWashImageOptions(name: string, opts: WashImageOptions): number {
  checkUvBounds(opts.uvBounds, `wash map ${name}`);
  const tolerance = opts.aspectTolerance ?? DEFAULT_ASPECT_TOLERANCE;
  if (!(tolerance >= 0)) throw new RangeError(`wash map ${name}: aspectTolerance must be >= 0, got ${tolerance}`);
  return tolerance;
}

function checkAspect(width: number, height: number, bounds: UvBounds, tolerance: number, name: string): void {
  const expected = (bounds.uMax - bounds.uMin) / (bounds.vMax - bounds.vMin);
  const found = width / height;
  if (Math.abs(found / expected - 1) <= tolerance) return;
  const [fitW, fitH] = sizeWithAspect(Math.max(width, height), expected, tolerance);
  throw new Error(
    `${name} is ${width} x ${height} (aspect ${found.toFixed(3)}), but the garment's uv range ` +
      `u ${bounds.uMin.toFixed(4)}..${bounds.uMax.toFixed(4)}, v ${bounds.vMin.toFixed(4)}..${bounds.vMax.toFixed(4)} ` +
      `has aspect ${expected.toFixed(3)} (width / height, tolerance ${(100 * tolerance).toFixed(1)} %): ` +
      `draw the map over the garment's uv range, e.g. ${fitW} x ${fitH}`,
  );
}

/**
 * A width and height with the aspect `aspect` (width / height, within `tolerance`) whose longer
 * side is `side` or, where so few pixels cannot hold the aspect, the first power-of-two multiple
 * of it that can (a 1 x 1 map for an aspect of 4.6 is answered with 32 x 7, not 1 x 1 again).
 */
function sizeWithAspect(side: number, aspect: number, tolerance: number): [number, number] {
  for (let long = Math.max(1, side); ; long *= 2) {
    const size: [number, number] = aspect >= 1 ? [long, Math.max(1, Math.round(long / aspect))] : [Math.max(1, Math.round(long * aspect)), long];
    if (Math.abs(size[0] / size[1] / aspect - 1) <= tolerance || long >= 1 << 20) return size;
  }
}

/**
 * Decoded RGBA pixels as a wash map over `opts.uvBounds`; `name` is the file's name in messages.
 * Throws when the image is empty or its aspect does not match the uv range's.
 */
export function washFromPixels(image: WashPixels, name: string, opts: WashImageOptions): LoadedWash {
  const tolerance = checkWashImageOptions(name, opts);
  if (image.width < 1 || image.height < 1) throw new Error(`${name} is empty (${image.width} x ${image.height} pixels)`);
  checkAspect(image.width, image.height, opts.uvBounds, tolerance, name);

  const count = image.width * image.height;
  const data = new Float32Array(count);
  let min = Infinity;
  let max = -Infinity;
  const d = image.data;
  for (let i = 0; i < count; i++) {
    const w = (0.2126 * d[4 * i] + 0.7152 * d[4 * i + 1] + 0.0722 * d[4 * i + 2]) / 255;
    data[i] = w;
    min = Math.min(min, w);
    max = Math.max(max, w);
  }
  const warnings = max - min < 0.5 / 255 ? [`${name} has one value everywhere (${min.toFixed(3)}): the wash will be uniform`] : [];
  return { map: { width: image.width, height: image.height, data, bounds: { ...opts.uvBounds } }, warnings };
}

/** `map` with every value multiplied by `strength` (0 to 1), as generateWash's `strength` does. */
export function scaleWash(map: WashMap, strength: number): WashMap {
  if (!(strength >= 0 && strength <= 1)) throw new RangeError(`wash strength must be a number in [0, 1], got ${strength}`);
  return { ...map, data: map.data.map((w) => w * strength), bounds: { ...map.bounds } };
}
