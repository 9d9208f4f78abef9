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
import { D_AshikhminShirley, F_Schlick, Fd_AshikhminShirley } from './brdf.ts';
import { evaluateFabric, prepareFabric, shadeYarnD, yarnColors, yarnFrame, yarnNormal, type FabricQuery, type PreparedFabric } from './fabric.ts';
import type { FabricParams } from './params.ts';
import { weaveLookup, type WeaveTable } from './weave.ts';
import { crimpSlope, fract, hashU32, NOISE_PERIOD, NOISE_PERIOD_BITS, perturbedNormal, YARN_INDEX_BIAS, yarnBrightness, yarnNoise } from './yarn.ts';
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

/**
 * The summed-area table as the shader reads it, an RGBA32UI texture of W x (2 H + 1) texels laid
 * out for weaveIntegral's corners, so that one corner costs two texel fetches instead of nine:
 * texel (i, j) of the first H rows holds S(i, j), S(i + 1, j), S(i, j + 1), S(i + 1, j + 1); of
 * the next H rows, S(W, j), S(W, j + 1), S(i, H), S(i + 1, H); texel (0, 2 H) holds S(W, H).
 */
export function packWeaveSat(sat: Uint32Array, W: number, H: number): Uint32Array {
  const S = (i: number, j: number) => sat[j * (W + 1) + i];
  const out = new Uint32Array(W * (2 * H + 1) * 4);
  for (let j = 0; j < H; j++) {
    for (let i = 0; i < W; i++) {
      out.set([S(i, j), S(i + 1, j), S(i, j + 1), S(i + 1, j + 1)], (j * W + i) * 4);
      out.set([S(W, j), S(W, j + 1), S(i, H), S(i + 1, H)], ((H + j) * W + i) * 4);
    }
  }
  out[2 * H * W * 4] = S(W, H);
  return out;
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
  /** Share of each type's cells (warp, weft) that carry a crimp ramp: floats / cells. */
  crimpRampShare: [number, number];
  sat: Uint32Array;
  /**
   * Where the floats end, per line of the pattern: `crimpEnds` holds, for each column i, the share
   * of its weft cells that start a float (entry 2 i) and that end one (2 i + 1); then, for each row
   * j, the same for its warp cells (at 2 (W + j)). A strip one column wide sees the weft crossing
   * it at one position along the weft's floats: on the first half of a cell the ramps are those of
   * the floats that start there, on the second half those that end there.
   */
  crimpEnds: Float32Array;
}

const statsCache = new WeakMap<FabricParams, FabricStatistics>();

/**
 * Each non-endless float has two crimp ramps of half a cell, on which the tilt runs uniformly
 * from 0 to yarnCrimp (towards either end: uniform over [-yarnCrimp, yarnCrimp] over the ramps);
 * the rest of the float is flat. crimpRampShare is the share of a type's cells that ramp,
 * floats / cells: 1 for plain weave, 1/4 for a 5-harness satin's floats of 4.
 */
