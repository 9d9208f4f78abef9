// The colour editor's pure operations: the colourway list (duplicate, rename, delete, select, edit
// the active one) with unique names, the fabric parameters a colourway gives (they validate), the
// stripe edits of a plan, and the plan as sett text: letters chosen for a plan's colours, half
// setts for mirrored plans, hex for colours without a letter, and a round trip over random plans.
// Bad input throws one message naming the field and leaves its arguments as they were.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { MAX_SEQUENCE_THREADS, parseSett, presets, sequenceLength, SettError, validateParams, type ThreadStripe } from '../../src/model/index.ts';
import {
  activeColourway, checkedColourways, colourwayOf, colourwayParams, colourwaysOf, duplicateColourway, insertStripe, moveStripe, parseSettText, removeColourway,
  MAX_COLOURWAYS, removeStripe, renameColourway, selectColourway, setStripe, settPalette, settText, STANDARD_SETT_COLOURS, updateActive, type Colourways,
} from '../../src/studio/colourways.ts';

const three = (): Colourways => {
  const a = colourwayOf(presets.tartan, 'Black Watch');
  const b = colourwayOf(presets.gingham, 'Gingham');
  const c = colourwayOf(presets.houndstooth, 'Houndstooth');
  return { list: [a, b, c], active: 1 };
};

/** `f` throws an Error whose message matches `pattern`, and `cw` is unchanged by it. */
function refuses<T>(value: T, f: (v: T) => unknown, pattern: RegExp): void {
  const before = structuredClone(value);
  expect(() => f(value)).toThrow(pattern);
  expect(value).toEqual(before);
}

