import { describe, expect, it } from 'vitest';
import {
  boxSawtooth, buildWeaveSat, evaluateFabric, evaluateFabricFiltered, evaluateFabricLod, evaluateFabricPrefilter,
  lodAlpha, prepareFabric, presets, warpCoverageInBox, fract, normalize, type FabricParams, type Footprint, type Vec3,
  boxYarnBrightness, clipToHorizon, diffuseFiltered, diffuseSpread, entryLobes, Fd_AshikhminShirley, noisePrefixTable, normalMass, NOISE_PERIOD, perturbedNormal, uniformLobe,
  yarnBrightness, yarnNoise, footprintSlice, footprintSlicing, SHEAR_SLICES, SHEAR_START,
  boundingBox, cellsSpanned, crimpOverRange, crimpSlope, footprintSliceBoxes, MAX_CELLS_SPANNED, sliceParts, yarnSpanShare,
} from '../../src/model/index.ts';
import { boxAverage, dirs, isotropic } from '../helpers/footprint.ts';

describe('box-filtered sawtooth', () => {
  it('matches brute-force averages of 2 fract(t) - 1 and its variance', () => {
    for (const [t, w] of [[0.3, 0.1], [0.95, 0.2], [12.4, 3.7], [-5.2, 0.5], [1e5 + 0.25, 0.75]]) {
      let m = 0, m2 = 0;
      const n = 200000;
      for (let k = 0; k < n; k++) {
        const s = 2 * fract(t - w / 2 + (w * (k + 0.5)) / n) - 1;
        m += s; m2 += s * s;
      }
      m /= n; m2 /= n;
      const [mean, variance] = boxSawtooth(t, w);
      expect(mean).toBeCloseTo(m, 4);
      expect(variance).toBeCloseTo(m2 - m * m, 4);
    }
    expect(boxSawtooth(0.3, 0)).toEqual([2 * 0.3 - 1, 0]);
  });
});

describe('exact coverage from the summed-area table', () => {
  it('equals brute-force counting of warp area in boxes, wrapped and far from the origin', () => {
    const p = presets.satin5;
    const f = prepareFabric(p);
    const sat = buildWeaveSat(f.table);
    const W = f.table.width, H = f.table.height;
    const up = (x: number, y: number) => f.table.texels[((((Math.floor(y) % H) + H) % H) * W + (((Math.floor(x) % W) + W) % W)) * 4] === 1;
    for (const [u0, v0, du, dv] of [[0.2, 0.3, 1.7, 0.6], [4.5, 3.5, 2.2, 3.1], [-3.3, -1.1, 0.4, 7.9], [10000.25, 20000.5, 13.3, 2.2]]) {
      let n = 0, inside = 0;
      const m = 400;
      for (let a = 0; a < m; a++) for (let b = 0; b < m; b++) { n++; if (up(u0 + (du * (a + 0.5)) / m, v0 + (dv * (b + 0.5)) / m)) inside++; }
      expect(warpCoverageInBox(sat, W, H, u0, v0, u0 + du, v0 + dv)).toBeCloseTo(inside / n, 2);
    }
  });
});

describe("Weft's analytic prefilter (evaluateFabricFiltered)", () => {
  it.each(['denim', 'redTwill', 'satin5', 'plain'] as const)('%s: converges to the unfiltered model as the footprint goes to zero (to 1e-7)', (name) => {
    const p = presets[name];
    for (const uv of [[0.0123, 0.0456], [0.3001, 0.7003]] as [number, number][]) {
      for (const [wi, wo] of dirs) {
        const exact = evaluateFabric(p, { uv, wi, wo });
        const tiny = evaluateFabricFiltered(p, { uv, wi, wo }, isotropic(1e-6, p));
        // A footprint of a millionth of a cell still averages over that millionth: equal to 1e-7.
        for (let c = 0; c < 3; c++) expect(Math.abs(tiny[c] - exact[c])).toBeLessThanOrEqual(1e-7 * exact[c] + 1e-12);
        // and moves continuously away from it
        const small = evaluateFabricFiltered(p, { uv, wi, wo }, isotropic(1e-3, p));
        for (let c = 0; c < 3; c++) expect(Math.abs(small[c] - exact[c])).toBeLessThan(0.02 * exact[c] + 1e-4);
      }
    }
  });

  /**
   * Stated tolerances (relative, of the brightest channel) against the brute-force box average:
   *  - footprints of several cells (the cell level): TOLERANCE_CELLS. Measured worst: 2.5 % denim,
   *    5.6 % red twill and plain, 6.2 % satin. The diffuse is integrated over the slope spread with
   *    the quadrature clipped to the horizon; the specular is the lobe convolved with the uniform
   *    spread (erf), evaluated at the normal its light comes from; the crimp is a mixture of flat
   *    float and ramps.
   *  - footprints under a cell (the yarn level, up to 3 x 3 cells exactly): TOLERANCE_YARNS.
   *    Measured worst 16.1 % (denim at 0.3 cells, near the mirror direction, where the box covers
   *    part of a narrow highlight and the rest of the yarn's spread is summarised by its
   *    variance; satin 15.3 % at 0.7 cells, 17.9 % before docs/MODEL.md item 34 sent square boxes
   *    under two cells to the yarn level instead of partly to the cell level).
   */
  const TOLERANCE_CELLS = 0.08;
  const TOLERANCE_YARNS = 0.2;
  it.each(['denim', 'redTwill', 'satin5', 'plain'] as const)('%s: converges to the box-filtered average as the footprint grows', (name) => {
    const p = presets[name];
    const rows: string[] = [];
    for (const cells of [0.3, 0.7, 4, 16]) {
      for (const uv of [[0.0123, 0.0456], [0.3001, 0.7003]] as [number, number][]) {
        for (const [wi, wo] of dirs) {
          const fp = isotropic(cells, p);
          const ref = boxAverage(p, uv, fp, wi, wo);
          const got = evaluateFabricFiltered(p, { uv, wi, wo }, fp);
          const scale = Math.max(...ref);
          const err = Math.max(...[0, 1, 2].map((c) => Math.abs(got[c] - ref[c]))) / scale;
          rows.push(`${cells} cells: ${(100 * err).toFixed(1)} %`);
          expect(err, `${name} ${cells} cells uv ${uv}`).toBeLessThan(cells >= 4 ? TOLERANCE_CELLS : TOLERANCE_YARNS);
        }
      }
    }
    console.info(`${name} analytic vs box average: ${rows.join(', ')}`);
  });
});

