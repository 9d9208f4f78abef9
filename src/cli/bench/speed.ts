/**
 * `weft bench speed`: frame times of the material's modes against three's own materials, by the
 * protocol of shared/MEASURE.md ("Speed"):
 *
 * - one page run in headless Chromium (src/cli/page/speed.ts): every variant compiled and warmed
 *   first, then frames round-robin (A B C A B C ...), each a render and a 1 x 1 readPixels, timed
 *   in the page; the median and the 10th percentile of each variant, and its ratio to
 *   MeshStandardMaterial and to MeshLambertMaterial from the same run;
 * - the drape at 1024 x 1024 (`--gpu`: 1920 x 1080 and 3840 x 2160 with hardware acceleration);
 * - `--scaling`: one thing varied at a time (resolution, triangles, threads across the cloth);
 * - `--export-gpu <dir>`: the variants' programs, uniforms, textures and geometry for the native
 *   harness of bench/gpu/ (./gpu-export.ts).
 *
 * Writes speed.json, speed.md and speed.svg (speed-gpu.* with --gpu; speed-scaling.* with
 * --scaling) into the output folder.
 */
import { mkdirSync, writeFileSync } from 'node:fs';
import { cpus } from 'node:os';
import { join, resolve } from 'node:path';
import type { PresetName } from '../../model/index.ts';
import type { Distance, SceneName } from '../../three/scenes/index.ts';
import { BROWSER_FLAGS, findChromium, GPU_BROWSER_FLAGS, SOFTWARE_RENDERER } from '../chromium.ts';
import { startHarness, type Harness } from '../harness.ts';
import { SPEED_VARIANTS, type SpeedSetup, type SpeedSetupInfo, type SpeedVariant } from '../page/speed-api.ts';
import { writeGpuExport } from './gpu-export.ts';
import { formatDuration, gitRevision, presetParams, round, type BenchIo } from './quality.ts';
import { scalingMarkdown, scalingSvg, speedMarkdown, speedSvg } from './speed-report.ts';

export { SPEED_VARIANTS, type SpeedVariant };

/** The scaling sweeps: each varies one thing from the base set-up. */
export const SWEEPS = ['resolution', 'triangles', 'threads'] as const;
export type Sweep = (typeof SWEEPS)[number];

export interface SpeedSize {
  width: number;
  height: number;
}

export interface SpeedBenchOptions {
  /** Output folder (created). */
  out: string;
  quick: boolean;
  /** What to run: the variant table, the scaling sweeps, or the export for bench/gpu/. */
  mode: 'table' | 'scaling' | 'export';
  /** Folder of the export (mode 'export'). */
  exportDir: string | null;
  /** The export's threads across the cloth (null: the preset's). */
  exportThreads: number | null;
  scene: SceneName;
  distance: Distance;
  preset: PresetName;
  variants: SpeedVariant[];
  /** Image sizes of the table (one page set-up each); the export uses the first. */
  sizes: SpeedSize[];
  /** Timed frames per variant (MEASURE: at least 30). */
  frames: number;
  /** Untimed frames per variant after compiling. */
  warmup: number;
  /** Chromium with hardware acceleration (GPU_BROWSER_FLAGS, or `gpuFlags`). */
  gpu: boolean;
  gpuFlags: string[];
  sweeps: Sweep[];
  /** Square image sides of the resolution sweep. */
  resolutions: number[];
  /** Cloth triangles of the triangle sweep (a subdivided drape). */
  triangles: number[];
  /** Threads across the cloth (threadsPerUnitU = threadsPerUnitV: the drape's uv spans the cloth once). */
  threads: number[];
  /** Variants of the sweeps. */
  scalingVariants: SpeedVariant[];
}

type Profile = Omit<SpeedBenchOptions, 'out' | 'mode' | 'exportDir' | 'exportThreads' | 'gpu' | 'gpuFlags'>;

/**
 * The full run. The cloth is seen from the scene's `mid` pose, where it covers 60 % of a square
 * frame (20 % at `far`), so the figures are mostly the cloth's shading, not the box and the floor.
 */
