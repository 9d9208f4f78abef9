// WIF 1.1 import: reads the text of a Weaving Information File into a WifDraft, the drawdown of the
// whole draft with its colours, spacing and thickness, and every problem repaired on the way.
// Real files stray from the spec in many small ways, so the reader is lenient where the data
// still says what was meant (each repair is a warning in draft.problems) and throws a WifError
// naming the file and line where it does not.
import { numericPart, parseBool, readIni } from './ini.ts';
import type { IniFile, IniSection } from './ini.ts';
import { fail, indexed, intList, intValue, lastKey, MAX_SHAFT, MAX_TREADLE, quote, section, warn } from './fields.ts';
import type { Indexed, KeyRule, WifContext } from './fields.ts';
import { expandColours, expandLengths, hasLengths, pastEnd, readColours, readLengths, readPalette, readUnits } from './threads.ts';
import type { Side, ThreadProperty } from './threads.ts';
import { addAll, drawdown, sameSet, shaftSet, wordsFor } from './drawdown.ts';
import type { ShaftSet } from './drawdown.ts';
import { WIF_MAX_THREADS } from './types.ts';
import type { WifDraft, WifProblem } from './types.ts';

/** Sections [CONTENTS] need not list: the two it sits beside and the obsolete [TRANSLATIONS]. */
const NOT_LISTED = new Set(['WIF', 'CONTENTS', 'TRANSLATIONS']);

const END_KEYS: KeyRule = { noun: 'end', shiftZero: true };
const PICK_KEYS: KeyRule = { noun: 'pick', shiftZero: true };
/** Tie-up keys are treadle names that [TREADLING] refers to, so a treadle 0 is kept as written (and is never pressed). */
const TREADLE_KEYS: KeyRule = { noun: 'treadle', shiftZero: false, max: MAX_TREADLE };

type Lists = Map<number, Indexed<number[]>>;
const nonEmpty = (v: number[]): boolean => v.length > 0;

/**
 * [CONTENTS] should list every section present; real files often do not. The headers actually
 * present are trusted, and a mismatch is one warning each way.
 */
function checkContents(ctx: WifContext, ini: IniFile): void {
  const contents = section(ini, 'CONTENTS');
  if (!contents) return;
  const listed = new Set<string>();
  for (const e of contents.entries.values()) if (parseBool(e.value) === true) listed.add(e.key.toUpperCase());
  const unlisted = [...ini.sections.keys()].filter((n) => !NOT_LISTED.has(n) && !listed.has(n));
  if (unlisted.length > 0) {
    warn(ctx, contents.line, 'CONTENTS', `[CONTENTS] does not list ${unlisted.map((n) => `[${quote(n)}]`).join(', ')}; read anyway`);
  }
  const absent = [...listed].filter((n) => !ini.sections.has(n) && !NOT_LISTED.has(n) && !n.startsWith('PRIVATE'));
  if (absent.length > 0) {
    warn(ctx, contents.line, 'CONTENTS', `[CONTENTS] lists ${absent.map((n) => `[${quote(n)}]`).join(', ')} but the file has no such section`);
  }
}

/** Title and source program; a Version other than 1.x is read as 1.1 with a warning (1.2 occurs and is quiet). */
function readHeader(ctx: WifContext, ini: IniFile): { title?: string; sourceProgram?: string } {
  const wif = section(ini, 'WIF');
  const v = wif?.entries.get('version');
  if (v) {
    const t = numericPart(v.value);
    if (!/^\d+(\.\d+)?$/.test(t)) warn(ctx, v.line, 'WIF', `Version '${quote(t)}' is not a number; read as WIF 1.1`);
    else if (Math.floor(Number(t)) !== 1) warn(ctx, v.line, 'WIF', `Version ${t}: read as WIF 1.1`);
  }
  const out: { title?: string; sourceProgram?: string } = {};
  // Text values carry no comment, so a ';' is part of the text. Patternland writes a line break in a title as '//'.
  const t = section(ini, 'TEXT')?.entries.get('title') ?? wif?.entries.get('title');
  const title = t?.value.split('//').map((s) => s.trim()).join('\n').trim();
  if (title) out.title = title;
  const prog = wif?.entries.get('source program')?.value.trim();
  const ver = wif?.entries.get('source version')?.value.trim();
  if (prog) out.sourceProgram = ver ? `${prog} ${ver}` : prog;
  return out;
}

interface Declared {
  value: number;
  line: number;
}

interface Weaving {
  section?: IniSection;
  shafts?: Declared;
  treadles?: Declared;
  rising: boolean;
}