describe("the analytic mode's strip level (footprints long on one axis, short on the other)", () => {
  /**
   * A cloth seen at a grazing angle has footprints a fraction of a cell wide and many cells long.
   * Before the strip level such footprints fell to the cell level, which averages away the warp
   * ends (or picks) that the short side still resolves, and the crimp of the yarns crossing the
   * strip at a known point of their floats (plain weave: 32 % off; now 3.7 %).
   * Stated tolerances against the brute-force box average (relative, of the brightest channel):
   * the RMS over the cases below TOLERANCE_STRIPS_RMS; every case below TOLERANCE_STRIPS.
   * Measured: RMS 1.6 % plain, 3.3 % red twill, 3.2 % denim, 8.9 % satin; worst 27 % (satin) at
   * the third pair of directions, a highlight near the mirror direction whose narrow lobe the
   * spread of normals summarises; all other cases within 15 %. (Denim's worst was 33.6 %, RMS
   * 8.5 %, until the diffuse spread stopped returning 0 where its along clip at the mean across
   * component found nothing: docs/MODEL.md item 36.) (Relative to
   * the brightest channel: a darker cloth with the same highlight measures more. The denim's
   * indigo went from #1a3466, 31 %, to #263460; #1d2b50 would measure 43 %, see docs/MODEL.md.)
   */
  const TOLERANCE_STRIPS = 0.35;
  const TOLERANCE_STRIPS_RMS = 0.1;
  it.each(['denim', 'redTwill', 'satin5', 'plain'] as const)('%s: within the tolerance of the box average', (name) => {
    const p = presets[name];
    const rows: string[] = [];
    const errs: number[] = [];
    for (const [cu, cv] of [[0.3, 3], [3, 0.3], [0.2, 8]]) {
      for (const uv of [[0.0123, 0.0456], [0.3001, 0.7003]] as [number, number][]) {
        for (const [wi, wo] of dirs) {
          const fp: Footprint = { dUVdx: [cu / p.threadsPerUnitU, 0], dUVdy: [0, cv / p.threadsPerUnitV] };
          const ref = boxAverage(p, uv, fp, wi, wo, 200);
          const got = evaluateFabricFiltered(p, { uv, wi, wo }, fp);
          const err = Math.max(...[0, 1, 2].map((c) => Math.abs(got[c] - ref[c]))) / Math.max(...ref);
          rows.push(`${cu}x${cv}: ${(100 * err).toFixed(1)} %`);
          errs.push(err);
        }
      }
    }
    console.info(`${name} strips vs box average: ${rows.join(', ')}`);
    const rms = Math.sqrt(errs.reduce((a, e) => a + e * e, 0) / errs.length);
    console.info(`${name} strips: worst ${(100 * Math.max(...errs)).toFixed(1)} %, rms ${(100 * rms).toFixed(1)} %`);
    expect(Math.max(...errs)).toBeLessThan(TOLERANCE_STRIPS);
    expect(rms).toBeLessThan(TOLERANCE_STRIPS_RMS);
  });
});

