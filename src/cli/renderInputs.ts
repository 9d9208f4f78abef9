/**
 * `weft render`'s wash and garment inputs: --wash (a seed, or a PNG / JPEG wash map), --wash-strength,
 * --garment (glTF, GLB or OBJ with uvs) and its --up and --units. Checked in two steps, both before
 * the browser starts: the option values and that the files exist, with the other options
 * (`checkRenderInputs`, sync), then the files' contents (`loadRenderInputs`, async: a garment's size
 * against GARMENT_MAX_BYTES before it is read, then it loads through three's loaders after
 * garment.ts's checks, and a wash map is validated against the uv range of what it will cover). `pageInputs` turns the result
 * into the render page's FabricRenderParams fields. Messages come without the "weft render: "
 * prefix, which args.ts adds.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { byteLimitProblem, GARMENT_MAX_BYTES } from '../model/limits.ts';
import type { UvBounds, WashMap } from '../model/wash.ts';
import { embedGltfBuffers, GarmentError, garmentUnits, garmentUps, loadGarment, type GarmentUnits, type GarmentUp, type GltfFileReader } from '../three/garment.ts';
import { sceneWashLayout } from '../three/garmentScene.ts';
import type { AnySceneName } from '../three/scenes/index.ts';
import type { FabricRenderParams, WashMapJson } from './page/api.ts';
import { readWashFile } from './washFile.ts';

/** --wash: a procedural wash from a seed, or a wash map file (its map once loadRenderInputs read it). */
export type WashRequest =
  | { kind: 'seed'; seed: number; strength?: number }
  | { kind: 'file'; file: string; path: string; strength?: number; map?: WashMap };

/** --garment: the file, and once loadRenderInputs read it, its bytes and uv range. */
export interface GarmentRequest {
  file: string;
  path: string;
  data?: Uint8Array;
  uvBounds?: UvBounds;
  /**
   * The file's up axis and units: --up and --units as given, and once loadRenderInputs read the
   * file, as loadGarment settled them (given, glTF's y-up metres, or guessed for an OBJ); the render
   * page's garment field carries them so that it turns the garment as Node did, without guessing.
   */
  up?: GarmentUp;
  units?: GarmentUnits;
  /** Triangles, once loadRenderInputs read the file (for messages about the garment's size). */
  triangles?: number;
}

export interface RenderInputs {
  wash?: WashRequest;
  garment?: GarmentRequest;
  /** Allowed but probably not meant (e.g. a wash map of one value); one line each. */
  warnings?: string[];
}

/** The option values commander collects for these inputs. */
export interface RawRenderInputs {
  wash?: string;
  washStrength?: string;
  garment?: string;
  /** --up: the garment file's up axis. */
  up?: string;
  /** --units: the garment file's units. */
  units?: string;
}

export type InputsResult = { ok: true; inputs: RenderInputs } | { ok: false; error: string };

const WASH_FILE = /\.(png|jpe?g)$/i;
const GARMENT_FILE = /\.(glb|gltf|obj)$/i;

/** Why `file` (resolved: `path`) cannot be read as the `what`, or undefined: it is missing or a directory. */
export function inputFileProblem(what: string, file: string, path: string): string | undefined {
  if (!existsSync(path)) return `${what} "${file}" does not exist`;
  if (statSync(path).isDirectory()) return `${what} "${file}" is a directory`;
  return undefined;
}

function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** Why fs could not read `path`, in words and one line: "no such file /x/a.bin", "permission denied for /x/a.bin". */
function readProblem(e: unknown, path: string): string {
  const code = (e as NodeJS.ErrnoException | undefined)?.code;
  if (code === 'ENOENT') return `no such file ${path}`;
  if (code === 'EACCES' || code === 'EPERM') return `permission denied for ${path}`;
  if (code === 'EISDIR') return `${path} is a directory`;
  return message(e).replace(/\r\n|\r|\n/g, ' ');
}

/** Checks the values of --wash, --wash-strength and --garment, and that their files exist. */
export function checkRenderInputs(raw: RawRenderInputs, cwd: string): InputsResult {
  const fail = (error: string): InputsResult => ({ ok: false, error });
  const inputs: RenderInputs = {};
  let strength: number | undefined;
  if (raw.washStrength !== undefined) {
    if (raw.wash === undefined) return fail('--wash-strength needs --wash');
    strength = Number(raw.washStrength);
    if (raw.washStrength.trim() === '' || !(strength >= 0 && strength <= 1)) return fail(`--wash-strength must be a number from 0 to 1, got "${raw.washStrength}"`);
  }
  const withStrength = strength === undefined ? {} : { strength };
  if (raw.wash !== undefined) {
    const value = raw.wash;
    if (/^[0-9]+$/.test(value)) {
      if (!Number.isSafeInteger(Number(value))) return fail(`--wash seed must be at most ${Number.MAX_SAFE_INTEGER}, got "${value}"`);
      inputs.wash = { kind: 'seed', seed: Number(value), ...withStrength };
    } else if (WASH_FILE.test(value)) {
      const path = resolve(cwd, value);
      const problem = inputFileProblem('wash map', value, path);
      if (problem) return fail(problem);
      inputs.wash = { kind: 'file', file: value, path, ...withStrength };
    } else {
      return fail(`--wash must be an integer seed or a .png or .jpg wash map, got "${value}"`);
    }
  }
  for (const [option, value, choices] of [['--up', raw.up, garmentUps], ['--units', raw.units, garmentUnits]] as const) {
    if (value === undefined) continue;
    if (raw.garment === undefined) return fail(`${option} needs --garment`);
    if (!(choices as readonly string[]).includes(value)) return fail(`${option} must be one of ${choices.join(', ')}, got "${value}"`);
  }
  if (raw.garment !== undefined) {
    if (!GARMENT_FILE.test(raw.garment)) return fail(`--garment must name a .glb, .gltf or .obj file, got "${raw.garment}"`);
    const path = resolve(cwd, raw.garment);
    const problem = inputFileProblem('garment file', raw.garment, path);
    if (problem) return fail(problem);
    inputs.garment = { file: raw.garment, path, ...(raw.up ? { up: raw.up as GarmentUp } : {}), ...(raw.units ? { units: raw.units as GarmentUnits } : {}) };
  }
  return { ok: true, inputs };
}

