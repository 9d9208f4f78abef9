import { afterAll, describe, expect, it } from 'vitest';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { encode as encodeJpeg } from 'jpeg-js';
import { PNG } from 'pngjs';
import { decodeWashImage, encodeWashPng, readWashFile, writeWashPng } from '../../src/cli/washFile.ts';
import { washHeightFor, washPreviewColour, type UvBounds } from '../../src/model/wash.ts';
import { generateWash, jeansRegions } from '../../src/three/scenes/jeans/index.ts';

const dir = mkdtempSync(join(tmpdir(), 'weft-wash-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const square: UvBounds = { uMin: 0, uMax: 1, vMin: 0, vMax: 1 };

function pngOf(width: number, height: number, value: (x: number, y: number) => number): Buffer {
  const png = new PNG({ width, height });
  for (let i = 0; i < width * height; i++) {
    const g = value(i % width, Math.floor(i / width));
    png.data.set([g, g, g, 255], 4 * i);
  }
  return PNG.sync.write(png);
}

describe('wash map files', () => {
  it('round-trips a generated wash through a greyscale PNG to 1/255', () => {
    const regions = jeansRegions();
    const map = generateWash({ width: 200, height: washHeightFor(regions.bounds, 200), seed: 4, regions });
    const path = join(dir, 'jeans-wash.png');
    writeWashPng(map, path);
    expect(PNG.sync.read(readFileSync(path)).colorType).toBe(0);
    const { map: back, warnings } = readWashFile(path, { uvBounds: regions.bounds });
    expect(warnings).toEqual([]);
    expect([back.width, back.height]).toEqual([map.width, map.height]);
    expect(back.bounds).toEqual(regions.bounds);
    let worst = 0;
    for (let i = 0; i < map.data.length; i++) worst = Math.max(worst, Math.abs(back.data[i] - map.data[i]));
    expect(worst).toBeLessThanOrEqual(0.5 / 255 + 1e-6);
  });

  it('reads colour as Rec. 709 luma of the stored bytes, white = washed', () => {
    const png = new PNG({ width: 2, height: 1 });
    png.data.set([255, 255, 255, 255, 0, 0, 255, 0]);
    const { map } = decodeWashImage(PNG.sync.write(png), 'two.png', { uvBounds: { uMin: 0, uMax: 2, vMin: 0, vMax: 1 } });
    expect(map.data[0]).toBeCloseTo(1, 6);
    expect(map.data[1]).toBeCloseTo(0.0722, 6);
  });

  it('reads JPEG wash maps', () => {
    const width = 64;
    const height = 32;
    const data = new Uint8Array(4 * width * height);
    for (let i = 0; i < width * height; i++) data.set([(i % width) * 4, (i % width) * 4, (i % width) * 4, 255], 4 * i);
    const jpeg = encodeJpeg({ width, height, data }, 95).data;
    const { map } = decodeWashImage(jpeg, 'ramp.jpg', { uvBounds: { uMin: 0, uMax: 2, vMin: 0, vMax: 1 } });
    expect([map.width, map.height]).toEqual([width, height]);
    for (const x of [4, 32, 60]) expect(map.data[16 * width + x]).toBeCloseTo((4 * x) / 255, 1);
  });

  it('names the file and its first bytes when it is not an image', () => {
    expect(() => decodeWashImage(Buffer.from('hello, wash'), 'wash.txt', { uvBounds: square })).toThrow(
      'wash.txt is not a PNG or JPEG image: it starts with 68 65 6c 6c 6f 2c 20 77 "hello, w"',
    );
    expect(() => decodeWashImage(new Uint8Array(0), 'empty.png', { uvBounds: square })).toThrow('empty.png is empty (0 bytes)');
    const broken = Buffer.concat([pngOf(4, 4, () => 0).subarray(0, 40)]);
    expect(() => decodeWashImage(broken, 'cut.png', { uvBounds: square })).toThrow(/^cut\.png: not a readable PNG/);
    expect(() => decodeWashImage(Buffer.from([0xff, 0xd8, 0xff, 0, 1, 2]), 'cut.jpg', { uvBounds: square })).toThrow(/^cut\.jpg: not a readable JPEG/);
    expect(() => readWashFile(join(dir, 'missing.png'), { uvBounds: square })).toThrow(/cannot read wash map .*missing\.png/);
  });

  it('rejects a map whose aspect does not match the garment\'s uv range, within 2 %', () => {
    const bounds: UvBounds = { uMin: 0, uMax: 0.85, vMin: 0, vMax: 0.69 };
    const png = pngOf(100, 100, (x) => x);
    expect(() => decodeWashImage(png, 'square.png', { uvBounds: bounds })).toThrow(
      "square.png is 100 x 100 (aspect 1.000), but the garment's uv range u 0.0000..0.8500, v 0.0000..0.6900 has aspect 1.232 (width / height, tolerance 2.0 %): draw the map over the garment's uv range, e.g. 100 x 81",
    );
    // 1.5 % off passes, 2.5 % off does not; the tolerance can be widened.
    expect(() => decodeWashImage(pngOf(203, 200, (x) => x), 'near.png', { uvBounds: square })).not.toThrow();
    expect(() => decodeWashImage(pngOf(205, 200, (x) => x), 'off.png', { uvBounds: square })).toThrow(/off\.png is 205 x 200/);
    expect(() => decodeWashImage(pngOf(205, 200, (x) => x), 'off.png', { uvBounds: square, aspectTolerance: 0.05 })).not.toThrow();
    expect(() => decodeWashImage(png, 'square.png', { uvBounds: { uMin: 0, uMax: 0, vMin: 0, vMax: 1 } })).toThrow(/wash map square\.png: uv bounds must be finite/);
    // The size suggested has the aspect asked for, even where the refused map has too few pixels
    // to hold it (never the size just refused).
    const wide: UvBounds = { uMin: 0, uMax: 4.638, vMin: 0, vMax: 1 };
    expect(() => decodeWashImage(pngOf(1, 1, () => 0), 'dot.png', { uvBounds: wide })).toThrow(/: draw the map over the garment's uv range, e\.g\. 32 x 7$/);
    expect(() => decodeWashImage(pngOf(10, 300, () => 0), 'tall.png', { uvBounds: wide })).toThrow(/e\.g\. 300 x 65$/);
  });

  it('allows a map of one value but warns', () => {
    const { map, warnings } = decodeWashImage(pngOf(8, 8, () => 128), 'flat.png', { uvBounds: square });
    expect(map.data.every((w) => Math.abs(w - 128 / 255) < 1e-6)).toBe(true);
    expect(warnings).toEqual(['flat.png has one value everywhere (0.502): the wash will be uniform']);
  });

  it('writes a denim preview in colour', () => {
    const map = { width: 2, height: 1, data: new Float32Array([0, 1]), bounds: { uMin: 0, uMax: 2, vMin: 0, vMax: 1 } };
    const png = PNG.sync.read(encodeWashPng(map, { preview: true }));
    expect([...png.data.subarray(0, 3)]).toEqual(washPreviewColour(0));
    expect([...png.data.subarray(4, 7)]).toEqual(washPreviewColour(1));
    expect(() => encodeWashPng({ ...map, data: new Float32Array(3) })).toThrow(/a 2 x 1 map needs 2 values, got 3/);
    writeFileSync(join(dir, 'x.png'), encodeWashPng(map));
  });
});