export const SPEED_FULL: Readonly<Profile> = Object.freeze<Profile>({
  quick: false,
  scene: 'drape',
  distance: 'mid',
  preset: 'denim',
  variants: [...SPEED_VARIANTS],
  sizes: [{ width: 1024, height: 1024 }],
  frames: 40,
  warmup: 3,
  sweeps: [...SWEEPS],
  resolutions: [256, 512, 1024, 2048],
  triangles: [10_000, 100_000, 1_000_000],
  // The issue's 10 to 1,000, and beyond: at the drape's 1024^2 pose the analytic mode peaks near
  // 1,400 threads (docs/MODEL.md item 36), which 1,000 alone would miss.
  threads: [10, 100, 1000, 1400, 3000],
  scalingVariants: ['standard', 'none', 'lod', 'analytic'],
});

/** --quick: for CI; seconds, not minutes. Too few frames for figures: it checks the plumbing. */
export const SPEED_QUICK: Readonly<Profile> = Object.freeze<Profile>({
  ...SPEED_FULL,
  quick: true,
  sizes: [{ width: 128, height: 128 }],
  frames: 3,
  warmup: 2,
  resolutions: [64, 128],
  triangles: [10_000, 40_000],
  threads: [10, 1000],
});

/** The sizes of MEASURE's GPU runs. */
export const GPU_SIZES: readonly SpeedSize[] = Object.freeze([
  { width: 1920, height: 1080 },
  { width: 3840, height: 2160 },
]);

/** Scaling sweeps time fewer variants; MEASURE's minimum of frames is enough there. */
export const SCALING_FRAMES = 30;

/** The export's image size: its uniforms do not depend on it (only the aspect), and its reference images stay small. */
export const EXPORT_SIZE: Readonly<SpeedSize> = Object.freeze({ width: 480, height: 270 });

export interface VariantStats {
  name: SpeedVariant;
  median_ms: number;
  p10_ms: number;
  mean_ms: number;
  min_ms: number;
  max_ms: number;
  frames: number;
  /** median / MeshStandardMaterial's median in the same run (null without `standard`). */
  ratio_to_standard: number | null;
  ratio_to_lambert: number | null;
  /** Every timed frame, ms, in order. */
  raw_ms: number[];
}

export interface SizeRun {
  width: number;
  height: number;
  fabric_triangles: number;
  scene_triangles: number;
  fabric_share: number;
  /** renderer.info.programs.length after warm-up and after the timed frames (equal: nothing compiled while timing). */
  programs: { after_warmup: number; after_timing: number };
  compile_ms: number;
  warmup_ms: number;
  timed_s: number;
  variants: VariantStats[];
}

/** Where and how a run was measured (speed.json and speed-scaling.json). */
export interface SpeedContext {
  revision: string;
  dirty: boolean;
  browser: string;
  /** UNMASKED_RENDERER_WEBGL / UNMASKED_VENDOR_WEBGL. */
  renderer: string;
  vendor: string;
  three: string;
  flags: readonly string[];
  gpu: boolean;
  /** The renderer is a software rasteriser (SwiftShader, llvmpipe): the figures are a CPU's. */
  software_renderer: boolean;
  warnings: string[];
  date: string;
  machine: { cpus: number; cpu: string; platform: string; node: string };
  frame: string;
  lights: string[];
  options: Omit<SpeedBenchOptions, 'out'>;
  scene: SceneName;
  distance: Distance;
  preset: PresetName;
}

export interface SpeedReport extends SpeedContext {
  benchmark: 'speed';
  /** The first size's (MEASURE's schema); every size is in `sizes`. */
  width: number;
  height: number;
  variants: VariantStats[];
  sizes: SizeRun[];
  timings: { total_s: number };
}

export interface ScalingPoint {
  value: number;
  width: number;
  height: number;
  threads: number;
  fabric_triangles: number;
  fabric_share: number;
  variants: VariantStats[];
}

