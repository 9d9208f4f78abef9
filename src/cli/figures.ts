/**
 * `weft figures`: one image per figure of the seed paper, in docs/figures/ (docs/FIGURES.md shows
 * them). Each figure is a labelled sheet of panels: the paper's method as the seed describes it,
 * and beside or under it Weft's `analytic` mode from the same camera.
 *
 * How it renders: every panel is one image of a *job*, one scene built once by the page and drawn by
 * its batch path (FabricRenderParams.variants, each variant with its own fabric, mode and cameras;
 * the fabric is uniforms, so the variants share one program per mode). Scene builds dominate the
 * cost on a CPU (the PMREM environment, the programs), so the whole set is three of them: the
 * drape, the plane and the jeans, plus the Fig. 1 spheres. A figure lists its panels as
 * (job, variant, shot); only the variants and shots the selected figures use are rendered.
 *
 * Sample counts: every fabric panel is one sample per pixel, like the paper's images, so the
 * aliasing of `none` and `lod` shows and `analytic` is judged at its own cost; the Fig. 1 spheres
 * (no fabric) are 3 x 3 supersampled. Everything is seeded (the wash, the prefilter's jitter, the AO
 * noise) and the PNGs carry no time stamps, so one revision always writes the same bytes.
 */
import { mkdir, writeFile } from 'node:fs/promises';
import { join, relative } from 'node:path';
import type { Command } from 'commander';
import { int, type QualityArgsError } from './bench/args.ts';
import { blit, drawText, fillRect, GLYPH_H, strokeRect, textWidth } from './bench/grid.ts';
import { findChromium } from './chromium.ts';
import { startHarness, type Harness } from './harness.ts';
import { decodePng, downsampleSrgb, encodePng, type RgbaImage } from './image.ts';
import type { CameraPoseJson, FabricRenderParams, FabricVariant } from './page/api.ts';
import type { AsSpheresParams } from './page/figures.ts';
import { presets, type FabricParams } from '../model/index.ts';
import { cameraPoses } from '../three/scenes/index.ts';

export const FIGURES_PREFIX = 'weft figures: ';
export const DEFAULT_FIGURES_OUT = 'docs/figures';
/** The default panel (landscape); portrait panels swap the sides, square ones are height x height. */
export const DEFAULT_PANEL = Object.freeze({ width: 640, height: 360 });
/** The wash on the jeans of Figs. 12 to 14 (generateWash seed). */
export const FIGURE_WASH_SEED = 5;
/** Supersampling per axis of the Fig. 1 spheres. */
const SPHERE_SSAA = 3;
/** `weft render`'s tone mapping (RENDER_TONE_MAPPING in main.ts, which imports this module). */
const TONE_MAPPING = 'neutral';

// ---------------------------------------------------------------------------
// The catalogue

type PanelShape = 'landscape' | 'portrait' | 'square';

interface Shot {
  label: string;
  pose: CameraPoseJson;
  /** A region to show magnified by `factor` (nearest neighbour) or outlined (PanelRef.view). */
  crop?: { cx: number; cy: number; factor: number };
}

/** One material setting of a fabric job: the page's batch variant (its own fabric and cameras allowed), with a caption. */
interface Variant {
  label: string;
  fabric: FabricParams;
  aaMode: NonNullable<FabricVariant['aaMode']>;
  debugView?: FabricVariant['debugView'];
  ssao?: boolean;
}

/** One page render call: a scene (and wash) built once, every variant from the shots its panels use. */
interface FabricJob {
  kind: 'fabric';
  title: string;
  scene: FabricRenderParams['scene'];
  shape: PanelShape;
  wash?: boolean;
  shots: Record<string, Shot>;
  variants: Record<string, Variant>;
}

interface SpheresJob {
  kind: 'spheres';
  title: string;
  shape: 'square';
  /** One sphere per shot: its [x, y]. */
  shots: Record<string, { label: string; exponents: [number, number] }>;
}

type Job = FabricJob | SpheresJob;

interface PanelRef {
  job: string;
  shot: string;
  /** A variant of the job (fabric jobs only). */
  variant?: string;
  /** The shot's crop magnified, or the whole image with the crop outlined (default: the whole image). */
  view?: 'zoom' | 'outlined';
}

