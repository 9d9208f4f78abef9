// Weft's filters: yarn-dyed colours averaged over the footprint. Far away a pixel shows the
// area-weighted average of the threads on top, so a thread's colour counts by how much of the
// cloth it covers: an end by the share of its column's cells where the warp is up, a pick by the
// share of its row's where the weft is. Ends repeat the weave every W and the colour sequence
// every L, so the weighted colours repeat every lcm(W, L) ends (the combined repeat); their
// running sums over one combined repeat (colourTables, a texture on the GPU) give the exact
// weighted mean over any run of ends, whatever its width (boxYarnColours). The tables depend on
// the pattern's shares and the colours only: a colour change rebuilds them in O(lcm) without
// re-baking anything.
import { fadeWarp, prepareFabric, threadColour, type PreparedFabric } from '../fabric.ts';
import type { FabricParams } from '../params.ts';
import type { Vec3 } from '../vec3.ts';

/**
 * Longest combined repeat tabulated. Beyond it (a long sequence on a wide weave whose lengths
 * share no factor) the table runs over the sequence alone with every thread weighted alike,
 * which is exact for weaves whose every column (row) has the same share of warp (weft) on top.
 */
export const MAX_COLOUR_PERIOD = 16384;

/**
 * Running sums of one type's share-weighted colours over one combined repeat of `period` threads,
 * centred like the noise's (x - mean, so that they stay near zero and keep float32 precision):
 * entry k (k = 0..period) of `kd` is sum_{j < k} (share_j kd_j - meanKd), of `share`
 * sum_{j < k} (share_j - meanShare). Values are rounded to float32 as stored, and the sums are
 * taken from the stored values, so TS and GLSL see one table.
 */
export interface ColourPrefix {
  period: number;
  meanKd: Vec3;
  meanKs: Vec3;
  meanShare: number;
  /** 3 (period + 1) floats: kd, ks sums; 1 (period + 1): share sums. */
  kd: Float32Array;
  ks: Float32Array;
  share: Float32Array;
}

export interface ColourTables {
  warp: ColourPrefix;
  weft: ColourPrefix;
}

function gcd(a: number, b: number): number {
  return b === 0 ? a : gcd(b, a % b);
}

/** The combined repeat of a sequence of `n` threads over a weave of `cells` (MAX_COLOUR_PERIOD bounds it: then n). */
export function colourPeriod(n: number, cells: number): number {
  const l = (n / gcd(n, cells)) * cells;
  return l <= MAX_COLOUR_PERIOD ? l : n;
}

/** Share of each column's cells with the warp up (warp), or of each row's with the weft up. */
function lineShares(f: PreparedFabric, warp: boolean): number[] {
  const { width: W, height: H, texels } = f.table;
  const n = warp ? W : H;
  const out: number[] = [];
  for (let a = 0; a < n; a++) {
    let up = 0;
    const m = warp ? H : W;
    for (let b = 0; b < m; b++) {
      const cell = warp ? b * W + a : a * W + b;
      if ((texels[cell * 4] === 1) === warp) up++;
    }
    out.push(up / m);
  }
  return out;
}

function buildPrefix(f: PreparedFabric, warp: boolean): ColourPrefix {
  const t = warp ? f.warpThreads : f.weftThreads;
  const n = t.kd.length;
  const cells = warp ? f.table.width : f.table.height;
  const period = colourPeriod(n, cells);
  const tabulated = period === (n / gcd(n, cells)) * cells;
  const shares = lineShares(f, warp);
  const share = (k: number) => (tabulated ? shares[k % cells] : 1);
  const meanKd: Vec3 = [0, 0, 0];
  const meanKs: Vec3 = [0, 0, 0];
  let meanShare = 0;
  for (let k = 0; k < period; k++) {
    const s = share(k);
    for (let c = 0; c < 3; c++) {
      meanKd[c] += (s * t.kd[k % n][c]) / period;
      meanKs[c] += (s * t.ks[k % n][c]) / period;
    }
    meanShare += s / period;
  }
  const m = { kd: meanKd.map(Math.fround) as Vec3, ks: meanKs.map(Math.fround) as Vec3, share: Math.fround(meanShare) };
  const kd = new Float32Array(3 * (period + 1));
  const ks = new Float32Array(3 * (period + 1));
  const sh = new Float32Array(period + 1);
  for (let k = 0; k < period; k++) {
    const s = share(k);
    for (let c = 0; c < 3; c++) {
      kd[3 * (k + 1) + c] = kd[3 * k + c] + (s * t.kd[k % n][c] - m.kd[c]);
      ks[3 * (k + 1) + c] = ks[3 * k + c] + (s * t.ks[k % n][c] - m.ks[c]);
    }
    sh[k + 1] = sh[k] + (s - m.share);
  }
  return { period, meanKd: m.kd, meanKs: m.ks, meanShare: m.share, kd, ks, share: sh };
}