/**
 * [WEAVING]: the declared shafts and treadles (checked against the data later) and the shed. A
 * missing Rising Shed is strictly "false" by the spec's rule for optional booleans, but nearly
 * every program means a rising shed by it, so it is read as rising, with a warning.
 */
function readWeaving(ctx: WifContext, ini: IniFile): Weaving {
  const w = section(ini, 'WEAVING');
  if (!w) {
    warn(ctx, undefined, 'WEAVING', 'no [WEAVING] section: shafts and treadles are counted from the data and a rising shed is assumed');
    return { rising: true };
  }
  const count = (key: string, what: string): Declared | undefined => {
    const e = w.entries.get(key);
    if (!e || numericPart(e.value) === '') return undefined;
    return { value: intValue(ctx, e, `[WEAVING] ${what}`, 0, Infinity), line: e.line };
  };
  const out: Weaving = { section: w, rising: true };
  const shafts = count('shafts', 'Shafts');
  const treadles = count('treadles', 'Treadles');
  if (shafts) out.shafts = shafts;
  if (treadles) out.treadles = treadles;
  const r = w.entries.get('rising shed');
  if (!r || numericPart(r.value) === '') {
    warn(ctx, r?.line ?? w.line, 'WEAVING', 'no Rising Shed: read as a rising shed (what most programs mean; strictly the spec reads it as sinking)');
  } else {
    const b = parseBool(r.value);
    if (b === undefined) fail(ctx, r.line, `[WEAVING] Rising Shed: '${quote(r.value)}' is not true or false`);
    out.rising = b;
  }
  return out;
}

/**
 * The number of ends (or picks) of the draft: up to the last thread whose drawdown data names a
 * shaft (or treadle). Declared [WARP]/[WEFT] Threads are checked against it, not trusted: files
 * declare far more threads than they describe (WeavePoint writes 1200), so trailing threads with
 * no data are dropped, and data past the declared count is kept; either way with a warning. A
 * thread with data past WIF_MAX_THREADS refuses the draft. Nothing is sized by the declared count.
 */
function threadCount(ctx: WifContext, ini: IniFile, side: Side, data: Lists, sec: IniSection, empty: string): number {
  const noun = side === 'WARP' ? 'end' : 'pick';
  let last = 0;
  let over: number | undefined;
  for (const [k, v] of data) {
    if (v.value.length === 0) continue;
    if (k > last) last = k;
    if (k > WIF_MAX_THREADS && (over === undefined || k < over)) over = k;
  }
  if (over !== undefined) {
    fail(ctx, data.get(over)!.line, `[${sec.name}]: ${noun} ${over} is past the limit of ${WIF_MAX_THREADS} ${noun}s; drafts larger than ${WIF_MAX_THREADS} ends or picks are refused`);
  }
  if (last === 0) fail(ctx, sec.line, `[${sec.name}] ${data.size === 0 ? 'has no entries' : empty}: the draft has no ${noun}s`);
  const head = section(ini, side);
  const t = head?.entries.get('threads');
  const declared = t && numericPart(t.value) !== '' ? intValue(ctx, t, `[${side}] Threads`, 0, Infinity) : undefined;
  if (declared === undefined) {
    warn(ctx, t?.line ?? head?.line, side, `no [${side}] Threads: ${last} ${noun}s, as far as [${sec.name}] goes`);
  } else if (declared < last) {
    warn(ctx, t!.line, side, `[${side}] Threads=${declared} but [${sec.name}] goes to ${noun} ${last}: ${last} ${noun}s are read`);
  }
  const extent = Math.max(declared ?? 0, lastKey(data));
  if (extent > last) {
    const line = declared !== undefined && declared >= lastKey(data) ? t!.line : data.get(lastKey(data))!.line;
    const which = extent === last + 1 ? `${noun} ${extent} has` : `${noun}s ${last + 1}..${extent} (${extent - last}) have`;
    warn(ctx, line, side, `${which} no data in [${sec.name}]${declared !== undefined ? ` (declared: ${declared})` : ''}: trailing ${noun}s without data are dropped`);
  }
  return last;
}

/** Drops per-thread entries past the draft's last thread, with one warning per section. */
function warnPastEnd(ctx: WifContext, ini: IniFile, props: ThreadProperty<unknown>[], count: number): void {
  for (const p of props) {
    const n = pastEnd(p, count);
    if (n > 0) warn(ctx, section(ini, p.name)?.line, p.name, `${n} [${p.name}] ${n === 1 ? 'entry' : 'entries'} past the last ${p.side === 'WARP' ? 'end' : 'pick'} (${count}) dropped`);
  }
}

/**
 * Declared Shafts or Treadles against the largest one the data uses: data past the declared count
 * is trusted (files often use more than they declare); a missing or absurd count is replaced by
 * the data's; each with a warning. `quiet`: the count is not needed (treadles of a liftplan draft).
 */