interface FigureSpec {
  /** 1 to 14. */
  number: number;
  file: string;
  title: string;
  columns: number;
  panels: PanelRef[];
}

const pose = (p: { position: readonly number[]; target: readonly number[] }): CameraPoseJson => ({
  position: [p.position[0]!, p.position[1]!, p.position[2]!],
  target: [p.target[0]!, p.target[1]!, p.target[2]!],
});

/** A shot labelled with its camera's distance to the target ("CLOSE (7 CM)", "DISTANT (2.8 M)"). */
function shot(label: string, p: { position: readonly number[]; target: readonly number[] }, crop?: Shot['crop']): Shot {
  const at = pose(p);
  const d = Math.hypot(at.position[0] - at.target[0], at.position[1] - at.target[1], at.position[2] - at.target[2]);
  const distance = d < 1 ? `${Math.round(d * 100)} CM` : `${d.toFixed(1)} M`;
  return { label: label ? `${label} (${distance})` : distance, pose: at, ...(crop ? { crop } : {}) };
}

const drape = cameraPoses.drape;
/** 30 cm from the top of the drape, looking down at its front edge, where the cloth bends over the box into folds. */
export const DRAPE_30CM: CameraPoseJson = { position: [0.048, 0.689, 0.542], target: [0, 0.455, 0.36] };
/** The whole pair from the front, 1.9 m away (the jeans' far pose brought in until the pair fills a portrait frame: the seed's Figs. 13, 14). */
export const JEANS_FULL: CameraPoseJson = { position: [0.57, 0.68, 1.81], target: [0, 0.53, 0] };

/** Down into the waist from the front, 50 cm away: the back waistband's inside shows the cloth's back (white weft). */
export const JEANS_WAIST: CameraPoseJson = { position: [0.1, 1.1, 0.42], target: [0, 0.95, -0.05] };

const KANG = 'KANG 2010 (SEED)';
const NO_LOD = 'KANG 2010, NO LOD (SEED)';
const WITH_LOD = 'WITH LOD (SEED EQ. 5)';
const SEED_FULL = 'SEED: LOD + PREFILTER';
const WEFT = 'WEFT ANALYTIC';

const withoutYarnGeometry = (f: FabricParams): FabricParams => ({ ...f, fibreCurvature: 0, yarnCurvature: 0, yarnCrimp: 0 });
const plainFlat = withoutYarnGeometry(presets.plain);

