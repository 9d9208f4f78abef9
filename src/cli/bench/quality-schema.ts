/**
 * What `weft bench quality` takes and what it writes: its options and their two profiles (the
 * full run and --quick), and the shape of quality.json with the fixed texts it carries. Scripts
 * read quality.json (bench/gpu/), so its field names and the mode names in it are an interface.
 */
import type { PresetName } from '../../model/index.ts';
import { distances as ALL_DISTANCES, sceneNames as ALL_SCENES, type Distance, type SceneName } from '../../three/scenes/index.ts';
import type { CameraPoseJson, SsaaJitter } from '../page/api.ts';
import type { SweepRange } from './calibrate.ts';
import type { SweepReport } from './sweep.ts';
import type { MachineInfo } from './common.ts';
import { QUALITY_MODES, type QualityMode } from './variants.ts';

/**
 * The bench's presets: the seed's cloths, the yarn-dyed ones (colour stripes and checks beside
 * the weave's own pattern) and a black-and-white twill, the strongest contrast a twill has.
 */
export const QUALITY_PRESETS: readonly PresetName[] = [
  'denim', 'redTwill', 'satin5', 'plain',
  'houndstooth', 'gingham', 'tartan', 'pinstripe', 'chambray', 'oxford',
  'blackWhiteTwill',
];

/** Tone mapping of every bench image: the CLI's (src/cli/main.ts RENDER_TONE_MAPPING). */
export const BENCH_TONE_MAPPING = 'neutral' as const;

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
  /** Samples per axis of the still reference (16: the protocol's 256). */
  refSsaa: number;
  /**
   * The references' jitter (FabricRenderParams.ssaaJitter): 'pixel' (default), every pixel its
   * own stratified jitter, as the protocol asks; 'frame', one jitter per render for all pixels
   * (every pixel then samples the same sub-pixel positions, which aliases where a pixel holds
   * many threads).
   */
  refJitter: SsaaJitter;
  /** Scenes that get a dolly (flicker); empty for none. */
  dollyScenes: SceneName[];
  dollyFrames: number;
  dollyWidth: number;
  dollyHeight: number;
  /** Samples per axis of the dolly's reference sequence. */
  dollyRefSsaa: number;
  /** Distances of the sweep (./sweep.ts); 0: no sweep. */
  sweepCount: number;
  /** From the near distance to the far one, or through the one-pixel-per-thread band only. */
  sweepRange: SweepRange;
  /**
   * Write grid-<scene>-<preset>.jpg and its small preview-<scene>-<preset>.jpg (default true;
   * JPEGs: the grids are looked at, their errors are in the tables).
   */
  grids: boolean;
}

/** The full run: about 20 minutes on a 2-core machine rendering with SwiftShader. */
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
  sweepCount: 12,
  sweepRange: 'near-far',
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
  sweepCount: 4,
  sweepRange: 'band',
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
  machine: MachineInfo;
  options: Omit<QualityBenchOptions, 'out'>;
  tone_mapping: string;
  reference: { mode: 'none'; ssaa: number; samples_per_pixel: number; filter: 'box'; averaged_in: 'linear light, before the output transform'; jitter: string };
  flicker_reference: { mode: 'none'; ssaa: number; samples_per_pixel: number; frames: number; width: number; height: number; scenes: SceneName[]; path: string };
  distances: string;
  views: QualityView[];
  rows: QualityRow[];
  flicker: FlickerRow[];
  summary: QualitySummaryRow[];
  /** The distance sweep (absent with sweepCount 0). */
  sweep?: SweepReport;
  timings: { total_s: number; calls: Array<{ what: string; s: number; variant_ms: number[] }> };
}

/** The JSON's words for the references' jitter. */
export const REFERENCE_JITTER: Readonly<Record<SsaaJitter, string>> = {
  pixel: "stratified, one uniform sample per stratum, every pixel its own: each pass's camera offset moved in the shader to a point of its stratum hashed from pixel and pass",
  frame: 'stratified, one uniform sample per stratum, fixed seed, the same for every pixel',
};

/** The JSON's words for the dolly's path and the flicker measure. */
export const FLICKER_PATH =
  'along one view ray (plane: its common ray; drape, sphere: the far pose ray) from the calibrated near distance to the calibrated far distance, geometric steps; ' +
  'flicker = mean over fabric pixels (in both frames) and frame pairs of |I(t) - I(t-1)|, sRGB 0..1';

/** The JSON's words for the three distances (./calibrate.ts). */
export const DISTANCES_TEXT =
  'near: smaller side of a weave repeat 48 px at the image centre (the protocol: >= 32); mid: mean thread 2.83 px (2..4); far: coarser thread 0.2 px (<= 0.25). ' +
  'Camera moved along each scene pose ray to the calibrated distance from the cloth point; plane: one ray for all distances, metrics over the rows whose scale is in the range.';
