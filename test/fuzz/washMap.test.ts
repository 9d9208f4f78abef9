// Fuzzing wash map files (src/cli/washFile.ts decodeWashImage, pngjs and jpeg-js behind it): PNGs
// (RGBA and grey) and a JPEG of the garment's 2:1 uv range, mutated as bytes: bit flips, boundary
// bytes, 32-bit words overwritten (the IHDR and SOFn sizes among them), chunks inserted, deleted
// or duplicated, truncation; half the PNGs get their CRCs made right, and others have their
// inflated image data mutated and deflated again, to reach past the CRC and zlib checks. decodeWashImage may refuse with an Error whose message is one line
// naming the file; a header that claims more than IMAGE_MAX_PIXELS is refused before decoding.
// A map it returns has the size it claims and values in [0, 1].
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { decodeWashImage, JPEG_DECODE_MAX_MB } from '../../src/cli/washFile.ts';
import { IMAGE_MAX_PIXELS } from '../../src/model/limits.ts';
import { checkWashImageHeader, type LoadedWash } from '../../src/model/washImage.ts';
import { byteMutations, mutateBytes, mutatePngImageData, repairPngChecksums } from './mutate.ts';
import { fuzz, fuzzTimeoutMs, notOneLineNaming } from './runFuzz.ts';
import { jpegSeeds, pngSeeds, WASH_UV_BOUNDS } from './seeds.ts';

/** The short run's cases per format (the long run takes LONG_FACTOR times as many). */
const CASES = { png: 1000, jpeg: 1000 } as const;

/** A map decodeWashImage returned: as large as it says, every value a wash in [0, 1]. */
function wholeMap(result: unknown): void {
  const { map } = result as LoadedWash;
  if (map.data.length !== map.width * map.height) throw new Error(`a ${map.width} x ${map.height} map has ${map.data.length} values`);
  for (const w of map.data) if (!(w >= 0 && w <= 1)) throw new Error(`a map holds the wash ${w}`);
}

/** Damaged copies of `seeds`; `repair`, when given, is applied to half of them (PNG: CRCs made right). */
function damaged(seeds: Uint8Array[], repair?: (bytes: Uint8Array) => Uint8Array): fc.Arbitrary<Uint8Array> {
  return fc.tuple(fc.constantFrom(...seeds), byteMutations(6), fc.boolean()).map(([seed, m, fix]) => {
    const bytes = mutateBytes(seed, m);
    return fix && repair ? repair(bytes) : bytes;
  });
}

function washTarget(format: string, file: string, input: fc.Arbitrary<Uint8Array>, cases: number) {
  return {
    format,
    cases,
    input,
    parse: (bytes: Uint8Array) => decodeWashImage(bytes, file, { uvBounds: WASH_UV_BOUNDS, aspectTolerance: 10 }),
    refusal: (e: unknown) => notOneLineNaming(e, file),
    accepted: wholeMap,
  };
}

/** `seed` with its header's size set to width x height (PNG IHDR, or the JPEG's first SOFn). */
function claiming(seed: Uint8Array, width: number, height: number): Uint8Array {
  const out = seed.slice();
  const view = new DataView(out.buffer);
  if (out[0] === 0x89) {
    view.setUint32(16, width);
    view.setUint32(20, height);
    return out;
  }
  for (let at = 2; at + 8 < out.length; ) {
    const code = out[at + 1]!;
    if (code >= 0xc0 && code <= 0xc2) {
      view.setUint16(at + 5, height);
      view.setUint16(at + 7, width);
      return out;
    }
    at += 2 + view.getUint16(at + 2);
  }
  throw new Error('the seed has no frame header');
}

