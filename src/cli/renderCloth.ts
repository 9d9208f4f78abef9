/**
 * `weft render`'s cloth options: --wif (weave a WIF draft: its pattern, colours and density, in
 * the yarn look of --preset), --density (a real thread density, e.g. 28x20/cm or 70x50/in) and
 * --true-scale (a preset at its real cloth's density, presetDensities). A density becomes threads
 * per uv unit through the scene's uv scale: metresPerUv[scene] x 100 cm a uv unit, and for a
 * --garment file, whose uv scale Weft cannot know, 100 cm (uvs in metres). Checked before the
 * browser starts; messages come without the "weft render: " prefix, which args.ts adds.
 */
import { readFileSync, statSync } from 'node:fs';
import { byteLimitProblem, WIF_MAX_BYTES } from '../model/limits.ts';
import { resolve } from 'node:path';
import { atDensity, densityOf, describeDensity, parameterSpecs, parseDensity, presetDensities, presetNames, presets, UnitsError, validateParams, type ClothDensity, type FabricParams, type PresetName } from '../model/index.ts';
import { draftToFabric, noSpacingNote } from '../model/wif/fabric.ts';
import { readWif } from '../model/wif/read.ts';
import { WifError, type WifDraft } from '../model/wif/types.ts';
import { metresPerUv, type AnySceneName } from '../three/scenes/index.ts';
import { inputFileProblem } from './renderInputs.ts';

/** The density a draft without thread spacing is woven at, ends x picks per cm. */
export const DEFAULT_WIF_DENSITY: ClothDensity = Object.freeze({ endsPerCm: 20, picksPerCm: 20 });

/** Centimetres a uv unit on a garment file (its uvs taken as metres). */
export const GARMENT_CM_PER_UV = 100;

/** The option values commander collects for the cloth. */
export interface RawClothOptions {
  wif?: string;
  density?: string;
  trueScale?: boolean;
}

/** --wif: the draft's file as given, resolved, and its title. */
export interface WifRequest {
  file: string;
  path: string;
  title?: string;
}

/** The fabric the cloth options give, and what to tell the user about it. */
export interface ClothResult {
  fabric: FabricParams;
  wif?: WifRequest;
  /** The real density the cloth is woven at, when a cloth option set it. */
  density?: ClothDensity;
  /** Where that density comes from, for the density line ("from twill.wif's spacing"). */
  densityFrom?: string;
  cmPerUvUnit: number;
  /** Where the uv scale comes from ("drape, 160 cm a uv unit"). */
  uvScale: string;
  warnings: string[];
}

export type ClothCheck = { ok: true; cloth: ClothResult } | { ok: false; error: string };

