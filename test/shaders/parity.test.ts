// GPU parity: the GLSL twin (src/shaders) against the float64 reference (src/model), drawn into
// a float render target in headless Chromium, for every preset.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { rng } from '../helpers/rng.ts';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import {
  evaluateFabric, evaluateFabricBaked, evaluateFabricFiltered, fabricBack, evaluateFabricLod, evaluateFabricPrefilter,
  prepareFabric, presetNames, presets, weaveLookup, fract, type FabricParams, type Footprint,
} from '../../src/model/index.ts';
import type { ProbeCaseJson } from '../../src/cli/page/api.ts';

/**
 * Tolerance. float32 carries 24 bits (relative 6e-8 per operation). The chain of about a hundred
 * operations, and above all pow(NoH, e) with exponents up to a few hundred, whose exponent comes
 * from 1 - NoH^2 (a cancellation near the lobe's peak), grow that to at most 2.2e-3 relative in
 * the cases measured (wool gabardine; most presets stay below 3e-4). We allow 3e-3 relative, plus
 * 1e-6 absolute for values near zero (far below one 8-bit step of a lit pixel).
 *
 * Far from the uv origin the shader's thread coordinate U = u * threads is itself rounded to
 * float32 (at uv = 7, U ~ 2000 and its ulp 1.2e-4 of a cell); the fibre sawtooth and a lobe of
 * exponent 300 turn that shift into percent-level differences that no shader can avoid. There the
 * reference is evaluated at the float32 cell coordinate the GPU actually has, so the comparison
 * still tests the shading arithmetic with the same tolerance.
 */
const REL_TOL = 3e-3;
const ABS_TOL = 1e-6;

/** The uv whose thread coordinates are exactly the float32 products the shader computes. */
function float32CellUv(p: FabricParams, uv: [number, number]): [number, number] {
  return [Math.fround(uv[0] * p.threadsPerUnitU) / p.threadsPerUnitU, Math.fround(uv[1] * p.threadsPerUnitV) / p.threadsPerUnitV];
}


const dir = (thetaDeg: number, phiDeg: number): [number, number, number] => {
  const t = (thetaDeg * Math.PI) / 180;
  const p = (phiDeg * Math.PI) / 180;
  return [Math.sin(t) * Math.cos(p), Math.sin(t) * Math.sin(p), Math.cos(t)];
};

/**
 * Cases for one preset: uvs over two weave repeats (and far from the origin), each kept away
 * from the model's discontinuities (cell edges, fibre-sawtooth jumps) by 1e-3 of a period, where
 * float32 and float64 may legitimately land on different sides; directions from normal to 89
 * degrees, back-facing ones included.
 */
function casesFor(p: FabricParams, seed: number): ProbeCaseJson[] {
  const r = rng(seed);
  const f = prepareFabric(p);
  const cases: ProbeCaseJson[] = [];
  const thetas = [0, 20, 45, 70, 85, 89];
  while (cases.length < 2048) {
    const far = cases.length % 4 === 3 ? 7 : 0;
    // float32-rounded: the shader receives exactly these uvs.
    const uv: [number, number] = [Math.fround(far + (r() * 2 * f.table.width) / p.threadsPerUnitU), Math.fround(far + (r() * 2 * f.table.height) / p.threadsPerUnitV)];
    const U = uv[0] * p.threadsPerUnitU;
    const V = uv[1] * p.threadsPerUnitV;
    const near = (x: number) => Math.min(fract(x), 1 - fract(x)) < 1e-3;
    if (near(U) || near(V)) continue;
    const s = weaveLookup(f.table, f.threadsPerUnit, uv);
    if (near(p.fibresPerYarn * (s.alongCoord - p.fibreSlope * s.sigmaAcross))) continue;
    const k = cases.length;
    const f32 = (v: [number, number, number]) => v.map(Math.fround) as [number, number, number];
    const wi = f32(k % 3 === 0 ? dir(thetas[k % 6], (k * 37) % 360) : dir(r() * 95, r() * 360));
    const wo = f32(k % 5 === 0 ? dir(thetas[(k >> 1) % 6], (k * 53) % 360) : dir(r() * 95, r() * 360));
    cases.push({ uv, wi, wo });
  }
  return cases;
}