describe("between the strip level and the others (boxes under two cells long)", () => {
  /**
   * Where a box is under a cell on its short side, the strip level's weight goes to the yarn
   * level (the cells, each exact) while the slices' bounding box is under YARN_SPAN_START cells
   * long, fading to none at YARN_SPAN_END (yarnSpanShare); beyond, the strips take it, faded into
   * the cell level as the long-to-short ratio falls from STRIP_ASPECT_FULL to STRIP_ASPECT_START
   * (stripAspect). Against the brute-force box average (relative, of the brightest channel),
   * short sides 0.5 to 1 cell, ratios 1.1 to 2.4, both orientations. Measured RMS: denim 5.2 %,
   * red twill 3.2 %, satin 8.0 %, plain 1.4 %. The same cases before (all the weight to the
   * strips, faded into the cell level from ratio 1.5 to 1): 7.5 %, 4.6 %, 9.9 %, 1.8 %. Each bound
   * lies between the two (docs/MODEL.md item 34).
   */
  const BOUNDS = { denim: 0.065, redTwill: 0.04, satin5: 0.09, plain: 0.016 } as const;
  it.each(['denim', 'redTwill', 'satin5', 'plain'] as const)('%s: within its bound of the box average', (name) => {
    const p = presets[name];
    const errs: number[] = [];
    for (const s of [0.5, 0.75, 1]) {
      for (const ratio of [1.1, 1.4, 1.8, 2.4]) {
        for (const swap of [false, true]) {
          for (const uv of [[0.0123, 0.0456], [0.3001, 0.7003]] as [number, number][]) {
            const [cu, cv] = swap ? [s * ratio, s] : [s, s * ratio];
            const fp: Footprint = { dUVdx: [cu / p.threadsPerUnitU, 0], dUVdy: [0, cv / p.threadsPerUnitV] };
            for (const [wi, wo] of dirs) {
              const ref = boxAverage(p, uv, fp, wi, wo, 100);
              const got = evaluateFabricFiltered(p, { uv, wi, wo }, fp);
              errs.push(Math.max(...[0, 1, 2].map((c) => Math.abs(got[c] - ref[c]))) / Math.max(...ref));
            }
          }
        }
      }
    }
    const rms = Math.sqrt(errs.reduce((a, e) => a + e * e, 0) / errs.length);
    console.info(`${name} boxes under two cells: rms ${(100 * rms).toFixed(1)} %, worst ${(100 * Math.max(...errs)).toFixed(1)} %`);
    expect(rms).toBeLessThan(BOUNDS[name]);
  });

  it('gives the yarn level only boxes whose every cell it reaches (yarnSpanShare)', () => {
    expect(yarnSpanShare([0.2, 0.3, 1.6, 1.1])).toBe(1);
    expect(yarnSpanShare([0.2, 0.3, 2.2, 1.1])).toBe(0);
    const mid = yarnSpanShare([0.2, 0.3, 1.95, 1.1]);
    expect(mid).toBeGreaterThan(0);
    expect(mid).toBeLessThan(1);
    // Wherever it is above 0, the box overlaps at most MAX_CELLS_SPANNED cells a side, wherever it lies.
    for (let k = 0; k < 2000; k++) {
      const x0 = -3 + 0.00713 * k;
      const len = (0.3 + 0.00091 * k) % 2.2;
      const box: [number, number, number, number] = [x0, 0.25, x0 + len, 0.75];
      if (yarnSpanShare(box) > 0) expect(Math.ceil(box[2]) - Math.floor(box[0])).toBeLessThanOrEqual(MAX_CELLS_SPANNED);
    }
  });

  /**
   * The largest step of the filtered value between neighbouring boxes of a path, and its largest
   * excess over the brute-force box average's own step there (both relative to the brightest
   * channel). Where the box's end enters a cell the average itself moves, so the excess, not the
   * step, tells a jump from the signal.
   */
  function pathSteps(p: FabricParams, boxAt: (t: number) => [number, number]): { step: number; excess: number } {
    const uv: [number, number] = [0.0123, 0.0456];
    const [wi, wo] = dirs[1];
    let prev: { e: Vec3; r: Vec3 } | null = null;
    let step = 0;
    let excess = 0;
    const change = (a: Vec3, b: Vec3) => Math.max(...[0, 1, 2].map((c) => Math.abs(a[c] - b[c]))) / Math.max(...a);
    for (let k = 0; k <= 200; k++) {
      const [cu, cv] = boxAt(k / 200);
      const fp: Footprint = { dUVdx: [cu / p.threadsPerUnitU, 0], dUVdy: [0, cv / p.threadsPerUnitV] };
      const e = evaluateFabricFiltered(p, { uv, wi, wo }, fp);
      const r = boxAverage(p, uv, fp, wi, wo, 100);
      if (prev) {
        const d = change(e, prev.e);
        step = Math.max(step, d);
        excess = Math.max(excess, d - change(r, prev.r));
      }
      prev = { e, r };
    }
    return { step, excess };
  }

  it('is continuous as the box lengthens through both fades', () => {
    // Short side 0.8 cells, long side 0.8 to 2.2 cells: the long side crosses 1.5 to 2 (the yarn
    // level's fade) and the ratio 1.5 to 2 (the strips'). No step of 1/200 of the range may move
    // more than 1 % faster than the box average (measured: largest excess 0.22 % denim, 0.38 %
    // satin; largest steps 0.32 % and 0.61 %, as before this routing 0.32 % and 0.37 %). With the
    // cell level's fade from 0.7 cells (tried in docs/MODEL.md item 36) the satin step was 1.16 %,
    // excess 0.91 %, where the box's end enters the cells of a float's end.
    for (const name of ['denim', 'satin5'] as const) {
      const { step, excess } = pathSteps(presets[name], (t) => [0.8, 0.8 + 1.4 * t]);
      console.info(`${name}: largest step ${(100 * step).toFixed(2)} %, largest excess over the box average ${(100 * excess).toFixed(2)} %`);
      expect(excess).toBeLessThan(0.01);
    }
  });

  it("is continuous through the cell level's fade (CELL_LEVEL_START to CELL_LEVEL_END)", () => {
    // Square boxes of 0.6 to 1.2 cells. Measured largest excess over the box average: denim
    // 0.19 %, satin 0.51 %, red twill 0.38 %, plain 0.16 % (largest steps 0.29, 0.57, 0.40 and
    // 0.17 %). A switch instead of the fade (CELL_LEVEL_START 0.995) fails it: denim 6.8 %.
    for (const name of ['denim', 'satin5', 'redTwill', 'plain'] as const) {
      const { step, excess } = pathSteps(presets[name], (t) => [0.6 + 0.6 * t, 0.6 + 0.6 * t]);
      console.info(`${name} through the cell fade: largest step ${(100 * step).toFixed(2)} %, largest excess ${(100 * excess).toFixed(2)} %`);
      expect(excess).toBeLessThan(0.01);
    }
  });
});

