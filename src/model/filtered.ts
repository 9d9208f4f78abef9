// Level of detail and anti-aliasing of the fabric model, as functions of the pixel footprint.
//
//  - evaluateFabricLod: the seed's two-level LOD (section 4.1, eq. 5).
//  - evaluateFabricPrefilter: the seed's Algorithm 1, adaptive jittered supersampling.
//  - evaluateFabricFiltered: Weft's analytic prefilter, one shading sample per pixel
//    (shared/reference/PREFILTER_NOTES.md): what the footprint does not resolve is replaced by its
//    exact box average (fibre sawtooth, yarn curvature, warp/weft coverage from a summed-area
//    table of the pattern) or by its variance added to the lobe (LEAN / Toksvig-style widening).
//
// The footprint is the pixel's uv derivatives, as GLSL's dFdx(uv) and dFdy(uv) give them.
import { D_AshikhminShirley, Fd_AshikhminShirley } from './brdf.ts';
import { evaluateFabric, prepareFabric, shadeYarn, shadeYarnD, yarnColors, yarnFrame, yarnNormal, type FabricQuery, type PreparedFabric } from './fabric.ts';
import type { FabricParams } from './params.ts';
import { weaveLookup, type WeaveTable } from './weave.ts';
import { crimpSlope, fract, hashU32, perturbedNormal, yarnBrightness } from './yarn.ts';
import { dot, normalize, type Vec3 } from './vec3.ts';

export interface Footprint {
  /** d(uv)/dx over one pixel. */
  dUVdx: readonly [number, number];
  /** d(uv)/dy over one pixel. */
  dUVdy: readonly [number, number];
}

// ---------------------------------------------------------------------------------------------
// The seed's LOD (section 4.1, eq. 5)

/**
 * Resolution, in texels per weave cell, of the yarn-geometry "texture" whose mip level drives the
 * seed's LOD. The seed computes a mipmap level from uv derivatives and clamps it to [0, 1]; it
 * does not say of which texture. We take one with 8 texels per cell: the yarn detail is kept
 * while a cell spans 8 pixels or more and replaced by the weave level once it spans 4 or fewer
 * (the fibre ridges, 5 to 16 per cell in the presets, alias well before the cells do).
 */
export const LOD_TEXELS_PER_CELL = 8;

/** Mip level log2(texels per pixel) from the uv derivatives (the GL rule, isotropic). */
export function lodLevel(threadsPerUnit: readonly [number, number], fp: Footprint): number {
  const ax = Math.hypot(fp.dUVdx[0] * threadsPerUnit[0], fp.dUVdx[1] * threadsPerUnit[1]);
  const ay = Math.hypot(fp.dUVdy[0] * threadsPerUnit[0], fp.dUVdy[1] * threadsPerUnit[1]);
  return Math.log2(Math.max(ax, ay, 1e-30) * LOD_TEXELS_PER_CELL);
}

/** The seed's alpha: the mip level clamped to [0, 1] (0: yarn geometry, 1: weave only). */
export function lodAlpha(threadsPerUnit: readonly [number, number], fp: Footprint): number {
  return Math.min(Math.max(lodLevel(threadsPerUnit, fp), 0), 1);
}

const FLAT: Vec3 = [0, 0, 1];

/** D of the yarn's lobe with shading normal N (its own frame), for half vector H. */
export function D_yarn(warpUp: boolean, N: Vec3, H: Vec3, nu: number, nv: number): number {
  const { T, B } = yarnFrame(warpUp, N);
  return D_AshikhminShirley(dot(N, H), dot(H, T), dot(H, B), nu, nv);
}

/**
 * Seed eq. 5: p(h) = (1 - alpha) p(h . n_yarn) + alpha p(h . n_weave), with the perturbed (yarn)
 * normal and the unperturbed (weave) one. The seed recomputes only N.H; the other terms (Fresnel,
 * the A&S denominator, diffuse, occlusion) use the normal blended by the same alpha, so that the
 * weave level is the unperturbed model throughout (docs/MODEL.md).
 */
