// The edits the draft editor makes, each a pure function from a draft to a new draft: thread an
// end, tie a treadle to a shaft, press a treadle at a pick, lift a shaft at a pick, flip a cell of
// a drawdown, and resize. Resizing repeats what is there (a 4-end twill grown to 8 ends is still a
// twill) and shrinking truncates, so growing and then shrinking back returns the draft unchanged.
//
// Ends and picks are 0-based indices (threading[end], pattern.rows[pick][end]); shafts and
// treadles are 1-based, 0 meaning none. Every edit checks the draft and its arguments first and
// throws one RangeError naming what is wrong, never a TypeError from deep inside.
//
// toggleCell only edits a drawdown draft. On a four-part or liftplan draft the drawdown follows
// from the other parts, and flipping one cell would silently re-derive (and renumber) the whole
// threading and tie-up, so it is refused with a message saying to edit those parts or convert the
// draft to a drawdown first.
import { MAX_PATTERN_SIZE } from '../params.ts';
import { copyLoom, MAX_DRAFT_SHAFTS, MAX_DRAFT_TREADLES } from '../draft.ts';
import type { Draft, DrawdownDraft, LiftplanDraft, TreadlingDraft } from '../draft.ts';
import { assertDraft } from './check.ts';

/** A whole number in min..max, or a RangeError `${caller}: ${what} ...`. */
function checkArg(caller: string, what: string, v: number, min: number, max: number): void {
  if (!Number.isInteger(v)) throw new RangeError(`${caller}: ${what} ${String(v)} is not a whole number (${min}..${max})`);
  if (v < min || v > max) throw new RangeError(`${caller}: ${what} ${v} is out of range ${min}..${max}`);
}

/** `d` checked, and of one of `kinds`; else a RangeError saying which kinds the edit needs. */
function loomDraft(d: Draft, caller: string): TreadlingDraft | LiftplanDraft {
  assertDraft(d, caller);
  if (d.kind === 'drawdown') throw new RangeError(`${caller}: a drawdown draft has no threading; convert it to a four-part or liftplan draft first`);
  return d;
}

function treadlingDraft(d: Draft, caller: string): TreadlingDraft {
  assertDraft(d, caller);
  if (d.kind !== 'treadling') throw new RangeError(`${caller}: only a four-part draft has a tie-up and treadling (this one is a ${d.kind} draft)`);
  return d;
}

/** `line` (ascending shafts) with `s` added or removed. */
function toggled(line: readonly number[], s: number): number[] {
  return line.includes(s) ? line.filter((x) => x !== s) : [...line, s].sort((a, b) => a - b);
}

/** Threads end `end` (0-based) on `shaft` (1-based; 0 leaves it unthreaded). */
export function setThreading<T extends Draft>(d: T, end: number, shaft: number): T {
  const loom = loomDraft(d, 'setThreading');
  checkArg('setThreading', 'end index', end, 0, loom.threading.length - 1);
  checkArg('setThreading', 'shaft', shaft, 0, loom.shafts);
  const out = copyLoom(loom);
  out.threading[end] = shaft;
  return out as T;
}

/** Ties `treadle` to `shaft` if it is not, unties it if it is (both 1-based). */
export function toggleTieup(d: Draft, treadle: number, shaft: number): TreadlingDraft {
  const t = treadlingDraft(d, 'toggleTieup');
  checkArg('toggleTieup', 'treadle', treadle, 1, t.treadles);
  checkArg('toggleTieup', 'shaft', shaft, 1, t.shafts);
  const out = copyLoom(t);
  out.tieup[treadle - 1] = toggled(out.tieup[treadle - 1]!, shaft);
  return out;
}

/** Pick `pick` (0-based) presses `treadle` (1-based; 0 for none). */
export function setTreadling(d: Draft, pick: number, treadle: number): TreadlingDraft {
  const t = treadlingDraft(d, 'setTreadling');
  checkArg('setTreadling', 'pick index', pick, 0, t.treadling.length - 1);
  checkArg('setTreadling', 'treadle', treadle, 0, t.treadles);
  const out = copyLoom(t);
  out.treadling[pick] = treadle;
  return out;
}

/** Pick `pick` (0-based) lifts `shaft` (1-based) if it did not, and stops lifting it if it did. */
export function toggleLift(d: Draft, pick: number, shaft: number): LiftplanDraft {
  assertDraft(d, 'toggleLift');
  if (d.kind !== 'liftplan') throw new RangeError(`toggleLift: only a liftplan draft has a liftplan (this one is a ${d.kind} draft)`);
  checkArg('toggleLift', 'pick index', pick, 0, d.liftplan.length - 1);
  checkArg('toggleLift', 'shaft', shaft, 1, d.shafts);
  const out = copyLoom(d);
  out.liftplan[pick] = toggled(out.liftplan[pick]!, shaft);
  return out;
}

