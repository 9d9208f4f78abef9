// The studio's document: everything the designer made, in one versioned, validated value that the
// studio saves as a JSON file, shares in a link and keeps in the browser's storage. It holds the
// weave as the weaver drafts it, the colourways, the cloth's density in real units, the yarn, the
// scene, the wash, the camera and the rendering quality. The yarn's fields and their checks are
// derived from the fabric parameters' one declaration (src/model/params.ts), so that a new
// parameter reaches the document, its file and its link without an edit here. Bad input, from a
// file, a link or storage, is reported as one message that names where it came from and every
// field that is wrong; the document itself is plain data, never mutated, so that undo can keep it.
import { z } from 'zod';
import { DEFAULT_FOOTPRINT_FILTER, FOOTPRINT_FILTER_CHOICES, FOOTPRINT_SLICE_CHOICES, SHEAR_SLICES, type FootprintFilter, type FootprintSlices } from '../model/analytic/footprint.ts';
import { checkDraft, draftPattern, editableDraft, type Draft, type DraftKind } from '../model/draft.ts';
import { aaModes, type AaMode } from '../model/modes.ts';
import { colorParamKeys, describeValue, fabricParamsSchema, numberParamKeys, parameterSpecs, sequenceParamKeys, validateParams, type ColorParamKey, type FabricParams, type NumberParamKey, type SequenceParamKey } from '../model/params.ts';
import { presetLabels, presets, type PresetName } from '../model/presets.ts';
import { densityOf, threadsPerUvUnit } from '../model/units.ts';
import { metresPerUv } from '../three/scenes/index.ts';
import { colourwayOf, MAX_COLOURWAY_NAME, MAX_COLOURWAYS, type Colourways } from './colourways.ts';
import { backgroundNames, lightingNames, type BackgroundName, type LightingName } from './lighting.ts';

export const STUDIO_DOCUMENT_VERSION = 1;

/** The density parameters: the document keeps the density in real units instead (`density`). */
type DensityParamKey = 'threadsPerUnitU' | 'threadsPerUnitV';
/** The base diffuse colours: each colourway has its own. */
type BaseDiffuseKey = (typeof parameterSpecs)[SequenceParamKey]['base']['diffuse'];
/** Every number parameter but the density. */
export type YarnNumberKey = Exclude<NumberParamKey, DensityParamKey>;
/** The colour parameters the colourways do not hold: the specular colours. */
export type YarnColourKey = Exclude<ColorParamKey, BaseDiffuseKey>;
/** The yarn: the fabric parameters a colourway and the density leave. */
export type Yarn = { [K in YarnNumberKey]: number } & { [K in YarnColourKey]: string };

const densityParamKeys: readonly NumberParamKey[] = ['threadsPerUnitU', 'threadsPerUnitV'];
const baseDiffuseKeys: readonly ColorParamKey[] = sequenceParamKeys.map((k) => parameterSpecs[k].base.diffuse);
export const yarnNumberKeys: readonly YarnNumberKey[] = numberParamKeys.filter((k): k is YarnNumberKey => !densityParamKeys.includes(k));
export const yarnColourKeys: readonly YarnColourKey[] = colorParamKeys.filter((k): k is YarnColourKey => !baseDiffuseKeys.includes(k));

export const sceneChoices = ['drape', 'sphere', 'plane', 'jeans', 'garment'] as const;
export type StudioSceneName = (typeof sceneChoices)[number];
export const washModes = ['off', 'seed', 'file'] as const;
export type WashMode = (typeof washModes)[number];
export const unitChoices = ['cm', 'inch'] as const;

export interface StudioDocument {
  version: 1;
  /** The fabric's name (title of the saved file and of the WIF). */
  name: string;
  /** The weave as the weaver drafts it; its drawdown is the fabric's pattern. */
  draft: Draft;
  /** Colours: the active colourway is what the fabric wears. */
  colourways: Colourways;
  /** Thread density in real units (the studio converts with the scene's cm per uv unit). */
  density: { endsPerCm: number; picksPerCm: number };
  /** How lengths are shown: 'cm' (ends/picks per cm) or 'inch' (epi/ppi). */
  units: 'cm' | 'inch';
  /** The yarn: every other FabricParams number, and the specular colours (from parameterSpecs). */
  yarn: Yarn;
  scene: {
    name: StudioSceneName;
    lighting: LightingName;
    /** The key light's direction: degrees around the vertical from +z towards +x, and above the horizon. */
    keyAzimuthDeg: number;
    keyElevationDeg: number;
    background: BackgroundName;
    animate: boolean;
  };
  /** The wash (seed section 5.2); a 'file' wash's map is not in the document (the studio asks again). */
  wash: { mode: WashMode; seed: number; strength: number };
  /** The camera: null for the scene's default view. */
  view: { position: [number, number, number]; target: [number, number, number] } | null;
  quality: { aaMode: AaMode; footprintSlices: FootprintSlices; footprintFilter: FootprintFilter };
}

