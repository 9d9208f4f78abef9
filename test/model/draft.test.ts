// The weaver's draft (src/model/draft.ts): drawdowns of known drafts (plain weave, 2/2 twill, the
// 2/2 to 3/1 tie-up change, point draw), the smallest draft of a pattern and the conversions
// between kinds as fast-check properties, the edits and resizing, the messages checkDraft gives
// for bad fields, and a WIF file opening to its own threading, tie-up and treadling.
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import {
  checkDraft, convertDraft, draftFromPattern, draftFromWif, draftPattern, draftSize, editableDraft, pointDraw, resizeDraft,
  setThreading, setTreadling, straightDraw, toggleCell, toggleLift, toggleTieup, twillDraft, twillTieup, withThreading, withTwillTieup,
  MAX_DRAFT_SHAFTS, MAX_PATTERN_SIZE, readWif, writeWif,
} from '../../src/model/index.ts';
import type { Draft, LiftplanDraft, TreadlingDraft, WeavePattern } from '../../src/model/index.ts';

const rows = (...r: string[]): number[][] => r.map((s) => [...s].map(Number));

/** Random 0/1 patterns up to `max` x `max`. */
const patternArb = (max: number): fc.Arbitrary<WeavePattern> =>
  fc.tuple(fc.integer({ min: 1, max }), fc.integer({ min: 1, max })).chain(([w, h]) =>
    fc.array(fc.array(fc.integer({ min: 0, max: 1 }), { minLength: w, maxLength: w }), { minLength: h, maxLength: h }).map((r) => ({ rows: r })),
  );

/** Random valid four-part drafts up to 12 shafts and treadles, 24 ends and picks. */
const treadlingArb: fc.Arbitrary<TreadlingDraft> = fc
  .tuple(fc.integer({ min: 1, max: 12 }), fc.integer({ min: 1, max: 12 }), fc.integer({ min: 1, max: 24 }), fc.integer({ min: 1, max: 24 }))
  .chain(([shafts, treadles, ends, picks]) =>
    fc.record({
      kind: fc.constant('treadling' as const),
      shafts: fc.constant(shafts),
      treadles: fc.constant(treadles),
      threading: fc.array(fc.integer({ min: 0, max: shafts }), { minLength: ends, maxLength: ends }),
      tieup: fc.array(fc.subarray(Array.from({ length: shafts }, (_, k) => k + 1)), { minLength: treadles, maxLength: treadles }),
      treadling: fc.array(fc.integer({ min: 0, max: treadles }), { minLength: picks, maxLength: picks }),
    }),
  );

describe('drawdowns of known drafts', () => {
  it('plain weave: two shafts, two treadles', () => {
    const plain = twillDraft(1, 1, 4, 2);
    expect(draftPattern(plain).rows).toEqual(rows('1010', '0101'));
    expect(draftSize(plain)).toEqual({ ends: 4, picks: 2, shafts: 2, treadles: 2 });
  });

  it('a 2/2 twill on a straight draw, treadled straight', () => {
    const twill: TreadlingDraft = {
      kind: 'treadling', shafts: 4, treadles: 4, threading: [1, 2, 3, 4],
      tieup: [[1, 2], [2, 3], [3, 4], [1, 4]], treadling: [1, 2, 3, 4],
    };
    expect(twillDraft(2, 2)).toEqual(twill);
    expect(draftPattern(twill).rows).toEqual(rows('1100', '0110', '0011', '1001'));
  });

  it('2/2 twill to 3/1 twill is a tie-up change, and keeps a point draw', () => {
    const twill31 = withTwillTieup(twillDraft(2, 2), 3, 1);
    expect(twill31.threading).toEqual([1, 2, 3, 4]);
    expect(twill31.treadling).toEqual([1, 2, 3, 4]);
    expect(twill31.tieup).toEqual(twillTieup(3, 1));
    expect(draftPattern(twill31).rows).toEqual(rows('1110', '0111', '1011', '1101'));
    const point = withThreading(twillDraft(2, 2, 6, 4), pointDraw(6, 4));
    expect(withTwillTieup(point, 3, 1).threading).toEqual([1, 2, 3, 4, 3, 2]);
    // A 2/1 twill needs 3 shafts: the draft becomes a straight 3-shaft twill over the same threads.
    const twill21 = withTwillTieup(point, 2, 1);
    expect(draftSize(twill21)).toEqual({ ends: 6, picks: 4, shafts: 3, treadles: 3 });
    expect(draftPattern(twill21).rows).toEqual(rows('110110', '011011', '101101', '110110'));
  });

  it('unthreaded ends and empty picks are weft on top', () => {
    const d: TreadlingDraft = { kind: 'treadling', shafts: 2, treadles: 2, threading: [1, 0, 2], tieup: [[1, 2], []], treadling: [1, 0, 2] };
    expect(draftPattern(d).rows).toEqual(rows('101', '000', '000'));
  });

  it('threadings and tie-ups by name', () => {
    expect(straightDraw(6, 4)).toEqual([1, 2, 3, 4, 1, 2]);
    expect(pointDraw(8, 4)).toEqual([1, 2, 3, 4, 3, 2, 1, 2]);
    expect(pointDraw(3, 2)).toEqual([1, 2, 1]);
    expect(twillTieup(1, 1)).toEqual([[1], [2]]);
    expect(twillTieup(2, 1)).toEqual([[1, 2], [2, 3], [1, 3]]);
    expect(() => straightDraw(0, 4)).toThrow(/straightDraw: ends must be a whole number in 1\.\.1024, got 0/);
    expect(() => twillTieup(40, 40)).toThrow(/twillTieup: down/);
  });
});

