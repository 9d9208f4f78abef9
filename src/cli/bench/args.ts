/**
 * `weft bench quality` options: definition (commander) and validation, apart from running
 * anything. Options left out take the profile's value (QUALITY_FULL, or QUALITY_QUICK with
 * --quick).
 */
import type { Command } from 'commander';
import { distances as DISTANCES, sceneNames as SCENES, type Distance, type SceneName } from '../../three/scenes/index.ts';
import { MAX_PAGE_SSAA, ssaaJitters, type SsaaJitter } from '../page/api.ts';
import { sweepRanges, type SweepRange } from './calibrate.ts';
import { canonicalPreset } from './common.ts';
import { QUALITY_FULL, QUALITY_QUICK, type QualityBenchOptions } from './quality-schema.ts';
import { QUALITY_MODES, type QualityMode } from './variants.ts';

export const QUALITY_PREFIX = 'weft bench quality: ';
export const DEFAULT_BENCH_OUT = 'bench/results';

/** What commander collects (strings; booleans for flags). */
export interface RawQualityOptions {
  quick?: boolean;
  out?: string;
  scenes?: string;
  presets?: string;
  distances?: string;
  modes?: string;
  width?: string;
  height?: string;
  refSsaa?: string;
  refJitter?: string;
  frames?: string;
  dollyScenes?: string;
  dollyWidth?: string;
  dollyHeight?: string;
  dollyRefSsaa?: string;
  sweep?: string;
  sweepRange?: string;
  grids?: boolean;
}

export function defineQualityOptions(cmd: Command): Command {
  return cmd
    .option('--quick', 'a small run for CI (plane and drape, denim, 160x90, reference 8x8, 12-frame dolly)')
    .option('--out <dir>', `output folder (default ${DEFAULT_BENCH_OUT})`)
    .option('--scenes <list>', `comma-separated: ${SCENES.join(', ')}`)
    .option('--presets <list>', `comma-separated preset names (default ${QUALITY_FULL.presets.join(',')})`)
    .option('--distances <list>', `comma-separated: ${DISTANCES.join(', ')}`)
    .option('--modes <list>', `comma-separated: ${QUALITY_MODES.join(', ')}`)
    .option('--width <px>', 'still width (default 320; --quick 160)')
    .option('--height <px>', 'still height (default 180; --quick 90)')
    .option('--ref-ssaa <n>', `reference samples per axis, 1..${MAX_PAGE_SSAA} (default 16 = 256 samples; --quick 8)`)
    .option('--ref-jitter <kind>', 'the references\' jitter: pixel (every pixel its own, default) or frame (one per render for all pixels)')
    .option('--frames <n>', 'dolly frames (default 60; --quick 12)')
    .option('--dolly-scenes <list>', 'scenes with a dolly for flicker, or "none" (default plane,drape)')
    .option('--dolly-width <px>', 'dolly frame width (default 160)')
    .option('--dolly-height <px>', 'dolly frame height (default 90)')
    .option('--dolly-ref-ssaa <n>', 'reference sequence samples per axis (default 8; --quick 6)')
    .option('--sweep <n>', 'distances of the distance sweep, 0 for none (default 12; --quick 4)')
    .option('--sweep-range <range>', `${sweepRanges.join(' or ')}: from the near distance to the far one, or from 2 to 0.5 px per thread (default near-far; --quick band)`)
    .option('--no-grids', 'skip the image grids');
}

export interface QualityArgsError {
  error: string;
}

export function isQualityArgsError(r: QualityBenchOptions | QualityArgsError): r is QualityArgsError {
  return typeof (r as QualityArgsError).error === 'string';
}

/** A comma-separated option of names (each through `accept`, duplicates dropped), or one error line under `prefix`. */
export function list<T extends string>(what: string, raw: string | undefined, fallback: readonly T[], accept: (s: string) => T | undefined, allowNone = false, prefix = QUALITY_PREFIX): T[] | QualityArgsError {
  if (raw === undefined) return [...fallback];
  if (allowNone && raw.trim() === 'none') return [];
  const items = raw.split(',').map((s) => s.trim()).filter(Boolean);
  if (items.length === 0) return { error: `${prefix}--${what} needs at least one name` };
  const out: T[] = [];
  for (const item of items) {
    const v = accept(item);
    if (v === undefined) return { error: `${prefix}unknown ${what.replace(/s$/, '').replace('-', ' ')} "${item}"` };
    if (!out.includes(v)) out.push(v);
  }
  return out;
}