export interface ScalingReport extends SpeedContext {
  benchmark: 'speed-scaling';
  /** What every sweep holds fixed. */
  base: { width: number; height: number; threads: number; fabric_triangles: number | null };
  sweeps: Array<{ sweep: Sweep; unit: string; points: ScalingPoint[] }>;
  timings: { total_s: number };
}

/** The q-quantile of `xs` (linear between order statistics). */
export function quantile(xs: readonly number[], q: number): number {
  if (xs.length === 0) return Number.NaN;
  const s = [...xs].sort((a, b) => a - b);
  const pos = q * (s.length - 1);
  const lo = Math.floor(pos);
  const hi = Math.min(s.length - 1, lo + 1);
  return s[lo]! + (pos - lo) * (s[hi]! - s[lo]!);
}

/** Median, 10th percentile and the ratios to `standard` and `lambert` of one run's frames. */
export function variantStats(names: readonly SpeedVariant[], raw: readonly number[][]): VariantStats[] {
  const medians = raw.map((xs) => quantile(xs, 0.5));
  const ref = (name: SpeedVariant) => {
    const i = names.indexOf(name);
    return i < 0 ? null : medians[i]!;
  };
  const standard = ref('standard');
  const lambert = ref('lambert');
  return names.map((name, i) => {
    const xs = raw[i]!;
    const median = medians[i]!;
    return {
      name,
      median_ms: round(median, 3)!,
      p10_ms: round(quantile(xs, 0.1), 3)!,
      mean_ms: round(xs.reduce((a, b) => a + b, 0) / xs.length, 3)!,
      min_ms: round(Math.min(...xs), 3)!,
      max_ms: round(Math.max(...xs), 3)!,
      frames: xs.length,
      ratio_to_standard: standard ? round(median / standard, 4) : null,
      ratio_to_lambert: lambert ? round(median / lambert, 4) : null,
      raw_ms: xs.map((x) => round(x, 3)!),
    };
  });
}

/** The page's recent console lines, for error reports. */
interface PageWatch {
  recent: string[];
}

/** A page call; a failure or a page error carries the page's errors and its recent console lines. */
async function pageCall<T>(harness: Harness, watch: PageWatch, what: string, call: () => Promise<T>): Promise<T> {
  const errorsBefore = harness.errors.length;
  const details = () => {
    const pageErrors = harness.errors.slice(errorsBefore);
    return `${pageErrors.length ? `\npage errors:\n  ${pageErrors.join('\n  ')}` : ''}${watch.recent.length ? `\nrecent page log:\n  ${watch.recent.join('\n  ')}` : ''}`;
  };
  let r: T;
  try {
    r = await call();
  } catch (e) {
    throw new Error(`${what}: ${e instanceof Error ? e.message : String(e)}${details()}`);
  }
  if (harness.errors.length > errorsBefore) throw new Error(`${what}: the page reported errors${details()}`);
  return r;
}

interface Session {
  harness: Harness;
  watch: PageWatch;
  flags: readonly string[];
  /** Said on stderr when the browser started, and kept in the JSON. */
  warnings: string[];
}

/** Start Chromium (GPU flags with --gpu) and warn at once when a GPU run got a software renderer. */
async function openSession(o: Omit<SpeedBenchOptions, 'out'>, io: BenchIo): Promise<Session> {
  const watch: PageWatch = { recent: [] };
  const flags = o.gpu ? o.gpuFlags : BROWSER_FLAGS;
  const harness = await startHarness({
    executablePath: findChromium(),
    browserFlags: flags,
    onPageLog: (line) => {
      watch.recent.push(line.length > 300 ? `${line.slice(0, 300)}…` : line);
      if (watch.recent.length > 12) watch.recent.shift();
    },
  });
  const warnings: string[] = [];
  if (o.gpu && SOFTWARE_RENDERER.test(harness.info.renderer)) {
    const w = `--gpu asked for hardware acceleration but Chromium renders with "${harness.info.renderer}", a software rasteriser: these are CPU figures, not a GPU's`;
    warnings.push(w);
    io.stderr(`weft bench speed: WARNING: ${w}\n`);
  }
  return { harness, watch, flags, warnings };
}