/** Densities a document may hold, threads per cm (as units.ts's parseDensity: no cloth is finer or coarser). */
export const DENSITY_PER_CM = { min: 1, max: 400 } as const;
/** Most colourways one document keeps (colourways.ts's); the longest fabric name. */
export { MAX_COLOURWAYS };
export const MAX_FABRIC_NAME = 120;
/** At most this many problems are spelled out in one message (the count says how many there are). */
const MAX_LISTED_PROBLEMS = 12;

/**
 * How many problems a list holds: the draft's check folds a field's many problems into one line,
 * "draft.threading: 7 more problems", which counts as 7.
 */
function problemCount(problems: readonly string[]): number {
  let n = 0;
  for (const p of problems) n += Number(/: (\d+) more problems?$/.exec(p)?.[1] ?? 1);
  return n;
}

/** A document that could not be read: names its source and every problem, counted. */
export class DocumentError extends Error {
  /** How many problems there are (a folded "N more problems" line counts N). */
  readonly count: number;
  constructor(
    /** Where the document came from: a file name, "this link's fabric", "local storage". */
    readonly source: string,
    /** Each problem as "field: what is wrong". */
    readonly problems: readonly string[],
  ) {
    const count = problemCount(problems);
    const listed = problems.slice(0, MAX_LISTED_PROBLEMS).join('; ');
    const more = problems.length > MAX_LISTED_PROBLEMS ? `; and ${problems.length - MAX_LISTED_PROBLEMS} more` : '';
    super(`${source}: ${count === 1 ? '' : `${count} problems: `}${listed}${more}`);
    this.name = 'DocumentError';
    this.count = count;
  }
}

// ---------------------------------------------------------------------------------------------
// The schema. Each field's error says what it expected in a designer's words; the field's path is
// added when the problems are gathered (problemText).


/** An error function: "missing" for an absent field, else "expected <what>, got <value>". */
function expected(what: string) {
  return (iss: { input?: unknown }) => (iss.input === undefined ? 'missing' : `expected ${what}, got ${describeValue(iss.input)}`);
}

/** A whole number in [min, max]. */
function wholeNumber(min: number, max: number, what = 'a whole number') {
  return z
    .number({ error: expected(what) })
    .refine((v) => Number.isInteger(v) && v >= min && v <= max, { error: (iss) => `${describeValue(iss.input)} is not a whole number in [${min}, ${max}]` });
}

function numberIn(min: number, max: number, unit = '') {
  return z
    .number({ error: expected('a number') })
    .refine((v) => Number.isFinite(v) && v >= min && v <= max, { error: (iss) => `${describeValue(iss.input)} is out of range [${min}, ${max}]${unit}` });
}

function finite() {
  return z.number({ error: expected('a finite number') }).refine(Number.isFinite, { error: (iss) => `${describeValue(iss.input)} is not a finite number` });
}

/** One of a list of choices (a string or a number). */
function oneOf<T extends string | number>(choices: readonly T[]) {
  const list = choices.map((c) => JSON.stringify(c)).join(', ');
  return z.custom<T>((v) => (choices as readonly unknown[]).includes(v), {
    error: (iss) => (iss.input === undefined ? 'missing' : `${describeValue(iss.input)} is not one of ${list}`),
  });
}

/** An object of exactly these fields; an unknown field is reported with the known ones. */
function fields<S extends z.core.$ZodLooseShape>(what: string, shape: S) {
  const known = Object.keys(shape).join(', ');
  return z.strictObject(shape, {
    error: (iss) =>
      iss.code === 'unrecognized_keys'
        ? `unknown field${iss.keys.length > 1 ? 's' : ''} ${iss.keys.map((k) => JSON.stringify(k)).join(', ')}; ${what} has ${known}`
        : iss.input === undefined
          ? 'missing'
          : `expected ${what} { ${known} }, got ${describeValue(iss.input)}`,
  });
}

