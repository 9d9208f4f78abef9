// The threadings, tie-ups and treadlings a designer starts from, by name: the straight draw (ends
// on shafts 1, 2, ..., n, 1, 2, ...), the point draw (1..n and back, the basis of diamonds and
// bird's eyes), straight treadling, and the tie-up of an up/down twill. A 2/2 twill on a straight
// draw, treadled straight, becomes a 3/1 twill by changing the tie-up alone: withTwillTieup does
// that to a draft, keeping its threading and treadling when the shaft and treadle counts allow.
import { MAX_PATTERN_SIZE } from '../params.ts';
import { copyLoom, MAX_DRAFT_SHAFTS, MAX_DRAFT_TREADLES } from '../draft.ts';
import type { Draft, LiftplanDraft, TreadlingDraft } from '../draft.ts';
import { assertDraft } from './check.ts';

function checkArg(caller: string, what: string, v: number, min: number, max: number): void {
  if (!Number.isInteger(v) || v < min || v > max) throw new RangeError(`${caller}: ${what} must be a whole number in ${min}..${max}, got ${String(v)}`);
}

/** Ends 1..`ends` on shafts 1, 2, ..., shafts, 1, 2, ...: the straight draw. */
export function straightDraw(ends: number, shafts: number): number[] {
  checkArg('straightDraw', 'ends', ends, 1, MAX_PATTERN_SIZE);
  checkArg('straightDraw', 'shafts', shafts, 1, MAX_DRAFT_SHAFTS);
  return Array.from({ length: ends }, (_, i) => (i % shafts) + 1);
}

/**
 * The point draw: shafts 1, 2, ..., n, n - 1, ..., 2, then again from 1 (a repeat of 2n - 2 ends;
 * on 1 or 2 shafts it is the straight draw).
 */
export function pointDraw(ends: number, shafts: number): number[] {
  checkArg('pointDraw', 'ends', ends, 1, MAX_PATTERN_SIZE);
  checkArg('pointDraw', 'shafts', shafts, 1, MAX_DRAFT_SHAFTS);
  if (shafts <= 2) return straightDraw(ends, shafts);
  const period = 2 * shafts - 2;
  return Array.from({ length: ends }, (_, i) => {
    const k = i % period;
    return k < shafts ? k + 1 : period - k + 1;
  });
}

/** Picks on treadles 1, 2, ..., treadles, 1, 2, ...: straight treadling. */
export function straightTreadling(picks: number, treadles: number): number[] {
  checkArg('straightTreadling', 'picks', picks, 1, MAX_PATTERN_SIZE);
  checkArg('straightTreadling', 'treadles', treadles, 1, MAX_DRAFT_TREADLES);
  return Array.from({ length: picks }, (_, j) => (j % treadles) + 1);
}

/**
 * The tie-up of an `up`/`down` twill on up + down shafts and treadles: treadle t lifts shafts
 * t, t + 1, ..., t + up - 1 (wrapping round). On a straight draw treadled straight the warp floats
 * over `up` picks and under `down`, stepping one end a pick. twillTieup(1, 1) is plain weave.
 */
export function twillTieup(up: number, down: number): number[][] {
  checkArg('twillTieup', 'up', up, 1, MAX_DRAFT_SHAFTS - 1);
  checkArg('twillTieup', 'down', down, 1, MAX_DRAFT_SHAFTS - up);
  const n = up + down;
  return Array.from({ length: n }, (_, t) => Array.from({ length: up }, (_, k) => ((t + k) % n) + 1).sort((a, b) => a - b));
}

/** An up/down twill of up + down ends and picks (more with `ends`, `picks`): straight draw, straight treadling. */
export function twillDraft(up: number, down: number, ends = up + down, picks = up + down): TreadlingDraft {
  const tieup = twillTieup(up, down);
  const n = tieup.length;
  return { kind: 'treadling', shafts: n, treadles: n, threading: straightDraw(ends, n), tieup, treadling: straightTreadling(picks, n) };
}

/**
 * `d` (four-part) with the tie-up of an up/down twill. When `d` has up + down shafts and treadles
 * only the tie-up changes, so a point draw stays a point draw; otherwise the draft becomes
 * up + down shafts and treadles with a straight draw and straight treadling over the same ends and
 * picks, since its threading does not fit the new shafts.
 */
export function withTwillTieup(d: Draft, up: number, down: number): TreadlingDraft {
  assertDraft(d, 'withTwillTieup');
  if (d.kind !== 'treadling') throw new RangeError(`withTwillTieup: only a four-part draft has a tie-up (this one is a ${d.kind} draft)`);
  const tieup = twillTieup(up, down);
  const n = tieup.length;
  if (d.shafts === n && d.treadles === n) return { ...copyLoom(d), tieup };
  return twillDraft(up, down, d.threading.length, d.treadling.length);
}

/** `d` (four-part or liftplan) with its threading replaced by `threading` (e.g. straightDraw(...)). */
export function withThreading<T extends TreadlingDraft | LiftplanDraft>(d: T, threading: readonly number[]): T {
  const out = { ...copyLoom(d), threading: threading.slice() };
  assertDraft(out, 'withThreading');
  return out;
}