const JOBS: Record<string, Job> = {
  spheres: {
    kind: 'spheres',
    title: 'Ashikhmin-Shirley spheres',
    shape: 'square',
    shots: Object.fromEntries(
      ([[10, 1], [30, 1], [50, 1], [1, 10], [1, 30], [1, 50]] as Array<[number, number]>).map(([x, y]) => [`${x}-${y}`, { label: `X = ${x}, Y = ${y}`, exponents: [x, y] }]),
    ),
  },
  // Every drape figure: four fabrics on one build (the fabric is uniforms, so they share programs).
  drape: {
    kind: 'fabric',
    title: 'the drape (plain weave, denim, red twill)',
    scene: 'drape',
    shape: 'landscape',
    shots: {
      far: shot('DISTANT', drape.far, { cx: 0.5, cy: 0.55, factor: 4 }),
      mid: shot('DISTANCE', drape.mid),
      cm30: shot('', DRAPE_30CM),
      near: shot('CLOSE', drape.near),
    },
    variants: {
      plainFlatNone: { label: KANG, fabric: plainFlat, aaMode: 'none' },
      plainFlatAnalytic: { label: WEFT, fabric: plainFlat, aaMode: 'analytic' },
      plainNone: { label: KANG, fabric: presets.plain, aaMode: 'none' },
      plainAnalytic: { label: WEFT, fabric: presets.plain, aaMode: 'analytic' },
      denimNone: { label: NO_LOD, fabric: presets.denim, aaMode: 'none' },
      denimLod: { label: WITH_LOD, fabric: presets.denim, aaMode: 'lod' },
      denimLodLevel: { label: 'SEED LOD LEVEL', fabric: presets.denim, aaMode: 'lod', debugView: 'lod' },
      denimFootprint: { label: 'WEFT FOOTPRINT, 1/64 TO 4 CELLS', fabric: presets.denim, aaMode: 'analytic', debugView: 'lod' },
      denimFull: { label: SEED_FULL, fabric: presets.denim, aaMode: 'lod+prefilter' },
      denimAnalytic: { label: WEFT, fabric: presets.denim, aaMode: 'analytic' },
      redNone: { label: NO_LOD, fabric: presets.redTwill, aaMode: 'none' },
      redLod: { label: WITH_LOD, fabric: presets.redTwill, aaMode: 'lod' },
      redAnalytic: { label: WEFT, fabric: presets.redTwill, aaMode: 'analytic' },
    },
  },
  plane: {
    kind: 'fabric',
    title: 'denim on the plane',
    scene: 'plane',
    shape: 'landscape',
    shots: { near: { label: '', pose: pose(cameraPoses.plane.near), crop: { cx: 0.5, cy: 0.37, factor: 4 } } },
    variants: { full: { label: SEED_FULL, fabric: presets.denim, aaMode: 'lod+prefilter' }, analytic: { label: WEFT, fabric: presets.denim, aaMode: 'analytic' } },
  },
  jeans: {
    kind: 'fabric',
    title: 'the washed jeans',
    scene: 'jeans',
    shape: 'portrait',
    wash: true,
    shots: { near: shot('', cameraPoses.jeans.near), full: shot('', JEANS_FULL), waist: shot('WAIST, INSIDE', JEANS_WAIST) },
    variants: {
      full: { label: SEED_FULL, fabric: presets.denim, aaMode: 'lod+prefilter' },
      fullAo: { label: 'SEED + SSAO', fabric: presets.denim, aaMode: 'lod+prefilter', ssao: true },
      analytic: { label: WEFT, fabric: presets.denim, aaMode: 'analytic' },
      analyticAo: { label: 'WEFT + SSAO', fabric: presets.denim, aaMode: 'analytic', ssao: true },
    },
  },
};

/** [variant, shot, view] triples of one job, as panel references. */
const panels = (job: string, triples: Array<[string, string, PanelRef['view']?]>): PanelRef[] =>
  triples.map(([variant, shot, view]) => ({ job, variant, shot, ...(view ? { view } : {}) }));

