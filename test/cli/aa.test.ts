// The render page's anti-aliasing paths (src/cli/page/aa.ts): supersampling accumulated in linear
// light, three's MSAA / FXAA / SMAA passes, the fabric coverage mask and camera overrides.
import { utimesSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { maskRows, rmseOverMask, unpackMask, maskCount } from '../../src/cli/bench/metrics.ts';
import { startHarness, type Harness, type HarnessRenderResult } from '../../src/cli/harness.ts';
import { decodePng, type RgbaImage } from '../../src/cli/image.ts';
import type { FabricRenderParams } from '../../src/cli/page/api.ts';
import { inStratum, stratifiedOffsets } from '../../src/cli/page/aa.ts';
import { mergeParams, presets, type FabricParams } from '../../src/model/index.ts';
import { BACKGROUND_COLOR, cameraPoses } from '../../src/three/scenes/index.ts';

const W = 96;
const H = 54;

/** The largest per-channel difference and the share of pixels that differ at all. */
function difference(a: RgbaImage, b: RgbaImage): { max: number; share: number } {
  let max = 0;
  let differing = 0;
  for (let p = 0; p < a.width * a.height; p++) {
    let d = 0;
    for (let c = 0; c < 4; c++) d = Math.max(d, Math.abs(a.data[p * 4 + c]! - b.data[p * 4 + c]!));
    max = Math.max(max, d);
    if (d > 0) differing++;
  }
  return { max, share: differing / (a.width * a.height) };
}

const everyPixel = (img: RgbaImage) => new Uint8Array(img.width * img.height).fill(1);

describe('stratifiedOffsets', () => {
  it('puts one sample in each of the N x N strata of the pixel, the same ones every time', () => {
    for (const n of [2, 4, 16]) {
      const offsets = stratifiedOffsets(n);
      expect(offsets).toHaveLength(n * n);
      const strata = new Set(offsets.map(([x, y]) => `${Math.floor((x + 0.5) * n)},${Math.floor((y + 0.5) * n)}`));
      expect(strata.size).toBe(n * n);
      for (const [x, y] of offsets) {
        expect(x).toBeGreaterThanOrEqual(-0.5);
        expect(x).toBeLessThan(0.5);
        expect(y).toBeGreaterThanOrEqual(-0.5);
        expect(y).toBeLessThan(0.5);
      }
      expect(stratifiedOffsets(n)).toEqual(offsets);
    }
    // Jittered, not a regular grid: the samples are not all at stratum centres.
    expect(stratifiedOffsets(4).some(([x]) => Math.abs(((x + 0.5) * 4) % 1 - 0.5) > 0.05)).toBe(true);
    expect(stratifiedOffsets(1)).toEqual([[0, 0]]);
  });
});

describe('inStratum', () => {
  it('says where each stratified offset lies in its stratum, in window axes (y up)', () => {
    for (const n of [2, 4, 16]) {
      for (const [ox, oy] of stratifiedOffsets(n)) {
        const [rx, ry] = inStratum(ox, oy, n);
        expect(rx).toBeGreaterThanOrEqual(0);
        expect(rx).toBeLessThanOrEqual(1);
        expect(ry).toBeGreaterThanOrEqual(0);
        expect(ry).toBeLessThanOrEqual(1);
        // The stratum's corner plus r / n gives the offset back (y negated: setViewOffset's y runs down).
        expect((Math.floor((ox + 0.5) * n) + rx) / n - 0.5).toBeCloseTo(ox, 12);
        expect((Math.floor((-oy + 0.5) * n) + ry) / n - 0.5).toBeCloseTo(-oy, 12);
      }
    }
    expect(inStratum(0, 0, 1)).toEqual([0.5, 0.5]);
    expect(inStratum(0.5, -0.5, 4)).toEqual([1, 1]);
  });
});

describe('render page anti-aliasing paths', () => {
  let harness: Harness;
  const fine: FabricParams = (() => {
    const r = mergeParams(presets.denim, { threadsPerUnitU: 6000, threadsPerUnitV: 6000 });
    if (!r.ok) throw new Error(r.errors.join('; '));
    return r.params;
  })();

  const render = (params: Partial<FabricRenderParams>, size = { width: W, height: H }): Promise<HarnessRenderResult> =>
    harness.render({
      ...size,
      scene: 'fabric',
      toneMapping: 'neutral',
      params: { fabric: presets.denim, scene: 'plane', distance: 'far', ...params } satisfies FabricRenderParams,
    });
  const image = (r: HarnessRenderResult) => decodePng(r.pngBuffer);

  beforeAll(async () => {
    harness = await startHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('ssaa 1 with no post pass equals the direct render up to 8-bit rounding (plane, drape, sphere)', async () => {
    for (const scene of ['plane', 'drape', 'sphere'] as const) {
      const direct = image(await render({ scene, distance: 'mid' }));
      const viaPipeline = await render({ scene, distance: 'mid', ssaa: 1, post: 'none' });
      expect(viaPipeline.samplesPerPixel).toBe(1);
      const d = difference(direct, image(viaPipeline));
      expect(d.max, scene).toBeLessThanOrEqual(1);
      expect(d.share, scene).toBeLessThan(0.02);
    }
    expect(harness.errors).toEqual([]);
  });

  it('ssaa 4 of a finely woven far plane differs from ssaa 1 and is closer to ssaa 16', async () => {
    const r = await render({ fabric: fine, variants: [{ ssaa: 1 }, { ssaa: 4 }, { ssaa: 16 }] });
    const [one, four, sixteen] = r.batch!.images.map(([png]) => decodePng(Buffer.from(png!, 'base64')));
    const all = everyPixel(one!);
    const e1 = rmseOverMask(one!, sixteen!, all);
    const e4 = rmseOverMask(four!, sixteen!, all);
    expect(difference(one!, four!).share).toBeGreaterThan(0.2);
    expect(e4).toBeLessThan(0.7 * e1);
    expect(r.batch!.nanCounts.flat()).toEqual([0, 0, 0]);
    // The single-render path gives the batch's image.
    expect(difference(image(await render({ fabric: fine, ssaa: 4 })), four!).max).toBe(0);
    expect(harness.errors).toEqual([]);
  });

  it('per-pixel jitter: unchanged where the weave is resolved, converges where the shared jitter aliases', async () => {
    // The rasteriser snaps vertices to a sub-pixel grid (WebGL's SUBPIXEL_BITS: 4 on SwiftShader,
    // 1/16 pixel), so camera offsets give every pixel the same few sample positions; the per-pixel
    // jitter moves each pixel's shading point on its own, inside its stratum.
    // Resolved: the bottom rows of a coarsely woven plane (20 threads a unit); the two agree to noise.
    const coarse = mergeParams(presets.denim, { threadsPerUnitU: 20, threadsPerUnitV: 20 });
    if (!coarse.ok) throw new Error(coarse.errors.join('; '));
    const near = await render({ fabric: coarse.params, distance: 'near', variants: [{ ssaa: 8 }, { ssaa: 8, ssaaJitter: 'pixel' }] });
    const [nf, np] = near.batch!.images.map(([png]) => decodePng(Buffer.from(png!, 'base64')));
    const all = everyPixel(nf!);
    // Measured 0.0061.
    expect(rmseOverMask(nf!, np!, maskRows(all, W, (y) => y >= (2 * H) / 3))).toBeLessThan(0.01);
    // A finely woven far plane: the per-pixel 16 x 16 is 0.011 from the per-pixel 32 x 32, the
    // shared one 0.019 (measured).
    const far = await render({ fabric: fine, variants: [{ ssaa: 16 }, { ssaa: 16, ssaaJitter: 'pixel' }, { ssaa: 32, ssaaJitter: 'pixel' }] });
    const [f16, p16, p32] = far.batch!.images.map(([png]) => decodePng(Buffer.from(png!, 'base64')));
    expect(rmseOverMask(p16!, p32!, all)).toBeLessThan(0.75 * rmseOverMask(f16!, p32!, all));
    expect(near.batch!.nanCounts.flat().concat(far.batch!.nanCounts.flat())).toEqual([0, 0, 0, 0, 0]);
    expect(harness.errors).toEqual([]);
  });

  it('returns a coverage mask of the fabric only: not the background, not the box or the ground', async () => {
    const bg = [(BACKGROUND_COLOR >> 16) & 255, (BACKGROUND_COLOR >> 8) & 255, BACKGROUND_COLOR & 255];
    const isBackground = (img: RgbaImage, p: number) => [0, 1, 2].every((c) => Math.abs(img.data[p * 4 + c]! - bg[c]!) <= 1);

    // Sphere, far: the mask is exactly the pixels that are not background.
    const sphere = await render({ scene: 'sphere', distance: 'far', mask: true });
    const img = image(sphere);
    const mask = unpackMask(sphere.mask!, W, H);
    let agree = 0;
    for (let p = 0; p < W * H; p++) if ((mask[p] === 1) !== isBackground(img, p)) agree++;
    expect(maskCount(mask)).toBeGreaterThan(0.02 * W * H);
    expect(maskCount(mask)).toBeLessThan(0.5 * W * H);
    expect(agree / (W * H)).toBeGreaterThan(0.995);

    // Drape, far: the ground and the background are visible but not in the mask.
    const drape = await render({ scene: 'drape', distance: 'far', mask: true, ssaa: 2 });
    const dmask = unpackMask(drape.mask!, W, H);
    const dimg = image(drape);
    let nonBackground = 0;
    for (let p = 0; p < W * H; p++) if (!isBackground(dimg, p)) nonBackground++;
    expect(maskCount(dmask)).toBeGreaterThan(0.05 * W * H);
    expect(maskCount(dmask)).toBeLessThan(0.8 * nonBackground);

    // Plane: the sky rows (top) are outside the mask, the bottom rows inside.
    const plane = await render({ mask: true });
    const pmask = unpackMask(plane.mask!, W, H);
    expect(maskCount(pmask.subarray(0, W))).toBe(0);
    expect(maskCount(pmask.subarray((H - 1) * W))).toBe(W);
    expect(harness.errors).toEqual([]);
  });

  it('runs msaa, fxaa and smaa without page errors, each changing the image', async () => {
    const none = image(await render({ scene: 'sphere', distance: 'far' }));
    for (const post of ['msaa', 'fxaa', 'smaa'] as const) {
      const r = await render({ scene: 'sphere', distance: 'far', post });
      expect(r.nanCount, post).toBe(0);
      const d = difference(none, image(r));
      expect(d.share, post).toBeGreaterThan(0.005);
    }
    expect(harness.errors).toEqual([]);
    expect(harness.pageLoads).toBe(1);
  });

  it('overrides the camera pose, and batches poses and variants on one scene build', async () => {
    const pose = cameraPoses.plane.mid;
    const asPose = { position: [...pose.position] as [number, number, number], target: [...pose.target] as [number, number, number] };
    const scenePose = image(await render({ distance: 'mid' }));
    expect(difference(scenePose, image(await render({ distance: 'far', camera: asPose }))).max).toBeLessThanOrEqual(1);
    const b = await render({ distance: 'far', cameras: [asPose, { ...asPose, position: [0, 1, 0] }], variants: [{ ssaa: 1 }, { post: 'fxaa' }], mask: true });
    expect(b.batch!.images).toHaveLength(2);
    expect(b.batch!.images[0]).toHaveLength(2);
    expect(b.batch!.masks).toHaveLength(2);
    expect(difference(scenePose, decodePng(Buffer.from(b.batch!.images[0]![0]!, 'base64'))).max).toBeLessThanOrEqual(1);
    expect(difference(scenePose, decodePng(Buffer.from(b.batch!.images[0]![1]!, 'base64'))).share).toBeGreaterThan(0.2);
    expect(b.batch!.variantMs).toHaveLength(2);
    // Every pass and mask material is released with the scene: no more programs stay than after a
    // direct render (which keeps three's shadow depth program).
    const programs = () => harness.page.evaluate(() => window.weft!.countPrograms());
    const afterBatch = await programs();
    await render({ distance: 'far' });
    expect(afterBatch).toBeLessThanOrEqual(await programs());
  });

  it('never reloads the page when a served file changes (the harness serves the tree as it was at start)', async () => {
    const file = fileURLToPath(new URL('../../src/cli/page/aa.ts', import.meta.url));
    const now = new Date();
    utimesSync(file, now, now); // what an editor's save does to the watcher, without changing the file
    await new Promise((resolve) => setTimeout(resolve, 1500));
    await render({}, { width: 16, height: 16 });
    expect(harness.pageLoads).toBe(1);
    expect(harness.errors).toEqual([]);
  });

  it('rejects bad anti-aliasing parameters by name', async () => {
    await expect(render({ ssaa: 33 })).rejects.toThrow(/params\.ssaa must be an integer from 1 to 32/);
    await expect(render({ ssaa: 4, ssaaJitter: 'random' as never })).rejects.toThrow(/params\.ssaaJitter must be one of frame, pixel/);
    await expect(render({ ssaa: 0 })).rejects.toThrow(/params\.ssaa/);
    await expect(render({ post: 'taa' as never })).rejects.toThrow(/params\.post must be one of none, msaa, fxaa, smaa/);
    await expect(render({ camera: { position: [0, 1, 0], target: [0, 1, 0] } })).rejects.toThrow(/params\.camera: position and target coincide/);
    await expect(render({ variants: [{ ssaa: 2.5 }] })).rejects.toThrow(/params\.variants\[0\]\.ssaa/);
  });
});
