import { describe, expect, it } from 'vitest';
import { decode as decodeJpeg } from 'jpeg-js';
import { compareImages, decodePng, encodeJpeg, encodePng, imageStats, type RgbaImage } from '../../src/cli/image.ts';

function gradient(width: number, height: number): RgbaImage {
  const data = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const i = (y * width + x) * 4;
      data[i] = (x * 255) / (width - 1);
      data[i + 1] = (y * 255) / (height - 1);
      data[i + 2] = 96;
      data[i + 3] = 255;
    }
  }
  return { width, height, data };
}

function withBlock(img: RgbaImage, x0: number, y0: number, size: number, rgb: [number, number, number]): RgbaImage {
  const data = new Uint8Array(img.data);
  for (let y = y0; y < y0 + size; y++) {
    for (let x = x0; x < x0 + size; x++) {
      const i = (y * img.width + x) * 4;
      data.set([...rgb, 255], i);
    }
  }
  return { ...img, data };
}

function withAlpha(img: RgbaImage, a: number): Uint8Array {
  const data = new Uint8Array(img.data);
  for (let i = 3; i < data.length; i += 4) data[i] = a;
  return data;
}

describe('image helpers', () => {
  it('round-trips through PNG', () => {
    const img = gradient(40, 30);
    const back = decodePng(encodePng(img));
    expect(back.width).toBe(40);
    expect(back.height).toBe(30);
    expect(Buffer.compare(back.data, img.data)).toBe(0);
  });

  it('writes an opaque image as RGB and keeps alpha where a pixel is not opaque', () => {
    const img = gradient(40, 30);
    const colourType = (png: Buffer) => png[25]; // IHDR's colour type: 2 RGB, 6 RGBA
    const rgb = encodePng(img);
    expect(colourType(rgb)).toBe(2);
    expect(rgb.length).toBeLessThan(encodePng({ ...img, data: withAlpha(img, 254) }).length);
    const see = { ...img, data: withAlpha(img, 255) };
    see.data[3] = 128;
    const rgba = encodePng(see);
    expect(colourType(rgba)).toBe(6);
    expect(Buffer.compare(decodePng(rgba).data, see.data)).toBe(0);
  });

  it('encodes a JPEG close to the pixels, and refuses a bad quality', () => {
    const img = gradient(64, 48);
    const back = decodeJpeg(encodeJpeg(img), { useTArray: true });
    expect([back.width, back.height]).toEqual([64, 48]);
    let sum = 0;
    for (let i = 0; i < img.data.length; i++) if (i % 4 !== 3) sum += Math.abs(back.data[i]! - img.data[i]!);
    expect(sum / (64 * 48 * 3)).toBeLessThan(2);
    expect(() => encodeJpeg(img, 0)).toThrow('encodeJpeg: quality must be from 1 to 100, got 0');
  });

  it('passes identical images', () => {
    const img = gradient(100, 100);
    const r = compareImages(img, decodePng(encodePng(img)));
    expect(r).toMatchObject({ diffCount: 0, diffShare: 0, pass: true });
    expect(decodePng(r.diffPng).width).toBe(100);
  });

  it('detects a changed 8x8 block', () => {
    const img = gradient(100, 100);
    const changed = withBlock(img, 10, 20, 8, [255, 0, 255]);
    const r = compareImages(changed, img);
    expect(r.diffCount).toBe(64);
    expect(r.diffShare).toBeCloseTo(0.0064, 6);
    expect(r.pass).toBe(false); // 0.64 % > 0.5 %
    // The block is red in the diff image.
    const diff = decodePng(r.diffPng);
    const i = (24 * 100 + 14) * 4;
    expect([...diff.data.slice(i, i + 3)]).toEqual([255, 0, 0]);
    // A looser share lets it pass; a small block passes the default.
    expect(compareImages(changed, img, { maxDiffShare: 0.01 }).pass).toBe(true);
    expect(compareImages(withBlock(img, 0, 0, 5, [255, 0, 255]), img).pass).toBe(true);
  });

  it('ignores changes below the per-pixel threshold', () => {
    const img = gradient(50, 50);
    const data = new Uint8Array(img.data);
    for (let i = 0; i < data.length; i += 4) data[i] = Math.min(255, data[i]! + 1);
    expect(compareImages({ ...img, data }, img).diffCount).toBe(0);
    expect(compareImages({ ...img, data }, img, { pixelThreshold: 0 }).diffCount).toBeGreaterThan(0);
  });

  it('fails images of different sizes', () => {
    const r = compareImages(gradient(10, 10), gradient(10, 12));
    expect(r.pass).toBe(false);
    expect(r.reason).toMatch(/size differs: actual 10x10, expected 10x12/);
  });

  it('tells a blank image from a real one', () => {
    const blank: RgbaImage = { width: 20, height: 20, data: new Uint8Array(20 * 20 * 4).fill(255) };
    const s = imageStats(blank);
    expect(s.distinctColours).toBe(1);
    expect(s.stddev).toBe(0);
    expect(s.mean).toBeCloseTo(255, 6);
    expect(s.nonBackgroundShare()).toBe(0);
    const block = withBlock(blank, 0, 0, 10, [0, 0, 0]);
    expect(imageStats(block).nonBackgroundShare([255, 255, 255])).toBeCloseTo(0.25, 6);
    expect(imageStats(gradient(20, 20)).distinctColours).toBe(400);
  });
});
