// `weft bench quality`: calibration, metrics, options, and the --quick run end to end.
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { decode as decodeJpeg } from 'jpeg-js';
import { beforeAll, describe, expect, it } from 'vitest';
import { isQualityArgsError, validateQualityOptions } from '../../src/cli/bench/args.ts';
import { calibrateView, classifyScale, dollyPoses, focalPx, pixelScale, planeRowBands, threadSizes } from '../../src/cli/bench/calibrate.ts';
import { erodeMask, flicker, maskRows, rmseOverMask, ssimOverMask, structuredError, unpackMask } from '../../src/cli/bench/metrics.ts';
import { gaussianFilter1d, ssaaFilterTaps, stratifiedOffsets } from '../../src/cli/page/aaSettings.ts';
import { gridPreview, PREVIEW_MAX_WIDTH } from '../../src/cli/bench/grid.ts';
import { QUALITY_MODES, QUALITY_QUICK, type QualityReport } from '../../src/cli/bench/quality.ts';
import { QUALITY_PRESETS } from '../../src/cli/bench/quality-schema.ts';
import type { RgbaImage } from '../../src/cli/image.ts';
import { main, type CliIo } from '../../src/cli/main.ts';
import { presets } from '../../src/model/index.ts';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));
const BIN = join(ROOT, 'bin', 'weft.mjs');

function noise(width: number, height: number, seed: number): RgbaImage {
  const data = new Uint8Array(width * height * 4);
  let s = seed;
  for (let i = 0; i < data.length; i++) {
    s = (s * 1103515245 + 12345) >>> 0;
    data[i] = i % 4 === 3 ? 255 : s >>> 24;
  }
  return { width, height, data };
}

describe('calibration', () => {
  it("puts each distance at its target at the image centre, inside the protocol's ranges", () => {
    for (const scene of ['drape', 'sphere', 'plane'] as const) {
      for (const preset of QUALITY_PRESETS) {
        const near = calibrateView(scene, presets[preset], 'near', 180);
        const mid = calibrateView(scene, presets[preset], 'mid', 180);
        const far = calibrateView(scene, presets[preset], 'far', 180);
        expect(near.centre.repeatPx).toBeCloseTo(48, 6);
        expect(mid.centre.threadPxU).toBeGreaterThanOrEqual(2);
        expect(mid.centre.threadPxV).toBeLessThanOrEqual(4);
        expect(far.centre.coarseThreadPx).toBeCloseTo(0.2, 6);
        expect(classifyScale(near.centre)).toBe('near');
        expect(classifyScale(mid.centre)).toBe('mid');
        expect(classifyScale(far.centre)).toBe('far');
        expect(near.cameraDistance).toBeLessThan(mid.cameraDistance);
        expect(mid.cameraDistance).toBeLessThan(far.cameraDistance);
        // The camera sits at the calibrated distance from its target, and clips well inside it.
        const d = Math.hypot(...near.pose.position.map((p, i) => p - near.pose.target[i]!));
        expect(d).toBeCloseTo(near.cameraDistance, 9);
        expect(near.pose.near!).toBeLessThanOrEqual(d / 8 + 1e-12);
      }
    }
  });

  it('uses the pinhole scale px = size * H / (2 d tan(fov / 2))', () => {
    const sizes = threadSizes(presets.denim, 'drape');
    expect(sizes.u).toBeCloseTo(1.6 / 900, 12);
    expect(sizes.v).toBeCloseTo(1.6 / 700, 12);
    expect(sizes.repeat).toBeCloseTo((4 * 1.6) / 900, 12);
    expect(pixelScale(sizes, 1, 180).threadPxU).toBeCloseTo(((1.6 / 900) * 180) / (2 * Math.tan((20 * Math.PI) / 180)), 9);
    expect(focalPx(90)).toBeCloseTo(focalPx(180) / 2, 12);
  });

  it('splits plane images into rows of the wanted distance, sky rows in none', () => {
    for (const distance of ['near', 'mid', 'far'] as const) {
      const view = calibrateView('plane', presets.denim, distance, 180);
      const bands = planeRowBands(view.pose, presets.denim, 180);
      expect(bands).toHaveLength(180);
      expect(bands[90]).toBe(distance); // the centre row is the calibrated one
      expect(bands[0]).toBeNull(); // sky
      expect(bands.filter((b) => b === distance).length).toBeGreaterThan(15);
    }
  });

  it('dollies out along one ray with a constant ratio per frame', () => {
    const poses = dollyPoses('plane', presets.denim, 60, 90);
    expect(poses).toHaveLength(60);
    const dist = poses.map((p) => Math.hypot(...p.position.map((x, i) => x - p.target[i]!)));
    expect(dist[0]).toBeCloseTo(calibrateView('plane', presets.denim, 'near', 90).cameraDistance, 9);
    expect(dist[59]).toBeCloseTo(calibrateView('plane', presets.denim, 'far', 90).cameraDistance, 9);
    for (let i = 2; i < 60; i++) expect(dist[i]! / dist[i - 1]!).toBeCloseTo(dist[1]! / dist[0]!, 9);
    expect(new Set(poses.map((p) => p.target.join(','))).size).toBe(1);
  });
});