describe('colourways', () => {
  it('are made from a fabric, and give it back parameters that validate', () => {
    const cw = colourwaysOf(presets.tartan, 'Black Watch');
    expect(cw.active).toBe(0);
    const c = activeColourway(cw);
    expect(c.name).toBe('Black Watch');
    expect(sequenceLength(c.warpColours)).toBe(210);
    // A copy: editing the colourway never reaches the preset's stripes.
    c.warpColours[0].count = 99;
    expect(presets.tartan.warpColours![0].count).toBe(22);
    for (const preset of [presets.tartan, presets.gingham, presets.chambray, presets.pinstripe]) {
      const params = { ...presets.denim, ...colourwayParams(colourwayOf(preset, 'x')) };
      expect(validateParams(params).ok).toBe(true);
      expect(params.warpDiffuse).toBe(preset.warpDiffuse);
      expect(params.weftColours).toEqual(preset.weftColours ?? []);
    }
  });

  it('duplicate as "<name> copy", then "copy 2", after the original, made active', () => {
    let cw = three();
    cw = duplicateColourway(cw, 0);
    expect(cw.list.map((c) => c.name)).toEqual(['Black Watch', 'Black Watch copy', 'Gingham', 'Houndstooth']);
    expect(cw.active).toBe(1);
    expect(cw.list[1].warpColours).toEqual(cw.list[0].warpColours);
    expect(cw.list[1].warpColours).not.toBe(cw.list[0].warpColours);
    cw = duplicateColourway(cw, 0);
    cw = duplicateColourway(cw, 1); // a copy's copy counts on from the original's name
    expect(cw.list.map((c) => c.name).slice(0, 4)).toEqual(['Black Watch', 'Black Watch copy 2', 'Black Watch copy 3', 'Black Watch copy']);
    expect(new Set(cw.list.map((c) => c.name.toLowerCase())).size).toBe(cw.list.length);
    let many = three();
    while (many.list.length < MAX_COLOURWAYS) many = duplicateColourway(many, 0);
    expect(many.list[1].name).toBe(`Black Watch copy ${MAX_COLOURWAYS - 3}`);
    refuses(many, (v) => duplicateColourway(v, 0), /^colourway: 64 colourways already; at most 64/);
  });

  it('rename, refusing an empty name or another colourway\'s (in any case)', () => {
    const cw = three();
    const r = renameColourway(cw, 2, '  Dogstooth ');
    expect(r.list[2].name).toBe('Dogstooth');
    expect(r.active).toBe(1);
    expect(cw.list[2].name).toBe('Houndstooth');
    expect(renameColourway(cw, 1, 'GINGHAM').list[1].name).toBe('GINGHAM'); // its own name in another case
    refuses(cw, (v) => renameColourway(v, 2, '   '), /^colourway name: empty/);
    refuses(cw, (v) => renameColourway(v, 2, 'black watch'), /^colourway name: "black watch" is already the name of another colourway/);
    refuses(cw, (v) => renameColourway(v, 2, 'x'.repeat(61)), /^colourway name: 61 characters; at most 60/);
    refuses(cw, (v) => renameColourway(v, 3, 'New'), /^colourway: index 3 is out of range; there are 3 colourways/);
  });

  it('delete, keeping the last one and the active one sensible', () => {
    const cw = three(); // active 1
    expect(removeColourway(cw, 0)).toMatchObject({ active: 0, list: [{ name: 'Gingham' }, { name: 'Houndstooth' }] });
    expect(removeColourway(cw, 2).active).toBe(1);
    expect(removeColourway(cw, 1)).toMatchObject({ active: 1, list: [{ name: 'Black Watch' }, { name: 'Houndstooth' }] });
    const last = { ...cw, active: 2 };
    expect(removeColourway(last, 2).active).toBe(1);
    const one = colourwaysOf(presets.gingham, 'Only');
    refuses(one, (v) => removeColourway(v, 0), /^colourway: "Only" is the only colourway/);
    refuses(cw, (v) => removeColourway(v, -1), /^colourway: index -1 is out of range/);
  });

  it('select one, and edit the active one, every field checked', () => {
    const cw = three();
    expect(selectColourway(cw, 2).active).toBe(2);
    refuses(cw, (v) => selectColourway(v, 1.5), /^colourway: index 1.5 is out of range/);
    const red = updateActive(cw, { warpDiffuse: '#ff0000', weftColours: [{ count: 3, diffuse: '#00ff00' }] });
    expect(red.list[1]).toMatchObject({ name: 'Gingham', warpDiffuse: '#ff0000', weftColours: [{ count: 3, diffuse: '#00ff00' }] });
    expect(red.list[0]).toEqual(cw.list[0]);
    refuses(cw, (v) => updateActive(v, { weftDiffuse: 'blue' }), /^weftDiffuse: "blue" is not an sRGB colour/);
    refuses(cw, (v) => updateActive(v, { warpColours: [{ count: 2, diffuse: '#000000' }, { count: 0, diffuse: '#000000' }] }), /^warpColours stripe 2 count: 0 is not a whole number of threads/);
    refuses(cw, (v) => updateActive(v, { warpColours: [{ count: 4000, diffuse: '#000000' }, { count: 97, diffuse: '#000000' }] }), /^warpColours: 4097 threads in one repeat; at most 4096/);
    refuses(cw, (v) => updateActive(v, { name: 'Houndstooth' }), /^colourway name: "Houndstooth" is already/);
  });

  it('from outside are checked whole, with a message naming the colourway and field', () => {
    const cw = three();
    expect(checkedColourways(cw)).toEqual(cw);
    expect(checkedColourways(cw)).not.toBe(cw);
    const bad: [unknown, RegExp][] = [
      [null, /^colourways: expected \{ list/],
      [{ list: [], active: 0 }, /^colourways: the list is empty/],
      [{ ...cw, active: 3 }, /^colourway: index 3 is out of range/],
      [{ ...cw, list: [cw.list[0], { ...cw.list[1], name: 'BLACK WATCH' }] }, /^colourways.list\[1\] name: "BLACK WATCH" is already the name of colourway 0/],
      [{ ...cw, list: [{ ...cw.list[0], weftDiffuse: '#12345' }] }, /^colourways.list\[0\] weftDiffuse: "#12345" is not an sRGB colour/],
      [{ ...cw, list: [{ ...cw.list[0], warpColours: [{ count: 1, diffuse: '#000000', sheen: 1 }] }] }, /^colourways.list\[0\] warpColours stripe 1: unknown field sheen/],
    ];
    for (const [input, message] of bad) expect(() => checkedColourways(input)).toThrow(message);
  });
});

describe('stripes', () => {
  const plan: ThreadStripe[] = [{ count: 4, diffuse: '#101010' }, { count: 24, diffuse: '#b8262b' }, { count: 2, diffuse: '#e0b620' }];

  it('are set, inserted, removed and moved, as new plans', () => {
    expect(setStripe(plan, 1, { count: 8, diffuse: '#00ff00' })[1]).toEqual({ count: 8, diffuse: '#00ff00' });
    expect(insertStripe(plan, 3, { count: 1, diffuse: '#ffffff' }).map((s) => s.count)).toEqual([4, 24, 2, 1]);
    expect(insertStripe([], 0, { count: 1, diffuse: '#ffffff' })).toEqual([{ count: 1, diffuse: '#ffffff' }]);
    expect(removeStripe(plan, 0).map((s) => s.count)).toEqual([24, 2]);
    expect(removeStripe([{ count: 1, diffuse: '#ffffff' }], 0)).toEqual([]);
    expect(moveStripe(plan, 0, 2).map((s) => s.count)).toEqual([24, 2, 4]);
    expect(moveStripe(plan, 2, 0).map((s) => s.count)).toEqual([2, 4, 24]);
    expect(plan.map((s) => s.count)).toEqual([4, 24, 2]);
  });

  it('refuse bad input with a message naming the stripe and the field', () => {
    refuses(plan, (p) => setStripe(p, 1, { count: 2.5, diffuse: '#000000' }), /^stripe 2 count: 2.5 is not a whole number of threads in \[1, 4096\]/);
    refuses(plan, (p) => setStripe(p, 0, { count: 2, diffuse: 'red' }), /^stripe 1 colour: "red" is not an sRGB colour/);
    refuses(plan, (p) => setStripe(p, 0, { count: 2, diffuse: '#000000', specular: '#12' }), /^stripe 1 specular colour: "#12"/);
    refuses(plan, (p) => setStripe(p, 3, { count: 2, diffuse: '#000000' }), /^stripe: index 3 is out of range; the plan has 3 stripes \(0 to 2\)/);
    refuses(plan, (p) => insertStripe(p, 0, { count: MAX_SEQUENCE_THREADS, diffuse: '#000000' }), /^plan: 4126 threads in one repeat; at most 4096/);
    refuses(plan, (p) => moveStripe(p, 0, 5), /^stripe: index 5 is out of range/);
    refuses([], (p) => removeStripe(p, 0), /^stripe: index 0 is out of range; the plan has 0 stripes$/);
  });
});

describe('sett text', () => {
  it('names the presets\' colours by their tartan letters, and a mirrored plan as its half sett', () => {
    const tartan = settText(presets.tartan.warpColours!);
    expect(tartan).toBe('B/22 K2 B2 K2 B2 K16 G16 K2 G16 K16 B16 K2 B/4');
    expect(parseSettText(tartan, settPalette(presets.tartan.warpColours))).toEqual(presets.tartan.warpColours);
    expect(settText(presets.gingham.warpColours!)).toBe('R12 W12');
    expect(settText(presets.pinstripe.warpColours!)).toBe('B29 W1');
    expect(settText([])).toBe('');
  });

  it('gives letters not taken by the plan their standard colours, and writes a colour without a letter as hex', () => {
    const plan = [{ count: 4, diffuse: '#111111' }, { count: 2, diffuse: '#1a1a1a' }, { count: 3, diffuse: '#ff88cc' }];
    const palette = settPalette(plan);
    expect(palette.K).toBe('#111111');
    expect(palette.W).toBe(STANDARD_SETT_COLOURS.W);
    expect(settText(plan, palette)).toBe('K4 #1a1a1a×2 #ff88cc×3');
    expect(parseSettText('k4 w2, #1A2B3C7 #1a2b3cx1 #1a2b3c*2', palette).map((s) => `${s.diffuse}:${s.count}`)).toEqual([
      '#111111:4', `${STANDARD_SETT_COLOURS.W}:2`, '#1A2B3C:7', '#1a2b3c:1', '#1a2b3c:2',
    ]);
    expect(parseSettText('   ', palette)).toEqual([]);
  });

  it('keeps the speculars of the plan it replaces, colour by colour', () => {
    const like = [{ count: 4, diffuse: '#101010', specular: '#222222' }, { count: 4, diffuse: '#b8262b' }];
    expect(parseSettText('K2 R2 K6', settPalette(like), like)).toEqual([
      { count: 2, diffuse: '#101010', specular: '#222222' }, { count: 2, diffuse: '#b8262b' }, { count: 6, diffuse: '#101010', specular: '#222222' },
    ]);
  });

  it('refuses bad text with a SettError naming the token as typed', () => {
    const palette = settPalette([]);
    const bad: [string, RegExp][] = [
      ['K4 Q2', /^sett: "Q" in "Q2" is not in the palette \(K, W, R/],
      ['K4 R', /^sett: "R" is not a colour name followed by a thread count/],
      ['K/0 R4 Y/2', /^sett: "K\/0" has no threads/],
      ['K/4 R4 Y2', /^sett: a half sett marks both its pivots.*"Y2" is not marked/],
      ['K/4 R/4 Y/2', /^sett: "R\/4" is marked as a pivot/],
      ['K4000 R97', /^sett: 4097 threads in one repeat; at most 4096/],
      ['constructor4', /^sett: "constructor" in "constructor4" is not in the palette/],
      ['#12345×4', /^sett: "#12345×4" is not a colour name/],
    ];
    for (const [text, message] of bad) {
      expect(() => parseSettText(text, palette), text).toThrow(SettError);
      expect(() => parseSettText(text, palette), text).toThrow(message);
    }
    // parseSett itself keeps its notation, and reads hex colours as well.
    expect(parseSett('K4 #1a2b3c×2', { K: '#000000' })).toEqual([{ count: 4, diffuse: '#000000' }, { count: 2, diffuse: '#1a2b3c' }]);
  });

  it('round-trips any plan: settText then parseSettText with the same palette', () => {
    // Colours from a few near the standard ones (so letters are contested) and random ones.
    const colour = fc.oneof(
      fc.constantFrom('#101010', '#121212', '#1d2a52', '#1f4a33', '#b3202c', '#f1ede4', '#ffffff', '#808080', '#e0b620'),
      fc.integer({ min: 0, max: 0xffffff }).map((n) => '#' + n.toString(16).padStart(6, '0')),
    );
    const stripe = fc.record({ count: fc.integer({ min: 1, max: 60 }), diffuse: colour });
    const plan = fc.oneof(
      fc.array(stripe, { maxLength: 30 }),
      // Mirrored plans, written as half setts.
      fc.array(stripe, { minLength: 3, maxLength: 15 }).map((half) => [...half, ...half.slice(1, -1).reverse()]),
    );
    fc.assert(
      fc.property(plan, fc.array(stripe, { maxLength: 8 }), (p, other) => {
        const palette = settPalette(p, other);
        const text = settText(p, palette);
        expect(parseSettText(text, palette)).toEqual(p);
        expect(settText(p)).toBe(settText(parseSettText(settText(p), settPalette(p))));
      }),
      { numRuns: 400 },
    );
  });
});