function crimpEndShares(t: WeaveTable): Float32Array {
  const W = t.width;
  const H = t.height;
  const out = new Float32Array(2 * (W + H));
  const line = (slot: number, cellsOf: (k: number) => number, n: number, warp: boolean) => {
    let count = 0;
    let starts = 0;
    let ends = 0;
    for (let k = 0; k < n; k++) {
      const c = cellsOf(k) * 4;
      if ((t.texels[c] === 1) !== warp) continue;
      count++;
      if (t.texels[c + 3] === 1) continue; // endless: no ends
      if (t.texels[c + 1] === 0) starts++;
      if (t.texels[c + 1] === t.texels[c + 2] - 1) ends++;
    }
    out[2 * slot] = count ? starts / count : 0;
    out[2 * slot + 1] = count ? ends / count : 0;
  };
  for (let i = 0; i < W; i++) line(i, (j) => j * W + i, H, false);
  for (let j = 0; j < H; j++) line(W + j, (i) => j * W + i, W, true);
  return out;
}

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
  st = {
    crimpRampShare: [cells[0] ? floats[0] / cells[0] : 0, cells[1] ? floats[1] / cells[1] : 0],
    sat: buildWeaveSat(t),
    crimpEnds: crimpEndShares(t),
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
 * The strip level's strips run along the footprint box's long axis, which swaps where the box is
 * square: the strips' weight fades into the cell level as the box's long-to-short ratio falls
 * from STRIP_ASPECT_FULL to STRIP_ASPECT_START, so the swap is invisible. (Under two cells long
 * the yarn level takes the strips' weight first: yarnSpanShare, docs/MODEL.md item 34.)
 */
export const STRIP_ASPECT_START = 1.5;
export const STRIP_ASPECT_FULL = 2;

/** The strip level's share of the strip weight for a box of sides su, sv (STRIP_ASPECT_START to STRIP_ASPECT_FULL). */
export function stripAspect(su: number, sv: number): number {
  const lo = Math.min(su, sv);
  return lo > 0 ? smoothstep(STRIP_ASPECT_START, STRIP_ASPECT_FULL, Math.max(su, sv) / lo) : 1;
}

/**
 * The share of the strip level's weight that the yarn level (the cells, each exact) takes
 * instead: 1 while the long side of the slices' bounding box is under YARN_SPAN_START cells, 0
 * from YARN_SPAN_END, under which a box overlaps at most MAX_CELLS_SPANNED cells a side.
 */
export const YARN_SPAN_START = 1.5;
export const YARN_SPAN_END = 2;

export function yarnSpanShare(outer: readonly [number, number, number, number]): number {
  return 1 - smoothstep(YARN_SPAN_START, YARN_SPAN_END, Math.max(outer[2] - outer[0], outer[3] - outer[1]));
}

/**
 * Running sums of Kang's per-yarn noise over one period, centred (noise - 1/2, so the sums stay
 * near zero and keep float32 precision on the GPU): entry k of row t (0 warp, 1 weft) is
 * sum_{j < k} (yarnNoise(j) - 1/2). `totals` is the sum over the whole period. Laid out as a
 * NOISE_PREFIX_WIDTH-wide texture, warp rows first (an R32F texture on the GPU).
 */
export interface NoisePrefixTable {
  data: Float32Array;
  width: number;
  height: number;
  totals: [number, number];
}

export const NOISE_PREFIX_WIDTH = 128;

let noisePrefixCache: NoisePrefixTable | undefined;

export function noisePrefixTable(): NoisePrefixTable {
  if (noisePrefixCache) return noisePrefixCache;
  const data = new Float32Array(2 * NOISE_PERIOD);
  const totals: [number, number] = [0, 0];
  for (let t = 0; t < 2; t++) {
    let acc = 0;
    for (let k = 0; k < NOISE_PERIOD; k++) {
      // Stored rounded to float32 and summed from the stored values, so TS and GLSL see one table.
      data[t * NOISE_PERIOD + k] = acc;
      acc = Math.fround(data[t * NOISE_PERIOD + k] + (yarnNoise(k, t === 0) - 0.5));
    }
    totals[t] = acc;
  }
  noisePrefixCache = { data, width: NOISE_PREFIX_WIDTH, height: (2 * NOISE_PERIOD) / NOISE_PREFIX_WIDTH, totals };
  return noisePrefixCache;
}

/** sum_{j < k} (yarnNoise(j) - 1/2) for any integer k, from the table (the sequence is periodic). */
export function noisePrefix(table: NoisePrefixTable, k: number, warpUp: boolean): number {
  const b = k + YARN_INDEX_BIAS;
  const r = b & (NOISE_PERIOD - 1);
  const q = (b >> NOISE_PERIOD_BITS) - (YARN_INDEX_BIAS >> NOISE_PERIOD_BITS);
  return q * table.totals[warpUp ? 0 : 1] + table.data[(warpUp ? 0 : NOISE_PERIOD) + r];
}

/**
 * Kang's per-yarn noise, box-averaged exactly: the mean brightness of the yarns of one type under
 * the footprint [lo, hi) (yarn i covers [i, i + 1) in cells), weighted by overlap, for any width:
 * the two end yarns by their overlap, the whole yarns between from the running sums.
 */
export function boxYarnBrightness(table: NoisePrefixTable, noiseAmount: number, lo: number, hi: number, warpUp: boolean): number {
  const i0 = Math.floor(lo);
  const i1 = Math.floor(hi);
  if (i1 <= i0 || hi - lo <= 1e-6) return yarnBrightness(noiseAmount, i0, warpUp);
  let sum = (i0 + 1 - lo) * yarnNoise(i0, warpUp) + (hi - i1) * yarnNoise(i1, warpUp);
  if (i1 > i0 + 1) sum += noisePrefix(table, i1, warpUp) - noisePrefix(table, i0 + 1, warpUp) + 0.5 * (i1 - i0 - 1);
  return 1 - (noiseAmount * sum) / (hi - lo);
}

/** Floor of the mean occlusion (a z of 0.1: 84 degrees, as MAX_PERTURBATION_SLOPE). */
const MIN_OCCLUSION = 0.1;

/**
 * The lobe's exponent widened by a uniform spread of slopes of half-width h, whose variance is
 * h^2 / 3: sigma^2 = 1 / e + variance (PREFILTER_NOTES.md, 1-2), with sigma2 = 1 / e given. Every
 * entry's exponents are these, so a lobe carries its half-widths only: in the shader each float
 * of a lobe written to the pixel's lists and read back costs (docs/MODEL.md item 33).
 */
export function spreadExponent(sigma2: number, h: number): number {
  return 1 / (sigma2 + (h * h) / 3);
}

export function smoothstep(a: number, b: number, x: number): number {
  const t = Math.min(Math.max((x - a) / (b - a), 0), 1);
  return t * t * (3 - 2 * t);
}

/** One yarn seen by part of the footprint, its detail box-filtered over that part. */
export interface FilteredYarn {
  /** Weight of this entry in the pixel: its share of the footprint times its level's weight. */
  weight: number;
  warpUp: boolean;
  /** Mean slopes of the yarn's normal in the cloth frame (x, y) and their variances along and across the yarn. */
  slope: [number, number];
  varAlong: number;
  varAcross: number;
  /**
   * Share of the entry's yarn length on crimp ramps, whose variance along the yarn is varRamp
   * (varAlong is the flat part's): the crimp is a mixture, not a spread (0 at the yarn level,
   * which knows where on the float it is).
   */
  rampShare: number;
  varRamp: number;
  /** Mean along-yarn component on the ramps (0 where they tilt both ways alike). */
  rampSlope: number;
  N: Vec3;
  kd: Vec3;
  ks: Vec3;
  occlusion: number;
}

/** What one pixel of the analytic mode needs, computed once per pixel (independent of lights). */
export interface FilteredPixel {
  /** Weight of the cell level (for the debug view and tests; its entries carry it). */
  beta: number;
  /** The lobe's own exponents along and across the yarn (before widening). */
  exponents: [number, number];
  /**
   * The yarn level's (up to 2 x 2) cells under the footprint, weighted by their exact overlap;
   * the strip level's (up to 2 strips x 2 types); the cell level's warp and weft in proportion.
   * Weights sum to 1.
   */
  yarns: FilteredYarn[];
  /** The entries' lobes (entryLobes), in order: what the lights shade. */
  lobes: FilteredLobe[];
}

/**
 * One distribution of normals of one entry, as the lights shade it (shadeLobe): an entry's flat
 * part, or its crimp ramps. Everything that does not depend on the light is computed here, once
 * per pixel: the normal, the spreads' half-widths, the entry's weight, its share of the lobe and
 * the occlusion folded into the colours.
 */
export interface FilteredLobe {
  warpUp: boolean;
  /** Mean slope of the lobe's normals (cloth frame x, y) and that normal. */
  slope: [number, number];
  N: Vec3;
  /** Half-widths of the uniform spreads, sqrt(3 variance): along the yarn (specular), along it for the diffuse, across it. */
  hAlong: number;
  hDiffuse: number;
  hAcross: number;
  /**
   * Whether the lobe carries the entry's diffuse: the first lobe of an entry does, the whole
   * entry's (its flat part and its ramps as one spread, diffuseSlope and hDiffuse), and a ramp
   * lobe after a flat one does not. The shader keeps the diffuse lobes in a list of their own and
   * shades only those.
   */
  diffuse: boolean;
  /** The diffuse's mean slope: the entry's flat part and ramps together. */
  diffuseSlope: [number, number];
  /** Diffuse colour times the entry's weight (on the lobe that carries it, else 0). */
  kd: Vec3;
  /** Specular colour times the weight, the lobe's share and the occlusion. */
  ks: Vec3;
}

/**
 * An entry's lobes: its flat part (share 1 - rampShare) and its crimp ramps (rampShare, their
 * normals tilted by rampSlope along the yarn). The specular is shaded apart for each (the
 * highlight is where the mixture matters: one spread of the two's variance made a satin's sheen
 * 50-77 % too bright); the diffuse, smooth in the normal, is the mixture's once, on the first
 * lobe: its mean slope (shifted along the yarn by rampShare x rampSlope) and its variance (the
 * parts' variances and the spread of their means, r (1 - r) rampSlope^2). Where the ramps are
 * symmetric (rampSlope 0) that is the parts' mixed variance, as before; where they tilt one way it
 * makes one diffuse lobe of two, which on SwiftShader took about 7 % off the analytic pixel
 * where it holds most lobes (docs/MODEL.md item 37).
 */
export function entryLobes(y: FilteredYarn): FilteredLobe[] {
  const out: FilteredLobe[] = [];
  if (!(y.weight > 0)) return out;
  const r = y.rampShare;
  const m = y.rampSlope;
  const hDiffuse = Math.sqrt(3 * ((1 - r) * y.varAlong + r * y.varRamp + r * (1 - r) * m * m));
  const shift = r * m;
  const diffuseSlope: [number, number] = y.warpUp ? [y.slope[0], y.slope[1] + shift] : [y.slope[0] + shift, y.slope[1]];
  const hAcross = Math.sqrt(3 * y.varAcross);
  const scale = (c: Vec3, k: number): Vec3 => [c[0] * k, c[1] * k, c[2] * k];
  if (r < 1) {
    const hAlong = Math.sqrt(3 * y.varAlong);
    out.push({
      warpUp: y.warpUp, slope: y.slope, N: y.N, hAlong, hDiffuse, hAcross,
      diffuse: true, diffuseSlope,
      kd: scale(y.kd, y.weight),
      ks: scale(y.ks, y.weight * (1 - r) * y.occlusion),
    });
  }
  if (r > 0) {
    // The ramps' normals: the along component shifted by rampSlope.
    const slope: [number, number] = y.warpUp ? [y.slope[0], y.slope[1] + m] : [y.slope[0] + m, y.slope[1]];
    const hAlong = Math.sqrt(3 * y.varRamp);
    out.push({
      warpUp: y.warpUp, slope, N: perturbedNormal(slope[0], slope[1]), hAlong, hDiffuse, hAcross,
      diffuse: r >= 1, diffuseSlope,
      kd: scale(y.kd, r >= 1 ? y.weight : 0),
      ks: scale(y.ks, y.weight * r * y.occlusion),
    });
  }
  return out;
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
  // The crimp over the box's extent along the float: a mixture of the flat middle and the ramps.
  const crimp = s.floatEndless ? 0 : p.yarnCrimp;
  const t = 0.5 * (s.sigmaAlong + 1) * s.floatLength;
  const [rampShare, rampSlope, crimpVar] = crimpOverRange(t - 0.5 * bA, t + 0.5 * bA, s.floatLength, crimp);
  const fibreMean = p.fibreCurvature * sawMean;
  const fibreVar = p.fibreCurvature * p.fibreCurvature * sawVar;
  const acrossMean = p.yarnCurvature * sigmaMean;
  const acrossVar = p.yarnCurvature * p.yarnCurvature * sigmaVar;
  const slope: [number, number] = s.warpUp ? [acrossMean, fibreMean] : [fibreMean, acrossMean];
  const N = perturbedNormal(slope[0], slope[1]);
  const rampN = s.warpUp ? perturbedNormal(slope[0], slope[1] + rampSlope) : perturbedNormal(slope[0] + rampSlope, slope[1]);
  const { kd, ks } = yarnColors(f, s);
  return {
    weight,
    warpUp: s.warpUp,
    slope,
    varAlong: fibreVar,
    varAcross: acrossVar,
    rampShare,
    varRamp: fibreVar + crimpVar,
    rampSlope,
    N,
    kd,
    ks,
    occlusion: meanOcclusion((1 - rampShare) * N[2] + rampShare * rampN[2], fibreVar + rampShare * crimpVar + acrossVar),
  };
}

/**
 * The crimp (crimpSlope) over the part [t0, t1] of a float L cells long, t in cells from the
 * float's start: the share of the part on the ramps (the first and last half cell, where the
 * slope runs linearly from -c to 0 and from 0 to c), the ramps' mean slope there and its
 * variance, exact. A part of zero length is the point's slope (share 1 on a ramp, 0 off it).
 */
export function crimpOverRange(t0: number, t1: number, L: number, c: number): [share: number, mean: number, variance: number] {
  if (c === 0) return [0, 0, 0];
  const lo = Math.max(Math.min(t0, t1), 0);
  const hi = Math.min(Math.max(t0, t1), L);
  if (!(hi - lo > 1e-9)) {
    const x = Math.min(Math.max(0.5 * (t0 + t1), 0), L);
    const slope = crimpSlope((2 * x) / L - 1, L, c);
    return slope !== 0 ? [1, slope, 0] : [0, 0, 0];
  }
  let len = 0;
  let m1 = 0;
  let m2 = 0;
  // The ramps: [0, 1/2] with slope c (2 t - 1), [L - 1/2, L] with c (2 t - 2 L + 1) (one line when L = 1).
  for (const [p0, p1, b] of [[0, Math.min(0.5, 0.5 * L), -c], [Math.max(L - 0.5, 0.5 * L), L, c * (1 - 2 * L)]]) {
    const a = Math.max(lo, p0);
    const z = Math.min(hi, p1);
    if (!(z > a)) continue;
    const l = z - a;
    const mean = c * (a + z) + b;
    len += l;
    m1 += l * mean;
    m2 += l * (mean * mean + ((2 * c * l) ** 2) / 12);
  }
  if (!(len > 0)) return [0, 0, 0];
  const mean = m1 / len;
  return [len / (hi - lo), mean, Math.max(m2 / len - mean * mean, 0)];
}

/**
 * The axis-aligned box, in cells, that stands for the pixel's footprint: the parallelogram spanned
 * by dUVdx and dUVdy, box-filtered by the pixel. Each side is the width of the box whose variance
 * equals the parallelogram's along that axis, sqrt(dx^2 + dy^2) (a uniform parallelogram with
 * sides (a, 0) and (s, b) has a u-variance of (a^2 + s^2) / 12). The bounding box (|dx| + |dy|)
 * would blur a footprint that is sheared in uv, as every footprint off the centre column of a
 * receding plane is, by up to twice its size.
 */
export function footprintBox(threadsPerUnit: readonly [number, number], fp: Footprint): [number, number] {
  return [
    Math.hypot(fp.dUVdx[0], fp.dUVdy[0]) * threadsPerUnit[0],
    Math.hypot(fp.dUVdx[1], fp.dUVdy[1]) * threadsPerUnit[1],
  ];
}

/** The crimp of the yarns crossing a strip at a known position along them (stripYarns). */
export interface StripRamp {
  share: number;
  slope: number;
  variance: number;
}

/**
 * Where a strip one cell wide, at [x0, x1] of the cell along the crossing yarns, meets their
 * crimp: on the first half of a cell the ramps of the floats starting there, on the second half
 * those ending there (`crimpEnds`), both tilting by yarnCrimp (2 x - 1) at x (crimpSlope).
 */
export function stripRamp(f: PreparedFabric, crossingWarp: boolean, line: number, x0: number, x1: number): StripRamp {
  const p = f.params;
  const st = fabricStatistics(p);
  const W = f.table.width;
  const H = f.table.height;
  const slot = crossingWarp ? W + (((line % H) + H) % H) : ((line % W) + W) % W;
  const xc = 0.5 * (x0 + x1);
  const share = st.crimpEnds[2 * slot + (xc < 0.5 ? 0 : 1)];
  const c = p.yarnCrimp;
  return { share, slope: c * (2 * xc - 1), variance: ((2 * c * (x1 - x0)) ** 2) / 12 };
}

/**
 * The box's position along each axis as a sawtooth, boxSawtooth(U, bu) and boxSawtooth(V, bv):
 * the mean and variance of 2 fract(t) - 1 over the box's extent in cells along u and along v.
 * A yarn's across position (sigma_across = 2 fract(U) - 1 for a warp end, 2 fract(V) - 1 for a
 * weft pick) and the slope of a crimp ramp (yarnCrimp (2 x - 1) at x = fract of the along
 * coordinate, stripRamp) are this sawtooth along their axis; over whole yarns its mean is 0 and
 * its variance 1/3, over a box that ends part way through a yarn they are not, and the end yarns
 * tilt the mean normal (docs/MODEL.md item 26).
 */
export interface BoxSaws {
  u: [mean: number, variance: number];
  v: [mean: number, variance: number];
}

export function boxSaws(U: number, V: number, bu: number, bv: number): BoxSaws {
  return { u: boxSawtooth(U, bu), v: boxSawtooth(V, bv) };
}

/**
 * A yarn type seen over many yarns along at least one axis of the footprint (the yarn level's
 * exact detail replaced by the cell statistics there). The across component is resolved when the
 * type's across axis is the strip's short one (`acrossLo..acrossHi`, cells, within one yarn);
 * otherwise it is the box's sawtooth along that axis (`saws`: whole yarns and the part yarns at
 * the box's ends). Along the yarn: whole floats, the fibres' spread on the flat part and the crimp
 * ramps as a mixture, the ramps' slopes the box's sawtooth along the yarn unless `ramp` gives
 * them (the strip's crossing yarns). `brightness` is the box-averaged noise of the yarns seen.
 * With resolved = false this is the cell level's entry for the type.
 */
export function stripYarn(
  f: PreparedFabric, warpUp: boolean, resolved: boolean, acrossLo: number, acrossHi: number, brightness: number, weight: number,
  saws: BoxSaws, ramp?: StripRamp,
): FilteredYarn {
  const p = f.params;
  const st = fabricStatistics(p);
  const t = warpUp ? 0 : 1;
  const fibreVar = (p.fibreCurvature * p.fibreCurvature) / 3;
  const sawAcross = warpUp ? saws.u : saws.v;
  const sawAlong = warpUp ? saws.v : saws.u;
  const rampShare = ramp ? ramp.share : st.crimpRampShare[t];
  const rampVar = fibreVar + (ramp ? ramp.variance : p.yarnCrimp * p.yarnCrimp * sawAlong[1]);
  const rampSlope = ramp ? ramp.slope : p.yarnCrimp * sawAlong[0];
  let acrossMean = p.yarnCurvature * sawAcross[0];
  let acrossVar = p.yarnCurvature * p.yarnCurvature * sawAcross[1];
  if (resolved) {
    // sigma_across = 2 x - 1 is linear in the cell coordinate x of this yarn.
    const i = Math.floor(0.5 * (acrossLo + acrossHi));
    const lo = acrossLo - i;
    const hi = acrossHi - i;
    acrossMean = p.yarnCurvature * (lo + hi - 1);
    acrossVar = p.yarnCurvature * p.yarnCurvature * ((2 * (hi - lo)) ** 2) / 12;
  }
  const slope: [number, number] = warpUp ? [acrossMean, 0] : [0, acrossMean];
  const N = perturbedNormal(slope[0], slope[1]);
  const kd = warpUp ? f.warpDiffuse : f.weftDiffuse;
  const ks = warpUp ? f.warpSpecular : f.weftSpecular;
  return {
    weight,
    warpUp,
    slope,
    varAlong: fibreVar,
    varAcross: acrossVar,
    rampShare,
    varRamp: rampVar,
    rampSlope,
    N,
    kd: [kd[0] * brightness, kd[1] * brightness, kd[2] * brightness],
    ks: [ks[0] * brightness, ks[1] * brightness, ks[2] * brightness],
    occlusion: meanOcclusion(N[2], (1 - rampShare) * fibreVar + rampShare * rampVar + acrossVar),
  };
}

/**
 * The strip level, for a footprint much longer along one axis than the other (a cloth seen at a
 * grazing angle): the box is cut at the cell boundaries on its short axis into at most MAX_STRIPS strips,
 * each one yarn wide and many yarns long. In each, the type whose yarns run along the strip (the
 * warp in a column, the weft in a row) keeps its across-yarn detail and its own yarn's colour;
 * the other type is averaged over the strip like the cell level. A strip's share of the pixel
 * and its coverage (exact, summed-area table) are those of the footprint's slices' parts in it
 * (one slice, the box itself, by default).
 */
export function stripYarns(
  f: PreparedFabric, box: readonly [number, number, number, number], shortIsU: boolean, weight: number,
  slices: readonly SliceBox[] = [{ box, weight: 1 }],
): FilteredYarn[] {
  const p = f.params;
  const st = fabricStatistics(p);
  const [U0, V0, U1, V1] = box;
  const lo = shortIsU ? U0 : V0;
  const hi = shortIsU ? U1 : V1;
  // Cut at the cell boundaries: up to MAX_STRIPS strips.
  const cuts = [lo];
  for (let k = Math.floor(lo) + 1; k < hi && cuts.length < MAX_STRIPS; k++) cuts.push(k);
  cuts.push(hi);
  const table = noisePrefixTable();
  const out: FilteredYarn[] = [];
  for (let c = 0; c + 1 < cuts.length; c++) {
    const a = cuts[c];
    const b = cuts[c + 1];
    // The strip's share of the footprint, its warp coverage and its parts' box, from the slices' parts in it.
    const strip = sliceParts(slices, shortIsU ? [a, V0, b, V1] : [U0, a, U1, b], { sat: st.sat, W: f.table.width, H: f.table.height });
    const w = strip.weight;
    if (!(w > 0)) continue;
    const warp = strip.warp;
    const [p0, q0, p1, q1] = strip.box;
    const partSaws = boxSaws(0.5 * (p0 + p1), 0.5 * (q0 + q1), p1 - p0, q1 - q0);
    // The resolved type: the warp end of a column (shortIsU) or the weft pick of a row.
    const resolvedWarp = shortIsU;
    const own = yarnBrightness(p.noiseAmount, Math.floor(0.5 * (a + b)), resolvedWarp);
    const other = shortIsU
      ? boxYarnBrightness(table, p.noiseAmount, V0, V1, false)
      : boxYarnBrightness(table, p.noiseAmount, U0, U1, true);
    const ownShare = resolvedWarp ? warp : 1 - warp;
    if (ownShare > 0) out.push(stripYarn(f, resolvedWarp, true, shortIsU ? p0 : q0, shortIsU ? p1 : q1, own, weight * w * ownShare, partSaws));
    const line = Math.floor(0.5 * (a + b));
    const ramp = stripRamp(f, !resolvedWarp, line, a - line, b - line);
    if (ownShare < 1) out.push(stripYarn(f, !resolvedWarp, false, 0, 0, other, weight * w * (1 - ownShare), partSaws, ramp));
  }
  return out;
}

/**
 * A sheared footprint (every footprint off the centre column of a receding plane, and most on a
 * draped cloth) is not an axis-aligned box: its u and v are correlated, and a twill's diagonal
 * runs along or across it. The analytic mode cuts the footprint parallelogram (spanned by the
 * pixel's dUVdx and dUVdy, in cells) into SHEAR_SLICES slices along the side that carries more of
 * the correlation (|x y| of the side), each slice a parallelogram of its own with its own box;
 * the slices together are the footprint. Two things keep this continuous, so nothing pops:
 *  - how far the slices spread rises from 0 (every slice the whole footprint, at its centre:
 *    exactly the single box) to 1 (the true slices) as the correlation |rho| goes from SHEAR_START
 *    to SHEAR_END;
 *  - where both sides carry about as much (their shares within SLICE_SIDE_BLEND of even), the
 *    pixel takes both slicings, weighted, at twice the cost.
 * A footprint without shear stays one box.
 */
/** Slices per side the material may take (its footprintSlices option; 1 turns slicing off). */
export const FOOTPRINT_SLICE_CHOICES = [1, 2, 4] as const;
export type FootprintSlices = (typeof FOOTPRINT_SLICE_CHOICES)[number];

export function isFootprintSlices(n: unknown): n is FootprintSlices {
  return (FOOTPRINT_SLICE_CHOICES as readonly unknown[]).includes(n);
}

export const SHEAR_SLICES: FootprintSlices = 4;
export const SHEAR_START = 0.2;
export const SHEAR_END = 0.5;
export const SLICE_SIDE_BLEND = 0.1;

export interface FootprintSlicing {
  /** The sides in cells, dUVdx and dUVdy times the threads per unit. */
  a: [number, number];
  b: [number, number];
  /** How far the slices spread, 0 to 1. */
  spread: number;
  /** Slices per side taken (1 without shear, else SHEAR_SLICES). */
  count: number;
  /** Weight of the slicing across a (the rest is b's); 1 without shear. */
  weightA: number;
  /** The virtual slices to take, [first, end): 0 .. count - 1 slice a, count .. 2 count - 1 slice b. */
  first: number;
  end: number;
}

export function footprintSlicing(threadsPerUnit: readonly [number, number], fp: Footprint, slices: number = SHEAR_SLICES): FootprintSlicing {
  const a: [number, number] = [fp.dUVdx[0] * threadsPerUnit[0], fp.dUVdx[1] * threadsPerUnit[1]];
  const b: [number, number] = [fp.dUVdy[0] * threadsPerUnit[0], fp.dUVdy[1] * threadsPerUnit[1]];
  // Twelve times the footprint's variances and covariance in cells (a box of width w: w^2).
  const A = a[0] * a[0] + b[0] * b[0];
  const B = a[1] * a[1] + b[1] * b[1];
  const C = a[0] * a[1] + b[0] * b[1];
  const rho = A > 0 && B > 0 ? Math.min(Math.abs(C) / Math.sqrt(A * B), 1) : 0;
  const spread = slices > 1 ? smoothstep(SHEAR_START, SHEAR_END, rho) : 0;
  const count = spread > 0 ? slices : 1;
  const ca = Math.abs(a[0] * a[1]);
  const cb = Math.abs(b[0] * b[1]);
  const shareB = ca + cb > 0 ? cb / (ca + cb) : 0;
  const weightA = spread > 0 ? 1 - smoothstep(0.5 - SLICE_SIDE_BLEND, 0.5 + SLICE_SIDE_BLEND, shareB) : 1;
  return { a, b, spread, count, weightA, first: weightA > 0 ? 0 : count, end: weightA < 1 ? 2 * count : count };
}

export interface FootprintSlice {
  /** The slice's centre, cells from the footprint's. */
  offset: [number, number];
  /** Its box (footprintBox of its sides), cells. */
  box: [number, number];
  /** Its share of the pixel. */
  weight: number;
}

/** Virtual slice s of the slicing (footprintSlicing). */
export function footprintSlice(sl: FootprintSlicing, s: number): FootprintSlice {
  const acrossA = s < sl.count;
  const k = acrossA ? s : s - sl.count;
  const t = sl.count > 1 ? (k + 0.5) / sl.count - 0.5 : 0;
  // The sliced side shrinks from whole (spread 0) to 1 / count of itself (spread 1).
  const h = 1 - (sl.spread * (sl.count - 1)) / sl.count;
  const cut = acrossA ? sl.a : sl.b;
  const ha = acrossA ? h : 1;
  const hb = acrossA ? 1 : h;
  return {
    offset: [t * sl.spread * cut[0], t * sl.spread * cut[1]],
    box: [Math.hypot(ha * sl.a[0], hb * sl.b[0]), Math.hypot(ha * sl.a[1], hb * sl.b[1])],
    weight: (acrossA ? sl.weightA : 1 - sl.weightA) / sl.count,
  };
}

/** A slice as a box in cells, [u0, v0, u1, v1], with its share of the pixel. */
export interface SliceBox {
  box: readonly [number, number, number, number];
  weight: number;
}

/** The slicing's slices as boxes about the footprint's centre (U, V), in cells. */
export function footprintSliceBoxes(sl: FootprintSlicing, U: number, V: number): SliceBox[] {
  const out: SliceBox[] = [];
  for (let s = sl.first; s < sl.end; s++) {
    const k = footprintSlice(sl, s);
    const u = U + k.offset[0];
    const v = V + k.offset[1];
    out.push({ box: [u - 0.5 * k.box[0], v - 0.5 * k.box[1], u + 0.5 * k.box[0], v + 0.5 * k.box[1]], weight: k.weight });
  }
  return out;
}

/** Share of [a0, a1] that lies in [b0, b1] (a range of zero length: 1 inside, 0 outside). */
export function rangeShare(a0: number, a1: number, b0: number, b1: number): number {
  if (!(a1 > a0)) return a0 >= b0 && a0 < b1 ? 1 : 0;
  return Math.max(Math.min(a1, b1) - Math.max(a0, b0), 0) / (a1 - a0);
}

/**
 * Yarn-level cells and strips along one axis: at most this many (the slices' bounding box rarely
 * spans more at those levels; the yarn level's cells then take the rest in proportion, and the
 * last strip reaches to the end).
 */
export const MAX_CELLS_SPANNED = 3;
export const MAX_STRIPS = MAX_CELLS_SPANNED;

/** Cells that [lo, hi] overlaps, 1 to MAX_CELLS_SPANNED. */
export function cellsSpanned(lo: number, hi: number): number {
  const i0 = Math.floor(lo);
  let n = 1;
  while (n < MAX_CELLS_SPANNED && hi > i0 + n) n++;
  return n;
}

/** Bounding box of the slices' boxes. */
export function boundingBox(slices: readonly SliceBox[]): [number, number, number, number] {
  const b: [number, number, number, number] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const sb of slices) {
    b[0] = Math.min(b[0], sb.box[0]);
    b[1] = Math.min(b[1], sb.box[1]);
    b[2] = Math.max(b[2], sb.box[2]);
    b[3] = Math.max(b[3], sb.box[3]);
  }
  return b;
}

/**
 * The slices' parts in a region of the footprint's box (a yarn-level cell, a strip), as one box:
 * their share of the pixel, and the box with the same mean and variance of u and of v as the
 * parts together (each part uniform), kept within the region. A yarn's across slope is linear in
 * the position across it, so its mean and variance over the parts are the box's. With `sat`, the
 * parts' warp coverage too (exact per part, weighted by the parts' shares).
 */
export function sliceParts(
  slices: readonly SliceBox[], region: readonly [number, number, number, number], table?: { sat: Uint32Array; W: number; H: number },
): { weight: number; box: [number, number, number, number]; warp: number } {
  let w = 0;
  let warp = 0;
  const m = [0, 0];
  const q = [0, 0];
  for (const sb of slices) {
    const share = sb.weight * rangeShare(sb.box[0], sb.box[2], region[0], region[2]) * rangeShare(sb.box[1], sb.box[3], region[1], region[3]);
    if (!(share > 0)) continue;
    const part = [0, 1].map((a) => {
      const lo = Math.max(sb.box[a], region[a]);
      return [lo, Math.max(Math.min(sb.box[a + 2], region[a + 2]), lo)];
    });
    w += share;
    // Moments about the region's corner (float32 in the GLSL: cells from the origin would cancel).
    part.forEach(([lo, hi], a) => {
      const c = 0.5 * (lo + hi) - region[a];
      m[a] += share * c;
      q[a] += share * (c * c + ((hi - lo) * (hi - lo)) / 12);
    });
    if (table) warp += share * warpCoverageInBox(table.sat, table.W, table.H, part[0][0], part[1][0], part[0][1], part[1][1]);
  }
  const box = [0, 0, 0, 0] as [number, number, number, number];
  [0, 1].forEach((a) => {
    const mean = m[a] / Math.max(w, 1e-30);
    const extent = region[a + 2] - region[a];
    const size = Math.min(Math.sqrt(12 * Math.max(q[a] / Math.max(w, 1e-30) - mean * mean, 0)), extent);
    const c = region[a] + Math.min(Math.max(mean, 0.5 * size), extent - 0.5 * size);
    box[a] = c - 0.5 * size;
    box[a + 2] = c + 0.5 * size;
  });
  return { weight: w, box, warp: warp / Math.max(w, 1e-30) };
}

/** Coverage-weighted mixture of the slices' sawtooth moments (one yarn type's cell-level entry). */
class SawMixture {
  w = 0;
  m = [0, 0];
  q = [0, 0];
  add(saws: BoxSaws, w: number): void {
    this.w += w;
    [saws.u, saws.v].forEach(([mean, variance], a) => {
      this.m[a] += w * mean;
      this.q[a] += w * (variance + mean * mean);
    });
  }
  saws(): BoxSaws {
    const w = Math.max(this.w, 1e-30);
    const axis = (a: number): [number, number] => {
      const mean = this.m[a] / w;
      return [mean, Math.max(this.q[a] / w - mean * mean, 0)];
    };
    return { u: axis(0), v: axis(1) };
  }
}

export function filteredPixel(params: FabricParams, uv: readonly [number, number], fp: Footprint, slices: number = SHEAR_SLICES): FilteredPixel {
  const f = prepareFabric(params);
  const p = params;
  const st = fabricStatistics(params);
  const tpu = f.threadsPerUnit;
  const U = uv[0] * tpu[0];
  const V = uv[1] * tpu[1];
  // The footprint's slices (footprintSlicing) follow the parallelogram; their bounding box is the
  // footprint's box when there is one slice (a sheared slice's box sticks out of it a little).
  // Each level's cells and strips take the slices' parts in them, merged into one entry each
  // (sliceParts), so a pixel has as many entries as with one box.
  const [su, sv] = footprintBox(tpu, fp);
  const sliceBoxes = footprintSliceBoxes(footprintSlicing(tpu, fp, slices), U, V);
  const outer = boundingBox(sliceBoxes);
  const yarns: FilteredYarn[] = [];
  // Three levels, by each slice's long and short sides: the yarn level while the long side is
  // under a cell, the strip level while only the short one is, the cell level beyond; the
  // slices' weights summed.
  let yarnLevel = 0;
  let cellWeight = 0;
  let stripWeight = 0;
  for (const sb of sliceBoxes) {
    const bu = sb.box[2] - sb.box[0];
    const bv = sb.box[3] - sb.box[1];
    const bL = smoothstep(CELL_LEVEL_START, CELL_LEVEL_END, Math.max(bu, bv));
    const bS = smoothstep(CELL_LEVEL_START, CELL_LEVEL_END, Math.min(bu, bv));
    yarnLevel += sb.weight * (1 - bL);
    stripWeight += sb.weight * bL * (1 - bS);
    cellWeight += sb.weight * bL * bS;
  }
  const aspect = stripAspect(su, sv);
  const toYarns = yarnSpanShare(outer);
  yarnLevel += toYarns * stripWeight;
  cellWeight += (1 - aspect) * (1 - toYarns) * stripWeight;
  stripWeight *= aspect * (1 - toYarns);
  const betaLong = 1 - yarnLevel;
  // Yarn level: the cells under the slices (at most MAX_CELLS_SPANNED a side); each is shaded with
  // its detail filtered over the slices' parts in it as one box, weighted by their share (the
  // box's exact overlap when there is one slice). (The GLSL loops over the cells and, in each, the
  // slices.)
  if (betaLong < 1) {
    const level = 1 - betaLong;
    if (!(su > 0 && sv > 0)) {
      // A footprint of zero size sits in one cell with weight one.
      yarns.push(filteredYarn(f, uv, 0, 0, level));
    } else {
      const i0 = Math.floor(outer[0]);
      const j0 = Math.floor(outer[1]);
      const cols = cellsSpanned(outer[0], outer[2]);
      const rows = cellsSpanned(outer[1], outer[3]);
      // The share of the slices in those cells (1 unless the slices span more than
      // MAX_CELLS_SPANNED cells a side): the cells take the rest in proportion.
      const inside = sliceParts(sliceBoxes, [outer[0], outer[1], Math.min(outer[2], i0 + cols), Math.min(outer[3], j0 + rows)]).weight;
      for (let c = 0; c < cols * rows; c++) {
        const ci = i0 + (c % cols);
        const cj = j0 + Math.floor(c / cols);
        const cell = sliceParts(sliceBoxes, [Math.max(outer[0], ci), Math.max(outer[1], cj), Math.min(outer[2], ci + 1), Math.min(outer[3], cj + 1)]);
        const [a0, b0, a1, b1] = cell.box;
        if (!(cell.weight > 0)) continue;
        yarns.push(filteredYarn(f, [(0.5 * (a0 + a1)) / tpu[0], (0.5 * (b0 + b1)) / tpu[1]], a1 - a0, b1 - b0, (level * cell.weight) / inside));
      }
    }
  }
  const box: [number, number, number, number] = [U - 0.5 * su, V - 0.5 * sv, U + 0.5 * su, V + 0.5 * sv];
  // Strip level: the strips run along the box's long axis.
  if (stripWeight > 0) yarns.push(...stripYarns(f, outer, su <= sv, stripWeight, sliceBoxes));
  // Cell level: warp and weft in their exact proportions over each slice, with the slice's end
  // yarns, gathered into one entry a type.
  if (cellWeight > 0) {
    const warpMix = new SawMixture();
    const weftMix = new SawMixture();
    for (const sb of sliceBoxes) {
      const [a0, b0, a1, b1] = sb.box;
      const c = warpCoverageInBox(st.sat, f.table.width, f.table.height, a0, b0, a1, b1);
      const sliceSaws = boxSaws(0.5 * (a0 + a1), 0.5 * (b0 + b1), a1 - a0, b1 - b0);
      warpMix.add(sliceSaws, sb.weight * cellWeight * c);
      weftMix.add(sliceSaws, sb.weight * cellWeight * (1 - c));
    }
    // The noise of the yarns under the whole footprint: warp ends along u, weft picks along v.
    const table = noisePrefixTable();
    const warpBrightness = boxYarnBrightness(table, p.noiseAmount, box[0], box[2], true);
    const weftBrightness = boxYarnBrightness(table, p.noiseAmount, box[1], box[3], false);
    if (warpMix.w > 0) yarns.push(stripYarn(f, true, false, 0, 0, warpBrightness, warpMix.w, warpMix.saws()));
    if (weftMix.w > 0) yarns.push(stripYarn(f, false, false, 0, 0, weftBrightness, weftMix.w, weftMix.saws()));
  }
  const exponents: [number, number] = [p.exponentAlong, p.exponentAcross];
  return { beta: cellWeight, exponents, yarns, lobes: yarns.flatMap(entryLobes) };
}

/**
 * Mean of the occlusion z = sqrt(1 - |slope|^2) over normals with mean z `zMean` and slope
 * variance `variance`, taken as sqrt(zMean^2 - variance) (the root of the mean square; exact when
 * the variance is zero).
 */
export function meanOcclusion(zMean: number, variance: number): number {
  return Math.sqrt(Math.max(zMean * zMean - variance, MIN_OCCLUSION * MIN_OCCLUSION));
}

/** erfc(x) for x >= 0 by Abramowitz and Stegun 7.1.26 (absolute error below 1.5e-7), as the GLSL twin computes it. */
export function erfcApprox(x: number): number {
  return erfcPoly(x) * Math.exp(-x * x);
}

/** erfc(x) exp(x^2) for x >= 0: 7.1.26's polynomial, its exponential left to the caller, who shares it. */
export function erfcPoly(x: number): number {
  const t = 1 / (1 + 0.3275911 * x);
  return ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t;
}

/**
 * Phi(b) - Phi(a) for a <= b, the standard normal's mass between them, without the cancellation
 * of a difference of two values near 1 when both are far out on one side (float32 on the GPU).
 */
export function normalMass(a: number, b: number): number {
  return normalMassExp(a, b, Math.exp(-0.5 * a * a), Math.exp(-0.5 * b * b));
}

/**
 * normalMass given ea = exp(-a^2 / 2) and eb = exp(-b^2 / 2) (uniformLobe needs them too): the
 * three cases take erfc at |a| and |b| alike, so two erfc serve all three, and a shader computes
 * no branch's erfc that it does not use.
 */
export function normalMassExp(a: number, b: number, ea: number, eb: number): number {
  const k = Math.SQRT1_2;
  const Ea = erfcPoly(Math.abs(a) * k) * ea;
  const Eb = erfcPoly(Math.abs(b) * k) * eb;
  if (a >= 0) return 0.5 * (Ea - Eb);
  if (b <= 0) return 0.5 * (Eb - Ea);
  return 1 - 0.5 * (Ea + Eb);
}

/**
 * At most this many lobes in a pixel, whatever the slicing: 3 x 3 yarn-level cells and 3 strips
 * with two entries each, and the cell level's two entries, each entry of up to two lobes (flat
 * part and crimp ramps).
 */
export const MAX_FILTERED_LOBES = 2 * (MAX_CELLS_SPANNED * MAX_CELLS_SPANNED + MAX_STRIPS * 2 + 2);

/** Upper bound of uniformLobe's ratio (reached on the shoulders of a wide spread, about 1.6). */
export const MAX_LOBE_RATIO = 4;

/**
 * The lobe convolved with the uniform spread of normals that the footprint averages, along one
 * axis of slope. The A&S lobe is close to a Gaussian of variance sigma2 = 1 / e in slope; the
 * normals are spread uniformly over [-h, h] about the mean normal, and H sits at offset x from it
 * (tangent of the angle). Returns:
 *  - ratio: the Gaussian convolved with the box, a difference of erfs,
 *      u(x) = [Phi((x + h) / sigma) - Phi((x - h) / sigma)] / (2 h),
 *    divided by the Gaussian-widened lobe that spreadExponent gives (variance sigma2 + h^2 / 3).
 *    Multiplying the widened D by it keeps the energy and gives the lobe the box's flat top (the
 *    widened Gaussian over-peaks by up to 1 / 0.72) and the narrow lobe's tails (the widened
 *    one's are far too wide for H beyond the spread's edge);
 *  - offset: where the lobe's light comes from, the normal offset weighted by the lobe (the mean
 *    of a Gaussian at x truncated to [-h, h]), at which the rest of the BRDF is evaluated: near x
 *    for a narrow lobe, near 0 for a broad one.
 * Both are exact (1 and 0) when h = 0.
 */
export function uniformLobe(x: number, sigma2: number, h: number): [ratio: number, offset: number] {
  if (h <= 1e-6) return [1, 0];
  const sigma = Math.sqrt(sigma2);
  const a = (-h - x) / sigma;
  const b = (h - x) / sigma;
  // Three exponentials: erfc's two, shared with the offset, and the widened Gaussian's.
  const ea = Math.exp(-0.5 * a * a);
  const eb = Math.exp(-0.5 * b * b);
  const Z = normalMassExp(a, b, ea, eb);
  const w = sigma2 + (h * h) / 3;
  const g = Math.exp((-0.5 * x * x) / w) / Math.sqrt(2 * Math.PI * w);
  const ratio = Math.min(Z / (2 * h) / Math.max(g, 1e-30), MAX_LOBE_RATIO);
  const offset = Z > 1e-9 ? x + (sigma * (ea - eb)) / (Math.sqrt(2 * Math.PI) * Z) : x;
  return [ratio, Math.min(Math.max(offset, -h), h)];
}

/**
 * The normal of a yarn whose across-yarn component is t (across) or whose along-yarn component is
 * t (not across), the other component being `other`.
 */
export function spreadNormal(warpUp: boolean, across: boolean, t: number, other: number): Vec3 {
  // The warp's across component is the cloth's x, the weft's is y.
  return warpUp === across ? perturbedNormal(t, other) : perturbedNormal(other, t);
}

/**
 * Clip [m - h, m + h] (of the component spreadNormal varies) to where the normal sees both wi and
 * wo, each zero found by one secant step between the ends; null when nothing is left.
 */
export function clipToHorizon(
  warpUp: boolean, across: boolean, other: number, m: number, h: number, wi: readonly number[], wo: readonly number[],
): [number, number] | null {
  let t0 = m - h;
  let t1 = m + h;
  for (const w of [wi, wo]) {
    const d0 = dot(spreadNormal(warpUp, across, t0, other), w);
    const d1 = dot(spreadNormal(warpUp, across, t1, other), w);
    if (d0 <= 0 && d1 <= 0) return null;
    if (d0 < 0) t0 += (t1 - t0) * (d0 / (d0 - d1));
    else if (d1 < 0) t1 = t0 + (t1 - t0) * (d0 / (d0 - d1));
  }
  return [t0, t1];
}

/**
 * Mean over a uniform spread [m - h, m + h] of the across-yarn normal component of Fd (N.wi),
 * where N sees both wi and wo, the along component fixed at `along`: the spread is first clipped
 * to the horizon (clipToHorizon), then integrated by 2-point Gauss-Legendre. Without the clip a
 * quadrature node beyond the horizon of a grazing view drops much of the light (measured: plain
 * weave seen 78 degrees from the normal came out 25 % dark with 2 x 2 plain nodes, 4 % with clips).
 */
/** Fd (N.wi) at the normal with across component t and along component `along`, 0 where N misses wi or wo. */
export function diffuseValue(warpUp: boolean, t: number, along: number, wi: readonly number[], wo: readonly number[], F0: number): number {
  const n = spreadNormal(warpUp, true, t, along);
  const NoL = dot(n, wi);
  const NoV = dot(n, wo);
  return NoL > 0 && NoV > 0 ? Fd_AshikhminShirley(F0, NoL, NoV) * NoL : 0;
}

/**
 * One path for every spread, the clipped one (where nothing clips it is plain Gauss-Legendre; an
 * earlier test for that case saved nothing in a shader, which runs both sides of a branch its
 * lanes disagree on). h = 0 takes the value at m (the rule's limit: share 2 of the empty range).
 */
export function diffuseAcross(warpUp: boolean, along: number, m: number, h: number, wi: readonly number[], wo: readonly number[], F0: number): number {
  const value = (t: number): number => diffuseValue(warpUp, t, along, wi, wo, F0);
  const range = clipToHorizon(warpUp, true, along, m, h, wi, wo);
  if (!range) return 0;
  const [t0, t1] = range;
  const c = 0.5 * (t0 + t1);
  const r = (0.5 * (t1 - t0)) / Math.sqrt(3);
  const share = h > 0 ? (t1 - t0) / h : 2;
  return 0.25 * (value(c - r) + value(c + r)) * share;
}

/**
 * Mean of diffuseAcross over the uniform spread along the yarn [mA - hA, mA + hA], clipped to the
 * horizon the same way (at the mean across component) and integrated by 2-point Gauss-Legendre:
 * the crimp tilts normals along the yarn about as far as the yarn curvature does across it. Where
 * no normal at the mean across component sees both directions, other across components may: the
 * along spread is then kept whole and each node's across clip finds what is seen (it returned 0
 * there; against brute force over 400 random spreads and directions the RMS fell from 1.34 to
 * 0.75 % of a typical diffuse value, the worst case from 21.6 to 6.6 %, docs/MODEL.md item 36).
 * Dropping the along clip instead (7 normals, not 13) was 3 to 7 % faster but darkened grazing
 * pixels where the crimp tilts the along nodes past the horizon (drape, plain, near: 588 pixels
 * about 15/255 darker, RMSE +16 %).
 */
export function diffuseSpread(warpUp: boolean, mA: number, hA: number, mX: number, hX: number, wi: readonly number[], wo: readonly number[], F0: number): number {
  const range = clipToHorizon(warpUp, false, mX, mA, hA, wi, wo) ?? [mA - hA, mA + hA];
  const [t0, t1] = range;
  const c = 0.5 * (t0 + t1);
  const r = (0.5 * (t1 - t0)) / Math.sqrt(3);
  const share = hA > 0 ? (t1 - t0) / hA : 2;
  return 0.25 * (diffuseAcross(warpUp, c - r, mX, hX, wi, wo, F0) + diffuseAcross(warpUp, c + r, mX, hX, wi, wo, F0)) * share;
}

/**
 * The specular of one lobe (white, cosine included) averaged over a distribution of normals with
 * mean N spread uniformly by half-widths hAlong and hAcross along and across the yarn: the
 * distribution D at the mean normal with exponents widened by the spreads (spreadExponent) and reshaped
 * by uniformLobe (sigma2: the lobe's own variances, 1 / exponent); the rest of the BRDF (the A&S
 * denominator's max(N.L, N.V), the cosine) at the normal the lobe's light comes from (at a
 * grazing view the mean normal's small N.V would overstate it by 40 %). What depends on the light
 * alone, Fresnel over 4 H.L, is the caller's (shadeFilteredPixel), as is the occlusion (the lobe's ks).
 */
export function specularFiltered(
  warpUp: boolean, N: Vec3, H: Vec3, hAlong: number, hAcross: number,
  sigma2: readonly [number, number], wi: readonly number[], wo: readonly number[],
): number {
  const NoH = dot(N, H);
  if (NoH <= 0) return 0;
  const { T, B } = yarnFrame(warpUp, N);
  const HoT = dot(H, T);
  const HoB = dot(H, B);
  const [rT, oT] = uniformLobe(HoT / NoH, sigma2[0], hAlong);
  const [rB, oB] = uniformLobe(HoB / NoH, sigma2[1], hAcross);
  const D = D_AshikhminShirley(NoH, HoT, HoB, spreadExponent(sigma2[0], hAlong), spreadExponent(sigma2[1], hAcross)) * rT * rB;
  const Nh = normalize([N[0] + oT * T[0] + oB * B[0], N[1] + oT * T[1] + oB * B[1], N[2] + oT * T[2] + oB * B[2]]);
  const NoL = dot(Nh, wi);
  const NoV = dot(Nh, wo);
  return NoL > 0 && NoV > 0 ? (D / Math.max(NoL, NoV)) * NoL : 0;
}

/**
 * The diffuse of a yarn type (white, cosine included) over the same spread: 2 x 2-point
 * Gauss-Legendre, clipped to the horizon (diffuseSpread). This also counts the normals that tilt
 * away from the light or the viewer, which a flat normal would not.
 */
export function diffuseFiltered(
  warpUp: boolean, slope: readonly [number, number], hAlong: number, hAcross: number,
  wi: readonly number[], wo: readonly number[], F0: number,
): number {
  const mA = warpUp ? slope[1] : slope[0];
  const mX = warpUp ? slope[0] : slope[1];
  return diffuseSpread(warpUp, mA, hAlong, mX, hAcross, wi, wo, F0);
}

/** One lobe under one light; specScale = F_Schlick(F0, H.L) / (4 H.L), the light's share of the specular. */
export function shadeLobe(
  l: FilteredLobe, H: Vec3, sigma2: readonly [number, number], specScale: number, F0: number, wi: readonly number[], wo: readonly number[],
): Vec3 {
  const spec = specularFiltered(l.warpUp, l.N, H, l.hAlong, l.hAcross, sigma2, wi, wo) * specScale;
  const diff = l.diffuse ? diffuseFiltered(l.warpUp, l.diffuseSlope, l.hDiffuse, l.hAcross, wi, wo, F0) : 0;
  return [l.kd[0] * diff + l.ks[0] * spec, l.kd[1] * diff + l.ks[1] * spec, l.kd[2] * diff + l.ks[2] * spec];
}

export function shadeFilteredPixel(fp: FilteredPixel, F0: number, wi: readonly number[], wo: readonly number[]): Vec3 {
  const out: Vec3 = [0, 0, 0];
  if (wi[2] <= 0 || wo[2] <= 0) return out;
  // What every lobe shares under this light.
  const H = normalize([wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]]);
  const HoL = dot(H, wi);
  const specScale = F_Schlick(F0, HoL) / (4 * Math.max(HoL, 1e-6));
  const sigma2: [number, number] = [1 / fp.exponents[0], 1 / fp.exponents[1]];
  for (const l of fp.lobes) {
    const r = shadeLobe(l, H, sigma2, specScale, F0, wi, wo);
    out[0] += r[0]; out[1] += r[1]; out[2] += r[2];
  }
  return out;
}

/** `slices`: the material's footprintSlices (footprintSlicing). */
export function evaluateFabricFiltered(params: FabricParams, q: FabricQuery, fp: Footprint, slices: number = SHEAR_SLICES): Vec3 {
  return shadeFilteredPixel(filteredPixel(params, q.uv, fp, slices), params.fresnelF0, q.wi, q.wo);
}
