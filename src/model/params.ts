// Fabric parameters, declared once.
//
// Every fabric parameter is declared in `parameterSpecs` below: its name, meaning, unit, range,
// default and how the material consumes it (a uniform, or a texture for the weave pattern).
// Validation, the material's uniforms (the GLSL struct and its three.js twin, through
// src/model/uniforms.ts), the studio's controls, the CLI and docs/MODEL.md's table are all derived
// from this one declaration (CONVENTIONS.md, rule 4).
import { z } from 'zod';
import { MAX_SEQUENCE_THREADS, sequenceLength, type ColourSequence } from './threadColours.ts';

/** A weave pattern: `rows[j][i]` is cell (end i, pick j); 1 = warp up (warp yarn on top), 0 = weft up. */
export interface WeavePattern {
  /** H rows (picks, along v), each of W cells (ends, along u). */
  rows: number[][];
}

export interface FabricParams {
  pattern: WeavePattern;
  threadsPerUnitU: number;
  threadsPerUnitV: number;
  exponentAlong: number;
  exponentAcross: number;
  fresnelF0: number;
  fibresPerYarn: number;
  fibreCurvature: number;
  yarnCurvature: number;
  fibreSlope: number;
  yarnCrimp: number;
  warpDiffuse: string;
  warpSpecular: string;
  weftDiffuse: string;
  weftSpecular: string;
  noiseAmount: number;
  /** Yarn-dyed warp: one colour per end, as stripes (threadColours.ts); absent or empty: warpDiffuse throughout. */
  warpColours?: ColourSequence;
  /** Yarn-dyed weft: one colour per pick; absent or empty: weftDiffuse throughout. */
  weftColours?: ColourSequence;
}

export type NumberParamKey = {
  [K in keyof FabricParams]-?: FabricParams[K] extends number ? K : never;
}[keyof FabricParams];
export type ColorParamKey = {
  [K in keyof FabricParams]-?: FabricParams[K] extends string ? K : never;
}[keyof FabricParams];
export type SequenceParamKey = 'warpColours' | 'weftColours';

/**
 * Where the studio shows a parameter: with the weave (the pattern and the density, which the
 * studio edits as a draft and in ends and picks per cm), with the yarn, with the colours, or behind
 * the "advanced" fold (values a designer rarely changes).
 */
export type ParamGroup = 'weave' | 'yarn' | 'colour' | 'advanced';

interface SpecBase {
  /** A plain name for a designer; the precise one is in `meaning`. */
  label: string;
  meaning: string;
  group: ParamGroup;
  /** Where the seed paper names it (symbol and equation). */
  seed?: string;
}
export interface NumberSpec extends SpecBase {
  kind: 'number';
  unit: string;
  min: number;
  max: number;
  default: number;
  /** UI step for sliders. */
  step: number;
  /** Sliders for exponents and densities read better on a log scale. */
  logScale?: boolean;
  /** Only whole numbers are meaningful. */
  integer?: boolean;
  /**
   * Where the number goes in the material's uniform struct (src/model/uniforms.ts): a `float`
   * field of the parameter's own name, unless this names the `vec2` field and the component of it
   * that the number fills.
   */
  uniform?: { vec2: string; component: 'x' | 'y' };
}
/** A colour goes to the uniform struct as a `vec3` field of its own name, in linear RGB. */
export interface ColorSpec extends SpecBase {
  kind: 'color';
  unit: 'sRGB hex';
  default: string;
}
/** The pattern is no field of the uniform struct: the material uploads it as textures. */
export interface PatternSpec extends SpecBase {
  kind: 'pattern';
  unit: 'cells';
  min: number;
  max: number;
}

/**
 * A colour sequence is no field of the uniform struct either: the material uploads the expanded
 * per-thread colours and their filtering tables as a texture (src/model/analytic/colours.ts).
 */
export interface SequenceSpec extends SpecBase {
  kind: 'sequence';
  unit: 'threads';
  /** Most threads in one repeat of the sequence. */
  max: number;
  /** Which base colours a thread without its own specular takes, and an empty sequence's. */
  base: { diffuse: ColorParamKey; specular: ColorParamKey };
}

