/**
 * The `weft` command line. bin/weft.mjs loads this through tsx and calls
 * `main(process.argv.slice(2))`; `npx tsx src/cli/main.ts ...` works too.
 *
 * Exit codes: 0 done, 1 rendering failed, 2 bad input or no Chromium.
 */
import { readFileSync } from 'node:fs';
import { writeFile } from 'node:fs/promises';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { Command, CommanderError } from 'commander';
import {
  commanderErrorLine,
  defineRenderOptions,
  isArgsError,
  loadRenderRequest,
  validateRenderOptions,
  type RawRenderOptions,
  type RenderRequest,
} from './args.ts';
import { findChromium, MissingChromiumError } from './chromium.ts';
import { pageInputs } from './renderInputs.ts';
import type { Harness } from './harness.ts';
import { formatCount, GARMENT_MAX_TRIANGLES } from '../model/limits.ts';
import { CLOSE_DEADLINE_MS, HarnessFailure, isHarnessFailure } from './harnessFailure.ts';
import { defineQualityOptions, isQualityArgsError, QUALITY_PREFIX, validateQualityOptions, type RawQualityOptions } from './bench/args.ts';
import type { QualityBenchOptions } from './bench/quality-schema.ts';
import { defineSpeedOptions, isSpeedArgsError, SPEED_PREFIX, validateSpeedOptions, type RawSpeedOptions } from './bench/speed-args.ts';
import type { SpeedBenchOptions } from './bench/speed-schema.ts';
import { defineFiguresOptions, FIGURES_PREFIX, FiguresError, isFiguresArgsError, runFigures, validateFiguresOptions, type RawFiguresOptions } from './figures.ts';
import { defineWifCommands, WIF_PREFIX } from './wif.ts';

export { parseRenderArgs, isArgsError, type RenderRequest, type ParseRenderArgsResult } from './args.ts';

export const EXIT_OK = 0;
export const EXIT_FAILED = 1;
export const EXIT_USAGE = 2;

/** Where the CLI writes; injectable for tests. */
export interface CliIo {
  stdout(text: string): void;
  stderr(text: string): void;
}

export const processIo: CliIo = {
  stdout: (text) => void process.stdout.write(text),
  stderr: (text) => void process.stderr.write(text),
};

/** Khronos PBR Neutral: keeps the fabric's base colours recognisable, which is what a shop page needs. */
export const RENDER_TONE_MAPPING = 'neutral' as const;

/** A failure whose message is one finished line for stderr, with its exit code. */
export class CliError extends Error {
  constructor(
    message: string,
    readonly exitCode: number,
  ) {
    super(message);
    this.name = 'CliError';
  }
}

/** The exit code of a process stopped by `signal` (128 + its number), as shells report it. */
const SIGNAL_EXIT_CODES = { SIGINT: 130, SIGTERM: 143, SIGHUP: 129 } as const;
type StopSignal = keyof typeof SIGNAL_EXIT_CODES;

/**
 * A test hook, read from WEFT_TEST_FAULT by `weft render` only: make the page or browser fail
 * mid-render the way a real fault would (a renderer out of memory crashes, a stuck shader hangs
 * the page, a killed browser exits), so that tests can prove each ends the CLI cleanly.
 */
export const testFaults = ['page-crash', 'page-hang', 'browser-exit'] as const;
export type TestFault = (typeof testFaults)[number];

async function injectFault(harness: Harness, fault: string): Promise<void> {
  if (fault === 'page-crash') {
    const cdp = await harness.page.context().newCDPSession(harness.page);
    setTimeout(() => void cdp.send('Page.crash').catch(() => undefined), 200);
  } else if (fault === 'page-hang') {
    void harness.page.evaluate(() => {
      for (;;);
    }).catch(() => undefined);
  } else if (fault === 'browser-exit') {
    setTimeout(() => harness.browserPid !== undefined && process.kill(harness.browserPid, 'SIGKILL'), 200);
  } else {
    throw new CliError(`weft render: WEFT_TEST_FAULT must be one of ${testFaults.join(', ')}, got "${fault}"`, EXIT_USAGE);
  }
}