export function yarnBrdfLod(f: PreparedFabric, warpUp: boolean, Np: Vec3, kd: Vec3, ks: Vec3, wi: readonly number[], wo: readonly number[], alpha: number): Vec3 {
  const p = f.params;
  const N = normalize([Np[0] * (1 - alpha), Np[1] * (1 - alpha), Np[2] * (1 - alpha) + alpha]);
  const H = normalize([wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]]);
  const D = (1 - alpha) * D_yarn(warpUp, Np, H, p.exponentAlong, p.exponentAcross) + alpha * D_yarn(warpUp, FLAT, H, p.exponentAlong, p.exponentAcross);
  return shadeYarnD(N, wi, wo, D, p.fresnelF0, kd, ks, N[2]);
}

/** evaluateFabric with the seed's LOD; alpha from the footprint. */
export function evaluateFabricLod(params: FabricParams, q: FabricQuery, fp: Footprint): Vec3 {
  const f = prepareFabric(params);
  const s = weaveLookup(f.table, f.threadsPerUnit, q.uv);
  const alpha = lodAlpha(f.threadsPerUnit, fp);
  const Np = yarnNormal(params, s);
  const { kd, ks } = yarnColors(f, s);
  const r = yarnBrdfLod(f, s.warpUp, Np, kd, ks, q.wi, q.wo, alpha);
  const N = normalize([Np[0] * (1 - alpha), Np[1] * (1 - alpha), Np[2] * (1 - alpha) + alpha]);
  const c = Math.max(dot(N, q.wi), 0);
  return [r[0] * c, r[1] * c, r[2] * c];
}

// ---------------------------------------------------------------------------------------------
// The seed's Algorithm 1 (adaptive prefilter)

/** At least this many samples (the seed's "count > 5"). */
export const PREFILTER_MIN_SAMPLES = 5;
/** And at most this many: the seed's loop has no cap; an unbounded loop cannot ship in a shader. */
export const PREFILTER_MAX_SAMPLES = 32;
/**
 * The seed stops when the colour changes less than 1 / viewDistance; its units are not given.
 * In ours (metres, radiance factors in [0, 1]) 1 / d never binds, so the threshold is
 * PREFILTER_THRESHOLD_METRES / d: at 1 m the running mean must move by less than 0.02.
 */
export const PREFILTER_THRESHOLD_METRES = 0.02;

/** Jitter in [-0.5, 0.5) for sample k of a pixel (hash of seed and k, as in the shader). */
export function prefilterJitter(seed: number, k: number): [number, number] {
  const a = hashU32((Math.imul(seed >>> 0, 0x9e3779b1) + 2 * k) >>> 0);
  const b = hashU32((Math.imul(seed >>> 0, 0x9e3779b1) + 2 * k + 1) >>> 0);
  return [(a >>> 8) / 16777216 - 0.5, (b >>> 8) / 16777216 - 0.5];
}

/**
 * Algorithm 1 of the seed, with its intent implemented: samples jittered over the pixel's
 * footprint (the seed's worldPos + dFdx * 0.5 * rand + dFdy * 0.5 * rand with rand in [-1, 1]),
 * stopping once there are more than PREFILTER_MIN_SAMPLES and the running mean moved by less than
 * the threshold (the printed pseudo-code compares running sums, which never converge).
 * `lod` shades each sample with the seed's LOD (the Table 1 configuration).
 */
export function evaluateFabricPrefilter(params: FabricParams, q: FabricQuery, fp: Footprint, viewDistance: number, seed: number, lod: boolean): Vec3 {
  const threshold = PREFILTER_THRESHOLD_METRES / Math.max(viewDistance, 1e-6);
  const shade = (uv: readonly [number, number]) => (lod ? evaluateFabricLod(params, { ...q, uv: [uv[0], uv[1]] }, fp) : evaluateFabric(params, { ...q, uv: [uv[0], uv[1]] }));
  const sum = shade(q.uv);
  let count = 1;
  for (let k = 0; k < PREFILTER_MAX_SAMPLES - 1; k++) {
    const last: Vec3 = [sum[0] / count, sum[1] / count, sum[2] / count];
    const [r1, r2] = prefilterJitter(seed, k);
    const c = shade([q.uv[0] + fp.dUVdx[0] * r1 + fp.dUVdy[0] * r2, q.uv[1] + fp.dUVdx[1] * r1 + fp.dUVdy[1] * r2]);
    sum[0] += c[0]; sum[1] += c[1]; sum[2] += c[2];
    count++;
    const d = Math.hypot(sum[0] / count - last[0], sum[1] / count - last[1], sum[2] / count - last[2]);
    if (count > PREFILTER_MIN_SAMPLES && d < threshold) break;
  }
  return [sum[0] / count, sum[1] / count, sum[2] / count];
}

