// Weave lookup: which yarn is on top at a uv, and where on its float the point lies.
// Seed paper section 3.3 (alternating anisotropy between warp and weft cells) and the yarn-space
// offsets sigma^u, sigma^v of eqs. 3-4.
import type { WeavePattern } from './params.ts';

/**
 * Per-cell table derived from a pattern, exactly what the GPU pattern texture holds (one RGBA16UI
 * texel a cell): [warpUp, floatStart, floatLength, endless].
 * A float is the run of consecutive cells where the same yarn stays on top: along the column
 * (v) for warp-up cells, along the row (u) for weft-up cells. floatStart counts the cells
 * from the float's first cell to this one; floatLength is the run's length in cells; endless is 1
 * when the yarn stays on top through the whole repeat (its float has no ends).
 */
export interface WeaveTable {
  width: number;
  height: number;
  /** width * height * 4 entries, cell (i, j) at (j * width + i) * 4. */
  texels: Uint16Array;
}

export function patternSize(pattern: WeavePattern): { width: number; height: number } {
  return { width: pattern.rows[0].length, height: pattern.rows.length };
}

export function buildWeaveTable(pattern: WeavePattern): WeaveTable {
  const { width: W, height: H } = patternSize(pattern);
  const up = (i: number, j: number) => pattern.rows[((j % H) + H) % H][((i % W) + W) % W] === 1;
  const texels = new Uint16Array(W * H * 4);
  for (let j = 0; j < H; j++) {
    for (let i = 0; i < W; i++) {
      const warp = up(i, j);
      // Walk back to the float's start and forward to its end along the yarn's own direction.
      // A yarn that stays on top through the whole repeat has a float as long as the repeat; we
      // then start it at cell 0 (the seam is where its sigma wraps).
      const n = warp ? H : W;
      const same = (k: number) => (warp ? up(i, j + k) : !up(i + k, j));
      let back = 0;
      while (back < n - 1 && same(-(back + 1))) back++;
      let fwd = 0;
      while (fwd < n - 1 && same(fwd + 1)) fwd++;
      let start = back;
      let length = back + fwd + 1;
      const endless = length >= 2 * n - 1;
      if (endless) {
        length = n;
        start = warp ? j : i;
      }
      const o = (j * W + i) * 4;
      texels[o] = warp ? 1 : 0;
      texels[o + 1] = start;
      texels[o + 2] = length;
      texels[o + 3] = endless ? 1 : 0;
    }
  }
  return { width: W, height: H, texels };
}

/** What the weave says about one point of the cloth. */
export interface WeaveSample {
  /** true: the warp yarn (running along v) is on top; false: the weft yarn (along u). */
  warpUp: boolean;
  /** The yarn's global index: the end (warp) or pick (weft) number, not wrapped by the repeat. */
  yarnIndex: number;
  /** Position along the float, in [-1, 1] from its start to its end (the seed's sigma along the yarn). */
  sigmaAlong: number;
  /** Position across the yarn, in [-1, 1] from one edge to the other (the seed's sigma across). */
  sigmaAcross: number;
  /**
   * Position along the yarn within the cell, in [0, 1) (the seed's u_w or v_w in thread units,
   * taken modulo one thread: the fibre phase N_xi * u_w repeats every thread for whole N_xi, and
   * a cell-local value keeps float32 precision on huge uvs).
   */
  alongCoord: number;
  /** Length of the float in cells. */
  floatLength: number;
  /** The yarn stays on top through the whole repeat: its float has no ends. */
  floatEndless: boolean;
}

/**
 * How far from the uv origin the shader's weave lookup stays exact to THREAD_COORDINATE_TOLERANCE:
 * the largest |uv * threadsPerUnit| (threads from the origin) at which its float32 thread
 * coordinate U = uv * threadsPerUnit, rounded to nearest, is within the tolerance of the exact
 * product at the same float32 uv. Its rounding error is at most half an ulp of U, 2^-24 |U|, so
 * 2^14 threads keep it within 2^-10 of a thread; beyond, the error doubles with every doubling of
 * U, and past 2^24 threads U has no fraction left (every point of a cell shades alike). The
 * presets weave 600 to 2000 threads a uv unit: |uv| up to 8 to 27. A mesh whose uvs lie further
 * out loses as much again in its own float32 uvs and their interpolation, and needs its uvs
 * moved towards the origin by whole repeats (docs/MODEL.md, "Precision far from the uv origin").
 */
export const FLOAT32_THREAD_COORDINATE_LIMIT = 2 ** 14;
/** The thread-coordinate error that FLOAT32_THREAD_COORDINATE_LIMIT keeps to, in threads. */
export const THREAD_COORDINATE_TOLERANCE = 2 ** -10;

/**
 * Weave lookup at texture coordinate uv. `threadsPerUnit` = [ends per UV unit along u,
 * picks per UV unit along v]. Cell (i, j) holds end i and pick j; within the cell, u runs across
 * the warp yarn and along the weft yarn.
 */
export function weaveLookup(table: WeaveTable, threadsPerUnit: readonly [number, number], uv: readonly [number, number]): WeaveSample {
  const U = uv[0] * threadsPerUnit[0];
  const V = uv[1] * threadsPerUnit[1];
  const end = Math.floor(U);
  const pick = Math.floor(V);
  const fu = U - end;
  const fv = V - pick;
  const i = ((end % table.width) + table.width) % table.width;
  const j = ((pick % table.height) + table.height) % table.height;
  const o = (j * table.width + i) * 4;
  const warpUp = table.texels[o] === 1;
  const floatStart = table.texels[o + 1];
  const floatLength = table.texels[o + 2];
  const along = warpUp ? fv : fu;
  const across = warpUp ? fu : fv;
  return {
    warpUp,
    yarnIndex: warpUp ? end : pick,
    sigmaAlong: (2 * (floatStart + along)) / floatLength - 1,
    sigmaAcross: 2 * across - 1,
    alongCoord: along,
    floatLength,
    floatEndless: table.texels[o + 3] === 1,
  };
}

/**
 * The pattern seen from the back of the cloth, at the same (u, v): where the warp is on top of
 * the face, the weft is on top of the back, so every cell flips. (Seen from behind, the cloth is
 * mirrored; the shading frame on back faces is mirrored with it, see docs/MODEL.md, "Back faces".)
 * A warp-faced 3/1 twill (denim's face) becomes a weft-faced 1/3 twill.
 */
export function backPattern(pattern: WeavePattern): WeavePattern {
  return { rows: pattern.rows.map((row) => row.map((c) => (c === 1 ? 0 : 1))) };
}

/** Share of the repeat's cells where the warp is on top. */
export function warpCoverage(pattern: WeavePattern): number {
  let n = 0;
  let warp = 0;
  for (const row of pattern.rows) for (const c of row) { n++; warp += c; }
  return warp / n;
}
