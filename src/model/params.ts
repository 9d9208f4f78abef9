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

/**
 * Messages kept per parameter before the rest are folded into one "key: N more problems" (the
 * draft check's convention, src/model/draft/check.ts), so that a pattern of a million bad cells or
 * a plan of thousands of bad stripes gives a readable list; problemCount counts the folded ones.
 */
export const MESSAGES_PER_PARAMETER = 5;

/** "field: N more problems": the folded rest of a field's messages (problemCount reads N back). */
function moreProblems(field: string, n: number): string {
  return `${field}: ${n} more problem${n === 1 ? '' : 's'}`;
}

/** "pattern.rows[2]", "warpColours[0].count": a field's path as messages name it. */
function pathText(path: readonly PropertyKey[]): string {
  return path.map((k, n) => (typeof k === 'number' ? `[${k}]` : n ? `.${String(k)}` : String(k))).join('');
}

/** What an object holds, said after an unknown key: the parameters, a stripe's or a pattern's fields. */
const KNOWN_FIELDS = {
  parameters: `known: ${Object.keys(parameterSpecs).join(', ')}`,
  stripe: 'a stripe is { count, diffuse, specular? }',
  pattern: 'a pattern is { rows }',
} as const;

/** The message for one unknown key `key` of an object at `path` ([] for the parameter set itself). */
function unknownKeyMessage(path: readonly PropertyKey[], key: string, known: keyof typeof KNOWN_FIELDS): string {
  return path.length === 0 ? `unknown parameter ${JSON.stringify(key)}; ${KNOWN_FIELDS[known]}` : `${pathText(path)}: unknown field ${JSON.stringify(key)}; ${KNOWN_FIELDS[known]}`;
}

/**
 * A number parameter: one message, whatever is wrong with it (a value that is out of range and not
 * whole is reported as out of range). NaN and the infinities are numbers out of every range.
 */
function numberSchema(key: string, spec: NumberSpec) {
  const unit = spec.unit === '1' ? '' : ` (${spec.unit})`;
  const outOfRange = (v: unknown) => `${key}: ${describeValue(v)} is out of range [${spec.min}, ${spec.max}]${unit}`;
  return z
    .number({ error: (iss) => (typeof iss.input === 'number' ? outOfRange(iss.input) : `${key}: expected a number, got ${describeValue(iss.input)}`) })
    .superRefine((v, ctx) => {
      if (!(Number.isFinite(v) && v >= spec.min && v <= spec.max)) ctx.addIssue({ code: 'custom', message: outOfRange(v) });
      else if (spec.integer && !Number.isInteger(v)) ctx.addIssue({ code: 'custom', message: `${key}: ${describeValue(v)} must be a whole number` });
    });
}

function colorSchema(key: string) {
  return z
    .string({ error: (iss) => `${key}: expected an sRGB colour like "#1a2b3c", got ${describeValue(iss.input)}` })
    .regex(HEX, { error: (iss) => `${key}: ${describeValue(iss.input)} is not an sRGB colour like "#1a2b3c"` });
}

/**
 * The pattern: an object { rows } of 1..MAX_PATTERN_SIZE equally long rows of 0/1 cells. One
 * message per bad row or cell (at most MESSAGES_PER_PARAMETER, then a count of the rest); an
 * empty pattern is one problem (its height), not two.
 */
const patternSchema = z
  .strictObject(
    {
      rows: z.array(z.array(z.unknown(), { error: (iss) => `expected a row of 0/1 cells, got ${describeValue(iss.input)}` }), {
        error: (iss) => `expected an array of rows of 0/1 cells, got ${describeValue(iss.input)}`,
      }),
    },
    {
      error: (iss) =>
        iss.code === 'unrecognized_keys'
          ? iss.keys.map((k) => unknownKeyMessage(['pattern'], k, 'pattern')).join('; ')
          : `pattern: expected { rows: [[0,1,...], ...] }, got ${describeValue(iss.input)}`,
    },
  )
  .superRefine((p, ctx) => {
    const H = p.rows.length;
    const W = H > 0 ? p.rows[0].length : 0;
    const lim = `[${parameterSpecs.pattern.min}, ${parameterSpecs.pattern.max}]`;
    if (H < 1 || H > MAX_PATTERN_SIZE) ctx.addIssue({ code: 'custom', message: `pattern: height ${H} is out of range ${lim} (rows)` });
    if (H >= 1 && (W < 1 || W > MAX_PATTERN_SIZE)) ctx.addIssue({ code: 'custom', message: `pattern: width ${W} is out of range ${lim} (cells per row)` });
    // Rows and cells: counted past the first few, which are spelled out.
    let bad = 0;
    const add = (message: () => string) => {
      bad++;
      if (bad <= MESSAGES_PER_PARAMETER) ctx.addIssue({ code: 'custom', message: message() });
    };
    p.rows.forEach((row, j) => {
      if (row.length !== W) add(() => `pattern.rows[${j}]: has ${row.length} cells, row 0 has ${W}; all rows must be equally long`);
      row.forEach((c, i) => {
        if (c !== 0 && c !== 1) add(() => `pattern.rows[${j}][${i}]: ${describeValue(c)} is not 0 (weft up) or 1 (warp up)`);
      });
    });
    if (bad > MESSAGES_PER_PARAMETER) ctx.addIssue({ code: 'custom', message: moreProblems('pattern.rows', bad - MESSAGES_PER_PARAMETER) });
  });