describe('sheared footprints (footprintSlicing)', () => {
  /** Brute-force average of evaluateFabric over the footprint parallelogram itself (n x n midpoints of the pixel). */
  function parallelogramAverage(p: FabricParams, uv: [number, number], fp: Footprint, wi: Vec3, wo: Vec3, n = 48): Vec3 {
    const sum: Vec3 = [0, 0, 0];
    for (let a = 0; a < n; a++) {
      for (let b = 0; b < n; b++) {
        const x = (a + 0.5) / n - 0.5;
        const y = (b + 0.5) / n - 0.5;
        const e = evaluateFabric(p, { uv: [uv[0] + x * fp.dUVdx[0] + y * fp.dUVdy[0], uv[1] + x * fp.dUVdx[1] + y * fp.dUVdy[1]], wi, wo });
        sum[0] += e[0]; sum[1] += e[1]; sum[2] += e[2];
      }
    }
    return sum.map((v) => v / (n * n)) as Vec3;
  }
  const [wi, wo] = [normalize([0.3, 0.4, 1]), normalize([-0.1, -0.5, 0.8])];

  /**
   * The pixel's x side along u, its y side sheared along u by `shear` times its length (a twill's
   * diagonal runs along the shear for shear 1). RMS over 12 positions of the error relative to the
   * brightest channel. Measured (this test's console): denim at 1 cell, shear 1: 12.1 % with one
   * box, 1.9 % sliced; at 2 cells 21.9 % and 1.5 %; worst sliced 7.3 % (satin, 1 cell, shear 2,
   * 9.9 % with one box). Every case is below SLICED_TOLERANCE; where the single box is off by more
   * than 5 %, slicing takes at least a quarter of its error away; and nowhere is slicing more than
   * 1.5 points worse. Where it is worse, the slices' parts in a cell are merged into one box, which
   * loses how u and v correlate inside it: plain at half a cell, shear 1: 1.1 % to 1.8 %; satin at
   * half a cell, shear 2: 2.6 % to 3.9 %. (The allowance was one point until docs/MODEL.md item
   * 34 sent that footprint's one box, 1.1 x 0.5 cells, from the strips, at 15.0 %, to the yarn
   * level; its sliced error is unchanged.)
   */
  const SLICED_TOLERANCE = 0.1;
  it.each(['denim', 'redTwill', 'satin5', 'plain'] as const)('%s: slices bring a sheared footprint close to its parallelogram average', (name) => {
    const p = presets[name];
    const rows: string[] = [];
    for (const cells of [0.5, 1, 2]) {
      for (const shear of [1, 2]) {
        let e1 = 0;
        let e4 = 0;
        for (let k = 0; k < 12; k++) {
          const uv: [number, number] = [0.0123 + 0.0031 * k, 0.0456 + 0.0017 * k];
          const fp: Footprint = { dUVdx: [cells / p.threadsPerUnitU, 0], dUVdy: [(shear * cells) / p.threadsPerUnitU, cells / p.threadsPerUnitV] };
          const ref = parallelogramAverage(p, uv, fp, wi, wo);
          const scale = Math.max(...ref);
          const one = evaluateFabricFiltered(p, { uv, wi, wo }, fp, 1);
          const four = evaluateFabricFiltered(p, { uv, wi, wo }, fp, 4);
          for (let c = 0; c < 3; c++) {
            e1 += ((one[c] - ref[c]) / scale) ** 2 / 36;
            e4 += ((four[c] - ref[c]) / scale) ** 2 / 36;
          }
        }
        const [r1, r4] = [Math.sqrt(e1), Math.sqrt(e4)];
        rows.push(`${cells} cells shear ${shear}: ${(100 * r1).toFixed(1)} % -> ${(100 * r4).toFixed(1)} %`);
        expect(r4, `${name} ${cells} cells shear ${shear}`).toBeLessThan(SLICED_TOLERANCE);
        expect(r4, `${name} ${cells} cells shear ${shear}`).toBeLessThan(r1 + 0.015);
        if (r1 > 0.05) expect(r4, `${name} ${cells} cells shear ${shear}`).toBeLessThan(0.75 * r1);
      }
    }
    console.info(`${name} sheared, one box -> four slices: ${rows.join(', ')}`);
  });

  it('is continuous where slicing starts and where the sliced side changes', () => {
    const p = presets.denim;
    const t = p.threadsPerUnitU;
    const uv: [number, number] = [0.0123, 0.0456];
    const at = (fp: Footprint) => evaluateFabricFiltered(p, { uv, wi, wo }, fp);
    const near = (x: Vec3, y: Vec3) => Math.max(...[0, 1, 2].map((c) => Math.abs(x[c] - y[c]))) / Math.max(...y);
    // rho = s / sqrt(1 + s^2) for sides (1, 0) and (s, 1) cells: just below and just above SHEAR_START.
    const s0 = SHEAR_START / Math.sqrt(1 - SHEAR_START * SHEAR_START);
    const side = (s: number): Footprint => ({ dUVdx: [0.7 / t, 0], dUVdy: [(0.7 * s) / t, 0.7 / p.threadsPerUnitV] });
    expect(footprintSlicing([t, p.threadsPerUnitV], side(s0 * 0.999)).count).toBe(1);
    expect(footprintSlicing([t, p.threadsPerUnitV], side(s0 * 1.001)).count).toBe(SHEAR_SLICES);
    expect(near(at(side(s0 * 1.001)), at(side(s0 * 0.999)))).toBeLessThan(1e-3);
    // Both sides sheared alike: sides (1, e) and (e', 1) with |x y| of each equal, swept through the blend.
    const both = (e: number): Footprint => ({ dUVdx: [0.7 / t, (0.7 * 0.6) / p.threadsPerUnitV], dUVdy: [(0.7 * e) / t, 0.7 / p.threadsPerUnitV] });
    let last = at(both(0.5));
    for (let e = 0.5; e <= 0.7; e += 0.002) {
      const now = at(both(e));
      expect(near(now, last), `e ${e}`).toBeLessThan(0.01);
      last = now;
    }
    const mid = footprintSlicing([t, p.threadsPerUnitV], both(0.6));
    expect(mid.weightA).toBeCloseTo(0.5, 6);
    expect(mid.end - mid.first).toBe(2 * SHEAR_SLICES);
  });

  it('keeps one box for an unsheared footprint, and the slices cover the footprint', () => {
    const tpu: [number, number] = [600, 600];
    const square = footprintSlicing(tpu, { dUVdx: [1 / 600, 0], dUVdy: [0, 1 / 600] });
    expect([square.count, square.first, square.end]).toEqual([1, 0, 1]);
    expect(footprintSlice(square, 0)).toEqual({ offset: [0, 0], box: [1, 1], weight: 1 });
    // Fully sheared: four slices of the y side, a quarter of it each, at its quarter points.
    const sheared = footprintSlicing(tpu, { dUVdx: [0.5 / 600, 0], dUVdy: [2 / 600, 2 / 600] });
    expect(sheared.spread).toBe(1);
    const slices = Array.from({ length: sheared.end - sheared.first }, (_, k) => footprintSlice(sheared, sheared.first + k));
    expect(slices.reduce((a, s) => a + s.weight, 0)).toBeCloseTo(1, 12);
    expect(slices.map((s) => s.offset[1])).toEqual([-0.75, -0.25, 0.25, 0.75]);
    for (const s of slices) expect(s.box[1]).toBeCloseTo(0.5, 12);
  });

  it("merges the slices' parts in a region into one box with their share, mean and variance (sliceParts)", () => {
    const tpu: [number, number] = [100, 100];
    const fp: Footprint = { dUVdx: [0.6 / 100, 0.1 / 100], dUVdy: [1.1 / 100, 0.9 / 100] };
    const sl = footprintSlicing(tpu, fp);
    expect(sl.spread).toBe(1);
    const boxes = footprintSliceBoxes(sl, 12.3, 45.6);
    const outer = boundingBox(boxes);
    // The cells under the slices tile them: their shares sum to one.
    let total = 0;
    for (let i = Math.floor(outer[0]); i < outer[2]; i++) {
      for (let j = Math.floor(outer[1]); j < outer[3]; j++) {
        const region: [number, number, number, number] = [Math.max(outer[0], i), Math.max(outer[1], j), Math.min(outer[2], i + 1), Math.min(outer[3], j + 1)];
        const parts = sliceParts(boxes, region);
        total += parts.weight;
        if (!(parts.weight > 0)) continue;
        // Brute force: the mean and variance of u and v over the slices' boxes, clipped to the region.
        const n = 200;
        let w = 0;
        const m = [0, 0];
        const q = [0, 0];
        for (const b of boxes) {
          for (let a = 0; a < n; a++) {
            for (let c = 0; c < n; c++) {
              const u = b.box[0] + ((a + 0.5) / n) * (b.box[2] - b.box[0]);
              const v = b.box[1] + ((c + 0.5) / n) * (b.box[3] - b.box[1]);
              if (u < region[0] || u >= region[2] || v < region[1] || v >= region[3]) continue;
              w += b.weight / (n * n);
              [u, v].forEach((x, k) => { m[k] += (b.weight / (n * n)) * x; q[k] += (b.weight / (n * n)) * x * x; });
            }
          }
        }
        expect(parts.weight).toBeCloseTo(w, 3);
        for (const k of [0, 1]) {
          const mean = m[k] / w;
          const size = Math.sqrt(12 * (q[k] / w - mean * mean));
          const inRegion = Math.min(size, region[k + 2] - region[k]);
          expect(0.5 * (parts.box[k] + parts.box[k + 2]), `cell ${i} ${j} axis ${k}`).toBeCloseTo(Math.min(Math.max(mean, region[k] + 0.5 * inRegion), region[k + 2] - 0.5 * inRegion), 2);
          expect(parts.box[k + 2] - parts.box[k], `cell ${i} ${j} axis ${k}`).toBeCloseTo(inRegion, 2);
        }
      }
    }
    expect(total).toBeCloseTo(1, 12);
    // One slice: the region's part of the box itself.
    const one = footprintSliceBoxes(footprintSlicing(tpu, fp, 1), 12.3, 45.6);
    const box = one[0].box;
    const part = sliceParts(one, [12, 45, 13, 46]);
    expect(part.box.map((x) => x.toFixed(9))).toEqual([Math.max(box[0], 12), Math.max(box[1], 45), Math.min(box[2], 13), Math.min(box[3], 46)].map((x) => x.toFixed(9)));
    expect(cellsSpanned(0.2, 0.9)).toBe(1);
    expect(cellsSpanned(0.2, 1.1)).toBe(2);
    expect(cellsSpanned(-0.5, 9)).toBe(MAX_CELLS_SPANNED);
  });
});