/** A parameter that reaches the shader as a texture, not as a field of the uniform struct. */
export function isTextureParam(spec: { kind: string }): spec is PatternSpec | SequenceSpec {
  return spec.kind === 'pattern' || spec.kind === 'sequence';
}

/** Largest weave repeat, in cells along either axis (one texel a cell in the pattern texture). */
export const MAX_PATTERN_SIZE = 1024;

export const parameterSpecs = {
  pattern: {
    kind: 'pattern',
    label: 'Weave pattern',
    group: 'weave',
    meaning: 'W x H repeat of cells: 1 where the warp yarn is on top, 0 where the weft is. Rows are picks (along v), columns ends (along u).',
    unit: 'cells',
    min: 1,
    max: MAX_PATTERN_SIZE,
    seed: 'section 3.3',
  },
  threadsPerUnitU: {
    kind: 'number',
    label: 'Ends per UV unit',
    group: 'weave',
    meaning: 'Warp ends (threads crossed when moving along u, the weft direction) per unit of texture u.',
    unit: 'threads / UV unit',
    min: 1,
    max: 20000,
    default: 120,
    step: 1,
    logScale: true,
    uniform: { vec2: 'threadsPerUnit', component: 'x' },
  },
  threadsPerUnitV: {
    kind: 'number',
    label: 'Picks per UV unit',
    group: 'weave',
    meaning: 'Weft picks (threads crossed when moving along v, the warp direction) per unit of texture v.',
    unit: 'threads / UV unit',
    min: 1,
    max: 20000,
    default: 120,
    step: 1,
    logScale: true,
    uniform: { vec2: 'threadsPerUnit', component: 'y' },
  },
  exponentAlong: {
    kind: 'number',
    label: 'Sheen length along the yarn',
    group: 'yarn',
    meaning: 'Ashikhmin-Shirley exponent for half vectors tilted along the yarn: large values give a highlight that is narrow along the yarn.',
    unit: '1',
    min: 1,
    max: 10000,
    default: 60,
    step: 1,
    logScale: true,
    seed: 'x in eq. 2',
  },
  exponentAcross: {
    kind: 'number',
    label: 'Sheen spread across the yarn',
    group: 'yarn',
    meaning: 'Ashikhmin-Shirley exponent for half vectors tilted across the yarn: small values spread the highlight across it.',
    unit: '1',
    min: 1,
    max: 10000,
    default: 4,
    step: 1,
    logScale: true,
    seed: 'y in eq. 2',
  },
  fresnelF0: {
    kind: 'number',
    label: 'Surface reflectance',
    group: 'advanced',
    meaning: 'Schlick F0 of the fibre surface (0.04 for a dielectric of index 1.5; 0.02-0.06 for textile fibres).',
    unit: '1',
    min: 0,
    max: 1,
    default: 0.04,
    step: 0.005,
    seed: 'F in eq. 1',
  },
  fibresPerYarn: {
    kind: 'number',
    label: 'Fibres per yarn',
    group: 'yarn',
    meaning: 'Number of fibre strands per yarn: the sawtooth of eqs. 3-4 repeats this many times per thread length.',
    unit: 'per thread',
    min: 1,
    max: 64,
    default: 6,
    step: 1,
    integer: true,
    seed: 'N_xi in eqs. 3-4',
  },
  fibreCurvature: {
    kind: 'number',
    label: 'Fibre relief',
    group: 'yarn',
    meaning: 'Amplitude of the fibre sawtooth in the normal (0: smooth yarn, 0.5: strongly ridged).',
    unit: 'normal slope',
    min: 0,
    max: 0.95,
    default: 0.3,
    step: 0.01,
    seed: 'c_f in eqs. 3-4',
  },
  yarnCurvature: {
    kind: 'number',
    label: 'Yarn roundness',
    group: 'yarn',
    meaning: 'Tilt of the normal at the edge of a yarn (0: flat ribbon, 0.8: round yarn with dark sides).',
    unit: 'normal slope',
    min: 0,
    max: 0.95,
    default: 0.5,
    step: 0.01,
    seed: 'c_y in eqs. 3-4',
  },
  fibreSlope: {
    kind: 'number',
    label: 'Twist',
    group: 'yarn',
    meaning: 'Phase shift of the fibre ridges across the yarn: 0 gives ridges square to the yarn, 0.5 gives 45-degree twist ridges; the sign is the twist direction (S or Z).',
    unit: 'thread lengths per yarn half-width',
    min: -4,
    max: 4,
    default: 0.5,
    step: 0.05,
    seed: 's_f in eqs. 3-4',
  },
  yarnCrimp: {
    kind: 'number',
    label: 'Crimp at the crossings',
    group: 'yarn',
    meaning: 'Tilt of the normal where a float ends and its yarn dives under the crossing yarn, over the last half cell (0: the paper\'s flat float ends).',
    unit: 'normal slope',
    min: 0,
    max: 0.95,
    default: 0,
    step: 0.01,
    seed: 'Weft extension (not in the seed)',
  },
  warpDiffuse: {
    kind: 'color',
    label: 'Warp colour',
    group: 'colour',
    meaning: 'Diffuse albedo of the warp yarns.',
    unit: 'sRGB hex',
    default: '#8c8c8c',
    seed: 'section 4.2.1',
  },
  warpSpecular: {
    kind: 'color',
    label: 'Warp sheen colour',
    group: 'advanced',
    meaning: 'Colour that scales the warp yarns\' specular lobe.',
    unit: 'sRGB hex',
    default: '#ffffff',
    seed: 'section 4.2.1',
  },
  weftDiffuse: {
    kind: 'color',
    label: 'Weft colour',
    group: 'colour',
    meaning: 'Diffuse albedo of the weft yarns.',
    unit: 'sRGB hex',
    default: '#8c8c8c',
    seed: 'section 4.2.1',
  },
  weftSpecular: {
    kind: 'color',
    label: 'Weft sheen colour',
    group: 'advanced',
    meaning: 'Colour that scales the weft yarns\' specular lobe.',
    unit: 'sRGB hex',
    default: '#ffffff',
    seed: 'section 4.2.1',
  },
  noiseAmount: {
    kind: 'number',
    label: 'Yarn irregularity',
    group: 'yarn',
    meaning: 'Kang\'s per-yarn brightness variation: each yarn is darkened by a stable random share of up to this amount.',
    unit: '1',
    min: 0,
    max: 1,
    default: 0.2,
    step: 0.01,
    seed: 'section 5.2 (Kang 2010 noise)',
  },
  warpColours: {
    kind: 'sequence',
    label: 'Warping plan',
    group: 'colour',
    meaning: 'Yarn-dyed warp: stripes of { count, diffuse, specular? } repeating along u, one colour per end (a warping plan or a tartan sett); empty: every end has the warp colours.',
    unit: 'threads',
    max: MAX_SEQUENCE_THREADS,
    base: { diffuse: 'warpDiffuse', specular: 'warpSpecular' },
    seed: 'Weft extension (the seed has one colour per yarn type)',
  },
  weftColours: {
    kind: 'sequence',
    label: 'Weft plan',
    group: 'colour',
    meaning: 'Yarn-dyed weft: stripes of { count, diffuse, specular? } repeating along v, one colour per pick; empty: every pick has the weft colours.',
    unit: 'threads',
    max: MAX_SEQUENCE_THREADS,
    base: { diffuse: 'weftDiffuse', specular: 'weftSpecular' },
    seed: 'Weft extension (the seed has one colour per yarn type)',
  },
} as const satisfies Record<keyof FabricParams, NumberSpec | ColorSpec | PatternSpec | SequenceSpec>;

