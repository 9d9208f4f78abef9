/**
 * `weft bench quality`: every anti-aliasing mode against a 256-sample supersampled reference,
 * by the protocol of shared/MEASURE.md ("Image quality"):
 *
 * - scenes plane, drape, sphere; presets denim, redTwill, satin5, plain; distances near, mid, far
 *   (calibrated per fabric and image height: ./calibrate.ts);
 * - modes: the material's (`none`, `lod`, `prefilter`, `lod+prefilter`, `analytic`, one sample
 *   per pixel), `ssaa2` and `ssaa4` (N x N supersampling of `none`), and three's post passes
 *   `msaa`, `fxaa`, `smaa` on `none` (src/cli/page/aa.ts);
 * - the reference: `none` with 16 x 16 stratified jittered samples per pixel, each pixel its own
 *   jitter (ssaaJitter 'pixel': the rasteriser's sub-pixel grid would otherwise give every pixel
 *   the same sample positions), averaged in linear light (a box filter), then the same output transform (Khronos Neutral tone mapping, sRGB);
 * - RMSE (sRGB values in [0, 1]) and SSIM (ssim.js) over the fabric's pixels (for the plane: the
 *   rows whose own scale is the distance's), per scene, preset, distance and mode;
 * - flicker: a dolly from the near to the far distance; each mode's mean frame-to-frame change
 *   over the fabric divided by that of a supersampled reference sequence (64 samples per pixel in
 *   the full run: 256 per frame for 60 frames would take hours on SwiftShader).
 *
 * Each (scene, preset) is one page call for the stills (all views, all modes, one scene build)
 * and one for the dolly. Writes quality.json, quality.md, grid-<scene>-<preset>.jpg and
 * error-vs-distance.svg into the output folder.
 */
