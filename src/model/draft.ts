// A weaver's draft, the editable form of a weave: the four-part draft (threading, tie-up,
// treadling) of a floor loom, the liftplan of a dobby loom, or the drawdown drawn directly. Each
// gives the drawdown (the WeavePattern the material weaves); this file holds the draft's shape,
// its drawdown, the draft of a given drawdown, and conversion between the three kinds. The edits
// the studio's draft editor makes (draft/edit.ts), the check that names a bad field
// (draft/check.ts), the designer's threadings and tie-ups (draft/designs.ts) and the draft of a
// WIF file (draft/wif.ts) live beside it and are re-exported here. Everything is pure: functions
// return new drafts and never change their arguments; a bad draft or argument throws one
// RangeError naming the field and what is wrong.
//
// Numbering follows the types: ends and picks are 0-based indices into the arrays (threading[end],
// treadling[pick], pattern.rows[pick][end]); shafts and treadles are the 1-based numbers the arrays
// hold (0 meaning none), as a weaver numbers them. Messages name threads 1-based ("end 5").
import type { WeavePattern } from './params.ts';
import { fourPartDraft } from './wif/write.ts';
import { assertDraft, patternProblems } from './draft/check.ts';

/** Most shafts and treadles a draft may have in the studio's editor. */
export const MAX_DRAFT_SHAFTS = 64;
export const MAX_DRAFT_TREADLES = 64;

/** A floor loom's four-part draft on a rising shed: a lifted shaft brings its ends to the face. */
export interface TreadlingDraft {
  kind: 'treadling';
  shafts: number;
  treadles: number;
  /** 1-based shaft of each end, 0 for an unthreaded end (weft on top in every pick); length = ends. */
  threading: number[];
  /** tieup[t - 1]: the 1-based shafts treadle t lifts, ascending; length = treadles. */
  tieup: number[][];
  /** 1-based treadle of each pick, 0 for none (weft on top across the pick); length = picks. */
  treadling: number[];
}

/** A dobby loom's draft: a threading and, for each pick, the shafts it lifts. */
export interface LiftplanDraft {
  kind: 'liftplan';
  shafts: number;
  /** 1-based shaft of each end, 0 for an unthreaded end; length = ends. */
  threading: number[];
  /** liftplan[j]: the 1-based shafts pick j + 1 lifts, ascending; length = picks. */
  liftplan: number[][];
}

/** The interlacement drawn directly: the drawdown is the draft. */
export interface DrawdownDraft {
  kind: 'drawdown';
  pattern: WeavePattern;
}

export type Draft = TreadlingDraft | LiftplanDraft | DrawdownDraft;

export type DraftKind = Draft['kind'];

/** The size of a draft. A drawdown draft has no loom: 0 shafts and 0 treadles; a liftplan 0 treadles. */
export interface DraftSize {
  ends: number;
  picks: number;
  shafts: number;
  treadles: number;
}

export function draftSize(d: Draft): DraftSize {
  switch (d.kind) {
    case 'treadling':
      return { ends: d.threading.length, picks: d.treadling.length, shafts: d.shafts, treadles: d.treadles };
    case 'liftplan':
      return { ends: d.threading.length, picks: d.liftplan.length, shafts: d.shafts, treadles: 0 };
    case 'drawdown':
      return { ends: d.pattern.rows[0]?.length ?? 0, picks: d.pattern.rows.length, shafts: 0, treadles: 0 };
  }
}

/** The shafts each pick lifts: a liftplan's lines, or the tie-up of the treadle pressed (none for 0). */
export function draftLifts(d: TreadlingDraft | LiftplanDraft): number[][] {
  if (d.kind === 'liftplan') return d.liftplan.map((l) => l.slice());
  return d.treadling.map((t) => (t > 0 ? d.tieup[t - 1]!.slice() : []));
}

/** One pick of the drawdown: end i is up (1) when its shaft is among the lifted ones. */
function pickRow(threading: readonly number[], lifted: readonly number[], shafts: number): number[] {
  const up = new Uint8Array(shafts + 1);
  for (const s of lifted) up[s] = 1;
  // up[0] stays 0: an unthreaded end never rises.
  return threading.map((s) => up[s]!);
}

/**
 * The drawdown of `d`, ends wide and picks high (rows[pick][end]), rising shed: a lifted shaft
 * puts its ends on top (1). Unthreaded ends and picks that press no treadle are 0 throughout.
 * @throws RangeError naming the first problem checkDraft finds.
 */
export function draftPattern(d: Draft): WeavePattern {
  assertDraft(d, 'draftPattern');
  if (d.kind === 'drawdown') return { rows: d.pattern.rows.map((r) => r.slice()) };
  if (d.kind === 'liftplan') return { rows: d.liftplan.map((l) => pickRow(d.threading, l, d.shafts)) };
  // One row per treadle, copied for each pick that presses it.
  const byTreadle = d.tieup.map((l) => pickRow(d.threading, l, d.shafts));
  const none = d.threading.map(() => 0);
  return { rows: d.treadling.map((t) => (t > 0 ? byTreadle[t - 1]! : none).slice()) };
}