describe('draft of a pattern and conversions', () => {
  it('draftPattern(draftFromPattern(p)) is p, for random patterns up to 24 x 24', () => {
    fc.assert(fc.property(patternArb(24), (p) => {
      const d = draftFromPattern(p);
      expect(checkDraft(d)).toEqual([]);
      expect(draftPattern(d)).toEqual(p);
    }), { numRuns: 200 });
  });

  it('treadling -> liftplan -> drawdown -> treadling keep the drawdown', () => {
    fc.assert(fc.property(treadlingArb, (d) => {
      const p = draftPattern(d);
      const lift = convertDraft(d, 'liftplan') as LiftplanDraft;
      expect(lift.kind).toBe('liftplan');
      expect(lift.threading).toEqual(d.threading);
      expect(draftPattern(lift)).toEqual(p);
      const back = convertDraft(lift, 'treadling');
      expect(back.kind).toBe('treadling');
      expect(draftPattern(back)).toEqual(p);
      const dd = convertDraft(lift, 'drawdown');
      expect(dd).toEqual({ kind: 'drawdown', pattern: p });
      expect(draftPattern(convertDraft(dd, 'treadling'))).toEqual(p);
      expect(draftPattern(convertDraft(dd, 'liftplan'))).toEqual(p);
    }), { numRuns: 200 });
  });

  it('never changes its input', () => {
    const d = twillDraft(2, 2);
    const before = structuredClone(d);
    convertDraft(d, 'liftplan');
    toggleTieup(d, 1, 3);
    setThreading(d, 0, 0);
    resizeDraft(d, { ends: 9, shafts: 2 });
    expect(d).toEqual(before);
  });

  it('a drawdown too wide for the shafts stays a drawdown', () => {
    // 70 distinct columns: 70 shafts is past the limit of 64.
    const wide: WeavePattern = { rows: Array.from({ length: 7 }, (_, j) => Array.from({ length: 70 }, (_, i) => (i >> j) & 1)) };
    expect(editableDraft(wide).kind).toBe('drawdown');
    expect(() => convertDraft({ kind: 'drawdown', pattern: wide }, 'treadling')).toThrow(/70 different ends, and a draft has at most 64 shafts/);
    // 70 distinct picks on few ends: a liftplan holds it, a four-part draft does not.
    const tall: WeavePattern = { rows: Array.from({ length: 70 }, (_, j) => Array.from({ length: 7 }, (_, i) => (j >> i) & 1)) };
    const d = editableDraft(tall);
    expect(d.kind).toBe('liftplan');
    expect(draftPattern(d)).toEqual(tall);
    expect(() => convertDraft(d, 'treadling')).toThrow(/69 different lifts \(besides lifting none\)/);
  });
});