export const FIGURES: readonly FigureSpec[] = [
  {
    number: 1,
    file: 'fig01-ashikhmin-shirley.png',
    title: 'FIG. 1  ASHIKHMIN-SHIRLEY LOBES: X ALONG, Y ACROSS THE TANGENT',
    columns: 3,
    panels: Object.keys((JOBS.spheres as SpheresJob).shots).map((shot) => ({ job: 'spheres', shot })),
  },
  {
    number: 2,
    file: 'fig02-weave-without-yarn-geometry.png',
    title: 'FIG. 2  ALTERNATING ANISOTROPY, NO YARN GEOMETRY',
    columns: 2,
    panels: panels('drape', [['plainFlatNone', 'near'], ['plainFlatNone', 'far'], ['plainFlatAnalytic', 'near'], ['plainFlatAnalytic', 'far']]),
  },
  {
    number: 3,
    file: 'fig03-weave-with-yarn-geometry.png',
    title: 'FIG. 3  WITH YARN GEOMETRY (EQS. 3, 4)',
    columns: 2,
    panels: panels('drape', [['plainNone', 'far'], ['plainNone', 'near'], ['plainAnalytic', 'far'], ['plainAnalytic', 'near']]),
  },
  {
    number: 4,
    file: 'fig04-lod-level.png',
    title: 'FIG. 4  LOD LEVEL, FAR TO CLOSE (BLUE: YARN LEVEL, YELLOW: WEAVE LEVEL)',
    columns: 3,
    panels: panels('drape', [
      ['denimLodLevel', 'far'], ['denimLodLevel', 'cm30'], ['denimLodLevel', 'near'],
      ['denimFootprint', 'far'], ['denimFootprint', 'cm30'], ['denimFootprint', 'near'],
    ]),
  },
  {
    number: 5,
    file: 'fig05-aliasing.png',
    title: 'FIG. 5  ALIASING OF THE ORIGINAL: DISTANCE AND CLOSE-UP',
    columns: 2,
    panels: panels('drape', [['plainNone', 'mid'], ['plainNone', 'near'], ['plainAnalytic', 'mid'], ['plainAnalytic', 'near']]),
  },
  {
    number: 6,
    file: 'fig06-aliasing-denim.png',
    title: 'FIG. 6  DENIM ALIASING: DISTANT (MAGNIFIED) AND CLOSE',
    columns: 3,
    panels: panels('drape', [
      ['denimNone', 'far', 'outlined'], ['denimNone', 'far', 'zoom'], ['denimNone', 'cm30'],
      ['denimAnalytic', 'far', 'outlined'], ['denimAnalytic', 'far', 'zoom'], ['denimAnalytic', 'cm30'],
    ]),
  },
  {
    number: 7,
    file: 'fig07-lod-denim.png',
    title: 'FIG. 7  WITHOUT AND WITH LOD: DENIM',
    columns: 3,
    panels: panels('drape', [['denimNone', 'mid'], ['denimLod', 'mid'], ['denimAnalytic', 'mid']]),
  },
  {
    number: 8,
    file: 'fig08-lod-red-twill.png',
    title: 'FIG. 8  WITHOUT AND WITH LOD: RED TWILL',
    columns: 3,
    panels: panels('drape', [['redNone', 'mid'], ['redLod', 'mid'], ['redAnalytic', 'mid']]),
  },
  {
    number: 9,
    file: 'fig09-grazing-aliasing.png',
    title: 'FIG. 9  REMAINING ALIASING AT GRAZING ANGLES (LEFT: THE OUTLINED REGION, MAGNIFIED)',
    columns: 2,
    panels: panels('plane', [['full', 'near', 'zoom'], ['full', 'near', 'outlined'], ['analytic', 'near', 'zoom'], ['analytic', 'near', 'outlined']]),
  },
  {
    number: 10,
    file: 'fig10-denim.png',
    title: 'FIG. 10  DENIM AT 30 CM',
    columns: 2,
    panels: panels('drape', [['denimFull', 'cm30'], ['denimAnalytic', 'cm30']]),
  },
  {
    number: 11,
    file: 'fig11-denim-close-and-far.png',
    title: 'FIG. 11  DENIM CLOSE UP, AND FROM A DISTANCE',
    columns: 2,
    panels: panels('drape', [['denimFull', 'near'], ['denimFull', 'far'], ['denimAnalytic', 'near'], ['denimAnalytic', 'far']]),
  },
  {
    number: 12,
    file: 'fig12-jeans-close.png',
    title: 'FIG. 12  WASHED JEANS CLOSE UP, AND INSIDE THE WAIST (THE BACK OF THE DENIM)',
    columns: 2,
    panels: panels('jeans', [['full', 'near'], ['analytic', 'near'], ['full', 'waist'], ['analytic', 'waist']]),
  },
  {
    number: 13,
    file: 'fig13-jeans-far.png',
    title: 'FIG. 13  WASHED JEANS FROM A DISTANCE',
    columns: 2,
    panels: panels('jeans', [['fullAo', 'full'], ['analyticAo', 'full']]),
  },
  {
    number: 14,
    file: 'fig14-ssao.png',
    title: 'FIG. 14  WITHOUT AND WITH SSAO',
    columns: 4,
    panels: panels('jeans', [['full', 'full'], ['fullAo', 'full'], ['analytic', 'full'], ['analyticAo', 'full']]),
  },
];

// ---------------------------------------------------------------------------
// Options

export interface FiguresOptions {
  out: string;
  /** The landscape panel size. */
  width: number;
  height: number;
  /** Figure numbers to render (default all). */
  only: number[];
}

export interface RawFiguresOptions {
  out?: string;
  width?: string;
  height?: string;
  scale?: string;
  only?: string;
}

export function defineFiguresOptions(cmd: Command): Command {
  return cmd
    .option('--out <dir>', `output folder (default ${DEFAULT_FIGURES_OUT})`)
    .option('--width <px>', `panel width (default ${DEFAULT_PANEL.width})`)
    .option('--height <px>', `panel height (default ${DEFAULT_PANEL.height})`)
    .option('--scale <factor>', `panel size as a share of ${DEFAULT_PANEL.width}x${DEFAULT_PANEL.height}, e.g. 0.25 for a quick look`)
    .option('--only <list>', 'comma-separated figure numbers, e.g. 7,8,14 (default every figure)');
}