describe('GPU parity of evaluateFabric', () => {
  let harness: Harness;
  beforeAll(async () => {
    harness = await startHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it.each(presetNames)('GLSL matches the reference within float32 tolerance: %s', async (name) => {
    const p = presets[name];
    const cases = casesFor(p, name.length * 7919);
    const gpu = await harness.page.evaluate(
      ([fabric, c]) => window.weft!.probe(fabric, c, 'return evaluateFabric(fabric, fabricWeave, uv, wi, wo);'),
      [p, cases] as const,
    );
    let worst = 0;
    let nonZero = 0;
    for (let k = 0; k < cases.length; k++) {
      const uv = cases[k].uv[0] > 5 ? float32CellUv(p, cases[k].uv) : cases[k].uv;
      const ref = evaluateFabric(p, { ...cases[k], uv });
      for (let c = 0; c < 3; c++) {
        const g = gpu[k * 3 + c];
        const err = Math.abs(g - ref[c]);
        const allowed = REL_TOL * Math.abs(ref[c]) + ABS_TOL;
        if (process.env.WEFT_PARITY_REPORT && ref[c] > 1e-4) worst = Math.max(worst, err / Math.abs(ref[c]));
        if (!process.env.WEFT_PARITY_REPORT && !(err <= allowed)) {
          throw new Error(`${name} case ${k} channel ${c}: GPU ${g}, reference ${ref[c]} (uv ${cases[k].uv}, wi ${cases[k].wi}, wo ${cases[k].wo})`);
        }
        if (ref[c] > 1e-4) {
          nonZero++;
          worst = Math.max(worst, err / Math.abs(ref[c]));
        }
      }
    }
    if (process.env.WEFT_PARITY_REPORT) console.info(`${name}: worst relative error ${worst.toExponential(2)}`);
    // Most cases light the cloth: the comparison is not of zeros.
    expect(nonZero).toBeGreaterThan(cases.length);
    expect(worst).toBeLessThan(REL_TOL);
    expect(harness.errors).toEqual([]);
  });
});

/**
 * The filtered modes: footprints from a twentieth of a cell to eight cells per pixel, anisotropic
 * and rotated, near the origin (the cell-coordinate rounding of far uvs is covered above).
 * Tolerance as above, plus 2e-5 absolute: the summed-area sums and the box sawtooth subtract
 * quantities of order one, so their float32 results carry absolute errors of about 1e-6.
 */
function footprintCases(p: FabricParams, seed: number): (ProbeCaseJson & { dUVdx: [number, number]; dUVdy: [number, number] })[] {
  const r = rng(seed);
  return casesFor(p, seed)
    .filter((c) => c.uv[0] < 5)
    .slice(0, 1024)
    .map((c) => {
      const cells = Math.pow(2, -4.3 + r() * 7.3); // 1/20 to 8 cells per pixel
      const angle = r() * Math.PI;
      const stretch = 1 + 3 * r();
      const dUVdx: [number, number] = [Math.fround((cells * Math.cos(angle) * stretch) / p.threadsPerUnitU), Math.fround((cells * Math.sin(angle) * stretch) / p.threadsPerUnitV)];
      const dUVdy: [number, number] = [Math.fround((-cells * Math.sin(angle)) / p.threadsPerUnitU), Math.fround((cells * Math.cos(angle)) / p.threadsPerUnitV)];
      return { ...c, dUVdx, dUVdy };
    });
}

describe('GPU parity of the filtered modes', () => {
  let harness: Harness;
  beforeAll(async () => {
    harness = await startHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  // `back`: the GLSL reads the back's tables (fabricBack, set on back faces by the material) of
  // the face's uploads; the reference evaluates the model's fabricBack(params).
  const modes: Record<string, { glsl: string; ref: (p: FabricParams, c: ProbeCaseJson, fp: Footprint, k: number) => number[]; back?: boolean }> = {
    lod: { glsl: 'return evaluateFabricLod(fabric, fabricWeave, uv, wi, wo, dUVdx, dUVdy);', ref: (p: FabricParams, c: ProbeCaseJson, fp: Footprint) => evaluateFabricLod(p, c, fp) },
    analytic: { glsl: 'return evaluateFabricFiltered(fabric, fabricWeave, fabricWeaveSat, fabricNoiseSums, fabricCrimpEnds, uv, wi, wo, dUVdx, dUVdy);', ref: (p: FabricParams, c: ProbeCaseJson, fp: Footprint) => evaluateFabricFiltered(p, c, fp) },
    prefilter: {
      glsl: 'return evaluateFabricPrefilter(fabric, fabricWeave, uv, wi, wo, dUVdx, dUVdy, 1.5, uint(gl_FragCoord.x) + 7u, false);',
      ref: (p: FabricParams, c: ProbeCaseJson, fp: Footprint, k: number) => evaluateFabricPrefilter(p, c, fp, 1.5, (k % 1024) + 7, false),
    },
    baked: {
      glsl: 'return evaluateFabricBaked(fabric, fabricWeave, fabricNoiseSums, fabricBaked0, fabricBaked1, fabricBaked2, fabricBaked3, uv, wi, wo, dUVdx, dUVdy);',
      ref: (p: FabricParams, c: ProbeCaseJson, fp: Footprint) => evaluateFabricBaked(p, c, fp),
    },
    'baked, back face': {
      // The face's bake, its layer 1; the reference bakes the back's params, whose layer 0 is the same.
      glsl: 'fabricBack = true; return evaluateFabricBaked(fabric, fabricWeave, fabricNoiseSums, fabricBaked0, fabricBaked1, fabricBaked2, fabricBaked3, uv, wi, wo, dUVdx, dUVdy);',
      ref: (p: FabricParams, c: ProbeCaseJson, fp: Footprint) => evaluateFabricBaked(p, c, fp),
      back: true,
    },
    'none, back face': { glsl: 'fabricBack = true; return evaluateFabric(fabric, fabricWeave, uv, wi, wo);', ref: (p: FabricParams, c: ProbeCaseJson) => evaluateFabric(p, c), back: true },
    'analytic, back face': {
      glsl: 'fabricBack = true; return evaluateFabricFiltered(fabric, fabricWeave, fabricWeaveSat, fabricNoiseSums, fabricCrimpEnds, uv, wi, wo, dUVdx, dUVdy);',
      ref: (p: FabricParams, c: ProbeCaseJson, fp: Footprint) => evaluateFabricFiltered(p, c, fp),
      back: true,
    },
  };

  for (const [mode, m] of Object.entries(modes)) {
    it.each(['denim', 'redTwill', 'satin5', 'plain', 'irawanSilkShantung'] as const)(`${mode}: GLSL matches the reference: %s`, async (name) => {
      const face = presets[name];
      const p = m.back ? fabricBack(face) : face;
      const cases = footprintCases(p, name.length * 104729 + mode.length);
      const gpu = await harness.page.evaluate(([fabric, c, body]) => window.weft!.probe(fabric, c, body), [face, cases, m.glsl] as const);
      let bad = 0;
      let worst = 0;
      for (let k = 0; k < cases.length; k++) {
        const ref = m.ref(p, cases[k], cases[k], k);
        for (let c = 0; c < 3; c++) {
          const err = Math.abs(gpu[k * 3 + c] - ref[c]);
          if (!(err <= REL_TOL * Math.abs(ref[c]) + 2e-5)) {
            bad++;
            if (bad < 4) console.error(`${mode} ${name} case ${k}: GPU ${gpu[k * 3 + c]}, reference ${ref[c]} (${JSON.stringify(cases[k])})`);
          }
          if (ref[c] > 1e-3) worst = Math.max(worst, err / ref[c]);
        }
      }
      if (mode === 'prefilter') {
        // Algorithm 1's jittered samples are placed in float32: one that lands within rounding of
        // a cell edge or a fibre ridge shades the neighbouring yarn, and the adaptive stop may
        // then take a different count. Such flips are allowed in at most 1 % of the values; the
        // rest must match at the tolerance.
        expect(bad).toBeLessThanOrEqual(0.01 * cases.length * 3);
      } else {
        expect(bad).toBe(0);
        expect(worst).toBeLessThan(REL_TOL);
      }
    });
  }
});