describe('crimp over a range of the float (crimpOverRange)', () => {
  it('matches brute force: the share on the ramps, their mean slope and its variance', () => {
    const c = 0.4;
    for (const L of [1, 2, 3, 5]) {
      for (const [t0, t1] of [[0, 0.3], [0.2, 0.9], [0.1, L - 0.1], [L - 0.7, L], [0.45, 0.55], [L - 0.3, L - 0.1]]) {
        const [share, mean, variance] = crimpOverRange(t0, t1, L, c);
        const n = 20000;
        let on = 0;
        let m = 0;
        let q = 0;
        for (let k = 0; k < n; k++) {
          const t = t0 + ((k + 0.5) / n) * (t1 - t0);
          const s = crimpSlope((2 * t) / L - 1, L, c);
          if (s === 0) continue;
          on++;
          m += s;
          q += s * s;
        }
        const label = `L ${L} [${t0}, ${t1}]`;
        expect(share, label).toBeCloseTo(on / n, 3);
        if (on > 0) {
          expect(mean, label).toBeCloseTo(m / on, 3);
          expect(variance, label).toBeCloseTo(q / on - (m / on) ** 2, 4);
        }
      }
    }
    // A point is the model's slope there; no crimp, no ramps.
    expect(crimpOverRange(0.2, 0.2, 3, c)).toEqual([1, crimpSlope(0.4 / 3 - 1, 3, c), 0]);
    expect(crimpOverRange(1.5, 1.5, 3, c)).toEqual([0, 0, 0]);
    expect(crimpOverRange(0.1, 0.4, 3, 0)).toEqual([0, 0, 0]);
  });
});