/**
 * The CLI's reader of the files a .gltf names: relative to the .gltf's folder (fs's errors name the
 * path), each file's size added to `total` (the .gltf's own, to start) and checked against
 * GARMENT_MAX_BYTES before it is read.
 */
function besideFile(path: string, file: string, total: { bytes: number }): GltfFileReader {
  return (name) => {
    const buffer = resolve(dirname(path), name);
    total.bytes += statSync(buffer, { throwIfNoEntry: false })?.size ?? 0; // a missing file: the read below says so
    const problem = byteLimitProblem(`garment file "${file}" with its buffers`, total.bytes, GARMENT_MAX_BYTES);
    if (problem) throw new Error(problem);
    try {
      return readFileSync(buffer);
    } catch (e) {
      throw new Error(readProblem(e, buffer));
    }
  };
}

/**
 * Reads the garment (which must load, with uvs) and the wash map (which must be a PNG or JPEG
 * whose aspect matches the garment's uv range, or the scene's) of `inputs`.
 */
export async function loadRenderInputs(inputs: RenderInputs, scene: AnySceneName): Promise<InputsResult> {
  const fail = (error: string): InputsResult => ({ ok: false, error });
  const loaded: RenderInputs = { ...inputs };
  const warnings: string[] = [...(inputs.warnings ?? [])]; // e.g. a --wif draft's, from args.ts
  if (inputs.garment) {
    const { file, path, up, units } = inputs.garment;
    let data: Uint8Array;
    const total = { bytes: 0 };
    try {
      total.bytes = statSync(path).size;
      const problem = byteLimitProblem(`garment file "${file}"`, total.bytes, GARMENT_MAX_BYTES);
      if (problem) return fail(`${problem}; decimate it (e.g. Blender's Decimate modifier) or split it`);
      data = readFileSync(path);
    } catch (e) {
      // The file existed when checkRenderInputs looked; gone or unreadable since, stat or the read says why.
      return fail(`cannot read garment file "${file}": ${readProblem(e, path)}`);
    }
    try {
      data = embedGltfBuffers(data, file, besideFile(path, file, total));
      const garment = await loadGarment(data, file, { ...(up ? { up } : {}), ...(units ? { units } : {}) });
      const triangles = (garment.geometry.index?.count ?? garment.geometry.getAttribute('position').count) / 3;
      garment.geometry.dispose();
      loaded.garment = { ...inputs.garment, data, uvBounds: garment.uvBounds, up: garment.up, units: garment.units, triangles };
      warnings.push(...garment.warnings);
    } catch (e) {
      return fail(e instanceof GarmentError ? `bad garment: ${e.message}` : `cannot load garment "${file}": ${message(e)}`);
    }
  }
  if (inputs.wash?.kind === 'file') {
    const uvBounds = loaded.garment?.uvBounds ?? sceneWashLayout(scene).bounds;
    try {
      const wash = readWashFile(inputs.wash.path, { uvBounds });
      loaded.wash = { ...inputs.wash, map: wash.map };
      warnings.push(...wash.warnings);
    } catch (e) {
      return fail(`bad wash map: ${message(e)}`);
    }
  }
  if (warnings.length > 0) loaded.warnings = warnings;
  return { ok: true, inputs: loaded };
}

/** A wash map for the page: 8-bit values, base64 (WashMapJson). */
export function washMapJson(map: WashMap, strength?: number): WashMapJson {
  const bytes = Uint8Array.from(map.data, (w) => Math.round(255 * Math.min(1, Math.max(0, w))));
  return { width: map.width, height: map.height, data: Buffer.from(bytes).toString('base64'), bounds: { ...map.bounds }, ...(strength === undefined ? {} : { strength }) };
}

/**
 * The render page's `wash` and `garment` for `inputs` (after loadRenderInputs). With `garmentUrl`
 * (where the harness serves the garment's bytes: Harness.serveBytes) the page fetches the garment
 * from there; without it the bytes travel as base64.
 */
export function pageInputs(inputs: RenderInputs, garmentUrl?: string): Pick<FabricRenderParams, 'wash' | 'garment'> {
  const out: Pick<FabricRenderParams, 'wash' | 'garment'> = {};
  const { wash, garment } = inputs;
  if (wash?.kind === 'seed') {
    out.wash = { seed: wash.seed, ...(wash.strength === undefined ? {} : { strength: wash.strength }) };
  } else if (wash) {
    if (!wash.map) throw new Error(`pageInputs: wash map "${wash.file}" has not been read (loadRenderInputs)`);
    out.wash = washMapJson(wash.map, wash.strength);
  }
  if (garment) {
    if (!garment.data) throw new Error(`pageInputs: garment "${garment.file}" has not been read (loadRenderInputs)`);
    const bytes = garmentUrl !== undefined ? { url: garmentUrl } : { base64: Buffer.from(garment.data).toString('base64') };
    // The settled up axis and units (given, glTF's, or the guess made in Node): the page applies them without guessing again.
    out.garment = { fileName: garment.file, ...bytes, ...(garment.up ? { up: garment.up } : {}), ...(garment.units ? { units: garment.units } : {}) };
  }
  return out;
}