export const sequenceParamKeys: readonly SequenceParamKey[] = ['warpColours', 'weftColours'];
const sequenceKeySet = { warpColours: true, weftColours: true };

/** Every parameter's spec, as the union the generic code walks. */
export type AnySpec = NumberSpec | ColorSpec | PatternSpec | SequenceSpec;

export const numberParamKeys = (Object.keys(parameterSpecs) as (keyof FabricParams)[]).filter(
  (k): k is NumberParamKey => parameterSpecs[k].kind === 'number',
);
export const colorParamKeys = (Object.keys(parameterSpecs) as (keyof FabricParams)[]).filter(
  (k): k is ColorParamKey => parameterSpecs[k].kind === 'color',
);

const HEX = /^#[0-9a-fA-F]{6}$/;

function numberSchema(key: string, spec: NumberSpec) {
  const unit = spec.unit === '1' ? '' : ` (${spec.unit})`;
  return z
    .number({ error: (iss) => (Number.isNaN(iss.input) ? `${key}: NaN is out of range [${spec.min}, ${spec.max}]${unit}` : `${key}: expected a number, got ${describeValue(iss.input)}`) })
    .refine((v) => Number.isFinite(v) && v >= spec.min && v <= spec.max, {
      error: (iss) => `${key}: ${describeValue(iss.input)} is out of range [${spec.min}, ${spec.max}]${unit}`,
    })
    .refine((v) => !spec.integer || Number.isInteger(v), {
      error: (iss) => `${key}: ${describeValue(iss.input)} must be a whole number`,
    });
}