describe('far away', () => {
  it('denim converges to the area-weighted average of its warp and weft colours', () => {
    // No specular and no crimp, so the two yarn types differ only in colour and coverage.
    const p = { ...presets.denim, warpSpecular: '#000000', weftSpecular: '#000000', yarnCrimp: 0 };
    const f = prepareFabric(p);
    const wi = normalize([0.2, 0.3, 1]);
    const wo = normalize([-0.3, 0.1, 1]);
    const far = evaluateFabricFiltered(p, { uv: [0.37, 0.61], wi, wo }, isotropic(1000, p));
    const white = evaluateFabricFiltered({ ...p, warpDiffuse: '#ffffff', weftDiffuse: '#ffffff' }, { uv: [0.37, 0.61], wi, wo }, isotropic(1000, p));
    for (let c = 0; c < 3; c++) {
      const average = 0.75 * f.warpDiffuse[c] + 0.25 * f.weftDiffuse[c]; // denim is 3/1: 75 % warp
      expect(far[c] / white[c]).toBeCloseTo(average, 3);
    }
  });
});

describe("the seed's LOD (eq. 5)", () => {
  it('is the unfiltered model when a cell spans 8 pixels or more, and the flat weave at 4 or fewer', () => {
    const p = presets.redTwill;
    const flat = { ...p, fibreCurvature: 0, yarnCurvature: 0, yarnCrimp: 0 };
    expect(lodAlpha([p.threadsPerUnitU, p.threadsPerUnitV], isotropic(1 / 8, p))).toBe(0);
    expect(lodAlpha([p.threadsPerUnitU, p.threadsPerUnitV], isotropic(1 / 4, p))).toBe(1);
    expect(lodAlpha([p.threadsPerUnitU, p.threadsPerUnitV], isotropic(1 / 5.66, p))).toBeCloseTo(0.5, 2);
    for (const uv of [[0.0123, 0.0456], [0.3001, 0.7003]] as [number, number][]) {
      for (const [wi, wo] of dirs) {
        const near = evaluateFabricLod(p, { uv, wi, wo }, isotropic(0.05, p));
        const exact = evaluateFabric(p, { uv, wi, wo });
        const far = evaluateFabricLod(p, { uv, wi, wo }, isotropic(2, p));
        const weave = evaluateFabric(flat, { uv, wi, wo });
        for (let c = 0; c < 3; c++) {
          expect(near[c]).toBeCloseTo(exact[c], 12);
          expect(far[c]).toBeCloseTo(weave[c], 12);
        }
      }
    }
  });
});