function reconcile(ctx: WifContext, w: Weaving, declared: Declared | undefined, used: number, what: string, quiet: boolean): number {
  if (!declared) {
    if (w.section && !quiet) warn(ctx, w.section.line, 'WEAVING', `no [WEAVING] ${what}: ${used} from the data`);
    return used;
  }
  if (declared.value > WIF_MAX_THREADS) {
    warn(ctx, declared.line, 'WEAVING', `${what}=${declared.value} is past the limit of ${WIF_MAX_THREADS}; ${used} from the data`);
    return used;
  }
  if (used > declared.value) {
    warn(ctx, declared.line, 'WEAVING', `${what}=${declared.value} but the data uses ${what.toLowerCase()} up to ${used}: ${used} are read`);
    return used;
  }
  return declared.value;
}

/** The largest number in the lists of `m` whose key is at most `upTo`. */
function largest(m: Lists, upTo = Infinity): number {
  let n = 0;
  for (const [k, v] of m) if (k <= upTo) for (const x of v.value) if (x > n) n = x;
  return n;
}

/**
 * Reads the text of a WIF file. `file` names it in warnings and errors.
 *
 * The drawdown comes from [LIFTPLAN] when it lifts a shaft at some pick, else from [THREADING],
 * [TIEUP] and [TREADLING]: a liftplan says directly which shafts move at each pick, while the
 * treadling is a derived description through the tie-up, and a dobby draft's liftplan is the one
 * its program weaves from. When a file carries both and they disagree, a warning says so (the
 * liftplan still wins). Several shafts an end and several treadles a pick are read as written; 0
 * or an empty value means none. The shed is [WEAVING] Rising Shed (missing: rising, warned).
 *
 * Lenient on what real files do: case-insensitive names, CRLF or LF, comments, entries and
 * sections in any order, 0-based thread keys, sparse per-thread sections, numbers past the
 * declared Shafts or Treadles, declared counts that disagree with the data, a missing [CONTENTS]
 * or [WEAVING]. The draft runs to the last end (pick) whose data names a shaft (treadle); trailing
 * declared threads without data are dropped with a warning.
 *
 * @throws WifError when the file cannot be used: no threading, no treadling nor liftplan (or a
 *   treadling without a tie-up), a value that is not a number where one must be, or a draft with
 *   more than WIF_MAX_THREADS ends or picks (refused, never truncated).
 */