const FRAME_DEFINITION =
  'renderer.render(scene, camera) to the canvas (ssaa: the accumulation pipeline of src/cli/page/aa.ts, N x N jittered renders averaged in linear light, then the output pass), ' +
  'then gl.readPixels of 1 x 1 pixel, which waits for the GPU; timed with performance.now() in the page; round-robin over the variants';

/** Where the run is measured. */
function speedContext(session: Session, o: Omit<SpeedBenchOptions, 'out'>, lights: string[]): SpeedContext {
  const { harness } = session;
  const revision = gitRevision();
  return {
    revision,
    dirty: revision.endsWith('-dirty'),
    browser: `Chromium ${harness.browser.version()}`,
    renderer: harness.info.renderer,
    vendor: harness.info.vendor,
    three: harness.info.threeRevision,
    flags: session.flags,
    gpu: o.gpu,
    software_renderer: SOFTWARE_RENDERER.test(harness.info.renderer),
    warnings: session.warnings,
    date: new Date().toISOString(),
    machine: { cpus: cpus().length, cpu: cpus()[0]?.model ?? 'unknown', platform: `${process.platform} ${process.arch}`, node: process.version },
    frame: FRAME_DEFINITION,
    lights,
    options: o,
    scene: o.scene,
    distance: o.distance,
    preset: o.preset,
  };
}

interface Measured {
  info: SpeedSetupInfo;
  raw: number[][];
  programsAfter: number;
  timedS: number;
}

/**
 * Set up, warm, and time `frames` rounds; progress on stderr after each round. Throws when a
 * program was compiled during the timed rounds (the figures would include a compile).
 */
async function measure(session: Session, setup: SpeedSetup, frames: number, label: string, io: BenchIo): Promise<Measured> {
  const { harness, watch } = session;
  const page = harness.page;
  io.stderr(`${label}: compiling and warming ${setup.variants.length} variants…\n`);
  const info = await pageCall(harness, watch, `${label}: set-up`, () => page.evaluate((s) => window.weftSpeed!.setup(s), setup));
  const roundMs = info.warmupFrameMs.reduce((a, b) => a + b, 0);
  io.stderr(
    `${label}: compiled in ${formatDuration(info.compileMs / 1000)}, cloth ${info.fabricTriangles} triangles on ${(100 * info.fabricShare).toFixed(0)} % of the image; ` +
      `${frames} rounds of ${roundMs.toFixed(0)} ms: about ${formatDuration((frames * roundMs) / 1000 + frames * 0.05)}\n`,
  );
  const raw: number[][] = setup.variants.map(() => []);
  let programsAfter = info.programs;
  const t0 = Date.now();
  for (let k = 0; k < frames; k++) {
    const r = await pageCall(harness, watch, `${label}: round ${k + 1}`, () => page.evaluate(() => window.weftSpeed!.round()));
    r.ms.forEach((ms, i) => raw[i]!.push(ms));
    programsAfter = r.programs;
    const elapsed = (Date.now() - t0) / 1000;
    io.stderr(`[${k + 1}/${frames}] ${label}: ${r.ms.reduce((a, b) => a + b, 0).toFixed(0)} ms; ${formatDuration((elapsed / (k + 1)) * (frames - k - 1))} left\n`);
  }
  await pageCall(harness, watch, `${label}: teardown`, () => page.evaluate(() => window.weftSpeed!.teardown()));
  if (programsAfter !== info.programs) {
    throw new Error(`${label}: ${programsAfter - info.programs} program(s) were compiled during the timed frames; the warm-up missed a variant`);
  }
  return { info, raw, programsAfter, timedS: (Date.now() - t0) / 1000 };
}