// ---------------------------------------------------------------------------------------------
// Weft's analytic prefilter

/**
 * Box average and variance of the sawtooth 2 fract(t) - 1 over [t - w/2, t + w/2], exactly, from
 * its antiderivatives S1 = fract^2 - fract and S2 = floor / 3 + ((2 fract - 1)^3 + 1) / 6.
 * The box is shifted by a whole number of periods first, so float32 keeps its precision.
 */
export function boxSawtooth(t: number, w: number): [number, number] {
  if (w < 1e-4) return [2 * fract(t) - 1, 0];
  let a = t - 0.5 * w;
  a -= Math.floor(a);
  const b = a + w;
  const S1 = (x: number) => { const f = fract(x); return f * f - f; };
  const S2 = (x: number) => { const f = fract(x); const g = 2 * f - 1; return Math.floor(x) / 3 + (g * g * g + 1) / 6; };
  const mean = (S1(b) - S1(a)) / w;
  const meanSq = (S2(b) - S2(a)) / w;
  return [mean, Math.max(meanSq - mean * mean, 0)];
}

/**
 * Summed-area table of the pattern's warp cells, (W + 1) x (H + 1) counts:
 * sat[j * (W + 1) + i] = number of warp-up cells in [0, i) x [0, j). The GPU holds it in an
 * R32UI texture; both integrate the pattern exactly over any box.
 */
export function buildWeaveSat(table: WeaveTable): Uint32Array {
  const W = table.width;
  const H = table.height;
  const sat = new Uint32Array((W + 1) * (H + 1));
  for (let j = 1; j <= H; j++) {
    let row = 0;
    for (let i = 1; i <= W; i++) {
      row += table.texels[((j - 1) * W + (i - 1)) * 4] === 1 ? 1 : 0;
      sat[j * (W + 1) + i] = sat[(j - 1) * (W + 1) + i] + row;
    }
  }
  return sat;
}

/** Integral of the warp indicator over [0, x] x [0, y] (cells, x, y >= 0) of the periodic pattern. */
export function weaveIntegral(sat: Uint32Array, W: number, H: number, x: number, y: number): number {
  const S = (i: number, j: number) => sat[j * (W + 1) + i];
  const qx = Math.floor(x / W);
  const qy = Math.floor(y / H);
  const rx = x - qx * W;
  const ry = y - qy * H;
  const i = Math.min(Math.floor(rx), W - 1);
  const j = Math.min(Math.floor(ry), H - 1);
  const a = rx - i;
  const b = ry - j;
  // Within a cell the integral is bilinear in (a, b): interpolate the table's corners.
  const inner = S(i, j) + a * (S(i + 1, j) - S(i, j)) + b * (S(i, j + 1) - S(i, j)) + a * b * (S(i + 1, j + 1) - S(i + 1, j) - S(i, j + 1) + S(i, j));
  const fullCols = S(W, j) + b * (S(W, j + 1) - S(W, j)); // integral over [0, W] x [0, ry]
  const fullRows = S(i, H) + a * (S(i + 1, H) - S(i, H)); // integral over [0, rx] x [0, H]
  return qx * qy * S(W, H) + qx * fullCols + qy * fullRows + inner;
}

