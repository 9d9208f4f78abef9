// Numerics at the edges on the GPU (the reference's side is test/model/edges.test.ts): random
// valid parameter sets from their declared ranges (test/helpers/paramArbitraries.ts) render
// through the material to finite, non-negative pixels, from normal to grazing and behind the
// cloth; grazing and below-horizon light and view give exactly the reference's zeros in the GLSL;
// the exponents at both ends of their range match the reference; the float32 thread coordinate
// far from the uv origin stays within the bound the model declares
// (FLOAT32_THREAD_COORDINATE_LIMIT); and degenerate tangents (zero, along the normal, not finite),
// uv triangles of zero area and uvs in the thousands render without a NaN. three's
// computeTangents on such a mesh is checked in Node. One browser for the whole file, every part
// one page call of many jobs.
import fc from 'fast-check';
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import {
  defaultParams, evaluateFabric, FLOAT32_THREAD_COORDINATE_LIMIT, parameterSpecs, presets, THREAD_COORDINATE_TOLERANCE,
  type FabricParams,
} from '../../src/model/index.ts';
import type { EdgeFrameJob, EdgeMeshJson, EdgeProbeCase, EdgeProbeJob } from '../../src/cli/page/edges-api.ts';
import type { Harness } from '../../src/cli/harness.ts';
import { ABS_TOL, casesFor, REL_TOL, useHarness } from '../helpers/parity.ts';
import { validParams } from '../helpers/paramArbitraries.ts';
import { rng } from '../helpers/rng.ts';

const harness = useHarness();

const UNFILTERED = 'return evaluateFabric(fabric, fabricWeave, uv, wi, wo);';
/** The weave sample's cell coordinates (fu, fv) and the yarn's index, as the shader's weave lookup has them. */
const CELL_COORDINATES = `WeaveSample s = weaveLookup(fabricWeave, fabric.threadsPerUnit, uv);
float across = 0.5 * (s.sigmaAcross + 1.0);
return s.warpUp ? vec3(across, s.alongCoord, float(s.yarnIndex)) : vec3(s.alongCoord, across, float(s.yarnIndex));`;

async function probeBatch(h: Harness, jobs: EdgeProbeJob[]): Promise<number[][]> {
  return h.page.evaluate((j) => window.weftEdges!.probeBatch(j), jobs);
}

const f32 = (v: readonly number[]) => v.map(Math.fround);

/** Directions: normal, oblique, grazing (z 1e-3, 1e-6), on the horizon (z 0 and -0) and below it; float32. */
const EDGE_DIRECTIONS: [number, number, number][] = [
  [0, 0, 1],
  [0.6, 0, 0.8],
  [0, -0.8, 0.6],
  [Math.sqrt(1 - 1e-6), 0, 1e-3],
  [0, Math.sqrt(1 - 1e-12), 1e-6],
  [1, 0, 0],
  [0, 1, -0],
  [0.6, 0, -0.8],
  [0, 0, -1],
].map((d) => f32(d) as [number, number, number]);

/** Every pair of EDGE_DIRECTIONS at each uv, with a footprint of a few cells (the filtered modes'). */
function edgeCases(p: FabricParams, uvs: readonly [number, number][]): EdgeProbeCase[] {
  const cases: EdgeProbeCase[] = [];
  const du = 3 / p.threadsPerUnitU;
  const dv = 2 / p.threadsPerUnitV;
  for (const uv of uvs) {
    for (const wi of EDGE_DIRECTIONS) {
      for (const wo of EDGE_DIRECTIONS) cases.push({ uv: f32(uv) as [number, number], wi, wo, dUVdx: f32([du, 0.2 * dv]) as [number, number], dUVdy: f32([-0.3 * du, dv]) as [number, number] });
    }
  }
  return cases;
}