export function readWif(text: string, file: string): WifDraft {
  const problems: WifProblem[] = [];
  const ctx: WifContext = { file, problems };
  const ini = readIni(text, problems);
  checkContents(ctx, ini);
  const header = readHeader(ctx, ini);
  const weaving = readWeaving(ctx, ini);

  const thSec = section(ini, 'THREADING');
  if (!thSec) fail(ctx, undefined, 'no [THREADING] section: the draft has no ends');
  const threading: Lists = indexed(ctx, thSec, END_KEYS, (e) => intList(ctx, e, '[THREADING] shaft', MAX_SHAFT));
  const liftSec = section(ini, 'LIFTPLAN');
  const trSec = section(ini, 'TREADLING');
  const tuSec = section(ini, 'TIEUP');
  const lift: Lists = indexed(ctx, liftSec, PICK_KEYS, (e) => intList(ctx, e, '[LIFTPLAN] shaft', MAX_SHAFT));
  const treadling: Lists = indexed(ctx, trSec, PICK_KEYS, (e) => intList(ctx, e, '[TREADLING] treadle', MAX_TREADLE));
  const tieup: Lists = indexed(ctx, tuSec, TREADLE_KEYS, (e) => intList(ctx, e, '[TIEUP] shaft', MAX_SHAFT));
  const useLift = liftSec !== undefined && lastKey(lift, nonEmpty) > 0;
  if (!useLift) {
    if (!trSec) fail(ctx, liftSec?.line, liftSec ? '[LIFTPLAN] lifts no shaft and there is no [TREADLING]' : 'no [TREADLING] or [LIFTPLAN] section: the draft has no picks');
    if (!tuSec) fail(ctx, trSec.line, `[TREADLING] without a [TIEUP]${liftSec ? ' (and [LIFTPLAN] lifts no shaft)' : ' or [LIFTPLAN]'}: no pick lifts anything`);
  }
  if (tieup.has(0) && !useLift) warn(ctx, tieup.get(0)!.line, 'TIEUP', 'treadle 0 in [TIEUP] is never pressed (0 in [TREADLING] means no treadle); ignored');

  const ends = threadCount(ctx, ini, 'WARP', threading, thSec, 'threads no end on a shaft');
  const picks = useLift
    ? threadCount(ctx, ini, 'WEFT', lift, liftSec!, 'lifts no shaft')
    : threadCount(ctx, ini, 'WEFT', treadling, trSec!, 'presses no treadle');

  const maxShaft = Math.max(largest(threading, ends), useLift ? largest(lift, picks) : 0, largest(tieup));
  const words = wordsFor(maxShaft);
  const thSets = Array.from({ length: ends }, (_, i) => shaftSet(threading.get(i + 1)?.value ?? [], words));
  const tieSets = new Map<number, ShaftSet>();
  for (const [t, v] of tieup) if (t > 0) tieSets.set(t, shaftSet(v.value, words));
  const byTreadles = (j: number): ShaftSet => {
    const s = new Uint32Array(words);
    for (const t of treadling.get(j)?.value ?? []) {
      const x = tieSets.get(t);
      if (x) addAll(s, x);
    }
    return s;
  };
  const moved = Array.from({ length: picks }, (_, j) => (useLift ? shaftSet(lift.get(j + 1)?.value ?? [], words) : byTreadles(j + 1)));

  if (useLift && tuSec && lastKey(treadling, nonEmpty) > 0) {
    // Both forms: they should agree pick for pick (the tie-up may name shafts no end uses, which is harmless).
    let differ = 0;
    let first: number | undefined;
    for (let j = 1; j <= Math.max(picks, Math.min(lastKey(treadling, nonEmpty), WIF_MAX_THREADS)); j++) {
      const a = j <= picks ? moved[j - 1]! : new Uint32Array(words);
      if (!sameSet(a, byTreadles(j))) { differ++; first ??= j; }
    }
    if (differ > 0) {
      const line = lift.get(first!)?.line ?? treadling.get(first!)?.line ?? liftSec!.line;
      warn(ctx, line, 'LIFTPLAN', `[LIFTPLAN] and [TREADLING] + [TIEUP] disagree at ${differ} pick(s), first at pick ${first}; the liftplan is used`);
    }
  }

  const usedTreadles = Math.max(largest(treadling, useLift ? Infinity : picks), lastKey(tieup));
  const shafts = reconcile(ctx, weaving, weaving.shafts, maxShaft, 'Shafts', false);
  const treadles = reconcile(ctx, weaving, weaving.treadles, usedTreadles, 'Treadles', useLift);

  const dd = drawdown(thSets, moved, weaving.rising);
  if (dd.rows.every((r) => r.every((c) => c === 0))) {
    warn(ctx, (useLift ? liftSec : tuSec)?.line, useLift ? 'LIFTPLAN' : 'TIEUP', 'the weft is on top at every crossing: no pick raises a threaded end');
  }

  const palette = readPalette(ctx, ini);
  const draft: WifDraft = { file, ends, picks, shafts, treadles, risingShed: weaving.rising, from: useLift ? 'liftplan' : 'treadling', drawdown: dd, problems };
  // The file's own parts, as written, for an editor to open (the drawdown above is what they weave).
  const listOf = (m: Lists, n: number, upTo = Infinity): number[][] =>
    Array.from({ length: n }, (_, k) => (m.get(k + 1)?.value ?? []).filter((v) => v <= upTo));
  draft.threading = listOf(threading, ends);
  if (useLift) {
    draft.liftplan = listOf(lift, picks);
  } else {
    draft.tieup = listOf(tieup, treadles);
    draft.treadling = listOf(treadling, picks, treadles);
  }
  if (header.title !== undefined) draft.title = header.title;
  if (header.sourceProgram !== undefined) draft.sourceProgram = header.sourceProgram;
  for (const side of ['WARP', 'WEFT'] as const) {
    const count = side === 'WARP' ? ends : picks;
    const colours = readColours(ctx, ini, side, palette);
    const units = readUnits(ctx, ini, side, hasLengths(ini, side));
    const spacing = readLengths(ctx, ini, side, 'SPACING', units.cmPerUnit);
    const thickness = readLengths(ctx, ini, side, 'THICKNESS', units.cmPerUnit);
    warnPastEnd(ctx, ini, [colours, spacing, thickness], count);
    const c = expandColours(ctx, colours, count);
    const s = expandLengths(ctx, spacing, count);
    const t = expandLengths(ctx, thickness, count);
    if (side === 'WARP') {
      if (c) draft.warpColours = c;
      if (s) draft.warpSpacingCm = s;
      if (t) draft.warpThicknessCm = t;
    } else {
      if (c) draft.weftColours = c;
      if (s) draft.weftSpacingCm = s;
      if (t) draft.weftThicknessCm = t;
    }
    if (units.units !== undefined) draft.units ??= units.units;
  }
  return draft;
}
