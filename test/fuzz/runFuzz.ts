// The fuzz runner: feeds one format's mutated files to its parser through fast-check (a fixed seed,
// so a run reproduces, and shrinking, so a failure is reported as its smallest input) and fails a
// case that throws anything but the format's documented error, that runs past CASE_TIME_LIMIT_MS
// (a hang), or whose memory grows past CASE_MEMORY_LIMIT_BYTES (a blow-up the limits of
// src/model/limits.ts exist to prevent). Each run logs one line: the format, the cases, the time
// and the memory, so the docs can quote what is fuzzed.
//
// The short run (`make test`) and the long run (`make fuzz`: WEFT_FUZZ_LONG=1, LONG_FACTOR times
// the cases) differ only in the count; WEFT_FUZZ_CASES=N sets it outright and WEFT_FUZZ_SEED=N
// starts fast-check elsewhere.
import fc from 'fast-check';

/** The long run's cases, as a multiple of the short run's. */
export const LONG_FACTOR = 20;
export const LONG_RUN = process.env.WEFT_FUZZ_LONG === '1';

/** One case's time past which it counts as a hang (a synchronous parser is timed after it returns). */
export const CASE_TIME_LIMIT_MS = 2000;
/** One case's growth in JS heap and buffers past which it counts as a memory blow-up. */
export const CASE_MEMORY_LIMIT_BYTES = 512 * 1024 * 1024;
/** Growth of the process's resident memory over a whole run past which the parser leaks. */
export const RUN_MEMORY_LIMIT_BYTES = 1024 * 1024 * 1024;

const MB = 1024 * 1024;

/** How many cases a format runs: `short` in `make test`, LONG_FACTOR times that in the long run, or WEFT_FUZZ_CASES. */
export function caseCount(short: number): number {
  const fixed = Number(process.env.WEFT_FUZZ_CASES);
  if (Number.isInteger(fixed) && fixed > 0) return fixed;
  return LONG_RUN ? short * LONG_FACTOR : short;
}

/** A fuzz test's time limit: vitest's two minutes, or 50 ms a case when the run is longer (the long run). */
export function fuzzTimeoutMs(short: number): number {
  return Math.max(120_000, caseCount(short) * 50);
}

/** fast-check's seed for a format: fixed per format, moved by WEFT_FUZZ_SEED. */
export function fuzzSeed(format: string): number {
  let h = Number(process.env.WEFT_FUZZ_SEED ?? 0) | 0;
  for (const c of format) h = (Math.imul(h, 31) + c.charCodeAt(0)) | 0;
  return h;
}

export interface FuzzTarget<T> {
  /** Names the format in the log line and in failures: "WIF", "PNG wash map". */
  format: string;
  /** The short run's cases. */
  cases: number;
  /** Mutated inputs (usually a seed file and the mutations applied to it). */
  input: fc.Arbitrary<T>;
  /** Parses one input the way Weft does; what it returns is checked by `accepted`. */
  parse(input: T): unknown;
  /** Undefined when `error` is the format's documented failure, else what is wrong with it. */
  refusal(error: unknown): string | undefined;
  /** Checks what `parse` returned for an input it accepted; throws when it is not whole. */
  accepted?(result: unknown): void;
}

export interface FuzzReport {
  format: string;
  cases: number;
  accepted: number;
  refused: number;
  seconds: number;
  slowestMs: number;
  /** The largest growth of JS heap and buffers over one case, in MB (a lower bound: a GC may run inside a case). */
  largestCaseMB: number;
  /** Resident memory at the end of the run less at its start, in MB. */
  rssGrowthMB: number;
}

/** JS heap and buffers (ArrayBuffers live outside the heap), bytes. */
function heapAndBuffers(): number {
  const m = process.memoryUsage();
  return m.heapUsed + m.external;
}

class HangError extends Error {}

/** `value` awaited, failing with a HangError when it has not settled within `ms`. */
async function within<T>(value: T | Promise<T>, ms: number): Promise<T> {
  if (!(value instanceof Promise)) return value;
  let timer: ReturnType<typeof setTimeout> | undefined;
  const hang = new Promise<never>((_, reject) => {
    timer = setTimeout(() => reject(new HangError(`did not settle within ${ms} ms`)), ms);
  });
  try {
    return await Promise.race([value, hang]);
  } finally {
    clearTimeout(timer);
  }
}

function errorText(e: unknown): string {
  if (e instanceof Error) return `${e.constructor.name}: ${e.message.slice(0, 300)}`;
  return `a thrown ${typeof e}: ${String(e).slice(0, 300)}`;
}

