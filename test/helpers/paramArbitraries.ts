// fast-check arbitraries of fabric parameter sets, for the properties of the parameters' one
// schema (test/model/params-property.test.ts) and of the model and its GLSL at the edges of the
// declared ranges (test/three/edges.test.ts): valid sets drawn from each parameter's declared range
// in parameterSpecs (both ends included, exponents and densities also on a log scale), patterns
// from one cell to the largest repeat's side, colour sequences from none to the longest; and
// invalid sets, a valid set with chosen fields broken (out of range, wrong type, missing) and
// unknown keys added, together with the names of the fields broken.
import fc from 'fast-check';
import {
  colorParamKeys, MAX_PATTERN_SIZE, MAX_SEQUENCE_THREADS, numberParamKeys, parameterSpecs, sequenceParamKeys,
  type AnySpec, type ColourSequence, type FabricParams, type NumberParamKey, type NumberSpec, type WeavePattern,
} from '../../src/model/index.ts';

/** A value of a number parameter: either end of its range, or inside it (uniform, or log-uniform for log-scale ones). */
export function numberValue(key: NumberParamKey): fc.Arbitrary<number> {
  const spec: NumberSpec = parameterSpecs[key];
  const ends = fc.constantFrom(spec.min, spec.max);
  if (spec.integer) return fc.oneof(ends, fc.integer({ min: spec.min, max: spec.max }));
  const inside = fc.double({ min: spec.min, max: spec.max, noNaN: true }).map((x) => (Object.is(x, -0) ? 0 : x));
  if (!spec.logScale) return fc.oneof(ends, inside);
  const logInside = fc.double({ min: Math.log(spec.min), max: Math.log(spec.max), noNaN: true }).map((l) => Math.min(spec.max, Math.max(spec.min, Math.exp(l))));
  return fc.oneof(ends, inside, logInside);
}

/** An sRGB hex colour, either case. */
export const hexColour: fc.Arbitrary<string> = fc
  .tuple(fc.integer({ min: 0, max: 0xffffff }), fc.boolean())
  .map(([n, upper]) => {
    const h = n.toString(16).padStart(6, '0');
    return '#' + (upper ? h.toUpperCase() : h);
  });

/** A pattern W x H of random cells; all of one kind (endless floats) at times; up to 8 a side, or a side of the largest size. */
export const pattern: fc.Arbitrary<WeavePattern> = fc
  .record({
    width: fc.oneof(fc.integer({ min: 1, max: 8 }), fc.constant(1), fc.constant(MAX_PATTERN_SIZE)),
    height: fc.integer({ min: 1, max: 8 }),
    fill: fc.constantFrom('random', 'warp', 'weft'),
    seed: fc.integer(),
  })
  .chain(({ width, height, fill, seed }) => {
    // The largest side goes with a small other side, so that a set stays quick to evaluate.
    const [w, h] = width === MAX_PATTERN_SIZE && seed % 2 === 0 ? [Math.min(height, 2), MAX_PATTERN_SIZE] : [width, width === MAX_PATTERN_SIZE ? Math.min(height, 2) : height];
    if (fill !== 'random') return fc.constant({ rows: Array.from({ length: h }, () => Array.from({ length: w }, () => (fill === 'warp' ? 1 : 0))) });
    return fc.array(fc.array(fc.integer({ min: 0, max: 1 }), { minLength: w, maxLength: w }), { minLength: h, maxLength: h }).map((rows) => ({ rows }));
  });

/** A colour sequence: empty, a few stripes, or one stripe of the longest repeat. */
export const sequence: fc.Arbitrary<ColourSequence> = fc.oneof(
  fc.constant([]),
  fc.array(fc.record({ count: fc.integer({ min: 1, max: 64 }), diffuse: hexColour, specular: hexColour }, { requiredKeys: ['count', 'diffuse'] }), { minLength: 1, maxLength: 6 }),
  hexColour.map((diffuse) => [{ count: MAX_SEQUENCE_THREADS, diffuse }]),
);

/** A valid parameter set: every number, colour and the pattern; each colour sequence absent at times. */
export const validParams: fc.Arbitrary<FabricParams> = fc
  .record({
    numbers: fc.record(Object.fromEntries(numberParamKeys.map((k) => [k, numberValue(k)])) as Record<NumberParamKey, fc.Arbitrary<number>>),
    colours: fc.record(Object.fromEntries(colorParamKeys.map((k) => [k, hexColour])) as Record<string, fc.Arbitrary<string>>),
    pattern,
    sequences: fc.record(Object.fromEntries(sequenceParamKeys.map((k) => [k, sequence])) as Record<string, fc.Arbitrary<ColourSequence>>, { requiredKeys: [] }),
  })
  .map(({ numbers, colours, pattern: p, sequences }) => ({ pattern: p, ...numbers, ...colours, ...sequences }) as FabricParams);

/** How one field is broken; each kind gives exactly one problem. */
export type Breakage = 'below' | 'above' | 'notFinite' | 'fraction' | 'wrongType' | 'missing' | 'badCell' | 'raggedRow' | 'noRows' | 'patternField' | 'badStripe' | 'stripeField' | 'badColour';

