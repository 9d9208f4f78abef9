/**
 * What both benches share: the stderr sink, the revision and machine stamps of their JSON,
 * number and duration formatting, preset lookup, and page calls whose failures carry the page's errors and its recent
 * console lines.
 */
import { execFileSync } from 'node:child_process';
import { cpus } from 'node:os';
import { findPreset, presetNames, type FabricParams, type PresetName } from '../../model/index.ts';
import type { Harness } from '../harness.ts';
import { REPO_ROOT } from '../repoRoot.ts';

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

/** The machine a run is measured on, as the JSON records it. */
export interface MachineInfo {
  cpus: number;
  cpu: string;
  platform: string;
  node: string;
}

export function machineInfo(): MachineInfo {
  return { cpus: cpus().length, cpu: cpus()[0]?.model ?? 'unknown', platform: `${process.platform} ${process.arch}`, node: process.version };
}

export function formatDuration(s: number): string {
  if (s < 90) return `${Math.round(s)} s`;
  return `${Math.floor(s / 60)} min ${String(Math.round(s % 60)).padStart(2, '0')} s`;
}

/** `x` rounded to `digits` decimals; null when it is not finite (JSON has no NaN). */
export function round(x: number, digits = 6): number | null {
  if (!Number.isFinite(x)) return null;
  const k = 10 ** digits;
  return Math.round(x * k) / k;
}

/** The mean of the finite values, or null when there are none. */
export function mean(xs: ReadonlyArray<number | null>): number | null {
  const v = xs.filter((x): x is number => x !== null && Number.isFinite(x));
  return v.length ? v.reduce((a, b) => a + b, 0) / v.length : null;
}

export function presetParams(name: PresetName): FabricParams {
  const p = findPreset(name);
  if (!p) throw new Error(`unknown preset ${name}`);
  return p;
}

/** Canonical preset name for a user's spelling (kebab-case works), or undefined. */
export function canonicalPreset(name: string): PresetName | undefined {
  const p = findPreset(name);
  if (!p) return undefined;
  return presetNames.find((n) => findPreset(n) === p);
}

/** The page's recent console lines, for error reports. */
export interface PageWatch {
  recent: string[];
  /** The harness's onPageLog: keeps the last lines, each cut to a readable length. */
  onPageLog(line: string): void;
}

export function watchPage(keep = 12): PageWatch {
  const recent: string[] = [];
  return {
    recent,
    onPageLog(line) {
      recent.push(line.length > 300 ? `${line.slice(0, 300)}…` : line);
      if (recent.length > keep) recent.shift();
    },
  };
}

/** A page call; a failure or a page error carries the page's errors and its recent console lines. */
export async function pageCall<T>(harness: Harness, watch: PageWatch, what: string, call: () => Promise<T>): Promise<T> {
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