function nameSchema(what: string, longest: number) {
  return z
    .string({ error: expected(`${what} (text)`) })
    .refine((s) => s.trim().length > 0, { error: `${what} is empty` })
    .refine((s) => s.length <= longest, { error: (iss) => `${describeValue(iss.input)} is longer than ${longest} characters` });
}

/** The fields of each kind of draft (the draft's own check knows their values, not unknown fields). */
const draftFields: Readonly<Record<DraftKind, readonly string[]>> = {
  treadling: ['kind', 'shafts', 'treadles', 'threading', 'tieup', 'treadling'],
  liftplan: ['kind', 'shafts', 'threading', 'liftplan'],
  drawdown: ['kind', 'pattern'],
};

/** A draft, checked by the draft's own check (src/model/draft/check.ts), its messages placed under `draft.`. */
const draftSchema = z.unknown().superRefine((d, ctx) => {
  if (d === undefined) return void ctx.addIssue({ code: 'custom', message: 'missing' });
  if (typeof d !== 'object' || d === null || Array.isArray(d)) {
    return void ctx.addIssue({ code: 'custom', message: `expected a draft { kind: "treadling" | "liftplan" | "drawdown", ... }, got ${describeValue(d)}` });
  }
  const kind = (d as { kind?: unknown }).kind;
  const known = typeof kind === 'string' && Object.hasOwn(draftFields, kind) ? draftFields[kind as DraftKind] : undefined;
  const unknown = known ? Object.keys(d).filter((k) => !known.includes(k)) : [];
  if (unknown.length > 0) {
    const names = unknown.map((k) => JSON.stringify(k)).join(', ');
    ctx.addIssue({ code: 'custom', message: `unknown field${unknown.length > 1 ? 's' : ''} ${names}; a ${String(kind)} draft has ${known!.join(', ')}` });
  }
  const pattern = kind === 'drawdown' ? (d as { pattern?: unknown }).pattern : undefined;
  if (typeof pattern === 'object' && pattern !== null && !Array.isArray(pattern)) {
    const extra = Object.keys(pattern).filter((k) => k !== 'rows');
    if (extra.length > 0) ctx.addIssue({ code: 'custom', path: ['pattern'], message: `unknown field ${extra.map((k) => JSON.stringify(k)).join(', ')}; a pattern has rows` });
  }
  for (const problem of checkDraft(d as Draft)) {
    const m = /^(\w+): ([^]*)$/.exec(problem);
    ctx.addIssue(m ? { code: 'custom', path: [m[1]], message: m[2] } : { code: 'custom', message: problem });
  }
})
  // A good draft's fields in their declared order (the saved file's key order).
  .transform((d) => Object.fromEntries(draftFields[(d as Draft).kind].map((k) => [k, (d as Record<string, unknown>)[k]]))) as unknown as z.ZodType<Draft>;

/** The fabric parameters' own checks, one per parameter (their messages start with its name). */
const paramShape = fabricParamsSchema.shape as Record<keyof FabricParams, z.ZodType>;

/** A colour plan: a list (required here, unlike in FabricParams) with the parameter's own checks. */
function planSchema(key: SequenceParamKey) {
  const stripes = paramShape[key] as unknown as z.ZodType<unknown, unknown[]>;
  return z.array(z.unknown(), { error: expected('a list of stripes [{ count, diffuse, specular? }]') }).pipe(stripes);
}

const colourwaySchema = fields('a colourway', {
  name: nameSchema('a colourway name', MAX_COLOURWAY_NAME),
  ...Object.fromEntries(baseDiffuseKeys.map((k) => [k, paramShape[k]])),
  ...Object.fromEntries(sequenceParamKeys.map((k) => [k, planSchema(k)])),
});