describe('metrics', () => {
  const a = noise(40, 30, 1);
  const b = noise(40, 30, 2);
  const all = new Uint8Array(40 * 30).fill(1);

  it('RMSE is 0 for equal images, 1/255 for a one-level shift, and only counts masked pixels', () => {
    expect(rmseOverMask(a, a, all)).toBe(0);
    const shifted = { ...a, data: a.data.map((v, i) => (i % 4 === 3 ? v : Math.min(255, v + 1))) };
    const unclipped = maskRows(all, 40, () => true).map((m, p) => (a.data[p * 4]! < 255 && a.data[p * 4 + 1]! < 255 && a.data[p * 4 + 2]! < 255 ? m : 0));
    expect(rmseOverMask(a, shifted, unclipped)).toBeCloseTo(1 / 255, 12);
    const top = maskRows(all, 40, (y) => y < 15);
    const half = { ...a, data: a.data.map((v, i) => (i >= 40 * 15 * 4 ? 0 : v)) };
    expect(rmseOverMask(a, half, top)).toBe(0);
    expect(rmseOverMask(a, b, new Uint8Array(40 * 30))).toBeNaN();
  });

  it('SSIM (ssim.js) is 1 for equal images and lower for different ones', () => {
    expect(ssimOverMask(a, a, all)).toBeCloseTo(1, 9);
    expect(ssimOverMask(a, b, all)).toBeLessThan(0.2);
  });

  it('flicker is 0 for a still sequence and the mean absolute change otherwise', () => {
    expect(flicker([a, a, a], [all, all, all]).flicker).toBe(0);
    const grey = (v: number): RgbaImage => ({ width: 4, height: 4, data: new Uint8Array(64).map((_, i) => (i % 4 === 3 ? 255 : v)) });
    const m = new Uint8Array(16).fill(1);
    expect(flicker([grey(0), grey(51), grey(0)], [m, m, m]).flicker).toBeCloseTo(0.2, 12);
  });

  it('structured error: a moiré of the same RMSE as noise scores several times worse, and an image with no error scores 0', () => {
    const W = 160;
    const H = 90;
    const base: RgbaImage = { width: W, height: H, data: new Uint8Array(W * H * 4).map((_, i) => (i % 4 === 3 ? 255 : 128)) };
    const all1 = new Uint8Array(W * H).fill(1);
    const withError = (err: (x: number, y: number, n: number) => number) => {
      const img: RgbaImage = { width: W, height: H, data: new Uint8Array(base.data) };
      let s = 7;
      for (let i = 0; i < W * H; i++) {
        s = (s * 1103515245 + 12345) >>> 0;
        const v = Math.max(0, Math.min(255, Math.round(128 + err(i % W, Math.floor(i / W), s / 2 ** 32 - 0.5))));
        img.data[4 * i] = img.data[4 * i + 1] = img.data[4 * i + 2] = v;
      }
      return img;
    };
    // Arcs: a low-frequency ring pattern, what a moiré looks like; noise: white, uniform.
    const moire = withError((x, y) => 20 * Math.sin(Math.hypot(x - 80, y + 60) / 6));
    const noisy = withError((_x, _y, n) => 49 * n);
    const rm = rmseOverMask(moire, base, all1);
    const rn = rmseOverMask(noisy, base, all1);
    expect(rn / rm).toBeGreaterThan(0.95);
    expect(rn / rm).toBeLessThan(1.05);
    expect(structuredError(moire, base, all1)).toBeGreaterThan(4 * structuredError(noisy, base, all1));
    expect(structuredError(moire, base, all1)).toBeGreaterThan(0.5 * rm);
    expect(structuredError(base, base, all1)).toBe(0);
    // Only masked pixels count, and an error outside the mask does not leak in.
    const left = maskRows(all1, W, () => true).map((_, i) => (i % W < 80 ? 1 : 0));
    const rightOnly = withError((x) => (x >= 80 ? 40 : 0));
    expect(structuredError(rightOnly, base, left)).toBe(0);
    expect(structuredError(base, base, new Uint8Array(W * H))).toBeNaN();
  });

  it('erodes a mask by a radius, the image edge counting as outside', () => {
    const m = new Uint8Array(10 * 6).fill(1);
    const e = erodeMask(m, 10, 2);
    expect(Array.from(e.slice(2 * 10, 3 * 10))).toEqual([0, 0, 1, 1, 1, 1, 1, 1, 0, 0]);
    expect(e.reduce((a, b) => a + b, 0)).toBe(6 * 2);
  });

  it("resolves supersamples with pbrt's Gaussian (sigma 0.5, radius 1.5) over 3 x 3 neighbours, or with a box", () => {
    expect(gaussianFilter1d(1.5)).toBe(0);
    expect(gaussianFilter1d(0)).toBeCloseTo(1 - Math.exp(-4.5), 12);
    for (const n of [1, 4, 16]) {
      const offsets = stratifiedOffsets(n);
      for (const filter of ['box', 'gaussian'] as const) {
        const taps = ssaaFilterTaps(filter, offsets);
        expect(taps.flat().reduce((a, b) => a + b, 0)).toBeCloseTo(1, 12);
        for (const t of taps) expect(t.every((w) => w >= 0)).toBe(true);
      }
      // The box takes only each pixel's own samples.
      expect(ssaaFilterTaps('box', offsets).every((t) => t.every((w, k) => (k === 4 ? w === 1 / (n * n) : w === 0)))).toBe(true);
    }
    // A pass at offset (0.4, 0) renders in texel q the point q + 0.4: the pixel to its right
    // (which gathers it as its neighbour dx = -1) is 0.6 px from it, the one to its left (dx = +1) 1.4 px.
    const [t] = ssaaFilterTaps('gaussian', [[0.4, 0]]);
    expect(t![3]!).toBeGreaterThan(t![5]!);
    expect(t![3]! / t![4]!).toBeCloseTo(gaussianFilter1d(-0.6) / gaussianFilter1d(0.4), 12);
  });

  it('unpacks the page mask layout (bit i of byte i >> 3, least significant first)', () => {
    const mask = unpackMask(Buffer.from([0b00000101, 0b1]).toString('base64'), 3, 3);
    expect(Array.from(mask)).toEqual([1, 0, 1, 0, 0, 0, 0, 0, 1]);
    expect(() => unpackMask('AAAA', 3, 3)).toThrow(/needs 2 bytes/);
  });
});

