/**
 * `weft render` options: definition (commander) and validation, separate
 * from running anything so they can be unit-tested. The wash and garment inputs are checked in
 * renderInputs.ts, the cloth's --wif, --density and --true-scale in renderCloth.ts.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { basename, dirname, extname, resolve } from 'node:path';
import { Command, CommanderError } from 'commander';
import { aaModes, aaModeSpecs, findPreset, FOOTPRINT_SLICE_CHOICES, isFootprintFilter, isFootprintSlices, mergeParams, presetNames, SHEAR_SLICES, type AaMode, type FabricParams } from '../model/index.ts';
import { clothSideNames, distances as DISTANCES, garmentScenes, sceneNames as SCENES, type AnySceneName, type ClothSideName, type Distance, type SceneName } from '../three/scenes/index.ts';
import { checkRenderInputs, inputFileProblem, loadRenderInputs, type RawRenderInputs, type RenderInputs } from './renderInputs.ts';
import { checkClothOptions, DEFAULT_WIF_DENSITY, densityLine, type RawClothOptions, type WifRequest } from './renderCloth.ts';
import { byteLimitProblem, JSON_MAX_BYTES } from '../model/limits.ts';
import { problemCount } from '../model/params.ts';
import { debugViews, type DebugView, type FootprintFilter, type FootprintSlices } from '../three/WovenFabricMaterial.ts';

export { SCENES, DISTANCES, type SceneName, type Distance };

/** What --scene takes: the test scenes and the garment scenes (the jeans). */
export const RENDER_SCENES: readonly AnySceneName[] = Object.freeze([...SCENES, ...garmentScenes]);

/** Largest supersampling factor per axis (ssaa^2 renders of the output size). */
export const MAX_SSAA = 8;

/** --timeout's default, seconds: the render on the page, from the scene's set-up to the PNG (the browser's start is bounded on its own). */
export const DEFAULT_RENDER_TIMEOUT_S = 300;
/** --timeout's largest value, seconds (a day). */
export const MAX_RENDER_TIMEOUT_S = 86_400;

export const MIN_SIZE = 16;
export const MAX_SIZE = 8192;

export const RENDER_DEFAULTS = Object.freeze({
  preset: 'denim',
  /** The preset whose yarn look a --wif draft is woven in when --preset is not given. */
  wifPreset: 'plain',
  scene: 'drape' as SceneName,
  width: 1280,
  height: 720,
  distance: 'far' as Distance,
  ssaa: 3,
  aa: 'analytic' as AaMode,
  debug: 'none' as DebugView,
  slices: String(SHEAR_SLICES),
  footprintFilter: 'box',
});

/** A render; `wash`, `garment` and `warnings` (RenderInputs) come from --wash, --wash-strength and --garment. */
export interface RenderRequest extends RenderInputs {
  preset: string;
  scene: AnySceneName;
  width: number;
  height: number;
  /** The output file as the user gave it (or the default `<preset>-<scene>.png`): for messages. */
  out: string;
  /** `out` resolved against the working directory. */
  outPath: string;
  distance: Distance;
  /** The parsed JSON object from --params, when given. */
  params?: Record<string, unknown>;
  /** The preset with --params laid over it, validated. */
  fabric: FabricParams;
  /** Supersampling per axis: ssaa x ssaa stratified jittered renders at the output size, averaged in linear light. */
  ssaa: number;
  /** The material's anti-aliasing mode. */
  aa: AaMode;
  /** The material's debug view. */
  debug: DebugView;
  /** The material's footprintSlices (the analytic mode's slices of a sheared footprint). */
  slices: FootprintSlices;
  /** The material's footprintFilter (what the analytic mode averages a pixel over). */
  footprintFilter: FootprintFilter;
  /** Which faces of the cloth to draw; absent: the scene's own choice. */
  side?: ClothSideName;
  /** --params resolved against the working directory, when given. */
  paramsPath?: string;
  /** --wif: the draft the fabric's pattern, colours and density come from. */
  wif?: WifRequest;
  /** What the user is told about the cloth (its density and uv scale), one line each; not warnings. */
  notes?: string[];
  /** --timeout in milliseconds: the render fails with exit code 1 when it takes longer. */
  timeoutMs: number;
  /** --verbose: failures print their stack trace and the page's log. */
  verbose: boolean;
}

export interface ArgsError {
  /** One line, starting "weft render: ". */
  error: string;
}

export type ParseRenderArgsResult = RenderRequest | ArgsError;

export function isArgsError(r: ParseRenderArgsResult): r is ArgsError {
  return typeof (r as ArgsError).error === 'string';
}