describe("the seed's Algorithm 1", () => {
  it('takes at least six samples and averages towards the box average', () => {
    const p = presets.denim;
    const uv: [number, number] = [0.3001, 0.7003];
    const fp = isotropic(2, p);
    const [wi, wo] = dirs[0];
    const ref = boxAverage(p, uv, fp, wi, wo, 60);
    const point = evaluateFabric(p, { uv, wi, wo });
    let errPre = 0, errPoint = 0;
    for (let seed = 0; seed < 64; seed++) {
      const u: [number, number] = [uv[0] + seed * 0.0173, uv[1] + seed * 0.0311];
      const r = boxAverage(p, u, fp, wi, wo, 40);
      const got = evaluateFabricPrefilter(p, { uv: u, wi, wo }, fp, 1, seed, false);
      const pt = evaluateFabric(p, { uv: u, wi, wo });
      errPre += Math.abs(got[2] - r[2]);
      errPoint += Math.abs(pt[2] - r[2]);
    }
    expect(errPre).toBeLessThan(0.6 * errPoint);
    expect(ref[2]).toBeGreaterThan(0);
    expect(point[2]).toBeGreaterThan(0);
  });
});

describe('exact box averages of the per-yarn noise (running sums)', () => {
  it('equals brute-force overlap-weighted sums for any width, across the period and below zero', () => {
    const table = noisePrefixTable();
    for (const [lo, hi] of [[0.2, 0.7], [3.5, 4.25], [10.3, 57.9], [-20.6, 13.1], [NOISE_PERIOD - 5.5, NOISE_PERIOD + 9.25], [3 * NOISE_PERIOD + 0.5, 3 * NOISE_PERIOD + 900.5]]) {
      for (const warpUp of [true, false]) {
        let sum = 0;
        for (let i = Math.floor(lo); i < hi; i++) sum += (Math.min(hi, i + 1) - Math.max(lo, i)) * yarnBrightness(0.3, i, warpUp);
        expect(boxYarnBrightness(table, 0.3, lo, hi, warpUp)).toBeCloseTo(sum / (hi - lo), 5);
      }
    }
  });
  it('repeats every NOISE_PERIOD yarns and is independent for warp and weft', () => {
    expect(yarnNoise(7, true)).toBe(yarnNoise(7 + NOISE_PERIOD, true));
    expect(yarnNoise(-3, false)).toBe(yarnNoise(NOISE_PERIOD - 3, false));
    expect(yarnNoise(7, true)).not.toBe(yarnNoise(7, false));
  });
});