/**
 * The smallest four-part draft of `p` (rising shed): ends whose columns are equal share a shaft,
 * picks whose rows are equal share a treadle, numbered in order of first appearance. A pattern with
 * more than MAX_DRAFT_SHAFTS distinct columns (or MAX_DRAFT_TREADLES distinct rows) gives a draft
 * past the editor's limits, which checkDraft reports; editableDraft picks a kind that fits.
 * @throws RangeError for a pattern that is empty, ragged, too large or not 0/1.
 */
export function draftFromPattern(p: WeavePattern): TreadlingDraft {
  const problems = patternProblems(p, 'pattern');
  if (problems.length > 0) throw new RangeError(`draftFromPattern: ${problems[0]}`);
  const f = fourPartDraft(p);
  return { kind: 'treadling', shafts: Math.max(...f.threading), treadles: f.tieup.length, threading: f.threading, tieup: f.tieup, treadling: f.treadling };
}

/**
 * The draft of `p` the editor can hold: the smallest four-part draft when its shafts and treadles
 * fit the limits, else a liftplan on the same threading when the shafts fit, else the drawdown.
 */
export function editableDraft(p: WeavePattern): Draft {
  const d = draftFromPattern(p);
  if (d.shafts > MAX_DRAFT_SHAFTS) return { kind: 'drawdown', pattern: { rows: p.rows.map((r) => r.slice()) } };
  if (d.treadles > MAX_DRAFT_TREADLES) return { kind: 'liftplan', shafts: d.shafts, threading: d.threading, liftplan: draftLifts(d) };
  return d;
}

/** A liftplan's lines as treadles: one treadle per distinct non-empty line, in order of first appearance. */
function treadlesOf(d: LiftplanDraft): TreadlingDraft {
  const byKey = new Map<string, number>();
  const tieup: number[][] = [];
  const treadling = d.liftplan.map((l) => {
    if (l.length === 0) return 0;
    const key = l.join(',');
    let t = byKey.get(key);
    if (t === undefined) {
      t = tieup.push(l.slice());
      byKey.set(key, t);
    }
    return t;
  });
  if (tieup.length > MAX_DRAFT_TREADLES) {
    throw new RangeError(`convertDraft: the liftplan has ${tieup.length} different lifts (besides lifting none), and a four-part draft has at most ${MAX_DRAFT_TREADLES} treadles`);
  }
  // A liftplan that lifts nothing at all still gets one (empty) treadle: a draft has 1.. treadles.
  if (tieup.length === 0) tieup.push([]);
  return { kind: 'treadling', shafts: d.shafts, treadles: tieup.length, threading: d.threading.slice(), tieup, treadling };
}

/**
 * `d` as a draft of `kind`, with the same drawdown. Four-part to liftplan keeps the threading and
 * lifts each pick's tie-up; liftplan to four-part gives each distinct lift a treadle; anything to
 * drawdown is its drawdown; a drawdown to four-part or liftplan goes through draftFromPattern.
 * The same kind gives a copy.
 * @throws RangeError when `d` is not a valid draft, or the result would pass MAX_DRAFT_SHAFTS or
 *   MAX_DRAFT_TREADLES.
 */
export function convertDraft(d: Draft, kind: DraftKind): Draft {
  assertDraft(d, 'convertDraft');
  if (kind === 'drawdown') return { kind: 'drawdown', pattern: draftPattern(d) };
  if (kind !== 'treadling' && kind !== 'liftplan') throw new RangeError(`convertDraft: kind '${String(kind)}' is not treadling, liftplan or drawdown`);
  let loom: TreadlingDraft | LiftplanDraft;
  if (d.kind === 'drawdown') {
    loom = draftFromPattern(d.pattern);
    if (loom.shafts > MAX_DRAFT_SHAFTS) {
      throw new RangeError(`convertDraft: the drawdown has ${loom.shafts} different ends, and a draft has at most ${MAX_DRAFT_SHAFTS} shafts`);
    }
  } else {
    loom = copyLoom(d);
  }
  if (kind === 'liftplan') {
    return loom.kind === 'liftplan' ? loom : { kind: 'liftplan', shafts: loom.shafts, threading: loom.threading, liftplan: draftLifts(loom) };
  }
  if (loom.kind === 'liftplan') return treadlesOf(loom);
  if (loom.treadles > MAX_DRAFT_TREADLES) {
    throw new RangeError(`convertDraft: the drawdown has ${loom.treadles} different picks, and a four-part draft has at most ${MAX_DRAFT_TREADLES} treadles`);
  }
  return loom;
}

/** A deep copy of a four-part or liftplan draft. */
export function copyLoom<T extends TreadlingDraft | LiftplanDraft>(d: T): T {
  if (d.kind === 'liftplan') return { ...d, threading: d.threading.slice(), liftplan: d.liftplan.map((l) => l.slice()) };
  const t = d as TreadlingDraft;
  return { ...t, threading: t.threading.slice(), tieup: t.tieup.map((l) => l.slice()), treadling: t.treadling.slice() } as T;
}

/** A deep copy of any draft. */
export function copyDraft<T extends Draft>(d: T): T {
  if (d.kind === 'drawdown') return { kind: 'drawdown', pattern: { rows: d.pattern.rows.map((r) => r.slice()) } } as T;
  return copyLoom(d as TreadlingDraft | LiftplanDraft) as T;
}

export * from './draft/check.ts';
export * from './draft/edit.ts';
export * from './draft/designs.ts';
export * from './draft/wif.ts';