/** Share of warp-up area in the box [u0, u1] x [v0, v1] (cells), exact. */
export function warpCoverageInBox(sat: Uint32Array, W: number, H: number, u0: number, v0: number, u1: number, v1: number): number {
  const du = Math.max(u1 - u0, 1e-6);
  const dv = Math.max(v1 - v0, 1e-6);
  // Shift the box into the first repeat (whole repeats), so the sums stay small.
  const x0 = u0 - W * Math.floor(u0 / W);
  const y0 = v0 - H * Math.floor(v0 / H);
  const x1 = x0 + du;
  const y1 = y0 + dv;
  const I = (x: number, y: number) => weaveIntegral(sat, W, H, x, y);
  const c = (I(x1, y1) - I(x0, y1) - I(x1, y0) + I(x0, y0)) / (du * dv);
  return Math.min(Math.max(c, 0), 1);
}

/** Per-material statistics of the pattern, computed once on the CPU (uniforms on the GPU). */
export interface FabricStatistics {
  /** Variance of the crimp slope over all cells of each type (warp, weft). */
  crimpVariance: [number, number];
  sat: Uint32Array;
}

const statsCache = new WeakMap<FabricParams, FabricStatistics>();

/**
 * Each non-endless float has two crimp ramps of half a cell, on which the tilt runs uniformly
 * from 0 to yarnCrimp (mean square yarnCrimp^2 / 3): over a type's cells the crimp variance is
 * yarnCrimp^2 / 3 * floats / cells.
 */
export function fabricStatistics(params: FabricParams): FabricStatistics {
  let st = statsCache.get(params);
  if (st) return st;
  const t = prepareFabric(params).table;
  const cells = [0, 0];
  const floats = [0, 0];
  for (let k = 0; k < t.width * t.height; k++) {
    const type = t.texels[k * 4] === 1 ? 0 : 1;
    cells[type]++;
    if (t.texels[k * 4 + 1] === 0 && t.texels[k * 4 + 3] === 0) floats[type]++;
  }
  const c2 = (params.yarnCrimp * params.yarnCrimp) / 3;
  st = {
    crimpVariance: [cells[0] ? (c2 * floats[0]) / cells[0] : 0, cells[1] ? (c2 * floats[1]) / cells[1] : 0],
    sat: buildWeaveSat(t),
  };
  statsCache.set(params, st);
  return st;
}

/**
 * The cell-statistics level takes over between these footprint sizes (the larger side of the
 * footprint's bounding box, in cells). Up to one cell a side the yarn level integrates the box
 * exactly over the (at most 2 x 2) cells it covers; beyond, the cells' statistics do. The blend
 * starts at half a cell so that the change of method is gradual.
 */
export const CELL_LEVEL_START = 0.5;
export const CELL_LEVEL_END = 1.0;

/**
 * Kang's per-yarn noise, box-averaged: the brightness of the yarns of one type under the
 * footprint [lo, hi) (yarn i covers [i, i + 1) in cells), weighted by overlap, over up to
 * NOISE_BOX_MAX_YARNS yarns; wider boxes fade to the expectation 1 - noise / 2 (smoothly, from half
 * that many yarns on), which is what many yarns average to.
 */
export const NOISE_BOX_MAX_YARNS = 4;

export function boxYarnBrightness(noiseAmount: number, lo: number, hi: number, warpUp: boolean): number {
  const width = hi - lo;
  const mean = 1 - 0.5 * noiseAmount;
  if (width >= NOISE_BOX_MAX_YARNS) return mean;
  const i0 = Math.floor(lo);
  let sum = 0;
  for (let k = 0; k <= NOISE_BOX_MAX_YARNS; k++) {
    const i = i0 + k;
    const overlap = Math.min(hi, i + 1) - Math.max(lo, i);
    if (overlap > 0) sum += overlap * yarnBrightness(noiseAmount, i, warpUp);
  }
  const exact = width > 1e-6 ? sum / width : yarnBrightness(noiseAmount, i0, warpUp);
  const w = smoothstep(0.5 * NOISE_BOX_MAX_YARNS, NOISE_BOX_MAX_YARNS, width);
  return exact + (mean - exact) * w;
}

/** Floor of the mean occlusion (a z of 0.1: 84 degrees, as MAX_PERTURBATION_SLOPE). */
const MIN_OCCLUSION = 0.1;