const tablesCache = new WeakMap<FabricParams, ColourTables>();

/** The fabric's colour tables, cached per parameter object (the back's from fabricBack(params)). */
export function colourTables(params: FabricParams): ColourTables {
  let t = tablesCache.get(params);
  if (!t) {
    const f = prepareFabric(params);
    t = { warp: buildPrefix(f, true), weft: buildPrefix(f, false) };
    tablesCache.set(params, t);
  }
  return t;
}

/**
 * Integral of the centred sums over [0, x] threads (x may be any real): the running sum at
 * floor(x), whole repeats folded in, plus the part thread linearly. Channel c of `data` with
 * `stride` floats an entry.
 */
function centredIntegral(data: Float32Array, stride: number, c: number, period: number, x: number): number {
  const k = Math.floor(x);
  const q = Math.floor(k / period);
  const r = k - q * period;
  const at = (i: number) => data[i * stride + c];
  return q * at(period) + at(r) + (x - k) * (at(r + 1) - at(r));
}

/**
 * The mean colours of one type's threads under [lo, hi) (threads, thread i covering [i, i + 1)),
 * each weighted by its overlap and by its line's share of the type on top: what the footprint
 * shows of that type, exactly, for a footprint as tall as whole repeats across the threads. A run
 * whose threads never show on top (shares 0) takes the colour of the thread at its middle.
 */
export function boxYarnColours(f: PreparedFabric, lo: number, hi: number, warp: boolean): { kd: Vec3; ks: Vec3 } {
  const mid = threadColour(f, warp, Math.floor(0.5 * (lo + hi)));
  const len = hi - lo;
  if (!(len > 1e-6)) return mid;
  const p = colourTables(f.params)[warp ? 'warp' : 'weft'];
  const P = p.period;
  const shareSum = centredIntegral(p.share, 1, 0, P, hi) - centredIntegral(p.share, 1, 0, P, lo) + len * p.meanShare;
  if (!(shareSum > 1e-4 * len)) return mid;
  const avg = (data: Float32Array, mean: Vec3): Vec3 => {
    const out: Vec3 = [0, 0, 0];
    // A mean of colours is never negative; the centred sums' cancellation can leave a colour that
    // is 0 a hair below it (far from the origin), which the floor takes back to 0.
    for (let c = 0; c < 3; c++) out[c] = Math.max((centredIntegral(data, 3, c, P, hi) - centredIntegral(data, 3, c, P, lo) + len * mean[c]) / shareSum, 0);
    return out;
  };
  const kd = avg(p.kd, p.meanKd);
  return { kd: warp ? fadeWarp(f, kd) : kd, ks: avg(p.ks, p.meanKs) };
}

/** Width of the thread-colour texture, read as one long row of RGBA texels (threadColourTable). */
export const THREAD_COLOUR_TABLE_WIDTH = 1024;

/**
 * Everything the shader reads of the yarn-dyed colours, as RGBA32F texels in one long row:
 * each end's diffuse (rgb) and specular (two texels a thread), then each pick's; then for the face
 * and for the back (fabricBack), the warp's and the weft's ColourPrefix: a header (meanKd, meanShare),
 * (meanKs, 0), and for k = 0..period the sums (kd, share), (ks, 0). The GLSL finds each part from
 * the uniforms threadColourCounts and colourPeriods (the back's periods are the face's).
 */
export function threadColourTable(params: FabricParams, back: FabricParams): { data: Float32Array; width: number; height: number } {
  const f = prepareFabric(params);
  const parts: number[][] = [];
  for (const t of [f.warpThreads, f.weftThreads]) {
    t.kd.forEach((kd, i) => parts.push([...kd, 0], [...t.ks[i], 0]));
  }
  for (const side of [colourTables(params), colourTables(back)]) {
    for (const p of [side.warp, side.weft]) {
      parts.push([...p.meanKd, p.meanShare], [...p.meanKs, 0]);
      for (let k = 0; k <= p.period; k++) {
        parts.push([p.kd[3 * k], p.kd[3 * k + 1], p.kd[3 * k + 2], p.share[k]], [p.ks[3 * k], p.ks[3 * k + 1], p.ks[3 * k + 2], 0]);
      }
    }
  }
  const width = THREAD_COLOUR_TABLE_WIDTH;
  const height = Math.max(1, Math.ceil(parts.length / width));
  const data = new Float32Array(width * height * 4);
  parts.forEach((t, i) => data.set(t, i * 4));
  return { data, width, height };
}