/**
 * The pattern's height and width, checked before its rows and cells are: a hostile file's 100,000
 * rows would take seconds to check one by one. Same messages as patternSchema's own size check.
 */
const patternSize = z.unknown().superRefine((p, ctx) => {
  const rows = typeof p === 'object' && p !== null ? (p as { rows?: unknown }).rows : undefined;
  if (!Array.isArray(rows)) return;
  const lim = `[${parameterSpecs.pattern.min}, ${parameterSpecs.pattern.max}]`;
  if (rows.length > MAX_PATTERN_SIZE) ctx.addIssue({ code: 'custom', message: `pattern: height ${rows.length} is out of range ${lim} (rows)` });
  const W = Array.isArray(rows[0]) ? rows[0].length : 0;
  if (W > MAX_PATTERN_SIZE) ctx.addIssue({ code: 'custom', message: `pattern: width ${W} is out of range ${lim} (cells per row)` });
});

function sequenceSchema(key: string) {
  const hex = z
    .string({ error: (iss) => `expected an sRGB colour like "#1a2b3c", got ${describeValue(iss.input)}` })
    .regex(HEX, { error: (iss) => `${describeValue(iss.input)} is not an sRGB colour like "#1a2b3c"` });
  const stripe = z.strictObject(
    {
      count: z
        .number({ error: (iss) => `expected a thread count, got ${describeValue(iss.input)}` })
        .refine((v) => Number.isInteger(v) && v >= 1 && v <= MAX_SEQUENCE_THREADS, { error: (iss) => `${describeValue(iss.input)} is not a whole thread count in [1, ${MAX_SEQUENCE_THREADS}]` }),
      diffuse: hex,
      specular: hex.optional(),
    },
    {
      error: (iss) =>
        iss.code === 'unrecognized_keys'
          ? iss.keys.map((k) => `unknown field ${JSON.stringify(k)}; ${KNOWN_FIELDS.stripe}`).join('; ')
          : `expected a stripe { count, diffuse, specular? }, got ${describeValue(iss.input)}`,
    },
  );
  // More stripes than a repeat has threads is refused by its count alone: a hostile file's
  // 100,000 stripes would take seconds to check one by one.
  const stripeCount = z.unknown().superRefine((seq, ctx) => {
    if (Array.isArray(seq) && seq.length > MAX_SEQUENCE_THREADS) {
      ctx.addIssue({ code: 'custom', message: `${key}: ${seq.length} stripes, each of one thread or more; a repeat has at most ${MAX_SEQUENCE_THREADS} threads` });
    }
  });
  return stripeCount.pipe(z
    .array(stripe, { error: (iss) => `${key}: expected a list of stripes [{ count, diffuse, specular? }], got ${describeValue(iss.input)}` })
    .optional()
    .superRefine((seq, ctx) => {
      // The repeat's length only once every stripe's count is good (a bad one has its own message).
      if (!seq?.every((s) => Number.isInteger(s?.count) && s.count >= 1 && s.count <= MAX_SEQUENCE_THREADS)) return;
      const n = sequenceLength(seq);
      if (n > MAX_SEQUENCE_THREADS) ctx.addIssue({ code: 'custom', message: `${key}: ${n} threads in one repeat; at most ${MAX_SEQUENCE_THREADS}` });
    })).optional(); // absent is no sequence: a pipe from z.unknown() alone makes the key required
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
    // Nested too deeply for JSON.stringify's stack (a hostile file), or cyclic: String() would
    // recurse as deep again, so such a value is only named.
    if (Array.isArray(v)) return 'an array nested too deeply to show';
    if (typeof v === 'object' && v !== null) return 'an object nested too deeply to show';
    return String(v);
  }
}