function baseSetup(o: Omit<SpeedBenchOptions, 'out'>, size: SpeedSize, variants: SpeedVariant[], threads?: number, drapeTriangles?: number): SpeedSetup {
  const preset = presetParams(o.preset);
  const fabric = threads === undefined ? preset : { ...preset, threadsPerUnitU: threads, threadsPerUnitV: threads };
  return {
    fabric,
    scene: o.scene,
    distance: o.distance,
    width: size.width,
    height: size.height,
    variants,
    warmup: o.warmup,
    ...(drapeTriangles === undefined ? {} : { drapeTriangles }),
  };
}

function sizeRun(m: Measured, size: SpeedSize, variants: SpeedVariant[]): SizeRun {
  return {
    width: size.width,
    height: size.height,
    fabric_triangles: m.info.fabricTriangles,
    scene_triangles: m.info.sceneTriangles,
    fabric_share: round(m.info.fabricShare, 4)!,
    programs: { after_warmup: m.info.programs, after_timing: m.programsAfter },
    compile_ms: Math.round(m.info.compileMs),
    warmup_ms: Math.round(m.info.warmupMs),
    timed_s: round(m.timedS, 1)!,
    variants: variantStats(variants, m.raw),
  };
}

function writeOutputs(outDir: string, base: string, json: unknown, md: string, svg: string, io: BenchIo, out: string, totalS: number): void {
  mkdirSync(outDir, { recursive: true });
  writeFileSync(join(outDir, `${base}.json`), JSON.stringify(json, null, 2) + '\n');
  writeFileSync(join(outDir, `${base}.md`), md);
  writeFileSync(join(outDir, `${base}.svg`), svg);
  io.stderr(`wrote ${['json', 'md', 'svg'].map((e) => join(out, `${base}.${e}`)).join(', ')} in ${formatDuration(totalS)}\n`);
}

async function runTable(options: SpeedBenchOptions, session: Session, io: BenchIo, t0: number): Promise<SpeedReport> {
  const { out, ...o } = options;
  const runs: SizeRun[] = [];
  let lights: string[] = [];
  for (const size of o.sizes) {
    const m = await measure(session, baseSetup(o, size, o.variants), o.frames, `${size.width}x${size.height}`, io);
    lights = m.info.lights;
    runs.push(sizeRun(m, size, o.variants));
  }
  const first = runs[0]!;
  const report: SpeedReport = {
    benchmark: 'speed',
    ...speedContext(session, o, lights),
    width: first.width,
    height: first.height,
    variants: first.variants,
    sizes: runs,
    timings: { total_s: round((Date.now() - t0) / 1000, 1)! },
  };
  const base = o.gpu ? 'speed-gpu' : 'speed';
  writeOutputs(resolve(out), base, report, speedMarkdown(report), speedSvg(report), io, out, report.timings.total_s);
  return report;
}

function sweepValues(o: Omit<SpeedBenchOptions, 'out'>, sweep: Sweep): number[] {
  return sweep === 'resolution' ? o.resolutions : sweep === 'triangles' ? o.triangles : o.threads;
}

const SWEEP_UNITS: Readonly<Record<Sweep, string>> = {
  resolution: 'pixels per side (square image)',
  triangles: 'cloth triangles (subdivided drape)',
  threads: 'threads across the cloth (threadsPerUnitU = threadsPerUnitV)',
};