export interface ParseRenderArgsOptions {
  /** Directory relative paths are resolved against (default process.cwd()). */
  cwd?: string;
}

/** The raw option values commander collects (all strings). */
export interface RawRenderOptions extends RawRenderInputs, RawClothOptions {
  /** Absent: RENDER_DEFAULTS.preset, or RENDER_DEFAULTS.wifPreset with --wif. */
  preset?: string;
  scene: string;
  width: string;
  height: string;
  out?: string;
  params?: string;
  distance: string;
  ssaa: string;
  aa: string;
  debug: string;
  slices: string;
  footprintFilter: string;
  side?: string;
  /** Seconds, as typed; absent: DEFAULT_RENDER_TIMEOUT_S. */
  timeout?: string;
  verbose?: boolean;
}

const PREFIX = 'weft render: ';

/** --aa's help: each mode of the table (src/model/modes.ts) with its summary, one a line. */
const AA_HELP = `the fabric's anti-aliasing, one of:\n${aaModes.map((m) => `${m}: ${aaModeSpecs[m].summary}`).join('\n')}`;

/** Add the `render` options to `cmd` (used by both parseRenderArgs and the `weft` program). */
export function defineRenderOptions(cmd: Command): Command {
  return cmd
    .option('--preset <name>', `fabric preset (default: ${RENDER_DEFAULTS.preset}; with --wif: ${RENDER_DEFAULTS.wifPreset}, whose yarn look the draft is woven in)`)
    .option('--wif <file.wif>', `weave a WIF draft: its pattern, colours and density (its thread spacing, else ${DEFAULT_WIF_DENSITY.endsPerCm} x ${DEFAULT_WIF_DENSITY.picksPerCm} per cm), in --preset's yarns`)
    .option('--density <d>', "real thread density, e.g. 28x20/cm (ends x picks per cm) or 70x50/in (EPI x PPI): the preset or draft woven at it on the scene's uv scale (a --garment's uvs taken as metres)")
    .option('--true-scale', "weave the preset at its real cloth's density instead of its coarser, legible default")
    .option('--scene <scene>', `scene: ${RENDER_SCENES.join(', ')}`, RENDER_DEFAULTS.scene)
    .option('--width <px>', `image width in pixels, ${MIN_SIZE}..${MAX_SIZE}`, String(RENDER_DEFAULTS.width))
    .option('--height <px>', `image height in pixels, ${MIN_SIZE}..${MAX_SIZE}`, String(RENDER_DEFAULTS.height))
    .option('--out <file.png>', 'output PNG (default: <preset or draft>-<scene>.png)')
    .option('--params <file.json>', 'JSON file of fabric parameters overriding the preset')
    .option('--distance <distance>', `camera distance: ${DISTANCES.join(', ')}`, RENDER_DEFAULTS.distance)
    .option('--ssaa <n>', `supersampling per axis, 1..${MAX_SSAA} (1 = the raw one-sample shader)`, String(RENDER_DEFAULTS.ssaa))
    .option('--aa <mode>', AA_HELP, RENDER_DEFAULTS.aa)
    .option('--footprint-filter <name>', "analytic mode: what a pixel averages over, box (the footprint alone) or low-pass (two boxes: fewer moiré arcs, slower)", RENDER_DEFAULTS.footprintFilter)
    .option('--slices <n>', `analytic mode: slices of a sheared pixel footprint, ${FOOTPRINT_SLICE_CHOICES.join(', ')} (1 = off: faster, less exact where a twill's diagonal crosses a pixel)`, RENDER_DEFAULTS.slices)
    .option('--debug <view>', `debug view: ${debugViews.join(', ')} (lod: the LOD level / footprint per pixel)`, RENDER_DEFAULTS.debug)
    .option('--side <faces>', `faces of the cloth to draw: ${clothSideNames.join(', ')} (back faces show the cloth's back weave; default: double for jeans and garments, else front)`)
    .option('--wash <seed|file>', "a wash: an integer seed (procedural, over the scene's uv layout) or a PNG / JPEG wash map over the garment's uv range")
    .option('--wash-strength <0..1>', 'scales the wash (default 1)')
    .option('--garment <file>', 'render this garment (.glb, .gltf or .obj with uvs) instead of --scene, framed on its bounding box')
    .option('--up <y|z>', "the --garment file's up axis (default: y for glTF; for OBJ guessed from its shape and exporter, with a warning when z)")
    .option('--units <m|cm|mm|in>', "the --garment file's units (default: metres for glTF; for OBJ guessed from its size, with a warning when not metres)")
    .option('--timeout <seconds>', `give up (exit code 1) when the render takes longer than this, once the browser has started, 1..${MAX_RENDER_TIMEOUT_S} (default ${DEFAULT_RENDER_TIMEOUT_S})`)
    .option('--verbose', "on failure, print the stack trace and the render page's log");
}