const shape: Record<string, z.ZodType> = {};
for (const key of Object.keys(parameterSpecs) as (keyof FabricParams)[]) {
  const spec = parameterSpecs[key] as AnySpec;
  shape[key] = spec.kind === 'number' ? numberSchema(key, spec) : spec.kind === 'color' ? colorSchema(key) : spec.kind === 'sequence' ? sequenceSchema(key) : patternSize.pipe(patternSchema);
}
/**
 * The full parameter set; unknown keys are reported, not silently dropped. zod reports all the
 * unknown keys of an object as one issue: validateParams splits it, one message a key.
 */
export const fabricParamsSchema = z.strictObject(shape, {
  error: (iss) =>
    iss.code === 'unrecognized_keys'
      ? iss.keys.map((k) => unknownKeyMessage([], k, 'parameters')).join('; ')
      : `parameters: expected an object, got ${describeValue(iss.input)}`,
});

export type ValidationResult = { ok: true; params: FabricParams } | { ok: false; errors: string[] };

/** A stripe of a colour sequence: its path is [sequence key, index]. */
function isStripePath(path: readonly PropertyKey[]): boolean {
  return path.length === 2 && typeof path[0] === 'string' && Object.hasOwn(sequenceKeySet, path[0]) && typeof path[1] === 'number';
}

/**
 * One issue's messages, each naming its field: one a key for unknown keys (zod gives them as one
 * issue), "key: missing" for an absent parameter, and the schema's own message otherwise, with the
 * field's path in front unless the message starts with it already.
 */
function issueMessages(issue: z.core.$ZodIssue, given: Record<string, unknown>): string[] {
  const path = issue.path;
  if (issue.code === 'unrecognized_keys') {
    const known = path.length === 0 ? 'parameters' : isStripePath(path) ? 'stripe' : 'pattern';
    return issue.keys.map((k) => unknownKeyMessage(path, k, known));
  }
  const key = String(path[0]);
  if (path.length === 1 && !Object.hasOwn(given, key) && !Object.hasOwn(sequenceKeySet, key)) return [`${key}: missing`];
  if (path.length === 0) return [issue.message];
  const own = pathText(path);
  return [issue.message.startsWith(own) && /^[:.[]/.test(issue.message.slice(own.length)) ? issue.message : `${own}: ${issue.message}`];
}

/**
 * Validate a complete parameter set; returns every problem at once, one message per bad field (a
 * parameter, or a row, cell or stripe field of the pattern and the colour sequences), each
 * starting with the field's name; past MESSAGES_PER_PARAMETER messages for one parameter the rest
 * are one "key: N more problems" (problemCount counts them).
 */
export function validateParams(input: unknown): ValidationResult {
  const r = fabricParamsSchema.safeParse(input);
  // The schema has no transforms: hand back the caller's own object (zod returns a copy), so that
  // identity survives validation (the material re-uploads the pattern only when it changes).
  if (r.success) return { ok: true, params: input as FabricParams };
  const given = typeof input === 'object' && input !== null ? (input as Record<string, unknown>) : {};
  const messages = r.error.issues.flatMap((i) => issueMessages(i, given));
  // Each parameter's messages past the first few are counted, not spelled out.
  const errors: string[] = [];
  const kept = new Map<string, number>();
  const folded = new Map<string, number>();
  for (const m of messages) {
    const key = /^[A-Za-z]+/.exec(m)?.[0];
    if (key === undefined || !Object.hasOwn(parameterSpecs, key) || /: \d+ more problems?$/.test(m)) {
      errors.push(m);
      continue;
    }
    const n = kept.get(key) ?? 0;
    if (n < MESSAGES_PER_PARAMETER) {
      kept.set(key, n + 1);
      errors.push(m);
    } else {
      folded.set(key, (folded.get(key) ?? 0) + problemCount([m]));
    }
  }
  for (const [key, n] of folded) errors.push(moreProblems(key, n));
  return { ok: false, errors };
}

/**
 * How many problems a list of messages holds: one a message, and N for a folded
 * "field: N more problems" (the count a command line or a dialog reports).
 */
export function problemCount(errors: readonly string[]): number {
  let n = 0;
  for (const e of errors) n += Number(/: (\d+) more problems?$/.exec(e)?.[1] ?? 1);
  return n;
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
