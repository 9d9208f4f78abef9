// Properties of the fabric parameters' one schema (src/model/params.ts) over random parameter sets
// (test/helpers/paramArbitraries.ts): every valid set, drawn from the declared ranges with both
// ends, is accepted as it is and evaluates to finite, non-negative values in every mode of the
// reference, at normal, oblique, grazing and below-horizon directions; every invalid set is
// refused with one message per broken field, naming it, and one per unknown key, so that the
// count of problems is the count of fields broken. The same messages reach the CLI's --params
// (mergeParams) and the material (its constructor and setFabric). The GPU's side of the valid
// sets is test/three/edges.test.ts.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  aaModes, defaultParams, evaluateFabricMode, mergeParams, MESSAGES_PER_PARAMETER, parameterSpecs, problemCount, validateParams,
  type AaMode, type FabricParams, type FabricQuery,
} from '../../src/model/index.ts';
import { WovenFabricMaterial } from '../../src/three/WovenFabricMaterial.ts';
import { invalidParams, validParams } from '../helpers/paramArbitraries.ts';

/** More runs for a deeper search than the suite's (WEFT_PROPERTY_RUNS=10 runs ten times as many). */
const RUNS = Math.max(1, Number(process.env.WEFT_PROPERTY_RUNS ?? 1));
const runs = (n: number) => Math.round(n * RUNS);

/** Directions in the cloth frame: normal, oblique, grazing (z 1e-4 and exactly 0) and below the cloth. */
const DIRECTIONS: readonly (readonly [number, number, number])[] = [
  [0, 0, 1],
  [0.6, 0, 0.8],
  [0, -0.8, 0.6],
  [Math.sqrt(1 - 1e-8), 0, 1e-4],
  [0, 1, 0],
  [0.6, 0, -0.8],
];

/** uvs near the origin and far from it. */
const UVS: readonly (readonly [number, number])[] = [
  [0.0137, 0.0291],
  [0.51, 0.77],
  [1000.3, 4096.7],
];

/** Footprints: none, a tenth of a cell, and many cells (for the filtered modes). */
function footprints(p: FabricParams) {
  const cell: [number, number] = [1 / p.threadsPerUnitU, 1 / p.threadsPerUnitV];
  return [
    { dUVdx: [0, 0], dUVdy: [0, 0] },
    { dUVdx: [0.1 * cell[0], 0], dUVdy: [0, 0.1 * cell[1]] },
    { dUVdx: [6 * cell[0], 2 * cell[1]], dUVdy: [-1 * cell[0], 5 * cell[1]] },
  ] as const;
}

/** Modes evaluated for every set; the baked mode bakes statistics per set, so it sees fewer. */
const QUICK_MODES: readonly AaMode[] = aaModes.filter((m) => m !== 'baked');

function nonFiniteOrNegative(p: FabricParams, modes: readonly AaMode[]): string[] {
  const bad: string[] = [];
  for (const mode of modes) {
    for (const fp of footprints(p)) {
      for (const uv of UVS) {
        for (const wi of DIRECTIONS) {
          for (const wo of DIRECTIONS) {
            const q: FabricQuery = { uv, wi, wo };
            const v = evaluateFabricMode(mode, p, q, { footprint: fp });
            if (!v.every((x) => Number.isFinite(x) && x >= 0)) bad.push(`${mode} uv ${uv} wi ${wi} wo ${wo} footprint ${JSON.stringify(fp)}: ${v}`);
          }
        }
      }
    }
  }
  return bad;
}

