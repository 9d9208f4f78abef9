// The check of a draft: every way it can be wrong, each as one message that names the field and
// what is wrong ("threading: end 5 is on shaft 9, but the draft has 8 shafts"), so a draft read
// from a file, typed by hand or sent by a caller is refused with a reason and never crashes the
// drawdown. The limits are the editor's: 1..MAX_PATTERN_SIZE ends and picks (the material's
// largest repeat), 1..MAX_DRAFT_SHAFTS shafts and 1..MAX_DRAFT_TREADLES treadles. A field with many
// bad entries reports its first few and a count of the rest, so a message list stays readable.
import { MAX_PATTERN_SIZE } from '../params.ts';
import type { WeavePattern } from '../params.ts';
import { MAX_DRAFT_SHAFTS, MAX_DRAFT_TREADLES } from '../draft.ts';
import type { Draft } from '../draft.ts';

/** Messages kept per field before the rest are counted. */
const MESSAGES_PER_FIELD = 5;

/** Collects messages, at most MESSAGES_PER_FIELD a field, then "field: N more problems". */
class Problems {
  readonly list: string[] = [];
  private readonly extra = new Map<string, number>();
  private readonly count = new Map<string, number>();
  add(field: string, what: string): void {
    const n = (this.count.get(field) ?? 0) + 1;
    this.count.set(field, n);
    if (n <= MESSAGES_PER_FIELD) this.list.push(`${field}: ${what}`);
    else this.extra.set(field, n - MESSAGES_PER_FIELD);
  }
  done(): string[] {
    for (const [field, n] of this.extra) this.list.push(`${field}: ${n} more problem${n === 1 ? '' : 's'}`);
    return this.list;
  }
}

const isWhole = (v: unknown): v is number => typeof v === 'number' && Number.isInteger(v);
const show = (v: unknown): string => (typeof v === 'string' ? `'${v.length > 20 ? `${v.slice(0, 17)}...` : v}'` : Array.isArray(v) ? 'a list' : String(v));
const plural = (n: number, noun: string): string => `${n} ${noun}${n === 1 ? '' : 's'}`;

/** Whether `v` is a whole number in min..max; adds a message naming `field` if not. */
function checkCount(out: Problems, field: string, v: unknown, min: number, max: number): v is number {
  if (isWhole(v) && v >= min && v <= max) return true;
  out.add(field, isWhole(v) ? `${v} is out of range ${min}..${max}` : `${show(v)} is not a whole number (${min}..${max})`);
  return false;
}

/** A list of threads (ends or picks) of 1..MAX_PATTERN_SIZE entries. */
function checkThreadList(out: Problems, field: string, v: unknown, noun: string): v is unknown[] {
  if (!Array.isArray(v)) {
    out.add(field, `${show(v)} is not a list of ${noun}s`);
    return false;
  }
  if (v.length < 1 || v.length > MAX_PATTERN_SIZE) {
    out.add(field, `${plural(v.length, noun)}; a draft has 1..${MAX_PATTERN_SIZE} ${noun}s`);
    return false;
  }
  return true;
}

/**
 * A list of 1-based numbers up to `max`, ascending without repeats (a tie-up or liftplan line).
 * `who` names the owner ("treadle 2"), `verb` what it does to the numbers ("lifts").
 */
function checkShaftLine(out: Problems, field: string, who: string, line: unknown, max: number, noun: string): void {
  if (!Array.isArray(line)) {
    out.add(field, `${who}: ${show(line)} is not a list of ${noun}s`);
    return;
  }
  let previous = 0;
  for (const s of line) {
    if (!isWhole(s) || s < 1) out.add(field, `${who} lifts ${show(s)}, which is not a ${noun} number (1..${max})`);
    else if (s > max) out.add(field, `${who} lifts ${noun} ${s}, but the draft has ${plural(max, noun)}`);
    else if (s <= previous) out.add(field, `${who} lists ${noun} ${s} after ${noun} ${previous}; ${noun}s go in ascending order, once each`);
    if (isWhole(s)) previous = Math.max(previous, s);
  }
}

/** The threading: one 0..shafts entry per end. */
function checkThreading(out: Problems, threading: unknown, shafts: number | undefined): void {
  if (!checkThreadList(out, 'threading', threading, 'end')) return;
  threading.forEach((s, i) => {
    if (!isWhole(s) || s < 0) out.add('threading', `end ${i + 1} is on ${show(s)}, which is not a shaft number (0 for unthreaded)`);
    else if (shafts !== undefined && s > shafts) out.add('threading', `end ${i + 1} is on shaft ${s}, but the draft has ${plural(shafts, 'shaft')}`);
  });
}