const colourwaysSchema = fields('the colourways', {
  // The count is checked before the colourways are: a hostile file's 100,000 of them would take seconds to check one by one.
  list: z
    .array(z.unknown(), { error: expected('a list of colourways') })
    .max(MAX_COLOURWAYS, { error: (iss) => `${(iss.input as unknown[]).length} colourways; a document has 1 to ${MAX_COLOURWAYS}` })
    .pipe(z.array(colourwaySchema)),
  active: wholeNumber(0, MAX_COLOURWAYS - 1, 'the index of the colourway the fabric wears'),
}).superRefine((cw, ctx) => {
  const list = cw.list as unknown as Colourways['list'];
  if (list.length < 1) {
    ctx.addIssue({ code: 'custom', path: ['list'], message: `${list.length} colourways; a document has 1 to ${MAX_COLOURWAYS}` });
  }
  // Names compare ignoring case, as the colourway editor's (colourways.ts).
  const seen = new Map<string, number>();
  list.forEach((c, i) => {
    if (typeof c?.name !== 'string') return;
    const key = c.name.toLowerCase();
    const first = seen.get(key);
    if (first !== undefined) ctx.addIssue({ code: 'custom', path: ['list', i, 'name'], message: `${describeValue(c.name)} is also colourway ${first}'s name; names must differ` });
    else seen.set(key, i);
  });
  if (list.length > 0 && typeof cw.active === 'number' && cw.active >= list.length) {
    ctx.addIssue({ code: 'custom', path: ['active'], message: `${cw.active} is not a colourway; there ${list.length === 1 ? 'is 1 (0)' : `are ${list.length} (0 to ${list.length - 1})`}` });
  }
});

const yarnSchema = fields('the yarn', Object.fromEntries([...yarnNumberKeys, ...yarnColourKeys].map((k) => [k, paramShape[k]])));

const point = z.tuple([finite(), finite(), finite()], { error: expected('a point [x, y, z] in metres') });

/** The full document; its output keeps the fields in this order (documentToJson's key order). */
export const documentSchema = fields('a Weft studio document', {
  version: z.literal(STUDIO_DOCUMENT_VERSION, { error: (iss) => (iss.input === undefined ? 'missing' : `${describeValue(iss.input)} is not a Weft document version; this studio reads version ${STUDIO_DOCUMENT_VERSION}`) }),
  name: nameSchema('the fabric name', MAX_FABRIC_NAME),
  draft: draftSchema,
  colourways: colourwaysSchema,
  density: fields('a density', {
    endsPerCm: numberIn(DENSITY_PER_CM.min, DENSITY_PER_CM.max, ' ends per cm'),
    picksPerCm: numberIn(DENSITY_PER_CM.min, DENSITY_PER_CM.max, ' picks per cm'),
  }),
  units: oneOf(unitChoices),
  yarn: yarnSchema,
  scene: fields('a scene', {
    name: oneOf(sceneChoices),
    lighting: oneOf(lightingNames),
    keyAzimuthDeg: numberIn(-360, 360, ' degrees'),
    keyElevationDeg: numberIn(-90, 90, ' degrees'),
    background: oneOf(backgroundNames),
    animate: z.boolean({ error: expected('true or false') }),
  }),
  wash: fields('a wash', {
    mode: oneOf(washModes),
    seed: wholeNumber(0, Number.MAX_SAFE_INTEGER, 'a whole number from 0 up'),
    strength: numberIn(0, 1),
  }),
  view: fields('a view', { position: point, target: point }).nullable(),
  quality: fields('a quality', {
    aaMode: oneOf(aaModes),
    footprintSlices: oneOf(FOOTPRINT_SLICE_CHOICES),
    footprintFilter: oneOf(FOOTPRINT_FILTER_CHOICES),
  }),
}) as unknown as z.ZodType<StudioDocument>;

/** "draft.threading[4]" from a path. */
function pathText(path: readonly PropertyKey[]): string {
  return path.map((k, n) => (typeof k === 'number' ? `[${k}]` : n ? `.${String(k)}` : String(k))).join('');
}

/**
 * "field: what is wrong" for one issue. The fabric parameters' messages already start with their
 * own name ("fresnelF0: 3 is out of range"), or a path below it ("pattern.rows[2]: ..."): the part of
 * the path they name is not repeated.
 */
