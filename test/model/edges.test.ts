// Numerics at the edges on the float64 reference (the GPU's side is test/three/edges.test.ts):
// light and view on the horizon (z exactly 0, -0) and below it give exactly zero in every mode;
// grazing ones (z down to 1e-12) give finite values no larger than the lit ones nearby allow;
// the exponents at both ends of their declared range keep the A&S lobe finite, its peak at the
// normalisation's value; uvs in the thousands shade as near the origin, where the look repeats;
// and the shader's float32 thread-coordinate bound (FLOAT32_THREAD_COORDINATE_LIMIT) follows
// from round-to-nearest, emulated here with Math.fround.
import { describe, expect, it } from 'vitest';
import {
  aaModes, D_AshikhminShirley, evaluateFabric, evaluateFabricMode, FLOAT32_THREAD_COORDINATE_LIMIT, parameterSpecs, presets, THREAD_COORDINATE_TOLERANCE,
  type FabricParams, type Footprint, type Vec3,
} from '../../src/model/index.ts';

/** Points inside cells and off the fibre sawtooth's jumps, for presets' densities near 1000 threads a uv unit. */
const UVS: readonly [number, number][] = [
  [0.01234, 0.02345],
  [0.3141, 0.2718],
  [0.777, 0.555],
];

const footprint = (p: FabricParams): Footprint => ({ dUVdx: [2.5 / p.threadsPerUnitU, 0.4 / p.threadsPerUnitV], dUVdy: [-0.3 / p.threadsPerUnitU, 1.7 / p.threadsPerUnitV] });

/** A unit direction at `z` above the cloth (negative: below), azimuth `phiDeg`. */
function at(z: number, phiDeg: number): Vec3 {
  const s = Math.sqrt(Math.max(1 - z * z, 0));
  const p = (phiDeg * Math.PI) / 180;
  return [s * Math.cos(p), s * Math.sin(p), z];
}

const LIT: readonly Vec3[] = [[0, 0, 1], at(0.7, 30), at(0.3, 200)];
const HORIZON: readonly Vec3[] = [at(0, 0), [0, 1, -0], at(-1e-9, 90), at(-0.5, 45), [0, 0, -1]];
const GRAZING: readonly Vec3[] = [at(1e-3, 10), at(1e-6, 100), at(1e-12, 250)];

describe('light and view at the horizon and below it', () => {
  it.each(aaModes)('%s: exactly zero when either is on the horizon or below it, on the face and the back', (mode) => {
    for (const name of ['denim', 'tartan'] as const) {
      const p = presets[name];
      for (const uv of UVS) {
        for (const below of HORIZON) {
          for (const other of [...LIT, ...HORIZON]) {
            for (const back of [false, true]) {
              const ctx = { footprint: footprint(p), back };
              expect(evaluateFabricMode(mode, p, { uv, wi: below, wo: other }, ctx), `${name} wi ${below} wo ${other}`).toEqual([0, 0, 0]);
              expect(evaluateFabricMode(mode, p, { uv, wi: other, wo: below }, ctx), `${name} wi ${other} wo ${below}`).toEqual([0, 0, 0]);
            }
          }
        }
      }
    }
  });

  it.each(aaModes)('%s: finite and bounded when grazing, down to z = 1e-12', (mode) => {
    const p = presets.denim;
    const ctx = { footprint: footprint(p) };
    for (const uv of UVS) {
      // The largest value with a lit direction bounds what a grazing one may reach: A&S's
      // max(NoL, NoV) keeps the specular from growing as either direction falls to the horizon.
      let litMax = 0;
      for (const wi of LIT) for (const wo of LIT) litMax = Math.max(litMax, ...evaluateFabricMode(mode, p, { uv, wi, wo }, ctx));
      for (const g of GRAZING) {
        for (const other of [...LIT, ...GRAZING]) {
          for (const q of [{ uv, wi: g, wo: other }, { uv, wi: other, wo: g }]) {
            const v = evaluateFabricMode(mode, p, q, ctx);
            expect(v.every((x) => Number.isFinite(x) && x >= 0), JSON.stringify(q)).toBe(true);
            expect(Math.max(...v), JSON.stringify(q)).toBeLessThan(20 * litMax + 1e-9);
          }
        }
      }
    }
  });
});