/** Lobe exponent widened by a slope variance: sigma^2 = 1 / e + variance (PREFILTER_NOTES.md, 1-2). */
export function widenExponent(e: number, variance: number): number {
  return 1 / (1 / e + variance);
}

function smoothstep(a: number, b: number, x: number): number {
  const t = Math.min(Math.max((x - a) / (b - a), 0), 1);
  return t * t * (3 - 2 * t);
}

/** One yarn seen by part of the footprint, its detail box-filtered over that part. */
export interface FilteredYarn {
  /** Share of the footprint on this yarn's cell. */
  weight: number;
  warpUp: boolean;
  /** Mean slopes of the yarn's normal in the cloth frame (x, y) and their variances along and across the yarn. */
  slope: [number, number];
  varAlong: number;
  varAcross: number;
  N: Vec3;
  nu: number;
  nv: number;
  kd: Vec3;
  ks: Vec3;
  occlusion: number;
}

/** What one pixel of the analytic mode needs, computed once per pixel (independent of lights). */
export interface FilteredPixel {
  /** Weight of the cell-statistics level (0: the yarn level only). */
  beta: number;
  /** Yarn level: the (up to 2 x 2) cells under the footprint, weighted by their exact overlap. */
  yarns: FilteredYarn[];
  // Cell level: warp and weft in proportion, lobes widened by their yarns' full variance.
  warpCoverage: number;
  cellVarAlong: [number, number];
  cellVarAcross: number;
  cellNu: [number, number];
  cellNv: [number, number];
  cellOcclusion: [number, number];
  cellKd: [Vec3, Vec3];
  cellKs: [Vec3, Vec3];
}

/**
 * The yarn of the cell at uv, its detail box-filtered over a box of bu x bv cells centred at uv
 * and lying within the cell.
 */
export function filteredYarn(f: PreparedFabric, uv: readonly [number, number], bu: number, bv: number, weight: number): FilteredYarn {
  const p = f.params;
  const s = weaveLookup(f.table, f.threadsPerUnit, uv);
  const bA = s.warpUp ? bv : bu; // along the yarn
  const bX = s.warpUp ? bu : bv; // across it
  const phase = p.fibresPerYarn * (s.alongCoord - p.fibreSlope * s.sigmaAcross);
  const [sawMean, sawVar] = boxSawtooth(phase, p.fibresPerYarn * (bA + 2 * Math.abs(p.fibreSlope) * bX));
  // sigma_across is linear across the yarn: its box average and variance over the box (clipped to
  // the yarn, for boxes that reach past it).
  const x = 0.5 * (s.sigmaAcross + 1);
  const lo = Math.max(0, x - 0.5 * bX);
  const hi = Math.min(1, x + 0.5 * bX);
  const sigmaMean = lo + hi - 1;
  const sigmaVar = ((2 * (hi - lo)) ** 2) / 12;
  const crimp = s.floatEndless ? 0 : p.yarnCrimp;
  const crimpMean = crimpSlope(s.sigmaAlong, s.floatLength, crimp);
  // The crimp ramp rises by yarnCrimp over half a cell: slope 2 yarnCrimp per cell where it ramps.
  const inRamp = crimpMean !== 0 ? 1 : 0;
  const crimpVar = inRamp * ((2 * crimp * Math.min(bA, 0.5)) ** 2) / 12;
  const alongMean = p.fibreCurvature * sawMean + crimpMean;
  const alongVar = p.fibreCurvature * p.fibreCurvature * sawVar + crimpVar;
  const acrossMean = p.yarnCurvature * sigmaMean;
  const acrossVar = p.yarnCurvature * p.yarnCurvature * sigmaVar;
  const slope: [number, number] = s.warpUp ? [acrossMean, alongMean] : [alongMean, acrossMean];
  const N = perturbedNormal(slope[0], slope[1]);
  const { kd, ks } = yarnColors(f, s);
  return {
    weight,
    warpUp: s.warpUp,
    slope,
    varAlong: alongVar,
    varAcross: acrossVar,
    N,
    nu: widenExponent(p.exponentAlong, alongVar),
    nv: widenExponent(p.exponentAcross, acrossVar),
    kd,
    ks,
    occlusion: meanOcclusion(N[2], alongVar + acrossVar),
  };
}