function colorSchema(key: string) {
  return z
    .string({ error: (iss) => `${key}: expected an sRGB colour like "#1a2b3c", got ${describeValue(iss.input)}` })
    .regex(HEX, { error: (iss) => `${key}: ${describeValue(iss.input)} is not an sRGB colour like "#1a2b3c"` });
}

const patternSchema = z
  .object(
    {
      rows: z.array(z.array(z.unknown()), {
        error: (iss) => `pattern.rows: expected an array of rows of 0/1 cells, got ${describeValue(iss.input)}`,
      }),
    },
    { error: (iss) => `pattern: expected { rows: [[0,1,...], ...] }, got ${describeValue(iss.input)}` },
  )
  .superRefine((p, ctx) => {
    const H = p.rows.length;
    const W = H > 0 ? p.rows[0].length : 0;
    const lim = `[${parameterSpecs.pattern.min}, ${parameterSpecs.pattern.max}]`;
    if (H < 1 || H > MAX_PATTERN_SIZE) ctx.addIssue({ code: 'custom', message: `pattern: height ${H} is out of range ${lim} (rows)` });
    if (W < 1 || W > MAX_PATTERN_SIZE) ctx.addIssue({ code: 'custom', message: `pattern: width ${W} is out of range ${lim} (cells per row)` });
    p.rows.forEach((row, j) => {
      if (row.length !== W) ctx.addIssue({ code: 'custom', message: `pattern.rows[${j}]: has ${row.length} cells, row 0 has ${W}; all rows must be equally long` });
      row.forEach((c, i) => {
        if (c !== 0 && c !== 1) ctx.addIssue({ code: 'custom', message: `pattern.rows[${j}][${i}]: ${describeValue(c)} is not 0 (weft up) or 1 (warp up)` });
      });
    });
  });

function sequenceSchema(key: string) {
  const hex = z.string().regex(HEX, { error: (iss) => `${describeValue(iss.input)} is not an sRGB colour like "#1a2b3c"` });
  const stripe = z.strictObject(
    {
      count: z
        .number({ error: (iss) => `expected a thread count, got ${describeValue(iss.input)}` })
        .refine((v) => Number.isInteger(v) && v >= 1 && v <= MAX_SEQUENCE_THREADS, { error: (iss) => `${describeValue(iss.input)} is not a whole thread count in [1, ${MAX_SEQUENCE_THREADS}]` }),
      diffuse: hex,
      specular: hex.optional(),
    },
    { error: (iss) => (iss.code === 'unrecognized_keys' ? `unknown field ${iss.keys.join(', ')}; a stripe is { count, diffuse, specular? }` : `expected a stripe { count, diffuse, specular? }, got ${describeValue(iss.input)}`) },
  );
  return z
    .array(stripe, { error: (iss) => `${key}: expected a list of stripes [{ count, diffuse, specular? }], got ${describeValue(iss.input)}` })
    .optional()
    .superRefine((seq, ctx) => {
      const n = sequenceLength(seq);
      if (n > MAX_SEQUENCE_THREADS) ctx.addIssue({ code: 'custom', message: `${key}: ${n} threads in one repeat; at most ${MAX_SEQUENCE_THREADS}` });
    });
}