describe('fuzz: wash maps', () => {
  it('a header claiming 60000 x 60000 is refused from the header, before decoding', () => {
    for (const [seed, file] of [[pngSeeds()[0]!, 'huge.png'], [jpegSeeds()[0]!, 'huge.jpg']] as const) {
      const huge = claiming(seed, 60000, 60000);
      const message = `${file} is 60000 x 60000 pixels (3,600,000,000), over the limit of 67,108,864 pixels (8192 x 8192); use a smaller image`;
      expect(() => checkWashImageHeader(huge, file)).toThrow(message);
      const t0 = performance.now();
      expect(() => decodeWashImage(huge, file, { uvBounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } })).toThrow(message);
      expect(performance.now() - t0).toBeLessThan(50);
      expect(8192 * 8192).toBe(IMAGE_MAX_PIXELS);
    }
    // Just within the limit, a PNG's header passes (the check of its data then finds the data missing).
    expect(checkWashImageHeader(claiming(pngSeeds()[0]!, 8192, 8192), 'big.png')).toEqual({ format: 'png', width: 8192, height: 8192, channels: 4 });
    expect(() => decodeWashImage(claiming(pngSeeds()[0]!, 8192, 8192), 'big.png', { uvBounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } })).toThrow(
      /^big\.png: not a readable PNG \(its image data is cut short: 520 of the 268,443,648 bytes a 8192 x 8192 image needs\)$/,
    );
  });

  it('a JPEG too short for the size its header claims is refused from the header, before decoding', () => {
    const seed = jpegSeeds()[0]!;
    const message = `short.jpg: not a readable JPEG (its header says 65296 x 255 pixels, which take at least 32,648 bytes of image data, but the file has ${seed.length} bytes)`;
    const t0 = performance.now();
    expect(() => decodeWashImage(claiming(seed, 65296, 255), 'short.jpg', { uvBounds: WASH_UV_BOUNDS, aspectTolerance: 1000 })).toThrow(message);
    expect(performance.now() - t0).toBeLessThan(50);
    // As many bytes as the fewest a JPEG of that size takes: the header passes.
    const side = 8 * Math.floor(Math.sqrt(8 * seed.length));
    expect(checkWashImageHeader(claiming(seed, side, side), 'fits.jpg')).toEqual({ format: 'jpeg', width: side, height: side, channels: 3 });
  });

  it('a JPEG jpeg-js would need more than JPEG_DECODE_MAX_MB for is refused from its header, before decoding', () => {
    // 8192 x 8192 passes the header (the pixel limit exactly, and comment segments make the file long
    // enough for its blocks); jpeg-js's blocks and lines of three components would take 1.2 GB.
    const seed = jpegSeeds()[0]!;
    const comment = new Uint8Array(4 + 65533);
    comment.set([0xff, 0xfe, 0xff, 0xff]);
    const padded = new Uint8Array(seed.length + 3 * comment.length);
    padded.set(seed.subarray(0, 2));
    for (let k = 0; k < 3; k++) padded.set(comment, 2 + k * comment.length);
    padded.set(seed.subarray(2), 2 + 3 * comment.length);
    const t0 = performance.now();
    expect(() => decodeWashImage(claiming(padded, 8192, 8192), 'big.jpg', { uvBounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } })).toThrow(
      `big.jpg is 8192 x 8192 pixels: decoding this JPEG takes about 1216 MiB, over the ${JPEG_DECODE_MAX_MB} MiB a JPEG may take; use a smaller image, or a PNG`,
    );
    expect(performance.now() - t0).toBeLessThan(50);
  });

  it('mutated PNG wash maps decode, or are refused with a one-line Error naming the file', { timeout: fuzzTimeoutMs(CASES.png) }, async () => {
    const imageData = fc.tuple(fc.constantFrom(...pngSeeds()), byteMutations(4)).map(([seed, m]) => mutatePngImageData(seed, m));
    await fuzz(washTarget('PNG wash map', 'fuzzed.png', fc.oneof(damaged(pngSeeds(), repairPngChecksums), imageData), CASES.png));
  });

  it('mutated JPEG wash maps decode, or are refused with a one-line Error naming the file', { timeout: fuzzTimeoutMs(CASES.jpeg) }, async () => {
    await fuzz(washTarget('JPEG wash map', 'fuzzed.jpg', damaged(jpegSeeds()), CASES.jpeg));
  });
});