describe('grid previews', () => {
  it('scale a grid down to PREVIEW_MAX_WIDTH with an area filter in linear light, its aspect kept', () => {
    const width = 2 * PREVIEW_MAX_WIDTH + 2;
    const height = 30;
    // Black and white columns: every preview pixel covers about as much of each, so it is the
    // linear mean, sRGB 188 (a mean of the sRGB values would give 128).
    const data = new Uint8Array(width * height * 4).map((_, i) => (i % 4 === 3 ? 255 : (i >> 2) % 2 ? 255 : 0));
    const preview = gridPreview({ width, height, data });
    expect(preview.width).toBe(PREVIEW_MAX_WIDTH);
    expect(preview.height).toBe(Math.round((height * PREVIEW_MAX_WIDTH) / width));
    for (let i = 0; i < preview.data.length; i += 4) {
      expect(Math.abs(preview.data[i]! - 188), `pixel ${i / 4}`).toBeLessThanOrEqual(2);
      expect(preview.data[i + 3]).toBe(255);
    }
    const small = noise(40, 30, 3);
    expect(gridPreview(small)).toBe(small);
  });
});

describe('weft bench quality options', () => {
  it('takes the quick profile with --quick and checks every name', () => {
    const q = validateQualityOptions({ quick: true });
    expect(isQualityArgsError(q)).toBe(false);
    if (isQualityArgsError(q)) return;
    expect(q).toMatchObject({ ...QUALITY_QUICK, out: 'bench/results' });
    const full = validateQualityOptions({});
    expect(full).toMatchObject({ scenes: ['drape', 'sphere', 'plane'], presets: [...QUALITY_PRESETS], refSsaa: 16, refJitter: 'pixel', dollyFrames: 60, sweepCount: 12, sweepRange: 'near-far' });
    expect(QUALITY_PRESETS).toEqual(expect.arrayContaining(['houndstooth', 'gingham', 'tartan', 'pinstripe', 'chambray', 'oxford', 'blackWhiteTwill']));
    expect(validateQualityOptions({ sweep: '1' })).toEqual({ error: 'weft bench quality: --sweep needs 0 (no sweep) or at least 2 distances, got 1' });
    expect(validateQualityOptions({ sweepRange: 'mid' })).toEqual({ error: 'weft bench quality: --sweep-range must be one of near-far, band, got "mid"' });
    expect(validateQualityOptions({ refJitter: 'frame' })).toMatchObject({ refJitter: 'frame' });
    expect(validateQualityOptions({ refJitter: 'grid' })).toEqual({ error: 'weft bench quality: --ref-jitter must be one of frame, pixel, got "grid"' });
    expect(validateQualityOptions({ presets: 'red-twill,denim' })).toMatchObject({ presets: ['redTwill', 'denim'] });
    expect(validateQualityOptions({ dollyScenes: 'none' })).toMatchObject({ dollyScenes: [] });
    expect(validateQualityOptions({ modes: 'none,taa' })).toEqual({ error: 'weft bench quality: unknown mode "taa"' });
    expect(validateQualityOptions({ refSsaa: '33' })).toEqual({ error: 'weft bench quality: --ref-ssaa must be an integer from 1 to 32, got "33"' });
  });

  it('is wired into weft: bad input exits 2 with one line', async () => {
    let err = '';
    const io: CliIo = { stdout: () => undefined, stderr: (t) => void (err += t) };
    let ran: unknown;
    expect(await main(['bench', 'quality', '--scenes', 'cube'], io, undefined, async (o) => void (ran = o))).toBe(2);
    expect(err).toBe('weft bench quality: unknown scene "cube"\n');
    expect(ran).toBeUndefined();
    err = '';
    expect(await main(['bench', 'quality', '--bogus'], io, undefined, async () => undefined)).toBe(2);
    expect(err).toMatch(/^weft bench quality: unknown option '--bogus' \(see weft bench quality --help\)\n$/);
    expect(await main(['bench', 'quality', '--quick', '--out', 'x'], io, undefined, async (o) => void (ran = o))).toBe(0);
    expect(ran).toMatchObject({ quick: true, out: 'x', width: 160 });
  });
});