/** A value as an error message quotes it: strings quoted, long values cut to about 40 characters. */
export function describeValue(v: unknown): string {
  if (typeof v === 'string') return JSON.stringify(v.length > 40 ? v.slice(0, 37) + '...' : v);
  if (v === undefined) return 'nothing';
  if (typeof v === 'number') return String(v);
  try {
    const s = JSON.stringify(v);
    return s.length > 40 ? s.slice(0, 37) + '...' : s;
  } catch {
    return String(v);
  }
}

const shape: Record<string, z.ZodType> = {};
for (const key of Object.keys(parameterSpecs) as (keyof FabricParams)[]) {
  const spec = parameterSpecs[key] as AnySpec;
  shape[key] = spec.kind === 'number' ? numberSchema(key, spec) : spec.kind === 'color' ? colorSchema(key) : spec.kind === 'sequence' ? sequenceSchema(key) : patternSchema;
}
/** The full parameter set; unknown keys are reported, not silently dropped. */
export const fabricParamsSchema = z.strictObject(shape, {
  error: (iss) =>
    iss.code === 'unrecognized_keys'
      ? `unknown parameter${iss.keys.length > 1 ? 's' : ''} ${iss.keys.map((k) => JSON.stringify(k)).join(', ')}; known: ${Object.keys(parameterSpecs).join(', ')}`
      : `parameters: expected an object, got ${describeValue(iss.input)}`,
});

export type ValidationResult = { ok: true; params: FabricParams } | { ok: false; errors: string[] };

/** Validate a complete parameter set; returns every problem at once. */
export function validateParams(input: unknown): ValidationResult {
  const r = fabricParamsSchema.safeParse(input);
  // The schema has no transforms: hand back the caller's own object (zod returns a copy), so that
  // identity survives validation (the material re-uploads the pattern only when it changes).
  if (r.success) return { ok: true, params: input as FabricParams };
  const given = typeof input === 'object' && input !== null ? (input as Record<string, unknown>) : {};
  const errors = r.error.issues.map((i) =>
    i.path.length === 1 && !(String(i.path[0]) in given) && !(String(i.path[0]) in sequenceKeySet)
      ? `${String(i.path[0])}: missing`
      : i.path.length > 1
        ? `${i.path.map((k, n) => (typeof k === 'number' ? `[${k}]` : n ? `.${String(k)}` : String(k))).join('')}: ${i.message}`
        : i.message,
  );
  return { ok: false, errors };
}

/**
 * Validate a partial parameter set (a JSON file of overrides) laid over `base`:
 * every problem of the overrides is reported, named by parameter.
 */
export function mergeParams(base: FabricParams, overrides: unknown): ValidationResult {
  if (typeof overrides !== 'object' || overrides === null || Array.isArray(overrides)) {
    return { ok: false, errors: [`parameters: expected an object of parameter overrides, got ${describeValue(overrides)}`] };
  }
  return validateParams({ ...base, ...(overrides as object) });
}

/** Throwing variant for code paths that already hold checked input. */
export function assertParams(input: unknown): FabricParams {
  const r = validateParams(input);
  if (!r.ok) throw new RangeError(`invalid fabric parameters:\n  ${r.errors.join('\n  ')}`);
  return r.params;
}

export const PLAIN_PATTERN: WeavePattern = { rows: [[1, 0], [0, 1]] };

export function defaultParams(): FabricParams {
  const p: Record<string, unknown> = { pattern: PLAIN_PATTERN };
  for (const k of numberParamKeys) p[k] = parameterSpecs[k].default;
  for (const k of colorParamKeys) p[k] = parameterSpecs[k].default;
  // No colour sequence, explicitly: a full parameter set laid over another (a preset picked in the
  // studio) then clears the stripes of the one before.
  for (const k of sequenceParamKeys) p[k] = [];
  return p as unknown as FabricParams;
}
