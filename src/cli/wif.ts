/**
 * `weft wif`: weaving drafts in and out. `info FILE` reports what a WIF file holds (its size,
 * loom, colours, units and density) and every problem found in it, `drawdown FILE` prints its
 * drawdown as rows of 1 (warp on top) and 0 (weft on top) or, with --png, as a picture in the
 * threads' colours, and `export --preset NAME` writes a preset's weave, colour sequences and real
 * density as WIF. A file that cannot be used fails with
 * one line naming the file, the line and what was wrong; main.ts registers the commands and turns
 * that into exit code 2.
 */
import { readFileSync, statSync } from 'node:fs';
import { byteLimitProblem, WIF_MAX_BYTES } from '../model/limits.ts';
import { writeFile } from 'node:fs/promises';
import type { Command } from 'commander';
import { CM_PER_INCH, describeDensity, findPreset, presetDensities, presetLabels, presetNames, presets, type PresetName } from '../model/index.ts';
import { draftDensity, fabricToWif, reducePattern, reduceThreads } from '../model/wif/fabric.ts';
import { readWif } from '../model/wif/read.ts';
import { WifError, type WifDraft } from '../model/wif/types.ts';
import { encodePng, type RgbaImage } from './image.ts';

export const WIF_PREFIX = 'weft wif: ';

/** What the commands need from main.ts: where to write, the version to declare, how to fail. */
export interface WifCommandContext {
  stdout(text: string): void;
  stderr(text: string): void;
  /** Source Version written into exported files. */
  version: string;
  /** The error main() reports as one line with exit code 2 (bad input). */
  usageError(message: string): Error;
}

/** The summary `weft wif info` prints (as text, or as this JSON). */
export interface WifInfo {
  file: string;
  name: string | null;
  sourceProgram: string | null;
  ends: number;
  picks: number;
  shafts: number;
  treadles: number;
  shed: 'rising' | 'sinking';
  from: WifDraft['from'];
  /** The drawdown's smallest repeat, the weave Weft tiles. */
  repeat: { ends: number; picks: number };
  /** Distinct colours over warp and weft; 0 when the file gives none. */
  colours: number;
  /** Threads in the smallest repeat of the warp's and the weft's colours; null where the file gives none. */
  warpColourRepeat: number | null;
  weftColourRepeat: number | null;
  units: string | null;
  /** Threads per cm from the file's spacing (1 / mean spacing), each null where the file gives none. */
  density: { endsPerCm: number | null; picksPerCm: number | null } | null;
  problems: WifDraft['problems'];
}

export function wifInfo(draft: WifDraft): WifInfo {
  const repeat = reducePattern(draft.drawdown).rows;
  const { endsPerCm, picksPerCm } = draftDensity(draft);
  const hasDensity = endsPerCm !== undefined || picksPerCm !== undefined;
  return {
    file: draft.file,
    name: draft.title ?? null,
    sourceProgram: draft.sourceProgram ?? null,
    ends: draft.ends,
    picks: draft.picks,
    shafts: draft.shafts,
    treadles: draft.treadles,
    shed: draft.risingShed ? 'rising' : 'sinking',
    from: draft.from,
    repeat: { ends: repeat[0]?.length ?? 0, picks: repeat.length },
    colours: new Set([...(draft.warpColours ?? []), ...(draft.weftColours ?? [])].map((c) => c.toLowerCase())).size,
    warpColourRepeat: draft.warpColours?.length ? reduceThreads(draft.warpColours).length : null,
    weftColourRepeat: draft.weftColours?.length ? reduceThreads(draft.weftColours).length : null,
    units: draft.units ?? null,
    density: hasDensity ? { endsPerCm: endsPerCm ?? null, picksPerCm: picksPerCm ?? null } : null,
    problems: draft.problems,
  };
}

/** "3 (warp repeats every 210 ends, weft every 210 picks)". */
function coloursText(info: WifInfo): string {
  if (info.colours === 0) return 'none given';
  const warp = info.warpColourRepeat === null ? 'warp: none given' : `warp repeats every ${info.warpColourRepeat} end${info.warpColourRepeat === 1 ? '' : 's'}`;
  const weft = info.weftColourRepeat === null ? 'weft: none given' : `weft every ${info.weftColourRepeat} pick${info.weftColourRepeat === 1 ? '' : 's'}`;
  return `${info.colours} (${warp}, ${weft})`;
}