export function filteredPixel(params: FabricParams, uv: readonly [number, number], fp: Footprint): FilteredPixel {
  const f = prepareFabric(params);
  const p = params;
  const st = fabricStatistics(params);
  const tpu = f.threadsPerUnit;
  // Bounding box of the pixel's footprint, in cells.
  const bu = (Math.abs(fp.dUVdx[0]) + Math.abs(fp.dUVdy[0])) * tpu[0];
  const bv = (Math.abs(fp.dUVdx[1]) + Math.abs(fp.dUVdy[1])) * tpu[1];
  const beta = smoothstep(CELL_LEVEL_START, CELL_LEVEL_END, Math.max(bu, bv));
  const U = uv[0] * tpu[0];
  const V = uv[1] * tpu[1];

  // Yarn level: a box of at most one cell a side overlaps at most 2 x 2 cells; each is shaded
  // with its detail filtered over its part of the box, weighted by that part's area (exact).
  const yarns: FilteredYarn[] = [];
  if (beta < 1) {
    const U0 = U - 0.5 * bu;
    const V0 = V - 0.5 * bv;
    const i0 = Math.floor(U0);
    const j0 = Math.floor(V0);
    for (let dj = 0; dj < 2; dj++) {
      for (let di = 0; di < 2; di++) {
        const ulo = Math.max(U0, i0 + di);
        const uhi = Math.min(U0 + bu, i0 + di + 1);
        const vlo = Math.max(V0, j0 + dj);
        const vhi = Math.min(V0 + bv, j0 + dj + 1);
        const ou = uhi - ulo;
        const ov = vhi - vlo;
        if (ou <= 0 || ov <= 0) continue;
        // A footprint of zero size sits in one cell with weight one.
        const weight = bu > 0 && bv > 0 ? (ou * ov) / (bu * bv) : 1;
        yarns.push(filteredYarn(f, [(0.5 * (ulo + uhi)) / tpu[0], (0.5 * (vlo + vhi)) / tpu[1]], ou, ov, weight));
      }
    }
    if (yarns.length === 0) yarns.push(filteredYarn(f, uv, 0, 0, 1));
  }

  // Cell level.
  const warpCoverage = warpCoverageInBox(st.sat, f.table.width, f.table.height, U - 0.5 * bu, V - 0.5 * bv, U + 0.5 * bu, V + 0.5 * bv);
  const yarnVarAcross = (p.yarnCurvature * p.yarnCurvature) / 3;
  const fibreVar = (p.fibreCurvature * p.fibreCurvature) / 3;
  // The yarns under the footprint: warp ends along u, weft picks along v.
  const warpBrightness = boxYarnBrightness(p.noiseAmount, U - 0.5 * bu, U + 0.5 * bu, true);
  const weftBrightness = boxYarnBrightness(p.noiseAmount, V - 0.5 * bv, V + 0.5 * bv, false);
  const cellNu: [number, number] = [0, 0];
  const cellNv: [number, number] = [0, 0];
  const cellOcclusion: [number, number] = [0, 0];
  const cellVarAlong: [number, number] = [0, 0];
  for (let t = 0; t < 2; t++) {
    const varT = fibreVar + st.crimpVariance[t];
    cellVarAlong[t] = varT;
    cellNu[t] = widenExponent(p.exponentAlong, varT);
    cellNv[t] = widenExponent(p.exponentAcross, yarnVarAcross);
    cellOcclusion[t] = meanOcclusion(1, varT + yarnVarAcross);
  }
  const scale = (c: Vec3, k: number): Vec3 => [c[0] * k, c[1] * k, c[2] * k];
  return {
    beta,
    yarns,
    warpCoverage,
    cellVarAlong,
    cellVarAcross: yarnVarAcross,
    cellNu,
    cellNv,
    cellOcclusion,
    cellKd: [scale(f.warpDiffuse, warpBrightness), scale(f.weftDiffuse, weftBrightness)],
    cellKs: [scale(f.warpSpecular, warpBrightness), scale(f.weftSpecular, weftBrightness)],
  };
}