/** The breakages that apply to a parameter (a colour sequence is optional: absent is no problem). */
export function breakagesOf(key: keyof FabricParams): Breakage[] {
  const spec = parameterSpecs[key] as AnySpec;
  switch (spec.kind) {
    case 'number':
      return ['below', 'above', 'notFinite', 'wrongType', 'missing', ...(spec.integer ? (['fraction'] as const) : [])];
    case 'color':
      return ['badColour', 'wrongType', 'missing'];
    case 'pattern':
      return ['badCell', 'raggedRow', 'noRows', 'patternField', 'wrongType', 'missing'];
    case 'sequence':
      return ['badStripe', 'stripeField', 'wrongType'];
  }
}

/** Values of the wrong type for any parameter (a string is right for colours, so it is not among theirs). */
const WRONG_TYPES: readonly unknown[] = [null, true, { value: 1 }, '0.5', [1, 2]];

/**
 * Whether `v` is of the wrong type for a parameter of `kind` with one problem only: a string is
 * right for colours, a list for sequences, and an object without rows is two problems for the
 * pattern (no rows, an unknown field).
 */
function isWrongType(kind: string, v: unknown): boolean {
  if (kind === 'color') return typeof v !== 'string';
  if (kind === 'sequence') return !Array.isArray(v);
  if (kind === 'pattern') return typeof v !== 'object' || v === null || Array.isArray(v);
  return true;
}

/** `params` with `key` broken in the way `how`, `pick` choosing among equivalent values; mutates a copy. */
export function breakField(params: Record<string, unknown>, key: keyof FabricParams, how: Breakage, pick: number): void {
  const spec = parameterSpecs[key];
  const choose = <T>(xs: readonly T[]): T => xs[Math.abs(pick) % xs.length]!;
  switch (how) {
    case 'missing':
      delete params[key];
      return;
    case 'wrongType':
      params[key] = choose(WRONG_TYPES.filter((v) => isWrongType(spec.kind, v)));
      return;
    case 'below':
    case 'above': {
      const s = spec as NumberSpec;
      const span = s.max - s.min;
      params[key] = how === 'below' ? s.min - choose([1e-9 * span + 1e-12, 0.5 * span, 1e300]) : s.max + choose([1e-9 * span + 1e-12, 0.5 * span, 1e300]);
      return;
    }
    case 'notFinite':
      params[key] = choose([Number.NaN, Number.POSITIVE_INFINITY, Number.NEGATIVE_INFINITY]);
      return;
    case 'fraction': {
      const s = spec as NumberSpec;
      params[key] = s.min + 0.5;
      return;
    }
    case 'badColour':
      params[key] = choose(['navy', '#12345', '#1234567', '#gggggg', '']);
      return;
    case 'badCell': {
      const p = params[key] as WeavePattern;
      params[key] = { rows: p.rows.map((r, j) => r.map((c, i) => (i === 0 && j === 0 ? choose([2, -1, 0.5, '1', null]) : c))) };
      return;
    }
    case 'raggedRow': {
      const p = params[key] as WeavePattern;
      // One row one cell longer than row 0: the last one, or a second row (keeping the height in range).
      const rows = p.rows.map((r) => r.slice());
      if (rows.length === 1) rows.push([...rows[0]!, 1]);
      else rows[rows.length - 1] = [...rows[0]!, 1];
      params[key] = { rows };
      return;
    }
    case 'noRows':
      params[key] = { rows: [] };
      return;
    case 'patternField':
      params[key] = { ...(params[key] as WeavePattern), repeat: 2 };
      return;
    case 'badStripe':
      params[key] = [{ count: choose([0, -3, 1.5, MAX_SEQUENCE_THREADS + 1]), diffuse: '#102030' }];
      return;
    case 'stripeField':
      params[key] = [{ count: 2, diffuse: '#102030', colour: 'red' }];
      return;
  }
}

/** Names that are no parameter's (nor __proto__, which an object literal cannot hold as a key). */
export const unknownKey: fc.Arbitrary<string> = fc
  .oneof(fc.string({ minLength: 1, maxLength: 12 }), fc.constantFrom('shininess', 'exponentalong', 'threadsPerUnit', 'colour', 'constructor', 'toString'))
  .filter((k) => !Object.hasOwn(parameterSpecs, k) && k !== '__proto__');

/** An invalid parameter set: the input, the fields broken (one problem each) and the unknown keys added. */
export interface InvalidParams {
  input: Record<string, unknown>;
  broken: (keyof FabricParams)[];
  unknown: string[];
}

const allKeys = Object.keys(parameterSpecs) as (keyof FabricParams)[];

/** A valid set with one or more fields broken, and/or unknown keys; at least one problem. */
export const invalidParams: fc.Arbitrary<InvalidParams> = fc
  .record({
    base: validParams,
    broken: fc.uniqueArray(fc.constantFrom(...allKeys), { maxLength: allKeys.length }),
    how: fc.array(fc.nat(), { minLength: allKeys.length, maxLength: allKeys.length }),
    pick: fc.nat(),
    unknown: fc.uniqueArray(unknownKey, { maxLength: 3 }),
  })
  .filter(({ broken, unknown }) => broken.length + unknown.length > 0)
  .map(({ base, broken, how, pick, unknown }) => {
    const input: Record<string, unknown> = { ...base };
    broken.forEach((key, n) => {
      const kinds = breakagesOf(key);
      breakField(input, key, kinds[how[n]! % kinds.length]!, pick + n);
    });
    for (const k of unknown) Object.defineProperty(input, k, { value: 1, enumerable: true, writable: true, configurable: true });
    return { input, broken, unknown };
  });