describe('exponents at both ends of their range', () => {
  const along = parameterSpecs.exponentAlong;
  const across = parameterSpecs.exponentAcross;
  const pairs: [number, number][] = [[along.min, across.min], [along.min, across.max], [along.max, across.min], [along.max, across.max]];

  it("the lobe's peak is its normalisation, sqrt((nu + 1)(nv + 1)) / (2 pi), and it is finite everywhere", () => {
    const bad: string[] = [];
    for (const [nu, nv] of pairs) {
      expect(D_AshikhminShirley(1, 0, 0, nu, nv)).toBeCloseTo(Math.sqrt((nu + 1) * (nv + 1)) / (2 * Math.PI), 9);
      for (let k = 0; k <= 2000; k++) {
        // Half vectors from the normal to the horizon, near the peak on a log scale.
        const theta = k === 0 ? 0 : (Math.PI / 2) * Math.pow(10, -7 + (7 * k) / 2000);
        for (const phi of [0, 0.4, Math.PI / 2]) {
          const s = Math.sin(theta);
          const d = D_AshikhminShirley(Math.cos(theta), s * Math.cos(phi), s * Math.sin(phi), nu, nv);
          if (!(Number.isFinite(d) && d >= 0)) bad.push(`${nu}/${nv} theta ${theta} phi ${phi}: ${d}`);
        }
      }
    }
    expect(bad).toEqual([]);
  });

  it.each(aaModes)('%s: the fabric shades to finite, non-negative values', (mode) => {
    for (const [exponentAlong, exponentAcross] of pairs) {
      const p = { ...presets.denim, exponentAlong, exponentAcross };
      const ctx = { footprint: footprint(p) };
      for (const uv of UVS) {
        for (const wi of [...LIT, ...GRAZING]) {
          for (const wo of [...LIT, ...GRAZING, wi]) {
            const v = evaluateFabricMode(mode, p, { uv, wi, wo }, ctx);
            expect(v.every((x) => Number.isFinite(x) && x >= 0), `${exponentAlong}/${exponentAcross} wi ${wi} wo ${wo}`).toBe(true);
          }
        }
      }
    }
  });
});

describe('uvs far from the origin', () => {
  it('shade in float64 as near the origin, where the look repeats (no noise, no colour plan)', () => {
    for (const name of ['denim', 'satin5', 'houndstooth'] as const) {
      const p: FabricParams = { ...presets[name], noiseAmount: 0, warpColours: [], weftColours: [] };
      const W = p.pattern.rows[0]!.length;
      const H = p.pattern.rows.length;
      for (const far of [1000, 4096]) {
        // A whole number of repeats nearest `far` uv units.
        const shift: [number, number] = [(Math.round((far * p.threadsPerUnitU) / W) * W) / p.threadsPerUnitU, (Math.round((far * p.threadsPerUnitV) / H) * H) / p.threadsPerUnitV];
        for (const uv of UVS) {
          const q = { uv, wi: LIT[1]!, wo: LIT[2]! };
          const near = evaluateFabric(p, q);
          const farValue = evaluateFabric(p, { ...q, uv: [uv[0] + shift[0], uv[1] + shift[1]] });
          for (let c = 0; c < 3; c++) expect(Math.abs(farValue[c]! - near[c]!), `${name} +${far}`).toBeLessThanOrEqual(1e-6 * near[c]! + 1e-12);
        }
      }
    }
  });

  it(`float32 rounding of U = uv * threads keeps within ${THREAD_COORDINATE_TOLERANCE} of a thread up to ${FLOAT32_THREAD_COORDINATE_LIMIT} threads, and no further`, () => {
    let worstInside = 0;
    let worstBeyond = 0;
    for (let k = 0; k < 20000; k++) {
      // Thread coordinates from 1 to 2^16 on a log scale, at a density of 1000.
      const U = Math.pow(2, 16 * ((k + 0.5) / 20000));
      const uv = Math.fround(U / 1000);
      const exact = uv * 1000;
      const gpu = Math.fround(uv * Math.fround(1000));
      const err = Math.abs(gpu - exact);
      if (exact <= FLOAT32_THREAD_COORDINATE_LIMIT) worstInside = Math.max(worstInside, err);
      else if (exact > 2 * FLOAT32_THREAD_COORDINATE_LIMIT) worstBeyond = Math.max(worstBeyond, err);
    }
    expect(worstInside).toBeLessThanOrEqual(THREAD_COORDINATE_TOLERANCE);
    // The bound (2^-24 |U|) is within a factor of two of the worst case: two octaves on, the
    // error is past the tolerance.
    expect(worstBeyond).toBeGreaterThan(THREAD_COORDINATE_TOLERANCE);
  });
});