/**
 * Mean of the occlusion z = sqrt(1 - |slope|^2) over normals with mean z `zMean` and slope
 * variance `variance`, taken as sqrt(zMean^2 - variance) (the root of the mean square; exact when
 * the variance is zero).
 */
export function meanOcclusion(zMean: number, variance: number): number {
  return Math.sqrt(Math.max(zMean * zMean - variance, MIN_OCCLUSION * MIN_OCCLUSION));
}

/**
 * One yarn type's radiance factor (cosine included) averaged over a distribution of normals with
 * mean slopes `slope` (cloth frame) and variances along / across the yarn:
 *  - specular: the lobe at the mean normal with exponents widened by the variances (nu, nv);
 *  - diffuse: the A&S diffuse term times the cosine is smooth in the normal, so its average is
 *    taken by 2 x 2-point Gauss quadrature of the slope distribution (mean +- one standard
 *    deviation along and across: exact for the variance). This also counts the normals that
 *    tilt away from the light or the viewer, which a flat normal would not.
 */
export function shadeYarnFiltered(
  warpUp: boolean, slope: readonly [number, number], varAlong: number, varAcross: number,
  wi: readonly number[], wo: readonly number[], nu: number, nv: number, F0: number,
  kd: readonly number[], ks: readonly number[], occlusion: number,
): Vec3 {
  if (wi[2] <= 0 || wo[2] <= 0) return [0, 0, 0];
  const N = perturbedNormal(slope[0], slope[1]);
  const spec = shadeYarn(warpUp, N, wi, wo, nu, nv, F0, [0, 0, 0], ks, occlusion);
  const cs = Math.max(dot(N, wi), 0);
  const sA = Math.sqrt(varAlong);
  const sX = Math.sqrt(varAcross);
  let diff = 0;
  for (let a = -1; a <= 1; a += 2) {
    for (let b = -1; b <= 1; b += 2) {
      const dx = slope[0] + (warpUp ? a * sX : b * sA);
      const dy = slope[1] + (warpUp ? b * sA : a * sX);
      const n = perturbedNormal(dx, dy);
      const NoL = dot(n, wi);
      const NoV = dot(n, wo);
      if (NoL > 0 && NoV > 0) diff += 0.25 * Fd_AshikhminShirley(F0, NoL, NoV) * NoL;
    }
  }
  return [kd[0] * diff + spec[0] * cs, kd[1] * diff + spec[1] * cs, kd[2] * diff + spec[2] * cs];
}

/** Radiance factor (cosine included) of a filtered pixel for one light. */
export function shadeFilteredPixel(fp: FilteredPixel, F0: number, wi: readonly number[], wo: readonly number[]): Vec3 {
  const out: Vec3 = [0, 0, 0];
  for (const y of fp.yarns) {
    const r = shadeYarnFiltered(y.warpUp, y.slope, y.varAlong, y.varAcross, wi, wo, y.nu, y.nv, F0, y.kd, y.ks, y.occlusion);
    const c = (1 - fp.beta) * y.weight;
    out[0] += r[0] * c; out[1] += r[1] * c; out[2] += r[2] * c;
  }
  if (fp.beta > 0) {
    for (let t = 0; t < 2; t++) {
      const a = t === 0 ? fp.warpCoverage : 1 - fp.warpCoverage;
      if (a <= 0) continue;
      const r = shadeYarnFiltered(t === 0, [0, 0], fp.cellVarAlong[t], fp.cellVarAcross, wi, wo, fp.cellNu[t], fp.cellNv[t], F0, fp.cellKd[t], fp.cellKs[t], fp.cellOcclusion[t]);
      const c = fp.beta * a;
      out[0] += r[0] * c; out[1] += r[1] * c; out[2] += r[2] * c;
    }
  }
  return out;
}

/** Weft's analytic mode: the fabric's radiance factor averaged over the pixel footprint. */
export function evaluateFabricFiltered(params: FabricParams, q: FabricQuery, fp: Footprint): Vec3 {
  return shadeFilteredPixel(filteredPixel(params, q.uv, fp), params.fresnelF0, q.wi, q.wo);
}
