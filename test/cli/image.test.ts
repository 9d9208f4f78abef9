import { describe, expect, it } from 'vitest';
import { compareImages, decodePng, encodePng, imageStats, type RgbaImage } from '../../src/cli/image.ts';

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

describe('image helpers', () => {
  it('round-trips through PNG', () => {
    const img = gradient(40, 30);
    const back = decodePng(encodePng(img));
    expect(back.width).toBe(40);
    expect(back.height).toBe(30);
    expect(Buffer.compare(back.data, img.data)).toBe(0);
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