/** A unit quad in the xy plane facing +z, corners (-0.5, -0.5) to (0.5, 0.5) counter-clockwise. */
function quad(uv: number[], tangent?: number[]): EdgeMeshJson {
  return {
    position: [-0.5, -0.5, 0, 0.5, -0.5, 0, 0.5, 0.5, 0, -0.5, 0.5, 0],
    normal: [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1],
    uv,
    ...(tangent ? { tangent } : {}),
    index: [0, 1, 2, 0, 2, 3],
  };
}
const QUAD_UV = [0, 0, 1, 0, 1, 1, 0, 1];
const each = (t: number[]) => [...t, ...t, ...t, ...t];

describe('numerics at the edges on the GPU', () => {
  it('random valid parameter sets render to finite, non-negative pixels, from normal to grazing and behind the cloth', async () => {
    const sets = fc.sample(validParams, { numRuns: 12, seed: 0x9e3 });
    // The quad's uvs span 0..1: at the largest densities, 20000 threads across 24 pixels.
    const views: { eye: [number, number, number]; light: [number, number, number] }[] = [
      { eye: [0.4, -1.2, 0.9], light: [0.3, 0.4, 1] },
      { eye: [0, -1.2, 0.15], light: [0.2, 1, 0.01] },
      { eye: [0.3, -0.5, -1.5], light: [0.3, 0.4, 1] },
    ];
    const frames: EdgeFrameJob[] = sets.flatMap((p) =>
      (['none', 'analytic'] as const).flatMap((aaMode) => views.map((v) => ({ fabric: p, aaMode, mesh: quad(QUAD_UV), eye: v.eye, light: v.light, size: 24 }))),
    );
    const rendered = await harness().page.evaluate((f) => window.weftEdges!.renderFrames(f), frames);
    const bad = rendered.flatMap((r, k) =>
      r.nonFinite > 0 || r.covered < 10 || r.minChannel < 0 ? [`set ${Math.floor(k / 6)} ${frames[k]!.aaMode} eye ${frames[k]!.eye}: ${JSON.stringify(r)}`] : [],
    );
    expect(bad).toEqual([]);
    expect(harness().errors).toEqual([]);
  });

  it('grazing and below-horizon light and view: exactly the reference zeros, the reference elsewhere', async () => {
    const names = ['denim', 'tartan'] as const;
    const jobs: EdgeProbeJob[] = names.map((name) => {
      const p = presets[name];
      // Points away from cell edges and fibre-sawtooth jumps, where float32 may fall on the other side.
      const uvs = casesFor(p, 17).slice(0, 12).filter((c) => c.uv[0] < 5).map((c) => c.uv);
      return { fabric: p, cases: edgeCases(p, uvs), body: UNFILTERED };
    });
    const probed = await probeBatch(harness(), jobs);
    let lit = 0;
    const bad: string[] = [];
    jobs.forEach((job, j) => {
      const p = presets[names[j]!];
      job.cases.forEach((c, k) => {
        const gpu = probed[j]!.slice(3 * k, 3 * k + 3);
        const ref = evaluateFabric(p, c);
        const horizon = !(c.wi[2] > 0) || !(c.wo[2] > 0);
        if (horizon) {
          if (!gpu.every((x) => x === 0) || !ref.every((x) => x === 0)) bad.push(`${names[j]} below the horizon ${JSON.stringify(c)}: GPU ${gpu}, reference ${ref}`);
          return;
        }
        // Grazing (z down to 1e-6): the same float32 tolerance as the parity tests.
        for (let ch = 0; ch < 3; ch++) {
          if (!(Math.abs(gpu[ch]! - ref[ch]!) <= REL_TOL * Math.abs(ref[ch]!) + ABS_TOL)) bad.push(`${names[j]} ${JSON.stringify(c)} channel ${ch}: GPU ${gpu[ch]}, reference ${ref[ch]}`);
          if (ref[ch]! > 1e-4) lit++;
        }
      });
    });
    expect(bad.slice(0, 4), `${bad.length} bad values`).toEqual([]);
    expect(lit).toBeGreaterThan(100);
  });

  it('exponents at both ends of their range match the reference', async () => {
    const along = parameterSpecs.exponentAlong;
    const across = parameterSpecs.exponentAcross;
    const pairs: [number, number][] = [[along.min, across.min], [along.min, across.max], [along.max, across.min], [along.max, across.max]];
    const sets = pairs.map(([exponentAlong, exponentAcross]) => ({ ...presets.denim, exponentAlong, exponentAcross }));
    const caseSets = sets.map((p, k) => casesFor(p, 31 + k).filter((c) => c.uv[0] < 5).slice(0, 512));
    const probed = await probeBatch(harness(), sets.map((p, k) => ({ fabric: p, cases: caseSets[k]!, body: UNFILTERED })));
    const worst: number[] = [];
    sets.forEach((p, k) => {
      let w = 0;
      caseSets[k]!.forEach((c, i) => {
        const ref = evaluateFabric(p, c);
        for (let ch = 0; ch < 3; ch++) {
          const g = probed[k]![3 * i + ch]!;
          expect(Number.isFinite(g)).toBe(true);
          w = Math.max(w, Math.abs(g - ref[ch]!) / (Math.abs(ref[ch]!) + ABS_TOL / REL_TOL));
        }
      });
      worst.push(w);
    });
    console.info(`exponents ${pairs.map((e, k) => `${e.join('/')}: ${worst[k]!.toExponential(2)}`).join(', ')} (worst relative error)`);
    // The parity tests' tolerance holds at both ends too.
    for (const w of worst) expect(w).toBeLessThan(REL_TOL);
  });

  it(`the float32 thread coordinate stays within ${THREAD_COORDINATE_TOLERANCE} of a thread up to ${FLOAT32_THREAD_COORDINATE_LIMIT} threads from the uv origin`, async () => {
    // The range's ends and the presets' coarsest and finest.
    const presetDensities = Object.values(presets).map((p) => p.threadsPerUnitU);
    const densities = [parameterSpecs.threadsPerUnitU.min, Math.min(...presetDensities), Math.max(...presetDensities), parameterSpecs.threadsPerUnitU.max];
    const offsets = [0, 1, 10, 100, 1000, 4096];
    const r = rng(7);
    const jobs: EdgeProbeJob[] = densities.map((t) => {
      const p = { ...defaultParams(), threadsPerUnitU: t, threadsPerUnitV: t };
      const cases: EdgeProbeCase[] = [];
      for (const offset of offsets) for (let k = 0; k < 48; k++) cases.push({ uv: f32([offset + r(), offset + r()]) as [number, number], wi: [0, 0, 1], wo: [0, 0, 1] });
      return { fabric: p, cases, body: CELL_COORDINATES };
    });
    const probed = await probeBatch(harness(), jobs);
    const rows: string[] = [];
    let checkedInside = 0;
    jobs.forEach((job, j) => {
      const t = densities[j]!;
      const worstAt = new Map<number, number>();
      job.cases.forEach((c, k) => {
        for (let axis = 0; axis < 2; axis++) {
          const U = c.uv[axis]! * t; // float64: exact to 2^-52 |U|
          const exact = U - Math.floor(U);
          const d = Math.abs(probed[j]![3 * k + axis]! - exact);
          const err = Math.min(d, 1 - d); // a point the GPU puts in the next cell, at its start
          // Round to nearest: at most half an ulp of U (2^-24 |U|), a hair more for the subtraction.
          expect(err, `${t} threads, uv ${c.uv[axis]}`).toBeLessThanOrEqual(2 ** -24 * Math.abs(U) * 1.01 + 2 ** -23);
          if (Math.abs(U) <= FLOAT32_THREAD_COORDINATE_LIMIT) {
            expect(err).toBeLessThanOrEqual(THREAD_COORDINATE_TOLERANCE);
            checkedInside++;
          }
          const offset = Math.floor(c.uv[axis]!);
          worstAt.set(offset, Math.max(worstAt.get(offset) ?? 0, err));
        }
      });
      rows.push(`${t}/uv: ${[...worstAt].map(([o, e]) => `+${o} ${e.toExponential(1)}`).join(', ')}`);
    });
    console.info(`worst thread-coordinate error, threads (density: uv offset error):\n  ${rows.join('\n  ')}`);
    expect(checkedInside).toBeGreaterThan(500);
  });

  it('degenerate tangents, uv triangles of zero area and uvs in the thousands render without a NaN', async () => {
    const nan = Number.NaN;
    const inf = Number.POSITIVE_INFINITY;
    const cases: [string, EdgeMeshJson][] = [
      ['a zero tangent', quad(QUAD_UV, each([0, 0, 0, 1]))],
      ['a tangent along the normal', quad(QUAD_UV, each([0, 0, 1, 1]))],
      ['a tangent against the normal', quad(QUAD_UV, each([0, 0, -1, 1]))],
      ['a tangent a hair off the normal', quad(QUAD_UV, each([1e-4, 0, 1, 1]))],
      ['a NaN tangent', quad(QUAD_UV, each([nan, nan, nan, nan]))],
      ['an infinite tangent', quad(QUAD_UV, each([inf, 0, 0, 1]))],
      ['handedness 0', quad(QUAD_UV, each([1, 0, 0, 0]))],
      ['handedness NaN', quad(QUAD_UV, each([1, 0, 0, nan]))],
      ['a mirrored island', quad([1, 0, 0, 0, 0, 1, 1, 1], each([-1, 0, 0, -1]))],
      ['one vertex without a tangent', quad(QUAD_UV, [1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1])],
      ['a zero-area uv triangle, zero tangent', quad(each([0.3, 0.3]), each([0, 0, 0, 1]))],
      ['a zero-area uv triangle, tangents computed', quad(each([0.3, 0.3]))],
      ['collinear uvs, zero tangent', quad([0, 0, 1, 1, 2, 2, 1, 1], each([0, 0, 0, 1]))],
      // Far from the origin the uv derivatives are quantised to float32's steps there (the footprint with them).
      ['uvs at 4096', quad(QUAD_UV.map((x) => x + 4096))],
    ];
    const views: { eye: [number, number, number]; side: string }[] = [
      { eye: [0.3, -0.4, 1.6], side: 'front' },
      { eye: [0.3, -0.4, -1.6], side: 'back' },
    ];
    const jobs: EdgeFrameJob[] = [];
    const labels: string[] = [];
    for (const aaMode of ['none', 'analytic'] as const) {
      for (const [label, mesh] of cases) {
        for (const v of views) {
          jobs.push({ fabric: presets.denim, aaMode, mesh, eye: v.eye, light: [0.5, 0.6, v.side === 'front' ? 1 : -1], size: 16 });
          labels.push(`${aaMode}, ${label}, ${v.side}`);
        }
      }
    }
    const rendered = await harness().page.evaluate((j) => window.weftEdges!.renderFrames(j), jobs);
    const bad = rendered.flatMap((r, k) => (r.nonFinite > 0 || r.covered < 50 || r.lit < r.covered / 2 ? [`${labels[k]}: ${JSON.stringify(r)}`] : []));
    expect(bad).toEqual([]);
    expect(harness().errors).toEqual([]);
  });
});

describe("three's computeTangents on degenerate uvs (Node)", () => {
  it('gives zero tangents, never NaN, for zero-area uv triangles; handedness -1 on a mirrored island', () => {
    // Two quads: the first's uvs all one point, the second's mirrored in u.
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 3, 1, 0, 2, 1, 0], 3));
    g.setAttribute('normal', new THREE.Float32BufferAttribute(Array.from({ length: 8 }, () => [0, 0, 1]).flat(), 3));
    g.setAttribute('uv', new THREE.Float32BufferAttribute([0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 1, 0, 0, 0, 0, 1, 1, 1], 2));
    g.setIndex([0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7]);
    g.computeTangents();
    const t = g.getAttribute('tangent');
    const tangents = Array.from({ length: 8 }, (_, i) => [t.getX(i), t.getY(i), t.getZ(i), t.getW(i)]);
    expect(tangents.flat().every(Number.isFinite)).toBe(true);
    for (let i = 0; i < 4; i++) expect(tangents[i]!.slice(0, 3).map(Math.abs)).toEqual([0, 0, 0]);
    for (let i = 4; i < 8; i++) {
      expect(tangents[i]![0]).toBeCloseTo(-1, 6);
      expect(tangents[i]![3]).toBe(-1);
    }
  });
});