describe('the lobe convolved with a uniform spread of normals', () => {
  it('normalMass is the standard normal mass between a and b, far out on either side too', () => {
    const phi = (x: number) => Math.exp(-0.5 * x * x) / Math.sqrt(2 * Math.PI);
    for (const [a, b] of [[-1, 1], [0.5, 2], [-3, -2.5], [4, 6], [-0.2, 0.1]]) {
      let m = 0;
      const n = 20000;
      for (let k = 0; k < n; k++) m += phi(a + ((b - a) * (k + 0.5)) / n) * ((b - a) / n);
      expect(Math.abs(normalMass(a, b) - m)).toBeLessThan(1e-6 + 1e-5 * m);
    }
  });
  it('is the widened lobe when the spread is zero, and keeps its energy when not', () => {
    expect(uniformLobe(0.3, 0.01, 0)).toEqual([1, 0]);
    for (const [sigma2, h] of [[0.01, 0.3], [0.3, 0.5], [0.0025, 0.2]]) {
      // ratio * (widened Gaussian) integrates to 1 over x, as the box-convolved lobe does.
      const w = sigma2 + (h * h) / 3;
      let e = 0;
      const n = 40000;
      const R = 8 * Math.sqrt(w) + h;
      for (let k = 0; k < n; k++) {
        const x = -R + (2 * R * (k + 0.5)) / n;
        e += uniformLobe(x, sigma2, h)[0] * (Math.exp((-0.5 * x * x) / w) / Math.sqrt(2 * Math.PI * w)) * ((2 * R) / n);
      }
      expect(e).toBeCloseTo(1, 3);
      // the lobe's light comes from inside the spread, towards H
      const [, off] = uniformLobe(0.1, sigma2, h);
      expect(off).toBeGreaterThan(0);
      expect(off).toBeLessThanOrEqual(Math.min(0.1, h) + 1e-12);
    }
  });
  /** Brute-force mean of Fd (N.wi) over the spread, n x n midpoints, where N sees wi and wo. */
  function diffuseBruteForce(warpUp: boolean, mA: number, hA: number, mX: number, hX: number, wi: Vec3, wo: Vec3, F0: number, n = 300): number {
    let sum = 0;
    for (let a = 0; a < n; a++) {
      for (let b = 0; b < n; b++) {
        const along = mA + hA * ((2 * (a + 0.5)) / n - 1);
        const across = mX + hX * ((2 * (b + 0.5)) / n - 1);
        const N = warpUp ? perturbedNormal(across, along) : perturbedNormal(along, across);
        const NoL = N[0] * wi[0] + N[1] * wi[1] + N[2] * wi[2];
        const NoV = N[0] * wo[0] + N[1] * wo[1] + N[2] * wo[2];
        if (NoL > 0 && NoV > 0) sum += Fd_AshikhminShirley(F0, NoL, NoV) * NoL;
      }
    }
    return sum / (n * n);
  }
  it('diffuseSpread keeps what the across spread sees where its mean across component sees nothing', () => {
    // The along clip is taken at the mean across component; here no normal there sees wo, but the
    // across spread's far side does. It returned 0 (the worst of 400 random spreads, 21.6 % of a
    // typical diffuse value); with the whole along spread kept, 1.4 % under brute force.
    const F0 = 0.04;
    const wi = normalize([-0.341, 0.207, 0.917]);
    const wo = normalize([-0.943, -0.215, 0.255]);
    const [mA, hA, mX, hX] = [0.186, 0.106, 0.289, 0.5625];
    expect(clipToHorizon(true, false, mX, mA, hA, wi, wo)).toBeNull();
    const ref = diffuseBruteForce(true, mA, hA, mX, hX, wi, wo, F0);
    expect(ref).toBeGreaterThan(0.05);
    expect(Math.abs(diffuseSpread(true, mA, hA, mX, hX, wi, wo, F0) - ref) / ref).toBeLessThan(0.03);
  });
  it('diffuseSpread matches brute force at grazing views, where unclipped quadrature loses a quarter', () => {
    const F0 = 0.04;
    const wi = normalize([0.3, 0.6, 0.5]);
    for (const woz of [0.9, 0.2, 0.08]) {
      const q = Math.sqrt(1 - woz * woz);
      const wo: Vec3 = [0, -q, woz];
      for (const warpUp of [true, false]) {
        const hA = 0.25, hX = 0.6;
        const ref = diffuseBruteForce(warpUp, 0, hA, 0, hX, wi, wo, F0);
        expect(Math.abs(diffuseSpread(warpUp, 0, hA, 0, hX, wi, wo, F0) - ref) / ref, `warp ${warpUp} wo.z ${woz}`).toBeLessThan(0.06);
      }
    }
  });
  it("an entry's one diffuse lobe, its flat part and its ramps together, stays close to their brute-force mixture", () => {
    // entryLobes shades the diffuse of an entry's flat part and its ramps (tilted one way along the
    // yarn, rampSlope) as one spread: their mixture's mean and variance (docs/MODEL.md item 37).
    // 200 random entries and directions above the horizon, errors as a share of a typical diffuse
    // value (0.3): one lobe RMS 0.62 %, worst 2.8 %; the two parts shaded apart, as before, 0.46 %
    // and 3.2 %. Leaving out the spread of the parts' means, r (1 - r) m^2, gives 1.61 % and 8.8 %;
    // not shifting the mean, 8.3 % and 39 %: both fail here.
    let seed = 1234567;
    const rnd = (): number => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
    const dir = (): Vec3 => {
      const ct = 0.05 + 0.95 * rnd(), st = Math.sqrt(1 - ct * ct), ph = 2 * Math.PI * rnd();
      return [st * Math.cos(ph), st * Math.sin(ph), ct];
    };
    const F0 = 0.04;
    let sq = 0, worst = 0;
    const n = 200;
    for (let k = 0; k < n; k++) {
      const warpUp = rnd() < 0.5;
      const r = 0.05 + 0.9 * rnd();
      const m = (rnd() < 0.5 ? -1 : 1) * (0.05 + 0.4 * rnd());
      const varAlong = (0.3 * rnd()) ** 2 / 3;
      const varRamp = varAlong + (0.45 * rnd()) ** 2 / 12;
      const varAcross = (0.6 * rnd()) ** 2 / 3;
      const mX = 0.3 * (2 * rnd() - 1), mA = 0.1 * (2 * rnd() - 1);
      const slope: [number, number] = warpUp ? [mX, mA] : [mA, mX];
      const wi = dir(), wo = dir();
      const hX = Math.sqrt(3 * varAcross);
      const ref = (1 - r) * diffuseBruteForce(warpUp, mA, Math.sqrt(3 * varAlong), mX, hX, wi, wo, F0, 120)
        + r * diffuseBruteForce(warpUp, mA + m, Math.sqrt(3 * varRamp), mX, hX, wi, wo, F0, 120);
      const lobes = entryLobes({
        weight: 1, warpUp, slope, varAlong, varAcross, rampShare: r, varRamp, rampSlope: m,
        N: perturbedNormal(slope[0], slope[1]), kd: [1, 1, 1], ks: [0, 0, 0], occlusion: 1,
      }).filter((l) => l.diffuse);
      expect(lobes.length).toBe(1);
      const l = lobes[0]!;
      const e = (l.kd[0] * diffuseFiltered(l.warpUp, l.diffuseSlope, l.hDiffuse, l.hAcross, wi, wo, F0) - ref) / 0.3;
      sq += e * e;
      worst = Math.max(worst, Math.abs(e));
    }
    const rms = Math.sqrt(sq / n);
    console.log(`one diffuse lobe an entry against the brute-force mixture: rms ${(100 * rms).toFixed(2)} %, worst ${(100 * worst).toFixed(1)} %`);
    expect(rms).toBeLessThan(0.01);
    expect(worst).toBeLessThan(0.06);
  });
});