function parseSize(name: string, value: string): number | ArgsError {
  const ok = /^[0-9]+$/.test(value) && Number(value) >= MIN_SIZE && Number(value) <= MAX_SIZE;
  if (!ok) return { error: `${PREFIX}--${name} must be an integer from ${MIN_SIZE} to ${MAX_SIZE}, got "${value}"` };
  return Number(value);
}

function oneOf<T extends string>(what: string, value: string, choices: readonly T[]): T | ArgsError {
  if ((choices as readonly string[]).includes(value)) return value as T;
  return { error: `${PREFIX}unknown ${what} "${value}"; choose one of ${choices.join(', ')}` };
}

type ParamsRead = { ok: true; value: Record<string, unknown> } | { ok: false; error: string };

function readParams(file: string, path: string): ParamsRead {
  const fail = (error: string): ParamsRead => ({ ok: false, error: PREFIX + error });
  const problem = inputFileProblem('params file', file, path);
  if (problem) return fail(problem);
  const tooBig = byteLimitProblem(`params file "${file}"`, statSync(path).size, JSON_MAX_BYTES);
  if (tooBig) return fail(tooBig);
  let text: string;
  try {
    text = readFileSync(path, 'utf8');
  } catch (e) {
    return fail(`cannot read params file "${file}": ${e instanceof Error ? e.message : String(e)}`);
  }
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    // V8 quotes the text around the error, line breaks and all: written as \n, the message stays one line (as document.ts's parseJson).
    const why = (e instanceof Error ? e.message : String(e)).replace(/\r\n|\r|\n/g, '\\n');
    return fail(`params file "${file}" is not valid JSON: ${why}`);
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value)) {
    const kind = value === null ? 'null' : Array.isArray(value) ? 'an array' : `a ${typeof value}`;
    return fail(`params file "${file}" must hold a JSON object, not ${kind}`);
  }
  return { ok: true, value: value as Record<string, unknown> };
}

