// The draft of a WIF file, as the weaver drew it where the editor can hold it: the file's own
// threading with its tie-up and treadling, or with its liftplan. The editor's drafts are rising
// shed with one shaft an end and one treadle a pick, so a file's parts are translated where that
// is exact and the file's drawdown is the judge: a sinking shed's moved shafts become the shafts
// not moved; several treadles pressed together become a liftplan line (their tie-ups' union); a
// sinking-shed pick that presses nothing (every threaded end up) becomes a liftplan line lifting
// every shaft. Whatever does not translate, or does not weave the file's drawdown, or passes the
// editor's limits (an end on two shafts, more than MAX_DRAFT_SHAFTS shafts), falls back to the
// smallest draft of the drawdown (editableDraft: four-part, liftplan, or the drawdown itself).
import type { WifDraft } from '../wif/types.ts';
import type { WeavePattern } from '../params.ts';
import { draftPattern, editableDraft, MAX_DRAFT_SHAFTS, MAX_DRAFT_TREADLES } from '../draft.ts';
import type { Draft, LiftplanDraft, TreadlingDraft } from '../draft.ts';
import { checkDraft } from './check.ts';

/** The shafts 1..shafts not in `moved` (ascending): what rises when `moved` sinks. */
function complement(moved: readonly number[], shafts: number): number[] {
  const sinks = new Set(moved);
  const out: number[] = [];
  for (let s = 1; s <= shafts; s++) if (!sinks.has(s)) out.push(s);
  return out;
}

function union(lines: readonly (readonly number[])[]): number[] {
  return [...new Set(lines.flat())].sort((a, b) => a - b);
}

/** The file's own parts as an editor draft, if they translate exactly (see the top of this file); else undefined. */
function ownDraft(w: WifDraft): Draft | undefined {
  const shafts = w.shafts;
  if (!w.threading || shafts < 1 || shafts > MAX_DRAFT_SHAFTS) return undefined;
  if (w.threading.some((l) => l.length > 1)) return undefined;
  const threading = w.threading.map((l) => l[0] ?? 0);
  const rising = (moved: readonly number[]): number[] => (w.risingShed ? moved.filter((s) => s <= shafts) : complement(moved, shafts));
  const liftplanOf = (moved: readonly (readonly number[])[]): LiftplanDraft => ({ kind: 'liftplan', shafts, threading, liftplan: moved.map(rising) });

  if (w.from === 'liftplan') return w.liftplan ? liftplanOf(w.liftplan) : undefined;
  if (!w.tieup || !w.treadling) return undefined;
  const tieup = w.tieup;
  const movedAt = (treadles: readonly number[]): number[] => union(treadles.map((t) => tieup[t - 1] ?? []));
  const oneTreadle = w.treadling.every((l) => l.length <= 1);
  // A sinking shed with no treadle pressed raises every threaded end, which no treadle of a rising tie-up does.
  const noneOnSinking = !w.risingShed && w.treadling.some((l) => l.length === 0);
  if (!oneTreadle || noneOnSinking || w.treadles < 1 || w.treadles > MAX_DRAFT_TREADLES) return liftplanOf(w.treadling.map(movedAt));
  const draft: TreadlingDraft = {
    kind: 'treadling',
    shafts,
    treadles: w.treadles,
    threading,
    tieup: tieup.map(rising),
    treadling: w.treadling.map((l) => l[0] ?? 0),
  };
  return draft;
}

function sameRows(a: WeavePattern, b: WeavePattern): boolean {
  if (a.rows.length !== b.rows.length) return false;
  return a.rows.every((r, j) => {
    const o = b.rows[j]!;
    return r.length === o.length && r.every((c, i) => c === o[i]);
  });
}

/**
 * The editor's draft of a WIF file: its own threading, tie-up and treadling (or liftplan) where
 * they translate exactly to a rising-shed draft within the limits and weave its drawdown; else the
 * smallest draft of its drawdown. The result always weaves `w.drawdown`.
 * @throws RangeError when the drawdown itself is empty, ragged or past MAX_PATTERN_SIZE.
 */
export function draftFromWif(w: WifDraft): Draft {
  const own = ownDraft(w);
  if (own && checkDraft(own).length === 0 && sameRows(draftPattern(own), w.drawdown)) return own;
  return editableDraft(w.drawdown);
}