function problemText(issue: z.core.$ZodIssue): string {
  const path = issue.path;
  for (let k = 0; k < path.length; k++) {
    if (typeof path[k] !== 'string') continue;
    const own = pathText(path.slice(k));
    const rest = issue.message.slice(own.length);
    if (issue.message.startsWith(own) && /^[:.[]/.test(rest)) {
      return k === 0 ? issue.message : `${pathText(path.slice(0, k))}.${issue.message}`;
    }
  }
  return path.length === 0 ? issue.message : `${pathText(path)}: ${issue.message}`;
}

/**
 * A document from parsed JSON (a file, a link, storage), checked whole; `source` names where it
 * came from in the error. Throws DocumentError listing every problem.
 */
export function parseDocument(input: unknown, source: string): StudioDocument {
  if (typeof input !== 'object' || input === null || Array.isArray(input)) {
    throw new DocumentError(source, [`expected a Weft studio document (a JSON object), got ${describeValue(input)}`]);
  }
  const version = (input as { version?: unknown }).version;
  if (typeof version === 'number' && Number.isInteger(version) && version > STUDIO_DOCUMENT_VERSION) {
    throw new DocumentError(source, [`made by a newer Weft (version ${version}); this studio reads version ${STUDIO_DOCUMENT_VERSION}`]);
  }
  const r = documentSchema.safeParse(input);
  if (!r.success) throw new DocumentError(source, r.error.issues.map(problemText));
  return r.data;
}

// ---------------------------------------------------------------------------------------------
// Documents made here: from a preset, and the studio's first.

/** Centimetres a uv unit on the drape, the scene the presets' densities were chosen for. */
export const DRAPE_CM_PER_UV = metresPerUv.drape * 100;

/**
 * The key light as the drape's light rig places it (src/three/scenes/index.ts: the sun at
 * (1.6, 3.2, 1.2) looking at (0, 0.2, 0)): azimuth from +z towards +x, elevation above the horizon.
 */
const DRAPE_KEY = { azimuthDeg: (Math.atan2(1.6, 1.2) * 180) / Math.PI, elevationDeg: (Math.atan2(3.0, 2.0) * 180) / Math.PI };

export function defaultScene(): StudioDocument['scene'] {
  return { name: 'drape', lighting: 'room', keyAzimuthDeg: DRAPE_KEY.azimuthDeg, keyElevationDeg: DRAPE_KEY.elevationDeg, background: 'dark', animate: false };
}

export function defaultQuality(): StudioDocument['quality'] {
  return { aaMode: 'analytic', footprintSlices: SHEAR_SLICES, footprintFilter: DEFAULT_FOOTPRINT_FILTER };
}

/** The yarn fields of a full parameter set. */
export function yarnOf(p: FabricParams): Yarn {
  const yarn: Record<string, number | string> = {};
  for (const k of yarnNumberKeys) yarn[k] = p[k];
  for (const k of yarnColourKeys) yarn[k] = p[k];
  return yarn as Yarn;
}

/**
 * A preset as a document: its weave drafted (the smallest four-part draft, as every preset's
 * fits the editor's shafts and treadles; editableDraft falls back to a liftplan or the drawdown
 * for a weave that does not), one colourway named after it, its density on the drape.
 */
export function documentFromPreset(name: PresetName): StudioDocument {
  const p = presets[name];
  if (!p) throw new RangeError(`documentFromPreset: no preset named ${describeValue(name)}`);
  const label = presetLabels[name];
  const d = densityOf(p, DRAPE_CM_PER_UV);
  return {
    version: STUDIO_DOCUMENT_VERSION,
    name: label,
    draft: editableDraft(p.pattern),
    colourways: { list: [colourwayOf(p, label)], active: 0 },
    density: { endsPerCm: d.endsPerCm, picksPerCm: d.picksPerCm },
    units: 'cm',
    yarn: yarnOf(p),
    scene: defaultScene(),
    wash: { mode: 'off', seed: 1, strength: 1 },
    view: null,
    quality: defaultQuality(),
  };
}

/** The studio's first document: the denim preset on the drape. */
export function defaultDocument(): StudioDocument {
  return documentFromPreset('denim');
}

// ---------------------------------------------------------------------------------------------
// The fabric the material wears.

/** Drawdowns already made, by draft: an unchanged draft keeps its pattern's identity (no re-upload). */
const drawdowns = new WeakMap<Draft, FabricParams['pattern']>();

function drawdownOf(draft: Draft): FabricParams['pattern'] {
  let pattern = drawdowns.get(draft);
  if (!pattern) {
    pattern = draftPattern(draft);
    drawdowns.set(draft, pattern);
  }
  return pattern;
}

/**
 * The fabric parameters of a document on a mesh of `cmPerUvUnit` cm a uv unit: the draft's
 * drawdown, the active colourway, the yarn, and the density in threads per uv unit. Throws a
 * DocumentError naming the field when the result is not a valid fabric (a density too fine for
 * the scene's uv scale, say).
 */
export function fabricOf(doc: StudioDocument, cmPerUvUnit: number): FabricParams {
  const source = `the fabric of ${describeValue(doc.name)}`;
  if (!(cmPerUvUnit > 0) || !Number.isFinite(cmPerUvUnit)) throw new DocumentError(source, [`the scene's scale: ${describeValue(cmPerUvUnit)} cm a uv unit is not a length`]);
  const colourway = doc.colourways.list[doc.colourways.active];
  if (!colourway) throw new DocumentError(source, [`colourways.active: ${doc.colourways.active} is not a colourway`]);
  const [u, v] = threadsPerUvUnit(doc.density, cmPerUvUnit);
  const problems: string[] = [];
  for (const [key, perUv, perCm, what] of [
    ['threadsPerUnitU', u, doc.density.endsPerCm, 'ends'],
    ['threadsPerUnitV', v, doc.density.picksPerCm, 'picks'],
  ] as const) {
    const spec = parameterSpecs[key];
    if (!(perUv >= spec.min && perUv <= spec.max)) {
      problems.push(`density.${what}PerCm: ${describeValue(perCm)} ${what} per cm on a scene of ${describeValue(cmPerUvUnit)} cm a uv unit is ${describeValue(perUv)} a uv unit; the material weaves ${spec.min} to ${spec.max}`);
    }
  }
  if (problems.length) throw new DocumentError(source, problems);
  const params: FabricParams = {
    pattern: drawdownOf(doc.draft),
    threadsPerUnitU: u,
    threadsPerUnitV: v,
    ...doc.yarn,
    warpDiffuse: colourway.warpDiffuse,
    weftDiffuse: colourway.weftDiffuse,
    warpColours: colourway.warpColours,
    weftColours: colourway.weftColours,
  };
  const r = validateParams(params);
  if (!r.ok) throw new DocumentError(source, r.errors);
  return r.params;
}

// ---------------------------------------------------------------------------------------------
// The JSON file.

/** Lines that fit this many characters are kept on one line. */
const INLINE_WIDTH = 72;

/** A value on one line: lists as compact JSON, objects spaced as `{ "count": 4, "diffuse": "#101012" }`. */
function inline(value: unknown): string {
  if (value === null || typeof value !== 'object') return JSON.stringify(value);
  if (Array.isArray(value)) return `[${value.map(inline).join(',')}]`;
  const entries = Object.entries(value).filter(([, v]) => v !== undefined);
  return entries.length === 0 ? '{}' : `{ ${entries.map(([k, v]) => `${JSON.stringify(k)}: ${inline(v)}`).join(', ')} }`;
}

/**
 * JSON, indented, keys in the order given: lists of numbers or strings and short objects stay on
 * one line, so a 1024-end threading is one line, a drawdown one line a pick, a stripe one line.
 */
function pretty(value: unknown, indent: string): string {
  if (value === null || typeof value !== 'object') return JSON.stringify(value);
  const flat = inline(value);
  const inner = indent + '  ';
  if (Array.isArray(value)) {
    if (value.every((x) => x === null || typeof x !== 'object') || flat.length <= INLINE_WIDTH) return flat;
    return `[\n${value.map((x) => inner + pretty(x, inner)).join(',\n')}\n${indent}]`;
  }
  if (flat.length <= INLINE_WIDTH) return flat;
  const entries = Object.entries(value).filter(([, v]) => v !== undefined);
  return `{\n${entries.map(([k, v]) => `${inner}${JSON.stringify(k)}: ${pretty(v, inner)}`).join(',\n')}\n${indent}}`;
}

/** The document as the studio saves it: checked, keys in the schema's order, indented. */
export function documentToJson(doc: StudioDocument): string {
  return pretty(parseDocument(doc, 'the studio\'s document'), '') + '\n';
}

/** A saved file: its JSON parsed (a parse error says where) and the document checked. */
export function documentFromJson(text: string, fileName: string): StudioDocument {
  return parseDocument(parseJson(text, fileName), fileName);
}

/** JSON.parse with an error that names the source and, where the parser says, the line and column. */
export function parseJson(text: string, source: string): unknown {
  try {
    return JSON.parse(text);
  } catch (e) {
    // V8 quotes the text around the error, line breaks and all: written as \n, the message stays one line.
    const message = (e instanceof Error ? e.message : String(e)).replace(/\r\n|\r|\n/g, '\\n');
    const at = /position (\d+)/.exec(message);
    let where = '';
    if (at) {
      const before = text.slice(0, Number(at[1]));
      const line = before.split('\n').length;
      where = ` (line ${line}, column ${before.length - before.lastIndexOf('\n')})`;
    }
    throw new DocumentError(source, [`not JSON: ${message}${where}`]);
  }
}