/** describeDensity when the file gives both spacings, else the one it gives. */
function densityText(density: NonNullable<WifInfo['density']>): string {
  const { endsPerCm, picksPerCm } = density;
  if (endsPerCm !== null && picksPerCm !== null) return describeDensity({ endsPerCm, picksPerCm });
  const one = (v: number, noun: string, perIn: string) => `${v.toFixed(1)} ${noun} per cm (${(v * CM_PER_INCH).toFixed(0)} ${perIn})`;
  return endsPerCm !== null ? `${one(endsPerCm, 'ends', 'EPI')}; no weft spacing given` : `${one(picksPerCm!, 'picks', 'PPI')}; no warp spacing given`;
}

export function formatWifInfo(info: WifInfo): string {
  const lines = [
    `file:      ${info.file}`,
    `name:      ${info.name ?? '(untitled)'}`,
    ...(info.sourceProgram ? [`program:   ${info.sourceProgram}`] : []),
    `ends:      ${info.ends}`,
    `picks:     ${info.picks}`,
    `shafts:    ${info.shafts}`,
    `treadles:  ${info.treadles}`,
    `shed:      ${info.shed}`,
    `drawdown:  from ${info.from}, repeats every ${info.repeat.ends} ends x ${info.repeat.picks} picks`,
    `colours:   ${coloursText(info)}`,
    `units:     ${info.units ?? 'none given'}`,
    `density:   ${info.density ? densityText(info.density) : 'no spacing given'}`,
    `problems:  ${info.problems.length === 0 ? 'none' : info.problems.length}`,
    ...info.problems.map(
      (p) => `  ${p.severity}${p.line !== undefined ? ` line ${p.line}` : ''}${p.section ? ` [${p.section}]` : ''}: ${p.message}`,
    ),
  ];
  return lines.join('\n') + '\n';
}

/** The drawdown as text: one row a pick, pick 1 first, end 1 leftmost (its smallest repeat with `repeat`). */
export function formatDrawdown(draft: WifDraft, repeat = false): string {
  const rows = repeat ? reducePattern(draft.drawdown).rows : draft.drawdown.rows;
  return rows.map((row) => row.join('')).join('\n') + '\n';
}

/** Pixels a crossing takes in the drawdown picture (`drawdown --png`), and its grid line's colour. */
export const DRAWDOWN_CELL_PX = 6;
const GRID = [40, 40, 40];

/**
 * The drawdown as a picture, as weavers draw it: one square a crossing in the colour of the
 * thread on top there (the file's colours, else dark warp and light weft), pick 1 at the top, end
 * 1 at the left, a dark line between crossings.
 */
export function drawdownImage(draft: WifDraft, cell = DRAWDOWN_CELL_PX): RgbaImage {
  const rows = draft.drawdown.rows;
  const width = rows[0].length * cell;
  const height = rows.length * cell;
  const data = new Uint8Array(width * height * 4);
  const rgb = (hex: string | undefined, fallback: number[]) => (hex ? [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16)) : fallback);
  rows.forEach((row, j) => {
    row.forEach((up, i) => {
      const c = up ? rgb(draft.warpColours?.[i], [60, 60, 70]) : rgb(draft.weftColours?.[j], [225, 220, 205]);
      for (let y = 0; y < cell; y++) {
        for (let x = 0; x < cell; x++) {
          const o = ((j * cell + y) * width + i * cell + x) * 4;
          const line = cell > 2 && (x === cell - 1 || y === cell - 1);
          data.set([...(line ? GRID : c), 255], o);
        }
      }
    });
  });
  return { width, height, data };
}

/**
 * The WIF text of a preset: its weave and colour sequences over their common repeat, woven at its
 * real cloth's density (presetDensities), its label as the title; undefined for an unknown name.
 */