describe('edits', () => {
  const twill = twillDraft(2, 2);

  it('thread, tie up, treadle, lift', () => {
    expect(draftPattern(setThreading(twill, 0, 2)).rows.map((r) => r[0])).toEqual([1, 1, 0, 0]);
    expect(setThreading(twill, 3, 0).threading).toEqual([1, 2, 3, 0]);
    expect(toggleTieup(twill, 1, 3).tieup[0]).toEqual([1, 2, 3]);
    expect(toggleTieup(twill, 1, 1).tieup[0]).toEqual([2]);
    expect(setTreadling(twill, 1, 1).treadling).toEqual([1, 1, 3, 4]);
    const lift = convertDraft(twill, 'liftplan');
    expect(toggleLift(lift, 0, 4).liftplan[0]).toEqual([1, 2, 4]);
  });

  it('toggleCell edits a drawdown draft and refuses a four-part one', () => {
    const dd = convertDraft(twill, 'drawdown');
    expect(draftPattern(toggleCell(dd, 3, 0)).rows[0]).toEqual([1, 1, 0, 1]);
    expect(() => toggleCell(twill, 0, 0)).toThrow(/toggleCell: the drawdown of a four-part draft follows from its threading/);
  });

  it('bad arguments get one message naming them', () => {
    expect(() => setThreading(twill, 4, 1)).toThrow('setThreading: end index 4 is out of range 0..3');
    expect(() => setThreading(twill, 0, 5)).toThrow('setThreading: shaft 5 is out of range 0..4');
    expect(() => toggleTieup(twill, 0, 1)).toThrow('toggleTieup: treadle 0 is out of range 1..4');
    expect(() => toggleLift(twill, 0, 1)).toThrow(/only a liftplan draft/);
    expect(() => setTreadling(twill, 0.5, 1)).toThrow(/pick index 0.5 is not a whole number/);
    expect(() => resizeDraft(twill, { ends: 2000 })).toThrow(`resizeDraft: ends 2000 is out of range 1..${MAX_PATTERN_SIZE}`);
    expect(() => resizeDraft(twill, { shafts: 65 })).toThrow(`resizeDraft: shafts 65 is out of range 1..${MAX_DRAFT_SHAFTS}`);
    expect(() => resizeDraft(convertDraft(twill, 'drawdown'), { shafts: 4 })).toThrow('resizeDraft: a drawdown draft has no shafts');
  });

  it('growing repeats: a 4-end twill grown to 8 ends and picks is still a twill', () => {
    const big = resizeDraft(twill, { ends: 8, picks: 8 });
    expect(draftPattern(big)).toEqual(draftPattern(twillDraft(2, 2, 8, 8)));
    const dd = resizeDraft(convertDraft(twill, 'drawdown'), { ends: 6, picks: 2 });
    expect(draftPattern(dd).rows).toEqual(rows('110011', '011001'));
  });

  it('fewer shafts unthread the ends on removed shafts; fewer treadles empty their picks', () => {
    const d = resizeDraft(twill, { shafts: 3, treadles: 2 });
    expect(d.threading).toEqual([1, 2, 3, 0]);
    expect(d.tieup).toEqual([[1, 2], [2, 3]]);
    expect(d.treadling).toEqual([1, 2, 0, 0]);
    expect(checkDraft(d)).toEqual([]);
  });

  it('resize up then down returns the original', () => {
    const grow = fc.record({
      ends: fc.integer({ min: 0, max: 30 }), picks: fc.integer({ min: 0, max: 30 }),
      shafts: fc.integer({ min: 0, max: 10 }), treadles: fc.integer({ min: 0, max: 10 }),
    });
    fc.assert(fc.property(treadlingArb, grow, fc.constantFrom('treadling', 'liftplan', 'drawdown'), (t, g, kind) => {
      const d: Draft = convertDraft(t, kind as Draft['kind']);
      const s = draftSize(d);
      const up = { ends: s.ends + g.ends, picks: s.picks + g.picks, ...(kind !== 'drawdown' ? { shafts: s.shafts + g.shafts } : {}), ...(kind === 'treadling' ? { treadles: s.treadles + g.treadles } : {}) };
      const down = { ends: s.ends, picks: s.picks, ...(kind !== 'drawdown' ? { shafts: s.shafts } : {}), ...(kind === 'treadling' ? { treadles: s.treadles } : {}) };
      const big = resizeDraft(d, up);
      expect(checkDraft(big)).toEqual([]);
      expect(resizeDraft(big, down)).toEqual(d);
    }), { numRuns: 200 });
  });
});