/** Validate what commander collected. */
export function validateRenderOptions(raw: RawRenderOptions, opts: ParseRenderArgsOptions = {}): ParseRenderArgsResult {
  const cwd = opts.cwd ?? process.cwd();

  const preset = raw.preset ?? (raw.wif !== undefined ? RENDER_DEFAULTS.wifPreset : RENDER_DEFAULTS.preset);
  const base = findPreset(preset);
  if (!base) return { error: `${PREFIX}unknown preset "${preset}"; choose one of ${presetNames.join(', ')}` };

  const scene = oneOf('scene', raw.scene, RENDER_SCENES);
  if (typeof scene !== 'string') return scene;
  const width = parseSize('width', raw.width);
  if (typeof width !== 'number') return width;
  const height = parseSize('height', raw.height);
  if (typeof height !== 'number') return height;
  const distance = oneOf('distance', raw.distance, DISTANCES);
  if (typeof distance !== 'string') return distance;
  const aa = oneOf('aa mode', raw.aa, aaModes);
  if (typeof aa !== 'string') return aa;
  const debug = oneOf('debug view', raw.debug, debugViews);
  if (typeof debug !== 'string') return debug;
  const slices = Number(raw.slices);
  if (!isFootprintSlices(slices) || !/^[0-9]+$/.test(raw.slices)) {
    return { error: `${PREFIX}--slices must be one of ${FOOTPRINT_SLICE_CHOICES.join(', ')}, got "${raw.slices}"` };
  }
  const footprintFilter = raw.footprintFilter === 'low-pass' ? 'lowPass' : raw.footprintFilter;
  if (!isFootprintFilter(footprintFilter)) return { error: `${PREFIX}--footprint-filter must be low-pass or box, got "${raw.footprintFilter}"` };
  let side: ClothSideName | undefined;
  if (raw.side !== undefined) {
    const s = oneOf('side', raw.side, clothSideNames);
    if (typeof s !== 'string') return s;
    side = s;
  }
  const timeoutS = raw.timeout === undefined ? DEFAULT_RENDER_TIMEOUT_S : Number(raw.timeout);
  if (!/^[0-9]+(\.[0-9]+)?$/.test(raw.timeout ?? '1') || !(timeoutS >= 1 && timeoutS <= MAX_RENDER_TIMEOUT_S)) {
    return { error: `${PREFIX}--timeout must be a number of seconds from 1 to ${MAX_RENDER_TIMEOUT_S}, got "${raw.timeout}"` };
  }
  const ssaa = Number(raw.ssaa);
  if (!/^[0-9]+$/.test(raw.ssaa) || ssaa < 1 || ssaa > MAX_SSAA) {
    return { error: `${PREFIX}--ssaa must be an integer from 1 to ${MAX_SSAA}, got "${raw.ssaa}"` };
  }
  if (width * ssaa > MAX_SIZE || height * ssaa > MAX_SIZE) {
    // The average is kept in float32 targets of the output size: the same memory bound as a
    // render ssaa times larger in 8 bits.
    return { error: `${PREFIX}${width}x${height} with --ssaa ${ssaa} is over the ${Math.floor(MAX_SIZE / ssaa)} px a side that supersampling allows at --ssaa ${ssaa} (${MAX_SIZE} / ${ssaa}); lower --ssaa or the size` };
  }

  const inputs = checkRenderInputs(raw, cwd);
  if (!inputs.ok) return { error: PREFIX + inputs.error };
  const garment = inputs.inputs.garment;
  const cloth = checkClothOptions(raw, base, preset, scene, garment !== undefined, cwd);
  if (!cloth.ok) return { error: PREFIX + cloth.error };
  const { wif } = cloth.cloth;
  const name = wif ? basename(wif.file, extname(wif.file)) : preset;
  const out = raw.out ?? `${name}-${garment ? basename(garment.file, extname(garment.file)) : scene}.png`;
  if (!/\.png$/i.test(out)) return { error: `${PREFIX}--out must name a .png file, got "${out}"` };
  const outPath = resolve(cwd, out);
  const outDir = dirname(outPath);
  if (!existsSync(outDir) || !statSync(outDir).isDirectory()) {
    return { error: `${PREFIX}cannot write "${out}": directory "${dirname(out)}" does not exist` };
  }

  const request: RenderRequest = { preset, scene, width, height, out, outPath, distance, ssaa, aa, debug, slices, footprintFilter, ...(side ? { side } : {}), fabric: cloth.cloth.fabric, timeoutMs: timeoutS * 1000, verbose: raw.verbose === true, ...inputs.inputs };
  if (wif) request.wif = wif;
  if (cloth.cloth.warnings.length > 0) request.warnings = [...(request.warnings ?? []), ...cloth.cloth.warnings];
  if (raw.params !== undefined) {
    const paramsPath = resolve(cwd, raw.params);
    const params = readParams(raw.params, paramsPath);
    if (!params.ok) return { error: params.error };
    const merged = mergeParams(cloth.cloth.fabric, params.value);
    if (!merged.ok) {
      const n = problemCount(merged.errors);
      return { error: `${PREFIX}params file "${raw.params}" has ${n} problem${n > 1 ? 's' : ''}: ${merged.errors.join('; ')}` };
    }
    request.params = params.value;
    request.paramsPath = paramsPath;
    request.fabric = merged.params;
  }
  request.notes = [densityLine(cloth.cloth, request.fabric)];
  return request;
}

/**
 * Reads the files of --garment and --wash (the garment must load with uvs, the wash map fit the
 * uv range it covers); passes an ArgsError through. After this, runRender starts nothing in vain.
 */
export async function loadRenderRequest(r: ParseRenderArgsResult): Promise<ParseRenderArgsResult> {
  if (isArgsError(r)) return r;
  const loaded = await loadRenderInputs(r, r.scene);
  return loaded.ok ? { ...r, ...loaded.inputs } : { error: PREFIX + loaded.error };
}

/** Turn a commander parse error into one "weft render: ..." line. */
export function commanderErrorLine(err: CommanderError, prefix = PREFIX): string {
  const msg = err.message.replace(/^error:\s*/, '').split('\n')[0]!.trim().replace(/\.$/, '');
  return `${prefix}${msg}`;
}

/**
 * Parse and validate the arguments after `weft render`
 * (e.g. `['--scene', 'sphere', '--width', '640']`).
 * Returns the request, or `{ error }` with one line for stderr.
 * Reads the --params file; does not start anything.
 */
export function parseRenderArgs(argv: readonly string[], opts: ParseRenderArgsOptions = {}): ParseRenderArgsResult {
  const cmd = defineRenderOptions(new Command('render'))
    .helpOption(false)
    .allowExcessArguments(false)
    .exitOverride()
    .configureOutput({ writeOut: () => undefined, writeErr: () => undefined, outputError: () => undefined });
  try {
    cmd.parse([...argv], { from: 'user' });
  } catch (e) {
    if (e instanceof CommanderError) return { error: commanderErrorLine(e) };
    throw e;
  }
  return validateRenderOptions(cmd.opts<RawRenderOptions>(), opts);
}