export function presetWif(name: string, version?: string): string | undefined {
  const params = findPreset(name);
  const key = presetNames.find((n) => presets[n] === params) as PresetName | undefined;
  if (!params || !key) return undefined;
  return fabricToWif(params, { title: presetLabels[key], density: presetDensities[key], ...(version !== undefined ? { version } : {}) });
}

function loadDraft(file: string, ctx: WifCommandContext): WifDraft {
  let text: string;
  let tooBig: string | undefined;
  try {
    tooBig = byteLimitProblem(file, statSync(file).size, WIF_MAX_BYTES);
    if (!tooBig) text = readFileSync(file, 'utf8');
  } catch (e) {
    const code = (e as NodeJS.ErrnoException).code;
    const why = code === 'ENOENT' ? 'no such file' : code === 'EISDIR' ? 'is a directory' : `cannot read the file${code ? ` (${code})` : ''}`;
    throw ctx.usageError(`${WIF_PREFIX}${file}: ${why}`);
  }
  if (tooBig) throw ctx.usageError(`${WIF_PREFIX}${tooBig}`);
  try {
    return readWif(text!, file);
  } catch (e) {
    if (e instanceof WifError) throw ctx.usageError(`${WIF_PREFIX}${e.message}`);
    throw e;
  }
}

/** Add `info`, `drawdown` and `export` under the `wif` command. */
export function defineWifCommands(wif: Command, ctx: WifCommandContext): Command {
  wif
    .command('info')
    .description("a WIF draft's name, size, shafts, treadles, shed, colours, units, density and every problem found")
    .argument('<file>', 'the .wif file')
    .option('--json', 'print JSON instead of text')
    .allowExcessArguments(false)
    .action((file: string, opts: { json?: boolean }) => {
      const info = wifInfo(loadDraft(file, ctx));
      ctx.stdout(opts.json ? JSON.stringify(info, null, 2) + '\n' : formatWifInfo(info));
    });

  wif
    .command('drawdown')
    .description('the drawdown as rows of 1 (warp on top) and 0 (weft on top), pick 1 first, end 1 leftmost')
    .argument('<file>', 'the .wif file')
    .option('--repeat', 'only its smallest repeat (the weave Weft tiles)')
    .option('--png <file>', `write the drawdown as a picture instead, ${DRAWDOWN_CELL_PX} px a crossing in the colour of the thread on top`)
    .allowExcessArguments(false)
    .action(async (file: string, opts: { repeat?: boolean; png?: string }) => {
      const draft = loadDraft(file, ctx);
      if (opts.png === undefined) {
        ctx.stdout(formatDrawdown(draft, opts.repeat === true));
        return;
      }
      const shown = opts.repeat ? { ...draft, drawdown: reducePattern(draft.drawdown) } : draft;
      try {
        await writeFile(opts.png, encodePng(drawdownImage(shown)));
      } catch (e) {
        const code = (e as NodeJS.ErrnoException).code;
        throw ctx.usageError(`${WIF_PREFIX}${opts.png}: cannot write the file${code ? ` (${code})` : ''}`);
      }
      ctx.stderr(`wrote ${opts.png}\n`);
    });

  wif
    .command('export')
    .description("write a preset's weave, colour sequences and real density as a WIF file")
    .requiredOption('--preset <name>', `one of ${presetNames.join(', ')}`)
    .option('--out <file>', 'where to write (default stdout)')
    .allowExcessArguments(false)
    .action(async (opts: { preset: string; out?: string }) => {
      const text = presetWif(opts.preset, ctx.version);
      if (text === undefined) throw ctx.usageError(`${WIF_PREFIX}unknown preset "${opts.preset}"; choose one of ${presetNames.join(', ')}`);
      if (opts.out === undefined) {
        ctx.stdout(text);
        return;
      }
      try {
        await writeFile(opts.out, text);
      } catch (e) {
        const code = (e as NodeJS.ErrnoException).code;
        throw ctx.usageError(`${WIF_PREFIX}${opts.out}: cannot write the file${code ? ` (${code})` : ''}`);
      }
      ctx.stderr(`wrote ${opts.out}\n`);
    });
  return wif;
}