export function isFiguresArgsError(r: FiguresOptions | QualityArgsError): r is QualityArgsError {
  return typeof (r as QualityArgsError).error === 'string';
}

function figureNumbers(raw: string | undefined): number[] | QualityArgsError {
  const all = FIGURES.map((f) => f.number);
  if (raw === undefined) return all;
  const out: number[] = [];
  for (const item of raw.split(',').map((s) => s.trim()).filter(Boolean)) {
    const n = /^(fig\.?\s*)?0*([0-9]+)$/i.exec(item)?.[2];
    if (n === undefined || !all.includes(Number(n))) return { error: `${FIGURES_PREFIX}--only: unknown figure "${item}" (the seed has figures 1 to ${all.length})` };
    if (!out.includes(Number(n))) out.push(Number(n));
  }
  if (out.length === 0) return { error: `${FIGURES_PREFIX}--only needs at least one figure number` };
  return out.sort((a, b) => a - b);
}

function panelSize(raw: RawFiguresOptions): { width: number; height: number } | QualityArgsError {
  if (raw.scale !== undefined && (raw.width !== undefined || raw.height !== undefined)) {
    return { error: `${FIGURES_PREFIX}give --scale or --width/--height, not both` };
  }
  if (raw.scale !== undefined) {
    const s = Number(raw.scale);
    const width = 2 * Math.round((DEFAULT_PANEL.width * s) / 2);
    const height = 2 * Math.round((DEFAULT_PANEL.height * s) / 2);
    if (!/^[0-9]*\.?[0-9]+$/.test(raw.scale) || !(s <= 4) || height < 16) {
      return { error: `${FIGURES_PREFIX}--scale must be a number from ${(16 / DEFAULT_PANEL.height).toFixed(3)} to 4, got "${raw.scale}"` };
    }
    return { width, height };
  }
  const width = int('width', raw.width, DEFAULT_PANEL.width, 16, 4096, FIGURES_PREFIX);
  if (typeof width !== 'number') return width;
  const height = int('height', raw.height, DEFAULT_PANEL.height, 16, 4096, FIGURES_PREFIX);
  if (typeof height !== 'number') return height;
  return { width, height };
}

/** Validate; returns the options or one "weft figures: ..." line. */
export function validateFiguresOptions(raw: RawFiguresOptions): FiguresOptions | QualityArgsError {
  const size = panelSize(raw);
  if ('error' in size) return size;
  const only = figureNumbers(raw.only);
  if (!Array.isArray(only)) return only;
  return { out: raw.out ?? DEFAULT_FIGURES_OUT, ...size, only };
}

// ---------------------------------------------------------------------------
// Rendering

export interface FigurePanel {
  label: string;
  image: RgbaImage;
}

export interface FigureResult {
  number: number;
  file: string;
  /** Where it was written. */
  path: string;
  panels: FigurePanel[];
}

interface Io {
  stderr(text: string): void;
}

/** Per variant of a job ('' for a job without variants), the shots its panels use, in catalogue order. */
type JobNeeds = Map<string, string[]>;

/** The figures chosen, and what each job must render for them. */
function plan(numbers: readonly number[]): { figures: FigureSpec[]; jobs: Map<string, JobNeeds> } {
  const figures = FIGURES.filter((f) => numbers.includes(f.number));
  const jobs = new Map<string, JobNeeds>();
  for (const p of figures.flatMap((f) => f.panels)) {
    const needs = jobs.get(p.job) ?? new Map<string, string[]>();
    const shots = needs.get(p.variant ?? '') ?? [];
    if (!shots.includes(p.shot)) shots.push(p.shot);
    needs.set(p.variant ?? '', shots);
    jobs.set(p.job, needs);
  }
  return { figures, jobs };
}

function shapeSize(shape: PanelShape, size: { width: number; height: number }): { width: number; height: number } {
  if (shape === 'portrait') return { width: size.height, height: size.width };
  if (shape === 'square') return { width: size.height, height: size.height };
  return size;
}

/** A rendering failure whose message is one finished line (main.ts prints it and exits 1). */
export class FiguresError extends Error {
  override readonly name = 'FiguresError';
}