/** What to try after the page or browser failed, for the message. */
function failureAdvice(failure: HarnessFailure, request: RenderRequest): string {
  if (failure.kind === 'timeout') {
    return `raise --timeout (now ${request.timeoutMs / 1000} s), or lower --width/--height or --ssaa`;
  }
  const triangles = request.garment?.triangles;
  const garment = triangles === undefined ? 'a smaller garment' : `a smaller garment (this one has ${formatCount(triangles)} triangles; the limit is ${formatCount(GARMENT_MAX_TRIANGLES)}, and less memory needs fewer)`;
  const smaller = request.garment ? `a lower --ssaa, a smaller --width/--height, or ${garment}` : 'a lower --ssaa or a smaller --width/--height';
  if (failure.kind === 'crashed') return `try ${smaller}; --verbose shows the page's log`;
  return `run it again; if it happens again, try ${smaller}, and --verbose to see the page's log`;
}

/**
 * Render `request` and write the PNG. `--ssaa N` > 1 goes through the page's anti-aliasing
 * pipeline: N x N stratified jittered renders at the output size, averaged in linear light before
 * the tone mapping, as the quality bench's `ssaa N` modes are.
 *
 * Ends cleanly whatever happens to the page: a crashed page, an exited browser and a render
 * past --timeout (counted from the render's start, after the browser's, which has its own
 * minute-long bounds) fail at once with a CliError (exit code 1) that says what happened and what to
 * try, and SIGINT, SIGTERM and SIGHUP close the browser before the process exits with the
 * signal's code; the browser is closed, or killed, on every path.
 *
 * @throws MissingChromiumError when there is no Chromium (before starting anything).
 */
export async function runRender(request: RenderRequest, io: CliIo = processIo): Promise<void> {
  const executablePath = findChromium();
  let harness: Harness | undefined;
  let stopping = false;
  const onSignal = (signal: StopSignal): void => {
    if (stopping) return;
    stopping = true;
    io.stderr(`weft render: stopped by ${signal}; closing the browser\n`);
    const exit = (): never => process.exit(SIGNAL_EXIT_CODES[signal]);
    setTimeout(() => {
      harness?.kill();
      exit();
    }, CLOSE_DEADLINE_MS).unref();
    void (harness?.close() ?? Promise.resolve()).finally(exit);
  };
  const signals = Object.keys(SIGNAL_EXIT_CODES) as StopSignal[];
  for (const signal of signals) process.on(signal, onSignal);
  const what = request.wif ? `${request.wif.file} (${request.preset} yarns)` : request.preset;
  const n = request.ssaa;
  const fail = (failure: HarnessFailure): CliError =>
    new CliError(`weft render: ${failure.kind === 'timeout' ? `the render did not finish within ${request.timeoutMs / 1000} s` : failure.message}, rendering ${what} at ${request.width}x${request.height}${n > 1 ? ` with --ssaa ${n}` : ''}; ${failureAdvice(failure, request)}`, EXIT_FAILED);
  try {
    io.stderr('starting browser…\n');
    // Imported here, not above: Vite and Playwright take seconds to load, which `weft --help` and
    // every refused argument would otherwise wait for.
    const { startHarness } = await import('./harness.ts');
    harness = await startHarness({ executablePath, handleSignals: false, ...(request.verbose ? { onPageLog: (line: string) => io.stderr(`page: ${line}\n`) } : {}) });
    if (stopping) return;
    const fault = process.env.WEFT_TEST_FAULT;
    if (fault) await injectFault(harness, fault);
    for (const warning of request.warnings ?? []) io.stderr(`weft render: warning: ${warning}\n`);
    for (const note of request.notes ?? []) io.stderr(`weft render: ${note}\n`);
    io.stderr(`rendering ${what} on ${request.garment?.file ?? request.scene} (${request.distance}, ${request.aa}) at ${request.width}x${request.height}${n > 1 ? `, ${n}x${n} supersampled` : ''}…\n`);
    const garmentUrl = request.garment?.data ? await harness.serveBytes(request.garment.file, request.garment.data) : undefined;
    const result = await harness.render(
      {
        width: request.width,
        height: request.height,
        scene: 'fabric',
        toneMapping: RENDER_TONE_MAPPING,
        params: { fabric: request.fabric, scene: request.scene, distance: request.distance, aaMode: request.aa, debugView: request.debug, footprintSlices: request.slices, footprintFilter: request.footprintFilter, ...(request.side ? { side: request.side } : {}), ...(n > 1 ? { ssaa: n } : {}), ...pageInputs(request, garmentUrl) },
      },
      { timeoutMs: request.timeoutMs },
    );
    await writeFile(request.outPath, result.pngBuffer);
    io.stderr(`wrote ${request.out}\n`);
    if (result.nanCount > 0) {
      io.stderr(`weft render: warning: ${result.nanCount} pixels have NaN or infinite values\n`);
    }
    if (harness.errors.length > 0) {
      throw new CliError(
        `weft render: the render page reported ${harness.errors.length} error(s):\n  ${harness.errors.join('\n  ')}`,
        EXIT_FAILED,
      );
    }
  } catch (e) {
    if (stopping) return; // the signal handler ends the process
    if (isHarnessFailure(e)) throw fail(e);
    throw e;
  } finally {
    for (const signal of signals) process.off(signal, onSignal);
    if (!stopping) await harness?.close();
  }
}