/** An integer option in [lo, hi], or one error line under `prefix`. */
export function int(what: string, raw: string | undefined, fallback: number, lo: number, hi: number, prefix = QUALITY_PREFIX): number | QualityArgsError {
  if (raw === undefined) return fallback;
  if (!/^[0-9]+$/.test(raw) || Number(raw) < lo || Number(raw) > hi) return { error: `${prefix}--${what} must be an integer from ${lo} to ${hi}, got "${raw}"` };
  return Number(raw);
}

export const oneOf =
  <T extends string>(choices: readonly T[]) =>
  (s: string): T | undefined =>
    (choices as readonly string[]).includes(s) ? (s as T) : undefined;

/** Validate; returns the options or one "weft bench quality: ..." line. */
export function validateQualityOptions(raw: RawQualityOptions): QualityBenchOptions | QualityArgsError {
  const base = raw.quick ? QUALITY_QUICK : QUALITY_FULL;
  const scenes = list<SceneName>('scenes', raw.scenes, base.scenes, oneOf(SCENES));
  if (!Array.isArray(scenes)) return scenes;
  const presets = list('presets', raw.presets, base.presets, canonicalPreset);
  if (!Array.isArray(presets)) return presets;
  const distances = list<Distance>('distances', raw.distances, base.distances, oneOf(DISTANCES));
  if (!Array.isArray(distances)) return distances;
  const modes = list<QualityMode>('modes', raw.modes, base.modes, oneOf(QUALITY_MODES));
  if (!Array.isArray(modes)) return modes;
  const dollyScenes = list<SceneName>('dolly-scenes', raw.dollyScenes, base.dollyScenes, oneOf(SCENES), true);
  if (!Array.isArray(dollyScenes)) return dollyScenes;
  const width = int('width', raw.width, base.width, 16, 4096);
  if (typeof width !== 'number') return width;
  const height = int('height', raw.height, base.height, 16, 4096);
  if (typeof height !== 'number') return height;
  const refSsaa = int('ref-ssaa', raw.refSsaa, base.refSsaa, 1, MAX_PAGE_SSAA);
  if (typeof refSsaa !== 'number') return refSsaa;
  const refJitter = raw.refJitter ?? base.refJitter;
  if (!(ssaaJitters as readonly string[]).includes(refJitter)) return { error: `${QUALITY_PREFIX}--ref-jitter must be one of ${ssaaJitters.join(', ')}, got ${JSON.stringify(refJitter)}` };
  const dollyFrames = int('frames', raw.frames, base.dollyFrames, 2, 600);
  if (typeof dollyFrames !== 'number') return dollyFrames;
  const dollyWidth = int('dolly-width', raw.dollyWidth, base.dollyWidth, 16, 4096);
  if (typeof dollyWidth !== 'number') return dollyWidth;
  const dollyHeight = int('dolly-height', raw.dollyHeight, base.dollyHeight, 16, 4096);
  if (typeof dollyHeight !== 'number') return dollyHeight;
  const dollyRefSsaa = int('dolly-ref-ssaa', raw.dollyRefSsaa, base.dollyRefSsaa, 1, MAX_PAGE_SSAA);
  if (typeof dollyRefSsaa !== 'number') return dollyRefSsaa;
  const sweepCount = int('sweep', raw.sweep, base.sweepCount, 0, 64);
  if (typeof sweepCount !== 'number') return sweepCount;
  if (sweepCount === 1) return { error: `${QUALITY_PREFIX}--sweep needs 0 (no sweep) or at least 2 distances, got 1` };
  const sweepRange = raw.sweepRange ?? base.sweepRange;
  if (!(sweepRanges as readonly string[]).includes(sweepRange)) return { error: `${QUALITY_PREFIX}--sweep-range must be one of ${sweepRanges.join(', ')}, got ${JSON.stringify(sweepRange)}` };
  return {
    out: raw.out ?? DEFAULT_BENCH_OUT,
    quick: raw.quick === true,
    scenes,
    presets,
    distances,
    modes,
    width,
    height,
    refSsaa,
    refJitter: refJitter as SsaaJitter,
    dollyScenes,
    dollyFrames,
    dollyWidth,
    dollyHeight,
    dollyRefSsaa,
    sweepCount,
    sweepRange: sweepRange as SweepRange,
    grids: raw.grids !== false,
  };
}