function checkPage(harness: Harness, what: string): void {
  if (harness.errors.length > 0) throw new FiguresError(`${FIGURES_PREFIX}the render page reported ${harness.errors.length} error(s) while rendering ${what}: ${harness.errors.join(' | ')}`);
}

/** Key of one rendered image: job / variant / shot. */
const imageKey = (job: string, variant: string | undefined, shot: string): string => `${job}/${variant ?? ''}/${shot}`;

async function renderSpheres(harness: Harness, job: SpheresJob, shots: readonly string[], size: { width: number; height: number }, images: Map<string, RgbaImage>, id: string): Promise<void> {
  const { width, height } = shapeSize(job.shape, size);
  for (const shot of shots) {
    const params: AsSpheresParams = { exponents: [job.shots[shot]!.exponents], columns: 1 };
    const r = await harness.render({ width: width * SPHERE_SSAA, height: height * SPHERE_SSAA, scene: 'as-spheres', toneMapping: TONE_MAPPING, params });
    images.set(imageKey(id, undefined, shot), downsampleSrgb(decodePng(r.pngBuffer), SPHERE_SSAA));
  }
}

/** One batch render of the page: every variant the figures need, each from its own shots. */
async function renderFabricJob(harness: Harness, job: FabricJob, needs: JobNeeds, size: { width: number; height: number }, images: Map<string, RgbaImage>, id: string, io: Io): Promise<void> {
  const { width, height } = shapeSize(job.shape, size);
  const names = [...needs.keys()];
  const variants = names.map((name): FabricVariant => {
    const v = job.variants[name]!;
    const cameras = needs.get(name)!.map((s) => job.shots[s]!.pose);
    return { aaMode: v.aaMode, debugView: v.debugView ?? 'none', ssao: v.ssao ?? false, ssaa: 1, fabric: v.fabric, cameras };
  });
  const params: FabricRenderParams = {
    fabric: job.variants[names[0]!]!.fabric,
    scene: job.scene,
    distance: 'far',
    ...(job.wash ? { wash: { seed: FIGURE_WASH_SEED } } : {}),
    variants,
  };
  const batch = (await harness.render({ width, height, scene: 'fabric', toneMapping: TONE_MAPPING, params })).batch!;
  names.forEach((name, i) =>
    needs.get(name)!.forEach((s, j) => {
      const nans = batch.nanCounts[i]![j]!;
      if (nans > 0) io.stderr(`${FIGURES_PREFIX}warning: ${nans} NaN pixels in ${job.title} (${name}, ${s})\n`);
      images.set(imageKey(id, name, s), decodePng(Buffer.from(batch.images[i]![j]!, 'base64')));
    }),
  );
}

/** The outlined source region of a crop, in pixels. */
function cropRect(crop: NonNullable<Shot['crop']>, img: RgbaImage): { x: number; y: number; w: number; h: number } {
  const w = Math.max(1, Math.floor(img.width / crop.factor));
  const h = Math.max(1, Math.floor(img.height / crop.factor));
  const x = Math.min(img.width - w, Math.max(0, Math.round(crop.cx * img.width - w / 2)));
  const y = Math.min(img.height - h, Math.max(0, Math.round(crop.cy * img.height - h / 2)));
  return { x, y, w, h };
}

const CROP_OUTLINE: [number, number, number] = [230, 40, 30];

/** One panel's picture: the image, its crop magnified, or the image with the crop outlined. */
function panelImage(ref: PanelRef, images: Map<string, RgbaImage>): FigurePanel {
  const job = JOBS[ref.job]!;
  const img = images.get(imageKey(ref.job, ref.variant, ref.shot))!;
  const shot = job.shots[ref.shot]!;
  const variantLabel = job.kind === 'fabric' && ref.variant ? job.variants[ref.variant]!.label : '';
  const label = [shot.label, ref.view === 'zoom' ? 'MAGNIFIED' : '', variantLabel].filter(Boolean).join(', ');
  const crop = 'crop' in shot ? shot.crop : undefined;
  if (!crop || ref.view === undefined) return { label, image: img };
  const rect = cropRect(crop, img);
  const out: RgbaImage = { width: img.width, height: img.height, data: new Uint8Array(img.data.length) };
  if (ref.view === 'zoom') {
    blit(out, img, 0, 0, rect, crop.factor);
  } else {
    out.data.set(img.data);
    strokeRect(out, rect.x - 1, rect.y - 1, rect.w + 2, rect.h + 2, CROP_OUTLINE);
  }
  return { label, image: out };
}