/** Problems with a drawdown: `field` names it in the messages ('pattern'). */
export function patternProblems(p: WeavePattern, field: string): string[] {
  const out = new Problems();
  const rows: unknown = (p as { rows?: unknown } | null | undefined)?.rows;
  if (!checkThreadList(out, field, rows, 'pick')) return out.done();
  const first: unknown = rows[0];
  const width = Array.isArray(first) ? first.length : 0;
  if (width < 1 || width > MAX_PATTERN_SIZE) {
    out.add(field, Array.isArray(first) ? `${plural(width, 'end')}; a draft has 1..${MAX_PATTERN_SIZE} ends` : 'pick 1 is not a list of cells');
    return out.done();
  }
  rows.forEach((row, j) => {
    if (!Array.isArray(row)) return out.add(field, `pick ${j + 1} is not a list of cells`);
    if (row.length !== width) return out.add(field, `pick ${j + 1} has ${plural(row.length, 'end')}, pick 1 has ${width}`);
    for (let i = 0; i < width; i++) {
      const c: unknown = row[i];
      if (c !== 0 && c !== 1) out.add(field, `pick ${j + 1}, end ${i + 1} holds ${show(c)}; cells are 0 or 1`);
    }
  });
  return out.done();
}

/**
 * Every problem with `d`, each naming the field ("threading: end 5 is on shaft 9, but the draft
 * has 8 shafts"); empty for a good draft. Takes anything (a draft parsed from JSON, say).
 */
export function checkDraft(d: Draft): string[] {
  const out = new Problems();
  const x = d as unknown as Record<string, unknown> | null;
  if (typeof x !== 'object' || x === null) {
    out.add('draft', `${show(x)} is not a draft object`);
    return out.done();
  }
  const kind = x.kind;
  if (kind === 'drawdown') return patternProblems(x.pattern as WeavePattern, 'pattern');
  if (kind !== 'treadling' && kind !== 'liftplan') {
    out.add('kind', `${show(kind)} is not treadling, liftplan or drawdown`);
    return out.done();
  }
  const shafts = checkCount(out, 'shafts', x.shafts, 1, MAX_DRAFT_SHAFTS) ? x.shafts : undefined;
  checkThreading(out, x.threading, shafts);
  if (kind === 'liftplan') {
    if (checkThreadList(out, 'liftplan', x.liftplan, 'pick')) {
      x.liftplan.forEach((line, j) => checkShaftLine(out, 'liftplan', `pick ${j + 1}`, line, shafts ?? Infinity, 'shaft'));
    }
    return out.done();
  }
  const treadles = checkCount(out, 'treadles', x.treadles, 1, MAX_DRAFT_TREADLES) ? x.treadles : undefined;
  const tieup = x.tieup;
  if (!Array.isArray(tieup)) out.add('tieup', `${show(tieup)} is not a list of treadles`);
  else {
    if (treadles !== undefined && tieup.length !== treadles) out.add('tieup', `${plural(tieup.length, 'treadle')} tied up, but the draft has ${plural(treadles, 'treadle')}`);
    tieup.forEach((line, t) => checkShaftLine(out, 'tieup', `treadle ${t + 1}`, line, shafts ?? Infinity, 'shaft'));
  }
  if (checkThreadList(out, 'treadling', x.treadling, 'pick')) {
    x.treadling.forEach((t, j) => {
      if (!isWhole(t) || t < 0) out.add('treadling', `pick ${j + 1} presses ${show(t)}, which is not a treadle number (0 for none)`);
      else if (treadles !== undefined && t > treadles) out.add('treadling', `pick ${j + 1} presses treadle ${t}, but the draft has ${plural(treadles, 'treadle')}`);
    });
  }
  return out.done();
}

/** Throws a RangeError `${caller}: first problem` (and how many more) when `d` is not a good draft. */
export function assertDraft(d: Draft, caller: string): void {
  const problems = checkDraft(d);
  if (problems.length === 0) return;
  const more = problems.length > 1 ? ` (and ${plural(problems.length - 1, 'more problem')})` : '';
  throw new RangeError(`${caller}: ${problems[0]}${more}`);
}