function packageVersion(): string {
  try {
    const pkg = JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8')) as { version?: string };
    return pkg.version ?? '0.0.0';
  } catch {
    return '0.0.0';
  }
}

/** Run `weft bench quality` (the default `bench` runner of main()). */
export async function runQualityBenchCommand(options: QualityBenchOptions, io: CliIo = processIo): Promise<void> {
  findChromium(); // a missing Chromium fails here, with install instructions
  const { runQualityBench } = await import('./bench/quality.ts');
  await runQualityBench(options, io);
}

/** Run `weft bench speed` (the default speed runner of main()). */
export async function runSpeedBenchCommand(options: SpeedBenchOptions, io: CliIo = processIo): Promise<void> {
  findChromium(); // a missing Chromium fails here, with install instructions
  const { runSpeedBench } = await import('./bench/speed.ts');
  await runSpeedBench(options, io);
}

function buildProgram(
  io: CliIo,
  onRender: (request: RenderRequest) => Promise<void>,
  onQualityBench: (options: QualityBenchOptions) => Promise<void>,
  onSpeedBench: (options: SpeedBenchOptions) => Promise<void>,
): Command {
  const program = new Command('weft')
    .description('Weft: procedural woven fabric for three.js')
    .version(packageVersion(), '-V, --version')
    .exitOverride()
    .configureOutput({
      writeOut: (s) => io.stdout(s),
      writeErr: (s) => io.stderr(s),
      outputError: () => undefined, // reported by main() as one line
    })
    .showHelpAfterError(false);

  const render = program
    .command('render')
    .description('render a fabric preset, or a WIF draft in a preset\'s yarns, to a PNG with headless Chromium')
    .allowExcessArguments(false);
  defineRenderOptions(render);
  render.action(async (_opts: unknown, cmd: Command) => {
    const request = await loadRenderRequest(validateRenderOptions(cmd.opts<RawRenderOptions>()));
    if (isArgsError(request)) throw new CliError(request.error, EXIT_USAGE);
    await onRender(request);
  });

  const bench = program.command('bench').description('benchmarks (protocols in docs/BENCHMARKS.md)');
  const quality = bench
    .command('quality')
    .description('image quality of every anti-aliasing mode against a 256-sample reference: JSON, Markdown, image grids, a plot')
    .allowExcessArguments(false);
  defineQualityOptions(quality);
  quality.action(async (_opts: unknown, cmd: Command) => {
    const options = validateQualityOptions(cmd.opts<RawQualityOptions>());
    if (isQualityArgsError(options)) throw new CliError(options.error, EXIT_USAGE);
    await onQualityBench(options);
  });
  const speed = bench
    .command('speed')
    .description('frame times of every anti-aliasing mode against three\'s materials (--scaling: sweeps; --export-gpu: for bench/gpu/)')
    .allowExcessArguments(false);
  defineSpeedOptions(speed);
  speed.action(async (_opts: unknown, cmd: Command) => {
    const options = validateSpeedOptions(cmd.opts<RawSpeedOptions>());
    if (isSpeedArgsError(options)) throw new CliError(options.error, EXIT_USAGE);
    await onSpeedBench(options);
  });

  const figures = program
    .command('figures')
    .description("one image per figure of the seed paper, the paper's method beside Weft's analytic mode (docs/figures/)")
    .allowExcessArguments(false);
  defineFiguresOptions(figures);
  figures.action(async (_opts: unknown, cmd: Command) => {
    const options = validateFiguresOptions(cmd.opts<RawFiguresOptions>());
    if (isFiguresArgsError(options)) throw new CliError(options.error, EXIT_USAGE);
    try {
      await runFigures(options, io);
    } catch (e) {
      throw e instanceof FiguresError ? new CliError(e.message, EXIT_FAILED) : e;
    }
  });

  const wif = program.command('wif').description('weaving drafts (WIF files): info, drawdown, export');
  defineWifCommands(wif, {
    stdout: (s) => io.stdout(s),
    stderr: (s) => io.stderr(s),
    version: packageVersion(),
    usageError: (message) => new CliError(message, EXIT_USAGE),
  });
  return program;
}