/**
 * Why `e` is not an Error with a one-line message naming `name`, or undefined when it is: the
 * refusal every format owes its user, whatever its own error class.
 */
export function notOneLineNaming(e: unknown, name: string): string | undefined {
  if (!(e instanceof Error)) return `threw ${errorText(e)}, not an Error`;
  if (/[\r\n]/.test(e.message)) return `the message is not one line: ${JSON.stringify(e.message.slice(0, 300))}`;
  if (!e.message.includes(name)) return `the message does not name ${name}: ${JSON.stringify(e.message.slice(0, 300))}`;
  return undefined;
}

/** Runs `target`'s cases; rejects, with the shrunk counterexample, on the first bad one. Logs one line. */
export async function fuzz<T>(target: FuzzTarget<T>): Promise<FuzzReport> {
  const cases = caseCount(target.cases);
  const report: FuzzReport = { format: target.format, cases, accepted: 0, refused: 0, seconds: 0, slowestMs: 0, largestCaseMB: 0, rssGrowthMB: 0 };
  const rssBefore = process.memoryUsage().rss;
  // A parser's promise that rejects with nobody awaiting it (a loader's second failure, after the
  // first was reported) is an uncaught error too: it ends a Node process. Caught here, it fails the case.
  const escaped: unknown[] = [];
  const onEscape = (reason: unknown): void => void escaped.push(reason);
  process.on('unhandledRejection', onEscape);
  const t0 = performance.now();
  try {
    await fc.assert(
      fc.asyncProperty(target.input, async (input) => {
        const memoryBefore = heapAndBuffers();
        const start = performance.now();
        let result: unknown;
        let failure: unknown;
        let threw = false;
        try {
          const parsed = target.parse(input);
          result = await within(parsed, CASE_TIME_LIMIT_MS);
          // Node reports a rejection nobody handled once the microtasks have run: wait for that.
          if (parsed instanceof Promise) await new Promise((resolve) => setImmediate(resolve));
        } catch (e) {
          if (e instanceof HangError) throw new Error(`${target.format}: a hang: the parse ${e.message}`);
          threw = true;
          failure = e;
          await new Promise((resolve) => setImmediate(resolve));
        }
        if (escaped.length > 0) {
          const reasons = escaped.splice(0).map(errorText).join('; ');
          throw new Error(`${target.format}: a promise rejected with nobody to handle it (${reasons}), besides the parse's own outcome (${threw ? errorText(failure) : 'read'})`);
        }
        const ms = performance.now() - start;
        const grown = heapAndBuffers() - memoryBefore;
        report.slowestMs = Math.max(report.slowestMs, ms);
        report.largestCaseMB = Math.max(report.largestCaseMB, grown / MB);
        if (ms > CASE_TIME_LIMIT_MS) throw new Error(`${target.format}: a hang: one case took ${ms.toFixed(0)} ms (limit ${CASE_TIME_LIMIT_MS} ms)`);
        if (grown > CASE_MEMORY_LIMIT_BYTES) throw new Error(`${target.format}: one case grew the heap and buffers by ${(grown / MB).toFixed(0)} MB (limit ${CASE_MEMORY_LIMIT_BYTES / MB} MB)`);
        if (threw) {
          const why = target.refusal(failure);
          if (why !== undefined) throw new Error(`${target.format}: an undocumented failure: ${why}`);
          report.refused++;
        } else {
          target.accepted?.(result);
          report.accepted++;
        }
      }),
      { numRuns: cases, seed: fuzzSeed(target.format) },
    );
  } finally {
    process.off('unhandledRejection', onEscape);
  }
  report.seconds = (performance.now() - t0) / 1000;
  report.rssGrowthMB = (process.memoryUsage().rss - rssBefore) / MB;
  console.log(
    `fuzz ${target.format}: ${cases} cases (${report.accepted} read, ${report.refused} refused) in ${report.seconds.toFixed(1)} s; ` +
      `slowest ${report.slowestMs.toFixed(0)} ms, largest case +${report.largestCaseMB.toFixed(0)} MB heap and buffers, rss ${report.rssGrowthMB >= 0 ? '+' : ''}${report.rssGrowthMB.toFixed(0)} MB over the run`,
  );
  if (report.rssGrowthMB * MB > RUN_MEMORY_LIMIT_BYTES) throw new Error(`${target.format}: resident memory grew by ${report.rssGrowthMB.toFixed(0)} MB over the run (limit ${RUN_MEMORY_LIMIT_BYTES / MB} MB)`);
  return report;
}