function message(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

/** The uv scale a render's cloth is laid out on: the scene's, or a garment file's (taken as metres). */
export function clothUvScale(scene: AnySceneName, garment: boolean): { cmPerUvUnit: number; uvScale: string } {
  if (garment) return { cmPerUvUnit: GARMENT_CM_PER_UV, uvScale: `the garment's uvs taken as metres, ${GARMENT_CM_PER_UV} cm a uv unit` };
  const cm = metresPerUv[scene] * 100;
  return { cmPerUvUnit: cm, uvScale: `${scene}, ${Number(cm.toPrecision(6))} cm a uv unit` };
}

/** `fabric` woven at `density` on `cmPerUvUnit` cm a uv unit, or why threadsPerUnitU/V cannot hold it. */
function wovenAt(fabric: FabricParams, density: ClothDensity, cmPerUvUnit: number, what: string, uvScale: string): FabricParams | string {
  const woven = atDensity(fabric, density, cmPerUvUnit);
  // The schema decides (it holds both densities' ranges); the message says it in threads per cm.
  if (validateParams(woven).ok) return woven;
  const { min, max } = parameterSpecs.threadsPerUnitU;
  return (
    `${what} (${describeDensity(density)}) on ${uvScale} is ${woven.threadsPerUnitU.toFixed(0)} x ${woven.threadsPerUnitV.toFixed(0)} threads per uv unit; ` +
    `threadsPerUnitU/V must be ${min} to ${max}, ${(min / cmPerUvUnit).toPrecision(3)} to ${(max / cmPerUvUnit).toPrecision(3)} threads per cm here`
  );
}

/** The presets' key for a preset's params (findPreset also takes kebab-case names). */
function presetKey(base: FabricParams): PresetName | undefined {
  return presetNames.find((n) => presets[n] === base);
}

/**
 * Checks and applies --wif, --density and --true-scale to the preset `base` (named `preset`):
 * reads and converts the draft, parses the density, and weaves the cloth at it on the uv scale.
 * Without any of them the fabric is `base` as it is.
 */
export function checkClothOptions(raw: RawClothOptions, base: FabricParams, preset: string, scene: AnySceneName, garment: boolean, cwd: string): ClothCheck {
  const fail = (error: string): ClothCheck => ({ ok: false, error });
  const { cmPerUvUnit, uvScale } = clothUvScale(scene, garment);
  const cloth: ClothResult = { fabric: base, cmPerUvUnit, uvScale, warnings: [] };

  let density: ClothDensity | undefined;
  if (raw.density !== undefined) {
    try {
      density = parseDensity(raw.density);
    } catch (e) {
      if (e instanceof UnitsError) return fail(`--density: ${e.message}`);
      throw e;
    }
  }
  if (raw.trueScale) {
    if (raw.density !== undefined) return fail('--true-scale and --density both set the density; give one of them');
    if (raw.wif !== undefined) return fail("--true-scale weaves a preset at its real cloth's density; a --wif draft is woven at its own (or give --density)");
  }

  if (raw.wif !== undefined) {
    const path = resolve(cwd, raw.wif);
    const problem = inputFileProblem('WIF file', raw.wif, path);
    if (problem) return fail(problem);
    const tooBig = byteLimitProblem(`WIF file "${raw.wif}"`, statSync(path).size, WIF_MAX_BYTES);
    if (tooBig) return fail(tooBig);
    let text: string;
    try {
      text = readFileSync(path, 'utf8');
    } catch (e) {
      return fail(`cannot read WIF file "${raw.wif}": ${message(e)}`);
    }
    let draft: WifDraft;
    try {
      draft = readWif(text, raw.wif);
    } catch (e) {
      if (e instanceof WifError) return fail(e.message);
      throw e;
    }
    for (const p of draft.problems) cloth.warnings.push(`${raw.wif}${p.line !== undefined ? `:${p.line}` : ''}: ${p.message}`);
    const woven = draftToFabric(draft, base, cmPerUvUnit, density ?? DEFAULT_WIF_DENSITY);
    // With --density, the file's missing spacing is no news: the user chose the density.
    const skip = density ? noSpacingNote(draft.file, density) : undefined;
    cloth.warnings.push(...woven.notes.filter((n) => n !== skip));
    cloth.wif = { file: raw.wif, path, ...(draft.title !== undefined ? { title: draft.title } : {}) };
    cloth.fabric = woven.params;
    cloth.density = woven.density;
    cloth.densityFrom = woven.densityFrom === 'file' ? `${raw.wif}'s thread spacing` : density ? '--density' : `the default for a draft without spacing`;
    if (density && woven.densityFrom === 'file') {
      cloth.warnings.push(`--density ${raw.density} replaces ${raw.wif}'s own ${describeDensity(woven.density)}`);
    }
  }

  if (density || raw.trueScale) {
    let what = `--density ${raw.density}`;
    if (raw.trueScale) {
      const key = presetKey(base);
      if (!key) return fail(`--true-scale: preset "${preset}" has no real density`);
      density = { endsPerCm: presetDensities[key].endsPerCm, picksPerCm: presetDensities[key].picksPerCm };
      what = `--true-scale`;
      cloth.densityFrom = `--true-scale: ${key}'s real cloth, ${presetDensities[key].source}`;
    } else {
      cloth.densityFrom = '--density';
    }
    const woven = wovenAt(cloth.fabric, density!, cmPerUvUnit, what, uvScale);
    if (typeof woven === 'string') return fail(woven);
    cloth.fabric = woven;
    cloth.density = density;
  }
  return { ok: true, cloth };
}

/**
 * The line `weft render` prints about the cloth's density: the density the final fabric is woven
 * at (after --params, which may set threadsPerUnitU/V itself), where it comes from, and the uv
 * scale. Without a cloth option it is the preset's own threads per uv unit, whose real cloth is
 * finer (--true-scale).
 */
export function densityLine(cloth: ClothResult, fabric: FabricParams): string {
  const overridden = fabric.threadsPerUnitU !== cloth.fabric.threadsPerUnitU || fabric.threadsPerUnitV !== cloth.fabric.threadsPerUnitV;
  const d = densityOf(fabric, cloth.cmPerUvUnit);
  const from = overridden
    ? '--params (its threadsPerUnitU/V)'
    : cloth.density ? cloth.densityFrom : "the preset's threadsPerUnitU/V, coarser than its real cloth for legibility (--true-scale weaves that)";
  return `density ${describeDensity(d)}, from ${from}; on ${cloth.uvScale}: ${fabric.threadsPerUnitU.toFixed(0)} x ${fabric.threadsPerUnitV.toFixed(0)} threads per uv unit`;
}