/** "weft render: ", "weft bench quality: ", "weft bench speed: " or "weft: ", for one-line errors. */
function commandPrefix(argv: readonly string[]): string {
  if (argv[0] === 'render') return 'weft render: ';
  if (argv[0] === 'bench' && argv[1] === 'quality') return QUALITY_PREFIX;
  if (argv[0] === 'bench' && argv[1] === 'speed') return SPEED_PREFIX;
  if (argv[0] === 'figures') return FIGURES_PREFIX;
  if (argv[0] === 'wif') return WIF_PREFIX;
  return 'weft: ';
}

/**
 * An unexpected error as one line: its message's first line, without Playwright's
 * "page.evaluate: " and the "Error: " of an error thrown in the page.
 */
export function oneLine(e: unknown): string {
  const text = e instanceof Error ? e.message : String(e);
  return (text.split('\n').find((l) => l.trim() !== '') ?? text).replace(/^[a-zA-Z.]+\.evaluate: /, '').replace(/^(Range|Type)?Error: /, '');
}

/** Run the `weft` command line on `argv` (without node and script); resolves to the exit code. */
export async function main(
  argv: readonly string[],
  io: CliIo = processIo,
  render: (request: RenderRequest, io: CliIo) => Promise<void> = runRender,
  qualityBench: (options: QualityBenchOptions, io: CliIo) => Promise<void> = runQualityBenchCommand,
  speedBench: (options: SpeedBenchOptions, io: CliIo) => Promise<void> = runSpeedBenchCommand,
): Promise<number> {
  const program = buildProgram(
    io,
    (request) => render(request, io),
    (options) => qualityBench(options, io),
    (options) => speedBench(options, io),
  );
  try {
    await program.parseAsync([...argv], { from: 'user' });
    return EXIT_OK;
  } catch (e) {
    if (e instanceof CommanderError) {
      if (e.code === 'commander.helpDisplayed' || e.code === 'commander.version') return EXIT_OK;
      if (e.code === 'commander.help') return EXIT_USAGE; // `weft` with no command: help went to stderr
      const prefix = commandPrefix(argv);
      const helpFor = prefix.replace(/^weft /, '').replace(/: $/, '');
      io.stderr(`${commanderErrorLine(e, prefix)} (see weft ${prefix === 'weft: ' ? '' : `${helpFor} `}--help)\n`);
      return EXIT_USAGE;
    }
    if (e instanceof CliError) {
      io.stderr(`${e.message}\n`);
      return e.exitCode;
    }
    if (e instanceof MissingChromiumError) {
      io.stderr(`${commandPrefix(argv)}${e.message}\n`);
      return EXIT_USAGE;
    }
    if (argv.includes('--verbose')) {
      io.stderr(`${commandPrefix(argv)}${e instanceof Error ? (e.stack ?? e.message) : String(e)}\n`);
    } else {
      io.stderr(`${commandPrefix(argv)}${oneLine(e)} (--verbose shows the stack trace)\n`);
    }
    return EXIT_FAILED;
  }
}

// `tsx src/cli/main.ts ...` runs the CLI; importing this module does not.
if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  process.exitCode = await main(process.argv.slice(2));
}