async function runScaling(options: SpeedBenchOptions, session: Session, io: BenchIo, t0: number): Promise<ScalingReport> {
  const { out, ...o } = options;
  const size = o.sizes[0]!;
  const sweeps: ScalingReport['sweeps'] = [];
  let lights: string[] = [];
  for (const sweep of o.sweeps) {
    const points: ScalingPoint[] = [];
    for (const value of sweepValues(o, sweep)) {
      const s = sweep === 'resolution' ? { width: value, height: value } : size;
      const setup = baseSetup(o, s, o.scalingVariants, sweep === 'threads' ? value : undefined, sweep === 'triangles' ? value : undefined);
      const m = await measure(session, setup, o.frames, `${sweep} ${value}`, io);
      lights = m.info.lights;
      points.push({
        value,
        width: s.width,
        height: s.height,
        threads: (setup.fabric as { threadsPerUnitU: number }).threadsPerUnitU,
        fabric_triangles: m.info.fabricTriangles,
        fabric_share: round(m.info.fabricShare, 4)!,
        variants: variantStats(o.scalingVariants, m.raw),
      });
    }
    sweeps.push({ sweep, unit: SWEEP_UNITS[sweep], points });
  }
  const preset = presetParams(o.preset);
  const report: ScalingReport = {
    benchmark: 'speed-scaling',
    ...speedContext(session, o, lights),
    base: {
      width: size.width,
      height: size.height,
      threads: preset.threadsPerUnitU,
      fabric_triangles: sweeps.find((w) => w.sweep !== 'triangles')?.points[0]?.fabric_triangles ?? null,
    },
    sweeps,
    timings: { total_s: round((Date.now() - t0) / 1000, 1)! },
  };
  writeOutputs(resolve(out), 'speed-scaling', report, scalingMarkdown(report), scalingSvg(report), io, out, report.timings.total_s);
  return report;
}

/** Seconds a run should take on this project's 2-core SwiftShader machine at 1024 x 1024 (a planning figure). */
export function estimateSeconds(o: Omit<SpeedBenchOptions, 'out'>): number {
  // Frame cost in 1024 x 1024 'standard' frames, measured on the drape (mid): about 0.45 s each.
  const cost: Record<SpeedVariant, number> = { basic: 0.9, lambert: 0.95, standard: 1, physical: 1.25, none: 1.05, prefilter: 1.8, 'lod+prefilter': 1.8, lod: 1.1, analytic: 9, analytic1: 2.7, baked: 2, ssaa2: 4.3, ssaa4: 16 };
  const frameS = (variants: SpeedVariant[], s: SpeedSize) => variants.reduce((a, v) => a + cost[v], 0) * 0.45 * Math.max(0.05, (s.width * s.height) / 1024 ** 2);
  const setupS = 20;
  if (o.mode === 'export') return setupS;
  if (o.mode === 'table') return o.sizes.reduce((a, s) => a + setupS + (o.frames + o.warmup) * frameS(o.variants, s), 0);
  let total = 0;
  for (const sweep of o.sweeps) {
    for (const v of sweepValues(o, sweep)) total += setupS + (o.frames + o.warmup) * frameS(o.scalingVariants, sweep === 'resolution' ? { width: v, height: v } : o.sizes[0]!);
  }
  return total;
}

/** Run the bench (table, scaling or export) and write its files. */
export async function runSpeedBench(options: SpeedBenchOptions, io: BenchIo): Promise<SpeedReport | ScalingReport | null> {
  const { out, ...o } = options;
  const t0 = Date.now();
  const what =
    o.mode === 'export'
      ? `export of ${o.variants.length} variants to ${o.exportDir}${o.exportThreads === null ? '' : ` at ${o.exportThreads} threads across the cloth`}`
      : o.mode === 'scaling'
        ? `scaling sweeps ${o.sweeps.join(', ')} of ${o.scalingVariants.join(', ')}, ${o.frames} frames each`
        : `${o.variants.length} variants x ${o.frames} frames at ${o.sizes.map((s) => `${s.width}x${s.height}`).join(' and ')}`;
  io.stderr(
    `weft bench speed${o.quick ? ' --quick' : ''}${o.gpu ? ' --gpu' : ''}: ${what}, ${o.scene} (${o.distance}), ${o.preset}` +
      `${o.gpu ? '' : `; estimated ${formatDuration(estimateSeconds(o))} on a 2-core SwiftShader machine`}\n`,
  );
  const session = await openSession(o, io);
  try {
    if (o.mode === 'export') {
      await writeGpuExport(session.harness, baseSetup(o, o.sizes[0]!, o.variants, o.exportThreads ?? undefined), o.exportDir!, io);
      return null;
    }
    return o.mode === 'scaling' ? await runScaling(options, session, io, t0) : await runTable(options, session, io, t0);
  } finally {
    await session.harness.close();
  }
}