describe('weft bench quality --quick, end to end', () => {
  let report: QualityReport;
  let out: string;
  let stderr = '';
  let code: number | null = null;
  let seconds = 0;

  beforeAll(async () => {
    out = mkdtempSync(join(tmpdir(), 'weft-bench-'));
    const t0 = Date.now();
    code = await new Promise<number | null>((resolve, reject) => {
      const child = spawn(process.execPath, [BIN, 'bench', 'quality', '--quick', '--out', out], { cwd: ROOT });
      child.stderr.on('data', (d: Buffer) => (stderr += d.toString()));
      child.on('error', reject);
      child.on('close', resolve);
    });
    seconds = (Date.now() - t0) / 1000;
    if (code === 0) report = JSON.parse(readFileSync(join(out, 'quality.json'), 'utf8')) as QualityReport;
  }, 600_000);

  it('exits 0, reports progress on stderr, and writes every output', () => {
    expect(code, stderr).toBe(0);
    expect(stderr).toMatch(/estimated/);
    expect(stderr).toMatch(new RegExp(`\\[\\d+/${QUALITY_MODES.length * 6}\\] plane denim far analytic: rmse`));
    for (const f of ['quality.json', 'quality.md', 'error-vs-distance.svg', 'grid-plane-denim.jpg', 'grid-drape-denim.jpg', 'preview-plane-denim.jpg', 'preview-drape-denim.jpg']) {
      expect(existsSync(join(out, f)), f).toBe(true);
    }
    expect(readFileSync(join(out, 'error-vs-distance.svg'), 'utf8')).toMatch(/^<svg[^>]*xmlns="http:\/\/www.w3.org\/2000\/svg"[\s\S]*<\/svg>\n$/);
    const md = readFileSync(join(out, 'quality.md'), 'utf8');
    expect(md).toMatch(/## Summary: mean over scenes and presets/);
    expect(md).toMatch(/\| `analytic` \|/);
    const grid = decodeJpeg(readFileSync(join(out, 'grid-drape-denim.jpg')));
    expect(grid.width).toBeGreaterThan(3 * 2 * 160);
    expect(grid.height).toBeGreaterThan(11 * 90);
    // The preview: the grid at most PREVIEW_MAX_WIDTH wide, its aspect kept, and linked from quality.md.
    const preview = decodeJpeg(readFileSync(join(out, 'preview-drape-denim.jpg')));
    expect(preview.width).toBe(Math.min(PREVIEW_MAX_WIDTH, grid.width));
    expect(preview.height).toBe(Math.round((grid.height * preview.width) / grid.width));
    expect(md).toMatch(/!\[drape denim: modes x distances\]\(preview-drape-denim\.jpg\)/);
    console.log(`weft bench quality --quick took ${seconds.toFixed(0)} s`);
  });

  it('writes valid JSON with every mode for every scene, preset and distance', () => {
    expect(typeof report.revision).toBe('string');
    expect(report.browser).toMatch(/^Chromium /);
    expect(report.renderer).toMatch(/SwiftShader/);
    expect(report.reference.samples_per_pixel).toBe(64);
    expect(report.flicker_reference.samples_per_pixel).toBe(36);
    for (const scene of ['plane', 'drape']) {
      for (const distance of ['near', 'mid', 'far']) {
        const group = report.rows.filter((r) => r.scene === scene && r.preset === 'denim' && r.distance === distance);
        expect(group.map((r) => r.mode).sort()).toEqual([...QUALITY_MODES].sort());
        for (const r of group) {
          expect(r.rmse, `${scene} ${distance} ${r.mode}`).toBeGreaterThanOrEqual(0);
          expect(r.rmse!).toBeLessThan(1);
          expect(r.ssim!).toBeLessThanOrEqual(1);
          expect(r.flicker_ratio!).toBeGreaterThan(0);
          expect(r.pixels).toBeGreaterThan(100);
          expect(r.nan_pixels).toBe(0);
        }
      }
    }
    expect(report.summary).toHaveLength(QUALITY_MODES.length * 3);
    expect(report.views).toHaveLength(6);
  });

  it('sweeps through the one-pixel-per-thread band against both references, and analytic leaves less structure than none', () => {
    const sweep = report.sweep!;
    expect(sweep.range).toBe('band');
    expect(sweep.views.map((v) => v.px_per_thread).slice(0, 4)).toEqual([2, 1.2599, 0.7937, 0.5]);
    expect(readFileSync(join(out, 'error-vs-thread-size.svg'), 'utf8')).toMatch(/^<svg[\s\S]*<\/svg>\n$/);
    expect(existsSync(join(out, 'sweep-drape-denim.jpg'))).toBe(true);
    // The centres alone: one 4x crop (40 x 22 px of a 160 x 90 image, magnified) per cell, four columns.
    const centres = decodeJpeg(readFileSync(join(out, 'sweep-centres-drape-denim.jpg')));
    const grid = decodeJpeg(readFileSync(join(out, 'sweep-drape-denim.jpg')));
    expect(centres.width).toBeLessThan(grid.width - 4 * 160);
    expect(centres.width).toBeGreaterThan(4 * 160);
    expect(readFileSync(join(out, 'quality.md'), 'utf8')).toMatch(/## The distance sweep/);
    for (const scene of ['plane', 'drape']) {
      for (let point = 0; point < 4; point++) {
        const at = (mode: string, reference: string) => sweep.rows.find((r) => r.scene === scene && r.point === point && r.mode === mode && r.reference === reference)!;
        // Every single-sample mode against both references; the supersampled ones against their own filter's.
        expect(sweep.rows.filter((r) => r.scene === scene && r.point === point)).toHaveLength(QUALITY_MODES.length * 2);
        for (const reference of ['box', 'gaussian']) {
          const a = at('analytic', reference);
          expect(a.pixels, `${scene} ${point}`).toBeGreaterThan(100);
          expect(a.nan_pixels).toBe(0);
          for (const metric of ['rmse', 'flip', 'structure'] as const) expect(a[metric]!, `${scene} ${point} ${metric}`).toBeGreaterThan(0);
          expect(a.structure!, `${scene} ${point} ${reference}`).toBeLessThan(at('none', reference).structure!);
          expect(a.flip!, `${scene} ${point} ${reference}`).toBeLessThan(at('none', reference).flip!);
        }
      }
    }
  });

  it('ranks analytic below none in RMSE on the far plane', () => {
    const far = (mode: string) => report.rows.find((r) => r.scene === 'plane' && r.distance === 'far' && r.mode === mode)!.rmse!;
    expect(far('analytic')).toBeLessThan(far('none'));
  });

  it('ranks 4 x 4 supersampling above none at every distance (the accumulation works)', () => {
    for (const scene of ['plane', 'drape']) {
      for (const distance of ['near', 'mid', 'far']) {
        const rmse = (mode: string) => report.rows.find((r) => r.scene === scene && r.distance === distance && r.mode === mode)!.rmse!;
        expect(rmse('ssaa4'), `${scene} ${distance}`).toBeLessThan(rmse('none'));
        expect(rmse('ssaa4'), `${scene} ${distance}`).toBeLessThan(rmse('ssaa2'));
      }
    }
  });
});

/** The yarn-dyed presets of the quality bench (QUALITY_PRESETS): their reference judges the colour filtering. */
const YARN_DYED = ['houndstooth', 'gingham'] as const;

describe('weft bench quality on the yarn-dyed presets (--quick, analytic and ssaa4 only)', () => {
  let report: QualityReport;
  let stderr = '';
  let code: number | null = null;

  beforeAll(async () => {
    const out = mkdtempSync(join(tmpdir(), 'weft-bench-yarn-'));
    const args = ['bench', 'quality', '--quick', '--presets', YARN_DYED.join(','), '--modes', 'analytic,ssaa4', '--distances', 'mid,far', '--dolly-scenes', 'none', '--sweep', '0', '--no-grids', '--out', out];
    code = await new Promise<number | null>((resolve, reject) => {
      const child = spawn(process.execPath, [BIN, ...args], { cwd: ROOT });
      child.stderr.on('data', (d: Buffer) => (stderr += d.toString()));
      child.on('error', reject);
      child.on('close', resolve);
    });
    if (code === 0) report = JSON.parse(readFileSync(join(out, 'quality.json'), 'utf8')) as QualityReport;
  }, 600_000);

  it('ranks analytic (one sample) below 4 x 4 supersampling in RMSE at mid and far distance', () => {
    expect(QUALITY_PRESETS).toEqual(expect.arrayContaining([...YARN_DYED]));
    expect(code, stderr).toBe(0);
    for (const preset of YARN_DYED) {
      for (const scene of ['plane', 'drape']) {
        for (const distance of ['mid', 'far']) {
          const rmse = (mode: string) => report.rows.find((r) => r.scene === scene && r.preset === preset && r.distance === distance && r.mode === mode)!.rmse!;
          expect(rmse('analytic'), `${scene} ${preset} ${distance}`).toBeLessThan(rmse('ssaa4'));
        }
      }
    }
  });
});