const SHEET_BACKGROUND: [number, number, number] = [24, 24, 24];
const SHEET_INK: [number, number, number] = [230, 230, 230];
const SHEET_DIM: [number, number, number] = [170, 170, 170];

/** The largest bitmap-font scale (2 or 1) at which `text` fits in `width`. */
const fitScale = (text: string, width: number): number => (textWidth(text, 2) <= width ? 2 : 1);

/** Draw `text` at `scale`, cut to the characters that fit in `width` (long captions on small panels). */
function drawFitted(img: RgbaImage, text: string, x: number, y: number, width: number, scale: number, rgb: readonly [number, number, number]): void {
  drawText(img, text.slice(0, Math.floor(width / textWidth('M', scale))), x, y, scale, rgb);
}

/** A titled sheet of panels in `columns` (cells as large as the largest panel), each captioned underneath. */
export function composeSheet(title: string, items: readonly FigurePanel[], columns: number): RgbaImage {
  const cellW = Math.max(...items.map((p) => p.image.width));
  const cellH = Math.max(...items.map((p) => p.image.height));
  const gap = Math.max(4, Math.round(cellH / 45));
  const caption = fitScale('M'.repeat(24), cellW);
  const lineH = (GLYPH_H + 4) * caption;
  const cols = Math.min(columns, items.length);
  const rows = Math.ceil(items.length / cols);
  const width = gap + cols * (cellW + gap);
  const titleScale = fitScale(title, width - 2 * gap);
  const top = gap + (GLYPH_H + 4) * titleScale + gap;
  const height = top + rows * (cellH + lineH + gap);
  const sheet: RgbaImage = { width, height, data: new Uint8Array(width * height * 4) };
  fillRect(sheet, 0, 0, width, height, SHEET_BACKGROUND);
  drawFitted(sheet, title, gap, gap, width - 2 * gap, titleScale, SHEET_INK);
  items.forEach((p, k) => {
    const x = gap + (k % cols) * (cellW + gap);
    const y = top + Math.floor(k / cols) * (cellH + lineH + gap);
    blit(sheet, p.image, x, y);
    drawFitted(sheet, p.label, x, y + cellH + 2 * caption, cellW, Math.min(caption, fitScale(p.label, cellW)), SHEET_DIM);
  });
  return sheet;
}

/**
 * Render the chosen figures into `options.out` (created if missing) and return them with their
 * panels. Progress goes to io.stderr.
 */
export async function runFigures(options: FiguresOptions, io: Io, harness?: Harness): Promise<FigureResult[]> {
  const { figures, jobs } = plan(options.only);
  const own = harness === undefined;
  const h = harness ?? (await startHarness({ executablePath: findChromium() }));
  const images = new Map<string, RgbaImage>();
  try {
    for (const [id, needs] of jobs) {
      const job = JOBS[id]!;
      const t0 = Date.now();
      const count = [...needs.values()].reduce((n, shots) => n + shots.length, 0);
      io.stderr(`${FIGURES_PREFIX}rendering ${job.title}: ${count} image(s)…`);
      if (job.kind === 'spheres') await renderSpheres(h, job, needs.get('') ?? [], options, images, id);
      else await renderFabricJob(h, job, needs, options, images, id, io);
      checkPage(h, job.title);
      io.stderr(` ${((Date.now() - t0) / 1000).toFixed(1)} s\n`);
    }
  } finally {
    if (own) await h.close();
  }
  await mkdir(options.out, { recursive: true });
  const results: FigureResult[] = [];
  for (const f of figures) {
    const items = f.panels.map((p) => panelImage(p, images));
    const path = join(options.out, f.file);
    await writeFile(path, encodePng(composeSheet(f.title, items, f.columns)));
    io.stderr(`${FIGURES_PREFIX}wrote ${relative(process.cwd(), path) || path}\n`);
    results.push({ number: f.number, file: f.file, path, panels: items });
  }
  return results;
}