describe('checkDraft names the bad field', () => {
  const twill = twillDraft(2, 2);
  it('accepts good drafts', () => {
    expect(checkDraft(twill)).toEqual([]);
    expect(checkDraft(convertDraft(twill, 'liftplan'))).toEqual([]);
    expect(checkDraft(convertDraft(twill, 'drawdown'))).toEqual([]);
  });

  it('threading, tie-up, treadling, counts', () => {
    const threading = [1, 2, 3, 4, 9, 2, 3, 4];
    expect(checkDraft({ ...twill, shafts: 8, threading })).toEqual(['threading: end 5 is on shaft 9, but the draft has 8 shafts']);
    expect(checkDraft({ ...twill, tieup: [[1, 2], [2, 5], [3, 4], [1, 4]] })).toEqual(['tieup: treadle 2 lifts shaft 5, but the draft has 4 shafts']);
    expect(checkDraft({ ...twill, tieup: [[2, 1], [2, 3], [3, 4], [1, 4]] })).toEqual(['tieup: treadle 1 lists shaft 1 after shaft 2; shafts go in ascending order, once each']);
    expect(checkDraft({ ...twill, tieup: twill.tieup.slice(0, 3) })).toEqual(['tieup: 3 treadles tied up, but the draft has 4 treadles']);
    expect(checkDraft({ ...twill, treadling: [1, 7] })).toEqual(['treadling: pick 2 presses treadle 7, but the draft has 4 treadles']);
    expect(checkDraft({ ...twill, shafts: 65 })).toContain('shafts: 65 is out of range 1..64');
    expect(checkDraft({ ...twill, treadles: 0, tieup: [] })).toEqual(['treadles: 0 is out of range 1..64']);
    expect(checkDraft({ ...twill, threading: [] })).toEqual(['threading: 0 ends; a draft has 1..1024 ends']);
    expect(checkDraft({ ...twill, threading: Array(1025).fill(1) })).toEqual(['threading: 1025 ends; a draft has 1..1024 ends']);
    expect(checkDraft({ ...twill, threading: [1, 'x' as unknown as number] })).toEqual(["threading: end 2 is on 'x', which is not a shaft number (0 for unthreaded)"]);
  });

  it('liftplan and drawdown', () => {
    const lift: LiftplanDraft = { kind: 'liftplan', shafts: 4, threading: [1, 2, 3, 4], liftplan: [[1, 2], [6]] };
    expect(checkDraft(lift)).toEqual(['liftplan: pick 2 lifts shaft 6, but the draft has 4 shafts']);
    expect(checkDraft({ kind: 'drawdown', pattern: { rows: [[1, 0], [1]] } })).toEqual(['pattern: pick 2 has 1 end, pick 1 has 2']);
    expect(checkDraft({ kind: 'drawdown', pattern: { rows: [[1, 2]] } })).toEqual(['pattern: pick 1, end 2 holds 2; cells are 0 or 1']);
    expect(checkDraft({ kind: 'drawdown', pattern: { rows: [] } })).toEqual(['pattern: 0 picks; a draft has 1..1024 picks']);
    expect(checkDraft({ kind: 'other' } as unknown as Draft)).toEqual(["kind: 'other' is not treadling, liftplan or drawdown"]);
    expect(checkDraft(null as unknown as Draft)).toEqual(['draft: null is not a draft object']);
  });

  it('many bad entries: the first few and a count', () => {
    const p = checkDraft({ ...twill, threading: Array(20).fill(9) });
    expect(p).toHaveLength(6);
    expect(p[5]).toBe('threading: 15 more problems');
  });

  it('draftPattern refuses a bad draft with the first problem', () => {
    expect(() => draftPattern({ ...twill, treadling: [5] })).toThrow('draftPattern: treadling: pick 1 presses treadle 5, but the draft has 4 treadles');
  });
});