import { execFileSync } from 'node:child_process';
import { mkdirSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
import { join, resolve } from 'node:path';
import { findPreset, presetNames, type FabricParams, type PresetName } from '../../model/index.ts';
import { distances as ALL_DISTANCES, sceneNames as ALL_SCENES, type Distance, type SceneName } from '../../three/scenes/index.ts';
import { BROWSER_FLAGS, findChromium } from '../chromium.ts';
import { REPO_ROOT, startHarness, type Harness } from '../harness.ts';
import { decodePng, encodeJpeg, type RgbaImage } from '../image.ts';
import { MAX_PAGE_SSAA, type CameraPoseJson, type FabricBatchResult, type FabricRenderParams, type FabricVariant, type SsaaJitter } from '../page/api.ts';
import { calibrateView, dollyPoses, planeRowBands, type CalibratedView, type PixelScale } from './calibrate.ts';
import { composeGrid } from './grid.ts';
import { flicker, maskCount, maskRows, rmseOverMask, ssimOverMask, unpackMask, type PixelMask } from './metrics.ts';
import { errorVsDistanceSvg, qualityMarkdown } from './report.ts';

/** The modes of quality.json, in MEASURE's order. */
export const QUALITY_MODES = ['none', 'lod', 'prefilter', 'lod+prefilter', 'analytic', 'analytic1', 'baked', 'analytic+msaa', 'ssaa2', 'ssaa4', 'msaa', 'fxaa', 'smaa'] as const;
export type QualityMode = (typeof QUALITY_MODES)[number];

export const QUALITY_PRESETS: readonly PresetName[] = ['denim', 'redTwill', 'satin5', 'plain'];

/** Tone mapping of every bench image: the CLI's (src/cli/main.ts RENDER_TONE_MAPPING). */
export const BENCH_TONE_MAPPING = 'neutral' as const;

/** The page variant that renders `mode`. */
export function modeVariant(mode: QualityMode): Required<Pick<FabricVariant, 'aaMode' | 'ssaa' | 'post'>> & Pick<FabricVariant, 'footprintSlices'> {
  switch (mode) {
    case 'ssaa2':
      return { aaMode: 'none', ssaa: 2, post: 'none' };
    case 'ssaa4':
      return { aaMode: 'none', ssaa: 4, post: 'none' };
    case 'msaa':
    case 'fxaa':
    case 'smaa':
      return { aaMode: 'none', ssaa: 1, post: mode };
    case 'analytic1':
      // The analytic mode without slicing sheared footprints (footprintSlices 1).
      return { aaMode: 'analytic', ssaa: 1, post: 'none', footprintSlices: 1 };
    case 'analytic+msaa':
      // One shading sample per pixel, four coverage samples: the silhouettes anti-aliased too.
      return { aaMode: 'analytic', ssaa: 1, post: 'msaa' };
    default:
      return { aaMode: mode, ssaa: 1, post: 'none' };
  }
}

export interface QualityBenchOptions {
  /** Output folder (created). */
  out: string;
  quick: boolean;
  scenes: SceneName[];
  presets: PresetName[];
  distances: Distance[];
  modes: QualityMode[];
  /** Still image size. */
  width: number;
  height: number;
  /** Samples per axis of the still reference (16: MEASURE's 256). */
  refSsaa: number;
  /**
   * The references' jitter (FabricRenderParams.ssaaJitter): 'pixel' (default), every pixel its
   * own stratified jitter, as MEASURE asks; 'frame', one jitter per render for all pixels (before
   * this option: a shared sub-pixel grid, which still aliases where a pixel holds many threads).
   */
  refJitter: SsaaJitter;
  /** Scenes that get a dolly (flicker); empty for none. */
  dollyScenes: SceneName[];
  dollyFrames: number;
  dollyWidth: number;
  dollyHeight: number;
  /** Samples per axis of the dolly's reference sequence. */
  dollyRefSsaa: number;
  /** Write grid-<scene>-<preset>.jpg (default true; a JPEG, about half a PNG's size: the grid is looked at, its errors are in the tables). */
  grids: boolean;
}

/** The full run: about 20 minutes on a 2-core SwiftShader machine (measured: 20 min 24 s). */
export const QUALITY_FULL: Readonly<Omit<QualityBenchOptions, 'out'>> = Object.freeze<Omit<QualityBenchOptions, 'out'>>({
  quick: false,
  scenes: [...ALL_SCENES],
  presets: [...QUALITY_PRESETS],
  distances: [...ALL_DISTANCES],
  modes: [...QUALITY_MODES],
  width: 320,
  height: 180,
  refSsaa: 16,
  refJitter: 'pixel',
  dollyScenes: ['plane', 'drape'],
  dollyFrames: 60,
  dollyWidth: 160,
  dollyHeight: 90,
  dollyRefSsaa: 8,
  grids: true,
});

/** --quick: for CI, well under two minutes. */
export const QUALITY_QUICK: Readonly<Omit<QualityBenchOptions, 'out'>> = Object.freeze<Omit<QualityBenchOptions, 'out'>>({
  quick: true,
  scenes: ['plane', 'drape'],
  presets: ['denim'],
  distances: [...ALL_DISTANCES],
  modes: [...QUALITY_MODES],
  width: 160,
  height: 90,
  refSsaa: 8,
  refJitter: 'pixel',
  dollyScenes: ['plane', 'drape'],
  dollyFrames: 12,
  dollyWidth: 160,
  dollyHeight: 90,
  dollyRefSsaa: 6,
  grids: true,
});

export interface QualityRow {
  scene: SceneName;
  preset: PresetName;
  distance: Distance;
  mode: QualityMode;
  rmse: number | null;
  ssim: number | null;
  /** The (scene, preset, mode) dolly's flicker / the reference sequence's; null without a dolly. */
  flicker_ratio: number | null;
  /** Pixels the metrics were taken over. */
  pixels: number;
  /** NaN / infinite pixels in the linear render. */
  nan_pixels: number;
}

export interface QualityView {
  scene: SceneName;
  preset: PresetName;
  distance: Distance;
  pose: CameraPoseJson;
  /** Camera to the cloth point at the image centre, metres. */
  camera_distance_m: number;
  /** Thread and repeat sizes at the image centre, px (the calibration's pinhole estimate). */
  px_per_thread: { u: number; v: number; mean: number; coarse: number; repeat: number };
  /** Fabric pixels (coverage mask) and the pixels the metrics use (plane: only the distance's rows). */
  fabric_pixels: number;
  metric_pixels: number;
  /** Plane only: the image rows counted for this distance. */
  rows_counted?: number;
}

export interface FlickerRow {
  scene: SceneName;
  preset: PresetName;
  mode: QualityMode | 'reference';
  flicker: number | null;
  flicker_ratio: number | null;
  /** Pixel-frame pairs averaged. */
  samples: number;
}

export interface QualitySummaryRow {
  mode: QualityMode;
  distance: Distance;
  rmse: number | null;
  ssim: number | null;
  flicker_ratio: number | null;
  /** Rows averaged. */
  n: number;
}

export interface QualityReport {
  benchmark: 'quality';
  revision: string;
  browser: string;
  renderer: string;
  three: string;
  flags: readonly string[];
  date: string;
  machine: { cpus: number; cpu: string; platform: string; node: string };
  options: Omit<QualityBenchOptions, 'out'>;
  tone_mapping: string;
  reference: { mode: 'none'; ssaa: number; samples_per_pixel: number; filter: 'box'; averaged_in: 'linear light, before the output transform'; jitter: string };
  flicker_reference: { mode: 'none'; ssaa: number; samples_per_pixel: number; frames: number; width: number; height: number; scenes: SceneName[]; path: string };
  distances: string;
  views: QualityView[];
  rows: QualityRow[];
  flicker: FlickerRow[];
  summary: QualitySummaryRow[];
  timings: { total_s: number; calls: Array<{ what: string; s: number; variant_ms: number[] }> };
}

/** A stderr sink. */
export interface BenchIo {
  stderr(text: string): void;
}

/** `git rev-parse HEAD`, with `-dirty` when tracked files have uncommitted changes; 'unknown' outside a checkout. */
export function gitRevision(): string {
  try {
    const rev = execFileSync('git', ['rev-parse', 'HEAD'], { cwd: REPO_ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
    const dirty = execFileSync('git', ['status', '--porcelain', '--untracked-files=no'], { cwd: REPO_ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
    return dirty ? `${rev}-dirty` : rev;
  } catch {
    return 'unknown';
  }
}

/** Variant cost in single-sample renders (the in-shader prefilter takes at least 5 shading samples a pixel). */
function variantCost(v: { aaMode: string; ssaa: number; post: string }): number {
  const shading = v.aaMode.includes('prefilter') ? 6 : v.aaMode === 'analytic' ? 1.5 : 1;
  return shading * v.ssaa * v.ssaa + (v.post === 'none' ? 0 : 0.3);
}

/**
 * Rough cost of one SwiftShader render of a bench scene at width x height, ms, fitted to a full
 * run on a 2-core machine (the drape's 37k triangles, box and ground cost twice the others).
 */
function sampleMs(scene: SceneName, width: number, height: number): number {
  const k = (width * height) / (320 * 180);
  return scene === 'drape' ? 16 + 24 * k : 6 + 11 * k;
}

/** Seconds the run should take on a 2-core SwiftShader machine (a planning figure, printed at the start). */
export function estimateSeconds(o: Omit<QualityBenchOptions, 'out'>): number {
  const modes = o.modes.map(modeVariant);
  const stillCost = variantCost({ aaMode: 'none', ssaa: o.refSsaa, post: 'none' }) + modes.reduce((s, v) => s + variantCost(v), 0);
  const dollyCost = variantCost({ aaMode: 'none', ssaa: o.dollyRefSsaa, post: 'none' }) + modes.reduce((s, v) => s + variantCost(v), 0);
  const compileS = 1 + new Set(modes.map((m) => m.aaMode)).size * 1.5;
  let s = 6;
  for (const scene of o.scenes) {
    for (let p = 0; p < o.presets.length; p++) {
      s += 2 + compileS + (o.distances.length * stillCost * sampleMs(scene, o.width, o.height)) / 1000;
      if (o.dollyScenes.includes(scene)) s += 2 + compileS + (o.dollyFrames * dollyCost * sampleMs(scene, o.dollyWidth, o.dollyHeight)) / 1000;
    }
  }
  return s;
}

export function formatDuration(s: number): string {
  if (s < 90) return `${Math.round(s)} s`;
  return `${Math.floor(s / 60)} min ${String(Math.round(s % 60)).padStart(2, '0')} s`;
}

export function round(x: number, digits = 6): number | null {
  if (!Number.isFinite(x)) return null;
  const k = 10 ** digits;
  return Math.round(x * k) / k;
}

function mean(xs: Array<number | null>): number | null {
  const v = xs.filter((x): x is number => x !== null && Number.isFinite(x));
  return v.length ? v.reduce((a, b) => a + b, 0) / v.length : null;
}

function scaleJson(s: PixelScale): QualityView['px_per_thread'] {
  return {
    u: round(s.threadPxU, 4)!,
    v: round(s.threadPxV, 4)!,
    mean: round(s.meanThreadPx, 4)!,
    coarse: round(s.coarseThreadPx, 4)!,
    repeat: round(s.repeatPx, 4)!,
  };
}

interface BatchOut {
  images: RgbaImage[][];
  masks: PixelMask[];
  nanCounts: number[][];
  variantMs: number[];
}

/** The page's recent console lines, for error reports. */
interface PageWatch {
  recent: string[];
}

/** One batch call; a failure carries the page's errors and its recent console lines. */
async function renderBatch(
  harness: Harness,
  watch: PageWatch,
  fabric: FabricParams,
  scene: SceneName,
  cameras: CameraPoseJson[],
  variants: FabricVariant[],
  width: number,
  height: number,
): Promise<BatchOut> {
  const params: FabricRenderParams = { fabric, scene, distance: 'far', cameras, variants, mask: true };
  const errorsBefore = harness.errors.length;
  const details = () => {
    const pageErrors = harness.errors.slice(errorsBefore);
    return `${pageErrors.length ? `\npage errors:\n  ${pageErrors.join('\n  ')}` : ''}${watch.recent.length ? `\nrecent page log:\n  ${watch.recent.join('\n  ')}` : ''}`;
  };
  let r;
  try {
    r = await harness.render({ width, height, scene: 'fabric', toneMapping: BENCH_TONE_MAPPING, params });
  } catch (e) {
    throw new Error(`${e instanceof Error ? e.message : String(e)}${details()}`);
  }
  if (harness.errors.length > errorsBefore) throw new Error(`the render page reported errors${details()}`);
  const b: FabricBatchResult | undefined = r.batch;
  if (!b || !b.masks) throw new Error('the render page returned no batch result (is the page older than the bench?)');
  return {
    images: b.images.map((row) => row.map((png) => decodePng(Buffer.from(png, 'base64')))),
    masks: b.masks.map((m) => unpackMask(m, width, height)),
    nanCounts: b.nanCounts,
    variantMs: b.variantMs,
  };
}

/** The JSON's words for the references' jitter. */
const REFERENCE_JITTER: Record<SsaaJitter, string> = {
  pixel: "stratified, one uniform sample per stratum, every pixel its own: each pass's camera offset moved in the shader to a point of its stratum hashed from pixel and pass",
  frame: 'stratified, one uniform sample per stratum, fixed seed, the same for every pixel',
};

/** Reference first, then the modes grouped by material mode (each switch recompiles). */
function orderedVariants(modes: readonly QualityMode[], refSsaa: number, refJitter: SsaaJitter): Array<{ key: QualityMode | 'reference'; variant: FabricVariant }> {
  const list: Array<{ key: QualityMode | 'reference'; variant: FabricVariant }> = [
    { key: 'reference', variant: { aaMode: 'none', ssaa: refSsaa, ssaaJitter: refJitter, post: 'none' } },
  ];
  const order = ['none', 'lod', 'prefilter', 'lod+prefilter', 'analytic', 'baked'];
  const sorted = [...modes].sort((a, b) => order.indexOf(modeVariant(a).aaMode) - order.indexOf(modeVariant(b).aaMode));
  for (const m of sorted) list.push({ key: m, variant: modeVariant(m) });
  return list;
}

export function presetParams(name: PresetName): FabricParams {
  const p = findPreset(name);
  if (!p) throw new Error(`unknown preset ${name}`);
  return p;
}

const GRID_LABEL: Record<QualityMode | 'reference', string> = {
  reference: 'reference',
  none: 'none',
  lod: 'lod',
  prefilter: 'prefilter',
  'lod+prefilter': 'lod+prefilter',
  analytic: 'analytic',
  analytic1: 'analytic, 1 slice',
  baked: 'baked',
  'analytic+msaa': 'analytic + msaa 4x',
  ssaa2: 'ssaa 2x2',
  ssaa4: 'ssaa 4x4',
  msaa: 'msaa 4x',
  fxaa: 'fxaa',
  smaa: 'smaa',
};

/** Run the bench and write its files; resolves to the report (also in quality.json). */
export async function runQualityBench(options: QualityBenchOptions, io: BenchIo): Promise<QualityReport> {
  const { out, ...o } = options;
  if (o.refSsaa < 1 || o.refSsaa > MAX_PAGE_SSAA || o.dollyRefSsaa < 1 || o.dollyRefSsaa > MAX_PAGE_SSAA) {
    throw new RangeError(`reference ssaa must be 1..${MAX_PAGE_SSAA}`);
  }
  const outDir = resolve(out);
  mkdirSync(outDir, { recursive: true });
  const t0 = Date.now();
  const estimate = estimateSeconds(o);
  const dollyCount = o.scenes.filter((s) => o.dollyScenes.includes(s)).length * o.presets.length;
  const stillCount = o.scenes.length * o.presets.length;
  const rowTotal = stillCount * o.distances.length * o.modes.length;
  io.stderr(
    `weft bench quality${o.quick ? ' --quick' : ''}: ${o.scenes.length} scenes x ${o.presets.length} presets x ${o.distances.length} distances x ${o.modes.length} modes ` +
      `at ${o.width}x${o.height} (reference ${o.refSsaa}x${o.refSsaa} = ${o.refSsaa ** 2} samples), ` +
      `${dollyCount} dollies of ${o.dollyFrames} frames at ${o.dollyWidth}x${o.dollyHeight} (reference ${o.dollyRefSsaa ** 2} samples); ` +
      `estimated ${formatDuration(estimate)} on a 2-core SwiftShader machine\n`,
  );

  const watch: PageWatch = { recent: [] };
  const harness = await startHarness({
    executablePath: findChromium(),
    onPageLog: (line) => {
      watch.recent.push(line.length > 300 ? `${line.slice(0, 300)}…` : line);
      if (watch.recent.length > 12) watch.recent.shift();
    },
  });
  const views: QualityView[] = [];
  const rows: QualityRow[] = [];
  const flickerRows: FlickerRow[] = [];
  const calls: QualityReport['timings']['calls'] = [];
  let rowIndex = 0;
  let callIndex = 0;
  const callTotal = stillCount + dollyCount;
  const progress = (what: string) => {
    const elapsed = (Date.now() - t0) / 1000;
    io.stderr(`(${callIndex + 1}/${callTotal}) ${what}… [${formatDuration(elapsed)} elapsed]\n`);
  };
  try {
    const browser = `Chromium ${harness.browser.version()}`;
    for (const scene of o.scenes) {
      for (const preset of o.presets) {
        const fabric = presetParams(preset);
        const variants = orderedVariants(o.modes, o.refSsaa, o.refJitter);

        // Stills: every distance, every mode, one page call.
        const calibrated: CalibratedView[] = o.distances.map((d) => calibrateView(scene, fabric, d, o.height));
        progress(`${scene} ${preset}: ${calibrated.length} views x ${variants.length} images at ${o.width}x${o.height}`);
        const tc = Date.now();
        const still = await renderBatch(harness, watch, fabric, scene, calibrated.map((v) => v.pose), variants.map((v) => v.variant), o.width, o.height);
        calls.push({ what: `${scene} ${preset} stills`, s: (Date.now() - tc) / 1000, variant_ms: still.variantMs });
        callIndex++;
        const refIndex = 0;
        const gridCells = variants.map(() => [] as Array<{ image: RgbaImage; caption?: string }>);
        calibrated.forEach((view, c) => {
          const fabricMask = still.masks[c]!;
          let metricMask = fabricMask;
          let rowsCounted: number | undefined;
          if (scene === 'plane') {
            const bands = planeRowBands(view.pose, fabric, o.height);
            metricMask = maskRows(fabricMask, o.width, (y) => bands[y] === view.distance);
            rowsCounted = bands.filter((b) => b === view.distance).length;
          }
          const metricPixels = maskCount(metricMask);
          views.push({
            scene,
            preset,
            distance: view.distance,
            pose: view.pose,
            camera_distance_m: round(view.cameraDistance, 6)!,
            px_per_thread: scaleJson(view.centre),
            fabric_pixels: maskCount(fabricMask),
            metric_pixels: metricPixels,
            ...(rowsCounted !== undefined ? { rows_counted: rowsCounted } : {}),
          });
          const ref = still.images[refIndex]![c]!;
          gridCells[refIndex]!.push({ image: ref, caption: `${o.refSsaa ** 2} spp` });
          variants.forEach((v, vi) => {
            if (v.key === 'reference') return;
            const img = still.images[vi]![c]!;
            const rmse = rmseOverMask(img, ref, metricMask);
            const ssim = ssimOverMask(img, ref, metricMask);
            rows.push({
              scene,
              preset,
              distance: view.distance,
              mode: v.key,
              rmse: round(rmse),
              ssim: round(ssim),
              flicker_ratio: null,
              pixels: metricPixels,
              nan_pixels: still.nanCounts[vi]![c]!,
            });
            gridCells[vi]!.push({ image: img, caption: Number.isFinite(rmse) ? `rmse ${rmse.toFixed(4)} ssim ${ssim.toFixed(3)}` : 'no pixels' });
            rowIndex++;
            io.stderr(`[${rowIndex}/${rowTotal}] ${scene} ${preset} ${view.distance} ${v.key}: rmse ${rmse.toFixed(4)} ssim ${ssim.toFixed(3)}\n`);
          });
        });
        if (o.grids) {
          const grid = composeGrid({
            title: `${scene} / ${preset}: image, centre x4 (reference ${o.refSsaa ** 2} spp)`,
            columns: calibrated.map((v) => ({
              heading: v.distance,
              subheadings: [
                `${v.centre.meanThreadPx >= 10 ? v.centre.meanThreadPx.toFixed(0) : v.centre.meanThreadPx.toFixed(2)} px / thread`,
                `repeat ${v.centre.repeatPx >= 10 ? v.centre.repeatPx.toFixed(0) : v.centre.repeatPx.toFixed(1)} px`,
              ],
            })),
            rows: variants.map((v) => GRID_LABEL[v.key]),
            cells: gridCells,
          });
          writeFileSync(join(outDir, `grid-${scene}-${preset}.jpg`), encodeJpeg(grid));
        }

        // The dolly: flicker of every mode and of the reference sequence.
        if (o.dollyScenes.includes(scene)) {
          const poses = dollyPoses(scene, fabric, o.dollyFrames, o.dollyHeight);
          const dv = orderedVariants(o.modes, o.dollyRefSsaa, o.refJitter);
          progress(`${scene} ${preset}: dolly, ${poses.length} frames x ${dv.length} sequences at ${o.dollyWidth}x${o.dollyHeight}`);
          const td = Date.now();
          const dolly = await renderBatch(harness, watch, fabric, scene, poses, dv.map((v) => v.variant), o.dollyWidth, o.dollyHeight);
          calls.push({ what: `${scene} ${preset} dolly`, s: (Date.now() - td) / 1000, variant_ms: dolly.variantMs });
          callIndex++;
          const refFlicker = flicker(dolly.images[0]!, dolly.masks);
          dv.forEach((v, vi) => {
            const f = vi === 0 ? refFlicker : flicker(dolly.images[vi]!, dolly.masks);
            const ratio = f.flicker / refFlicker.flicker;
            flickerRows.push({ scene, preset, mode: v.key, flicker: round(f.flicker), flicker_ratio: round(ratio, 4), samples: f.samples });
            if (v.key !== 'reference') {
              for (const row of rows) if (row.scene === scene && row.preset === preset && row.mode === v.key) row.flicker_ratio = round(ratio, 4);
            }
          });
          io.stderr(
            `  flicker ratio: ${flickerRows
              .filter((f) => f.scene === scene && f.preset === preset && f.mode !== 'reference')
              .map((f) => `${f.mode} ${f.flicker_ratio?.toFixed(2)}`)
              .join(', ')}\n`,
          );
        }
      }
    }

    const summary: QualitySummaryRow[] = [];
    for (const mode of o.modes) {
      for (const distance of o.distances) {
        const sel = rows.filter((r) => r.mode === mode && r.distance === distance);
        summary.push({
          mode,
          distance,
          rmse: round(mean(sel.map((r) => r.rmse)) ?? Number.NaN),
          ssim: round(mean(sel.map((r) => r.ssim)) ?? Number.NaN),
          flicker_ratio: round(mean(sel.map((r) => r.flicker_ratio)) ?? Number.NaN, 4),
          n: sel.length,
        });
      }
    }

    const report: QualityReport = {
      benchmark: 'quality',
      revision: gitRevision(),
      browser,
      renderer: harness.info.renderer,
      three: harness.info.threeRevision,
      flags: BROWSER_FLAGS,
      date: new Date().toISOString(),
      machine: { cpus: cpus().length, cpu: cpus()[0]?.model ?? 'unknown', platform: `${process.platform} ${process.arch}`, node: process.version },
      options: o,
      tone_mapping: BENCH_TONE_MAPPING,
      reference: {
        mode: 'none',
        ssaa: o.refSsaa,
        samples_per_pixel: o.refSsaa ** 2,
        filter: 'box',
        averaged_in: 'linear light, before the output transform',
        jitter: REFERENCE_JITTER[o.refJitter],
      },
      flicker_reference: {
        mode: 'none',
        ssaa: o.dollyRefSsaa,
        samples_per_pixel: o.dollyRefSsaa ** 2,
        frames: o.dollyFrames,
        width: o.dollyWidth,
        height: o.dollyHeight,
        scenes: o.scenes.filter((s) => o.dollyScenes.includes(s)),
        path:
          'along one view ray (plane: its common ray; drape, sphere: the far pose ray) from the calibrated near distance to the calibrated far distance, geometric steps; ' +
          'flicker = mean over fabric pixels (in both frames) and frame pairs of |I(t) - I(t-1)|, sRGB 0..1',
      },
      distances:
        'near: smaller side of a weave repeat 48 px at the image centre (MEASURE: >= 32); mid: mean thread 2.83 px (2..4); far: coarser thread 0.2 px (<= 0.25). ' +
        'Camera moved along each scene pose ray to the calibrated distance from the cloth point; plane: one ray for all distances, metrics over the rows whose scale is in the range.',
      views,
      rows,
      flicker: flickerRows,
      summary,
      timings: { total_s: 0, calls },
    };
    report.timings.total_s = round((Date.now() - t0) / 1000, 1)!;
    writeFileSync(join(outDir, 'quality.json'), JSON.stringify(report, null, 2) + '\n');
    writeFileSync(join(outDir, 'quality.md'), qualityMarkdown(report));
    writeFileSync(join(outDir, 'error-vs-distance.svg'), errorVsDistanceSvg(report));
    io.stderr(`wrote ${['quality.json', 'quality.md', 'error-vs-distance.svg', ...(o.grids ? ['grid-*.jpg'] : [])].map((f) => join(out, f)).join(', ')} in ${formatDuration(report.timings.total_s)}\n`);
    return report;
  } finally {
    await harness.close();
  }
}

/** Canonical preset name for a user's spelling (kebab-case works), or undefined. */
export function canonicalPreset(name: string): PresetName | undefined {
  const p = findPreset(name);
  if (!p) return undefined;
  return presetNames.find((n) => findPreset(n) === p);
}