/** Whether `message` names parameter `key` first ("key: ...", "key.rows[0]: ...", "key[1].count: ..."). */
const names = (message: string, key: string) => message.startsWith(key) && /^[:.[]/.test(message.slice(key.length));

describe('valid parameter sets', () => {
  it('are accepted as they are and evaluate to finite, non-negative values in every mode', () => {
    fc.assert(
      fc.property(validParams, (p) => {
        const r = validateParams(p);
        expect(r).toEqual({ ok: true, params: p });
        expect(nonFiniteOrNegative(p, QUICK_MODES)).toEqual([]);
      }),
      { numRuns: runs(60), seed: 0x5eed },
    );
  });

  it('evaluate to finite values in the baked mode too', () => {
    fc.assert(
      fc.property(validParams, (p) => {
        expect(nonFiniteOrNegative(p, ['baked'])).toEqual([]);
      }),
      { numRuns: runs(6), seed: 0xbaced },
    );
  });
});

describe('invalid parameter sets', () => {
  it('are refused with one message per broken field and per unknown key, each naming it', () => {
    fc.assert(
      fc.property(invalidParams, ({ input, broken, unknown }) => {
        const r = validateParams(input);
        expect(r.ok).toBe(false);
        if (r.ok) return;
        for (const key of broken) expect(r.errors.filter((e) => names(e, key)), `${key} in ${JSON.stringify(r.errors)}`).toHaveLength(1);
        for (const key of unknown) expect(r.errors.filter((e) => e.startsWith(`unknown parameter ${JSON.stringify(key)};`)), key).toHaveLength(1);
        expect(r.errors, JSON.stringify(input)).toHaveLength(broken.length + unknown.length);
        expect(problemCount(r.errors)).toBe(broken.length + unknown.length);
      }),
      { numRuns: runs(400), seed: 0xbad },
    );
  });

  it('give the same messages as overrides (--params) and to the material', () => {
    fc.assert(
      fc.property(invalidParams, ({ input }) => {
        const direct = validateParams(input);
        // Laid over a base that holds every parameter, a missing one is no longer missing.
        const merged = mergeParams(defaultParams(), input);
        const present = Object.keys(parameterSpecs).every((k) => Object.hasOwn(input, k));
        if (present) expect(merged).toEqual(direct);
        if (!merged.ok) {
          expect(() => new WovenFabricMaterial({ fabric: input as Partial<FabricParams> })).toThrow(merged.errors[0]);
          const m = new WovenFabricMaterial();
          expect(() => m.setFabric(input as Partial<FabricParams>)).toThrow(merged.errors[0]);
          expect(m.fabric).toEqual(defaultParams());
          m.dispose();
        }
      }),
      { numRuns: runs(40), seed: 0xface },
    );
  });
});

describe('the schema at its edges', () => {
  it('gives one message a key for unknown keys, __proto__ from JSON included', () => {
    const r = mergeParams(defaultParams(), JSON.parse('{"foo": 1, "bar": 2, "__proto__": 3}'));
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.errors.map((e) => e.split(';')[0])).toEqual(['unknown parameter "foo"', 'unknown parameter "bar"', 'unknown parameter "__proto__"']);
  });

  it('gives one message for a number both out of range and fractional, and for NaN and the infinities', () => {
    const r = mergeParams(defaultParams(), { fibresPerYarn: 100.5, fresnelF0: Number.POSITIVE_INFINITY, noiseAmount: Number.NaN });
    expect(r).toEqual({
      ok: false,
      errors: ['fresnelF0: Infinity is out of range [0, 1]', 'fibresPerYarn: 100.5 is out of range [1, 64] (per thread)', 'noiseAmount: NaN is out of range [0, 1]'],
    });
  });

  it('names the field of a bad row, an unknown pattern or stripe field, and a stripe without a colour', () => {
    const r = mergeParams(defaultParams(), {
      pattern: { rows: [[1, 0], 3], repeat: 2 },
      warpColours: [{ count: 1 }],
      weftColours: [{ count: 1, diffuse: '#000000', colour: 'red', tint: 1 }],
    });
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.errors.sort()).toEqual([
      'pattern.rows[1]: expected a row of 0/1 cells, got 3',
      'pattern: unknown field "repeat"; a pattern is { rows }',
      'warpColours[0].diffuse: expected an sRGB colour like "#1a2b3c", got nothing',
      'weftColours[0]: unknown field "colour"; a stripe is { count, diffuse, specular? }',
      'weftColours[0]: unknown field "tint"; a stripe is { count, diffuse, specular? }',
    ]);
  });

  it('spells out a few problems of a field and counts the rest', () => {
    const rows = Array.from({ length: 64 }, () => Array.from({ length: 64 }, () => 2));
    const stripes = Array.from({ length: 40 }, () => ({ count: 0, diffuse: '#000000' }));
    const r = mergeParams(defaultParams(), { pattern: { rows }, warpColours: stripes });
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.errors.filter((e) => e.startsWith('pattern'))).toHaveLength(MESSAGES_PER_PARAMETER + 1);
    expect(r.errors.filter((e) => e.startsWith('warpColours'))).toHaveLength(MESSAGES_PER_PARAMETER + 1);
    expect(r.errors).toContain(`pattern.rows: ${64 * 64 - MESSAGES_PER_PARAMETER} more problems`);
    expect(r.errors).toContain(`warpColours: ${40 - MESSAGES_PER_PARAMETER} more problems`);
    expect(problemCount(r.errors)).toBe(64 * 64 + 40);
  });

  it('refuses a constructor fabric that is no object of parameters', () => {
    expect(() => new WovenFabricMaterial({ fabric: 'denim' as unknown as Partial<FabricParams> })).toThrow(/expected an object of parameter overrides, got "denim"/);
    expect(() => new WovenFabricMaterial({ fabric: 5 as unknown as Partial<FabricParams> })).toThrow(/expected an object of parameter overrides, got 5/);
  });
});