describe('draftFromWif', () => {
  const HEAD = ['[WIF]', 'Version=1.1', 'Date=April 20, 1997', 'Developers=weaver@example.com', 'Source Program=By hand', '[CONTENTS]'];
  const file = (...lines: string[]): string => [...HEAD, ...lines].join('\n') + '\n';

  it("opens a four-part file to the file's own threading, tie-up and treadling", () => {
    // A point-draw 2/2 twill whose smallest draft would renumber shafts: the file's own parts are kept.
    const text = file(
      '[WEAVING]', 'Shafts=4', 'Treadles=4', 'Rising Shed=true', '[WARP]', 'Threads=6', '[WEFT]', 'Threads=4',
      '[THREADING]', '1=4', '2=3', '3=2', '4=1', '5=2', '6=3',
      '[TIEUP]', '1=1,2', '2=2,3', '3=3,4', '4=1,4',
      '[TREADLING]', '1=4', '2=3', '3=2', '4=1',
    );
    const w = readWif(text, 'point.wif');
    expect(w.threading).toEqual([[4], [3], [2], [1], [2], [3]]);
    expect(w.tieup).toEqual([[1, 2], [2, 3], [3, 4], [1, 4]]);
    expect(w.treadling).toEqual([[4], [3], [2], [1]]);
    const d = draftFromWif(w);
    expect(d).toEqual({ kind: 'treadling', shafts: 4, treadles: 4, threading: [4, 3, 2, 1, 2, 3], tieup: [[1, 2], [2, 3], [3, 4], [1, 4]], treadling: [4, 3, 2, 1] });
    expect(draftPattern(d)).toEqual(w.drawdown);
  });

  it('a liftplan file opens to its liftplan; a sinking shed is turned to a rising one', () => {
    const lift = readWif(file('[WEAVING]', 'Shafts=2', 'Rising Shed=true', '[THREADING]', '1=1', '2=2', '[LIFTPLAN]', '1=1', '2=2'), 'lift.wif');
    expect(lift.liftplan).toEqual([[1], [2]]);
    expect(draftFromWif(lift)).toEqual({ kind: 'liftplan', shafts: 2, threading: [1, 2], liftplan: [[1], [2]] });
    const sinking = readWif(file('[WEAVING]', 'Shafts=3', 'Treadles=3', 'Rising Shed=false', '[THREADING]', '1=1', '2=2', '3=3',
      '[TIEUP]', '1=1', '2=2', '3=3', '[TREADLING]', '1=1', '2=2', '3=3'), 'sinking.wif');
    const d = draftFromWif(sinking);
    expect(d).toMatchObject({ kind: 'treadling', tieup: [[2, 3], [1, 3], [1, 2]] });
    expect(draftPattern(d)).toEqual(sinking.drawdown);
  });

  it('several treadles a pick become a liftplan; an end on two shafts falls back to the drawdown', () => {
    const multi = readWif(file('[WEAVING]', 'Shafts=2', 'Treadles=2', 'Rising Shed=true', '[THREADING]', '1=1', '2=2',
      '[TIEUP]', '1=1', '2=2', '[TREADLING]', '1=1,2', '2=2'), 'multi.wif');
    expect(draftFromWif(multi)).toEqual({ kind: 'liftplan', shafts: 2, threading: [1, 2], liftplan: [[1, 2], [2]] });
    const two = readWif(file('[WEAVING]', 'Shafts=2', 'Treadles=2', 'Rising Shed=true', '[THREADING]', '1=1,2', '2=2',
      '[TIEUP]', '1=1', '2=2', '[TREADLING]', '1=1', '2=2'), 'two.wif');
    const d = draftFromWif(two);
    expect(d).toEqual(draftFromPattern(two.drawdown));
    expect(draftPattern(d)).toEqual(two.drawdown);
  });

  it("Weft's own files come back as the smallest draft", () => {
    const p: WeavePattern = { rows: rows('1100', '0110', '0011', '1001') };
    expect(draftFromWif(readWif(writeWif(p), 'twill.wif'))).toEqual(draftFromPattern(p));
  });
});