/**
 * Flips cell (end, pick) of a drawdown draft (both 0-based). Refused on a four-part or liftplan
 * draft, whose drawdown follows from its other parts (see the top of this file).
 */
export function toggleCell(d: Draft, end: number, pick: number): DrawdownDraft {
  assertDraft(d, 'toggleCell');
  if (d.kind !== 'drawdown') {
    throw new RangeError(`toggleCell: the drawdown of a ${d.kind === 'treadling' ? 'four-part' : 'liftplan'} draft follows from its threading and ${d.kind === 'treadling' ? 'tie-up and treadling' : 'liftplan'}; edit those, or convert the draft to drawdown only`);
  }
  const rows = d.pattern.rows;
  checkArg('toggleCell', 'end index', end, 0, rows[0]!.length - 1);
  checkArg('toggleCell', 'pick index', pick, 0, rows.length - 1);
  const out = rows.map((r) => r.slice());
  out[pick]![end] = 1 - out[pick]![end]!;
  return { kind: 'drawdown', pattern: { rows: out } };
}

/** The new size of a draft: any field left out keeps its value. */
export interface DraftResize {
  ends?: number;
  picks?: number;
  shafts?: number;
  treadles?: number;
}

/** `list` repeated cyclically (or truncated) to `n` entries, each copied by `copy`. */
function cycled<T>(list: readonly T[], n: number, copy: (x: T) => T): T[] {
  return Array.from({ length: n }, (_, k) => copy(list[k % list.length]!));
}

const same = <T>(x: T): T => x;

/**
 * `d` resized. Growing ends or picks repeats the existing threading, treadling, liftplan or
 * drawdown cyclically; shrinking truncates. Fewer shafts unthread the ends on the removed shafts
 * and drop them from the tie-up or liftplan; fewer treadles leave the picks that pressed a removed
 * treadle pressing none. New treadles start tied to nothing. Growing and then shrinking back gives
 * the draft back unchanged.
 * @throws RangeError for a size out of its limits (ends, picks 1..MAX_PATTERN_SIZE; shafts, treadles
 *   1..64), or one the draft's kind has not (shafts of a drawdown draft, treadles of a liftplan).
 */
export function resizeDraft<T extends Draft>(d: T, size: DraftResize): T {
  assertDraft(d, 'resizeDraft');
  const given = (['ends', 'picks', 'shafts', 'treadles'] as const).filter((k) => size[k] !== undefined);
  const limits = { ends: MAX_PATTERN_SIZE, picks: MAX_PATTERN_SIZE, shafts: MAX_DRAFT_SHAFTS, treadles: MAX_DRAFT_TREADLES };
  for (const k of given) {
    checkArg('resizeDraft', k, size[k]!, 1, limits[k]);
    if (d.kind === 'drawdown' && (k === 'shafts' || k === 'treadles')) throw new RangeError(`resizeDraft: a drawdown draft has no ${k}`);
    if (d.kind === 'liftplan' && k === 'treadles') throw new RangeError('resizeDraft: a liftplan draft has no treadles');
  }
  if (d.kind === 'drawdown') {
    const rows = d.pattern.rows;
    const ends = size.ends ?? rows[0]!.length;
    const picks = size.picks ?? rows.length;
    return { kind: 'drawdown', pattern: { rows: cycled(rows, picks, (r) => cycled(r, ends, same)) } } as T;
  }
  const shafts = size.shafts ?? d.shafts;
  const threading = cycled(d.threading, size.ends ?? d.threading.length, (s) => (s > shafts ? 0 : s));
  const keepShafts = (line: readonly number[]): number[] => line.filter((s) => s <= shafts);
  if (d.kind === 'liftplan') {
    const liftplan = cycled(d.liftplan, size.picks ?? d.liftplan.length, keepShafts);
    return { kind: 'liftplan', shafts, threading, liftplan } as T;
  }
  const t = d as TreadlingDraft;
  const treadles = size.treadles ?? t.treadles;
  const tieup = Array.from({ length: treadles }, (_, k) => keepShafts(t.tieup[k] ?? []));
  const treadling = cycled(t.treadling, size.picks ?? t.treadling.length, (x) => (x > treadles ? 0 : x));
  return { kind: 'treadling', shafts, treadles, threading, tieup, treadling } as T;
}
