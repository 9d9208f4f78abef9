// The studio's components in a real browser, each on its own test page (test/studio/pages/),
// all on one harness (one Vite server and one Chromium, started once for the file):
//
// - the draft editor (draft-editor.html, a 2/2 twill): a click on a tie-up or threading cell
//   changes the drawdown and reports the new draft through onChange; the keyboard cursor toggles a
//   cell; a drag paints a drawdown; the sizes resize and a bad size is one message naming the
//   field; a four-part draft's drawdown refuses a click with a reason; a 1024-end draft renders
//   and takes an edit well under a second;
// - the colour editor (colour-editor.html, the tartan preset's colourway): a stripe's colour or
//   count, a typed sett, the palette and the row buttons each hand onChange the right plan; a bad
//   sett or count goes to onError and leaves the plan as it was; duplicate, rename and switching
//   colourways show the right plans. Leaves a screenshot in /tmp/colour-editor.png for a look at
//   the layout;
// - the simulated drape (cloth.html): the solver runs in its module Worker; the mouse grabs the
//   front of the cloth and drags it up, which turns the orbit off, moves the vertices and changes
//   the picture; let go, the cloth falls back and stops (`moving` turns false), and the orbit is
//   back on. A press beside the cloth leaves the orbit alone. Screenshots are left in
//   /tmp/cloth-{rest,drag,after}.png to look at.
import { writeFileSync } from 'node:fs';
import { afterAll, beforeAll, beforeEach, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng, type RgbaImage } from '../../src/cli/image.ts';
import { draftPattern, twillDraft, type Draft, type TreadlingDraft } from '../../src/model/index.ts';
import { presets } from '../../src/model/presets.ts';
import type { Colourways } from '../../src/studio/colourways.ts';
import type { ClothPage } from './pages/cloth.ts';
import type { ColourEditorPage } from './pages/colour-editor.ts';

type Part = 'threading' | 'tieup' | 'treadling' | 'liftplan' | 'drawdown' | 'swatch';

const TARTAN_SETT = 'B/22 K2 B2 K2 B2 K16 G16 K2 G16 K16 B16 K2 B/4';

/** The cloth page's viewport, CSS px; the harness's own render page (unused here) gets it too, as when the cloth test started its own harness. */
const W = 320;
const H = 200;

let harness: Harness;
beforeAll(async () => {
  harness = await startHarness({ viewport: { width: W, height: H } });
});
afterAll(async () => {
  await harness?.close();
});

describe('draft editor', () => {
  let page: Page;
  const pageErrors: string[] = [];

  beforeAll(async () => {
    page = await harness.browser.newPage({ viewport: { width: 1000, height: 700 } });
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    await page.goto(new URL('/test/studio/pages/draft-editor.html', harness.url).href);
    await page.waitForFunction(() => window.draftTest !== undefined, null, { timeout: 30000 });
  });
  afterAll(async () => {
    await page?.close();
  });

  /** Shows `d` and forgets the drafts and messages reported so far. */
  const show = (d: Draft) =>
    page.evaluate((draft) => {
      const t = window.draftTest!;
      t.editor.setDraft(draft);
      t.changes.length = 0;
      t.latencies.length = 0;
      t.errors.length = 0;
    }, d);
  beforeEach(() => show(twillDraft(2, 2)));

  const changes = () => page.evaluate(() => window.draftTest!.changes);
  const errors = () => page.evaluate(() => window.draftTest!.errors);
  const centre = (part: Part, col: number, row: number) =>
    page.evaluate(([p, c, r]) => window.draftTest!.editor.cellCentre(p, c, r), [part, col, row] as const);
  const click = async (part: Part, col: number, row: number) => {
    const { x, y } = await centre(part, col, row);
    await page.mouse.click(x, y);
  };
  /**
   * Which cells are drawn filled (their centre pixel on screen is light), as rows[row][col] over
   * cols x rows cells from (col0, row0): one screenshot, so it reads what the user sees.
   */
  const drawn = async (part: Part, cols: number, rows: number, col0 = 0, row0 = 0): Promise<number[][]> => {
    const centres = await page.evaluate(([p, w, h, c0, r0]) => {
      const e = window.draftTest!.editor;
      return Array.from({ length: h }, (_, r) => Array.from({ length: w }, (_, c) => e.cellCentre(p, c0 + c, r0 + r)));
    }, [part, cols, rows, col0, row0] as const);
    const shot = decodePng(await page.screenshot());
    return centres.map((row) => row.map(({ x, y }) => (shot.data[(Math.floor(y) * shot.width + Math.floor(x)) * 4]! > 128 ? 1 : 0)));
  };
  const filled = async (part: Part, col: number, row: number) => (await drawn(part, 1, 1, col, row))[0]![0] === 1;
  /** The drawdown as drawn, rows[pick][end]. */
  const drawnDrawdown = (ends: number, picks: number) => drawn('drawdown', ends, picks);

  it('lays out a four-part draft: threading, tie-up, treadling, drawdown, swatch', async () => {
    const shown = await page.evaluate(() =>
      [...document.querySelectorAll<HTMLCanvasElement>('canvas[data-part]')].filter((c) => c.offsetParent !== null).map((c) => c.dataset.part),
    );
    expect(shown.sort()).toEqual(['drawdown', 'swatch', 'threading', 'tieup', 'treadling']);
    const [th, tu, dd, tr] = await Promise.all([centre('threading', 0, 0), centre('tieup', 0, 0), centre('drawdown', 0, 0), centre('treadling', 0, 0)]);
    expect(th.y).toBeLessThan(dd.y); // threading above the drawdown
    expect(tu.x).toBeGreaterThan(th.x); // tie-up right of the threading
    expect(tr.x).toBeCloseTo(tu.x, 0); // treadling under the tie-up
    expect(tr.y).toBeCloseTo(dd.y, 0); // level with the drawdown
    expect(await drawnDrawdown(4, 4)).toEqual(draftPattern(twillDraft(2, 2)).rows);
    expect(pageErrors).toEqual([]);
  });

  it('a click on a tie-up cell changes the drawdown and reports the draft', async () => {
    await click('tieup', 0, 2); // treadle 1 also lifts shaft 3
    const reported = await changes();
    expect(reported).toHaveLength(1);
    expect((reported[0] as TreadlingDraft).tieup[0]).toEqual([1, 2, 3]);
    const rows = draftPattern(reported[0]!).rows;
    expect(rows).toEqual([[1, 1, 1, 0], [0, 1, 1, 0], [0, 0, 1, 1], [1, 0, 0, 1]]);
    expect(await drawnDrawdown(4, 4)).toEqual(rows);
    expect(await filled('tieup', 0, 2)).toBe(true);
  });

  it('a click on a threading cell threads the end there; another click unthreads it', async () => {
    await click('threading', 0, 1); // end 1 onto shaft 2
    let reported = await changes();
    expect((reported[0] as TreadlingDraft).threading).toEqual([2, 2, 3, 4]);
    expect(await drawnDrawdown(1, 4)).toEqual([[1], [1], [0], [0]]);
    await click('threading', 0, 1);
    reported = await changes();
    expect((reported[1] as TreadlingDraft).threading).toEqual([0, 2, 3, 4]);
    expect(await drawnDrawdown(1, 4)).toEqual([[0], [0], [0], [0]]);
  });

  it('the keyboard moves a cursor and Space toggles', async () => {
    // A click puts the cursor on treadle 1, shaft 4 (and ties it); right, down: treadle 2, shaft 3.
    await click('tieup', 0, 3);
    expect(await page.evaluate(() => document.activeElement?.getAttribute('data-part'))).toBe('tieup');
    await page.evaluate(() => window.draftTest!.changes.splice(0));
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowDown');
    await page.keyboard.press('Space');
    const reported = await changes();
    expect(reported).toHaveLength(1);
    expect((reported[0] as TreadlingDraft).tieup[1]).toEqual([2]);
    await page.keyboard.press('Enter');
    expect(((await changes())[1] as TreadlingDraft).tieup[1]).toEqual([2, 3]);
  });

  it('resizes from the Ends input, and reports a bad size by name', async () => {
    await page.fill('input[name="ends"]', '8');
    await page.dispatchEvent('input[name="ends"]', 'change');
    const reported = await changes();
    expect(reported).toHaveLength(1);
    expect(draftPattern(reported[0]!)).toEqual(draftPattern(twillDraft(2, 2, 8, 4)));
    await page.fill('input[name="ends"]', '2000');
    await page.dispatchEvent('input[name="ends"]', 'change');
    expect(await errors()).toEqual(['Ends: 2000 is out of range 1..1024']);
    expect(await changes()).toHaveLength(1);
    expect(await page.inputValue('input[name="ends"]')).toBe('8');
  });

  it('drawdown only: a drag paints; a four-part drawdown refuses a click with a reason', async () => {
    await click('drawdown', 0, 0);
    expect(await changes()).toHaveLength(0);
    expect(await errors()).toEqual([expect.stringMatching(/^Drawdown: the drawdown of a four-part draft follows from/)]);
    await page.selectOption('select[name="kind"]', 'drawdown');
    expect(await page.evaluate(() => document.querySelector<HTMLElement>('canvas[data-part="threading"]')!.offsetParent)).toBeNull();
    // Pick 3 reads 0011: press on end 1 (turns it on), drag over ends 2..4: all on.
    const a = await centre('drawdown', 0, 2);
    const b = await centre('drawdown', 3, 2);
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move(b.x, b.y, { steps: 6 });
    await page.mouse.up();
    const last = (await changes()).at(-1)!;
    expect(last.kind).toBe('drawdown');
    expect(draftPattern(last).rows[2]).toEqual([1, 1, 1, 1]);
    expect(await drawnDrawdown(4, 4)).toEqual(draftPattern(last).rows);
  });

  it('renders a 1024-end draft and takes an edit well under a second', async () => {
    const big = twillDraft(2, 2, 1024, 1024);
    const setMs = await page.evaluate((d) => {
      const t0 = performance.now();
      window.draftTest!.editor.setDraft(d);
      return performance.now() - t0;
    }, big);
    expect(setMs).toBeLessThan(1500);
    const t0 = Date.now();
    await click('tieup', 0, 2);
    await page.waitForFunction(() => window.draftTest!.changes.length === 1, null, { timeout: 5000 });
    const wallMs = Date.now() - t0;
    const [latency] = await page.evaluate(() => window.draftTest!.latencies);
    expect(latency).toBeLessThan(500);
    expect(wallMs).toBeLessThan(1000);
    const d = (await changes())[0] as TreadlingDraft;
    expect(d.threading).toHaveLength(1024);
    expect(d.tieup[0]).toEqual([1, 2, 3]);
    // The drawdown redrew: end 3 of pick 1 is up now.
    expect(await filled('drawdown', 2, 0)).toBe(true);
  });
});

describe('colour editor', () => {
  let page: Page;
  const pageErrors: string[] = [];
  beforeAll(async () => {
    page = await harness.browser.newPage({ viewport: { width: 320, height: 1100 } });
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && pageErrors.push(m.text()));
    await page.goto(new URL('/test/studio/pages/colour-editor.html', harness.url).href);
    await page.waitForFunction(() => 'colourEditorPage' in window, null, { timeout: 30000 });
  });
  afterAll(async () => {
    await page?.close();
  });

  const last = () => page.evaluate(() => (window as unknown as { colourEditorPage: ColourEditorPage }).colourEditorPage.changes.at(-1) ?? null) as Promise<Colourways | null>;
  const counts = () => page.evaluate(() => {
    const p = (window as unknown as { colourEditorPage: ColourEditorPage }).colourEditorPage;
    return { changes: p.changes.length, errors: [...p.errors] };
  });
  const warp = (selector: string) => page.locator(`[data-colour-plan="warp"] ${selector}`);
  const weft = (selector: string) => page.locator(`[data-colour-plan="weft"] ${selector}`);
  const rows = (side: 'warp' | 'weft') => page.locator(`[data-colour-plan="${side}"] [data-stripe]`);

  it('shows the tartan: its half sett, 24 stripes and 210 threads a repeat', async () => {
    expect(await warp('input[data-field="sett"]').inputValue()).toBe(TARTAN_SETT);
    expect(await weft('input[data-field="sett"]').inputValue()).toBe(TARTAN_SETT);
    expect(await rows('warp').count()).toBe(presets.tartan.warpColours!.length);
    expect(await page.textContent('[data-total="warp"]')).toBe('210 threads a repeat');
    expect(await warp('[data-stripe="1"] input[data-field="hex"]').inputValue()).toBe('#101012');
    expect(await page.inputValue('select[data-field="colourway"]')).toBe('0');
    // The palette: the plan's three colours (navy is also the base), labelled with their letters.
    expect(await page.locator('[data-palette] [data-colour]').allTextContents()).toEqual(['B', 'K', 'G']);
    expect(await page.isDisabled('button[data-action="delete"]')).toBe(true);
  });

  it('hands onChange the plan with a stripe\'s new colour and count', async () => {
    await warp('[data-stripe="1"] input[data-field="colour"]').fill('#ff0000');
    let cw = (await last())!;
    const expected = presets.tartan.warpColours!.map((s) => ({ ...s }));
    expected[1].diffuse = '#ff0000';
    expect(cw.list[0].warpColours).toEqual(expected);
    expect(cw.list[0].weftColours).toEqual(presets.tartan.weftColours);
    expect(await warp('[data-stripe="1"] input[data-field="hex"]').inputValue()).toBe('#ff0000');

    await warp('[data-stripe="1"] input[data-field="count"]').fill('5');
    await warp('[data-stripe="1"] input[data-field="count"]').press('Enter');
    cw = (await last())!;
    expected[1].count = 5;
    expect(cw.list[0].warpColours).toEqual(expected);
    expect(await page.textContent('[data-total="warp"]')).toBe('213 threads a repeat');

    await warp('[data-stripe="2"] input[data-field="hex"]').fill('0f0');
    await warp('[data-stripe="2"] input[data-field="hex"]').press('Enter');
    expect((await last())!.list[0].warpColours[2].diffuse).toBe('#00ff00');
  });

  it('refuses a bad count with a message naming the stripe, and keeps the plan', async () => {
    const before = await counts();
    const plan = (await last())!.list[0].warpColours;
    await warp('[data-stripe="0"] input[data-field="count"]').fill('0');
    await warp('[data-stripe="0"] input[data-field="count"]').press('Enter');
    const after = await counts();
    expect(after.changes).toBe(before.changes);
    expect(after.errors.at(-1)).toBe('Warp stripe 1 count: 0 is not a whole number of threads in [1, 4096]');
    expect(await warp('[data-stripe="0"] input[data-field="count"]').getAttribute('aria-invalid')).toBe('true');
    expect((await last())!.list[0].warpColours).toEqual(plan);
  });

  it('applies a typed sett, and refuses a bad one leaving the plan as it was', async () => {
    const sett = warp('input[data-field="sett"]');
    await sett.fill('K4 R24 K24 Y4');
    await sett.press('Enter');
    const plan = (await last())!.list[0].warpColours;
    expect(plan.map((s) => s.count)).toEqual([4, 24, 24, 4]);
    expect(plan[0].diffuse).toBe('#101012'); // the plan's own black is K
    expect(plan[0].diffuse).toBe(plan[2].diffuse);
    expect(await rows('warp').count()).toBe(4);
    expect(await page.textContent('[data-total="warp"]')).toBe('56 threads a repeat');

    const before = await counts();
    await sett.fill('K4 Q2');
    await sett.press('Enter');
    const after = await counts();
    expect(after.changes).toBe(before.changes);
    expect(after.errors.at(-1)).toMatch(/^Warp sett: "Q" in "Q2" is not in the palette \(/);
    expect(await rows('warp').count()).toBe(4);
    expect(await sett.inputValue()).toBe('K4 Q2'); // kept, to be corrected
    expect(await sett.getAttribute('aria-invalid')).toBe('true');
  });

  it('moves, removes and adds stripes, and colours the selected one from the palette', async () => {
    await warp('[data-stripe="0"] button[data-action="down"]').click();
    expect((await last())!.list[0].warpColours.map((s) => s.count)).toEqual([24, 4, 24, 4]);
    await warp('[data-stripe="3"] button[data-action="remove"]').click();
    expect((await last())!.list[0].warpColours.map((s) => s.count)).toEqual([24, 4, 24]);
    await warp('button[data-action="add-stripe"]').click(); // after the selected stripe (the last)
    let plan = (await last())!.list[0].warpColours;
    expect(plan.at(-1)).toEqual({ count: 4, diffuse: presets.tartan.warpDiffuse });
    // Select stripe 1 (a click in its row), then a palette colour.
    await warp('[data-stripe="0"] input[data-field="count"]').click();
    await page.locator('[data-palette] [data-colour="#1f4a33"]').click();
    plan = (await last())!.list[0].warpColours;
    expect(plan[0]).toEqual({ count: 24, diffuse: '#1f4a33' });
  });

  it('duplicates the colourway, renames it, and switches between them', async () => {
    await page.click('button[data-action="duplicate"]');
    let cw = (await last())!;
    expect(cw.list.map((c) => c.name)).toEqual(['Black Watch', 'Black Watch copy']);
    expect(cw.active).toBe(1);
    expect(cw.list[1].warpColours).toEqual(cw.list[0].warpColours);
    expect(await page.inputValue('select[data-field="colourway"]')).toBe('1');

    // Edit the copy's weft; the original keeps its own.
    await weft('input[data-field="sett"]').fill('W8 K8');
    await weft('input[data-field="sett"]').press('Enter');
    cw = (await last())!;
    expect(cw.list[1].weftColours.map((s) => s.count)).toEqual([8, 8]);
    expect(cw.list[0].weftColours).toEqual(presets.tartan.weftColours);

    await page.click('button[data-action="rename"]');
    await page.fill('input[data-field="colourway-name"]', 'Dress');
    await page.press('input[data-field="colourway-name"]', 'Enter');
    expect((await last())!.list.map((c) => c.name)).toEqual(['Black Watch', 'Dress']);
    expect(await page.isVisible('select[data-field="colourway"]')).toBe(true);

    // A name another colourway has: refused, the name field stays open to correct it.
    const before = await counts();
    await page.click('button[data-action="rename"]');
    await page.fill('input[data-field="colourway-name"]', 'black watch');
    await page.press('input[data-field="colourway-name"]', 'Enter');
    expect((await counts()).errors.at(-1)).toBe('colourway name: "black watch" is already the name of another colourway');
    expect((await counts()).changes).toBe(before.changes);
    await page.press('input[data-field="colourway-name"]', 'Escape');

    await page.selectOption('select[data-field="colourway"]', '0');
    cw = (await last())!;
    expect(cw.active).toBe(0);
    expect(await weft('input[data-field="sett"]').inputValue()).toBe(TARTAN_SETT);
    await page.selectOption('select[data-field="colourway"]', '1');
    expect(await weft('input[data-field="sett"]').inputValue()).toBe('W8 K8');
    expect(await rows('weft').count()).toBe(2);
    expect(await page.isDisabled('button[data-action="delete"]')).toBe(false);

    await page.screenshot({ path: '/tmp/colour-editor.png', fullPage: true });
  });

  it('refuses colourways set() cannot show, without onChange, and disposes of itself', async () => {
    const before = await counts();
    const r = await page.evaluate(() => {
      const p = (window as unknown as { colourEditorPage: ColourEditorPage }).colourEditorPage;
      p.editor.set({ list: [], active: 0 });
      const stillShown = document.querySelectorAll('[data-colour-plan="weft"] [data-stripe]').length;
      p.editor.set(p.initial);
      const reset = (document.querySelector('[data-colour-plan="warp"] [data-field="sett"]') as HTMLInputElement).value;
      p.editor.dispose();
      return { stillShown, reset, left: document.querySelectorAll('[data-colour-editor]').length };
    });
    expect(r).toEqual({ stillShown: 2, reset: TARTAN_SETT, left: 0 });
    const after = await counts();
    expect(after.changes).toBe(before.changes);
    expect(after.errors.slice(before.errors.length)).toEqual(['colourways: the list is empty; a fabric needs one colourway']);
    expect(pageErrors).toEqual([]);
  });
});

describe('cloth in the browser', () => {
  let page: Page;
  const pageErrors: string[] = [];
  beforeAll(async () => {
    page = await harness.browser.newPage({ viewport: { width: W, height: H } });
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && pageErrors.push(m.text()));
    await page.goto(new URL(`/test/studio/pages/cloth.html?w=${W}&h=${H}`, harness.url).href);
    await page.waitForFunction(() => {
      const p = (window as unknown as { clothPage?: ClothPage }).clothPage;
      return !!p && p.frames() > 2;
    }, null, { timeout: 60000 });
  });
  afterAll(async () => {
    await page?.close();
  });

  const state = () =>
    page.evaluate(() => {
      const p = (window as unknown as { clothPage: ClothPage }).clothPage;
      return { moving: p.controller.moving, threaded: p.controller.threaded, frames: p.controller.frames, stepMs: p.controller.stepMs, updateMs: p.updateMs(), orbit: p.orbit.enabled, dragging: p.interaction.dragging };
    });
  const positions = () => page.evaluate(() => (window as unknown as { clothPage: ClothPage }).clothPage.positions());
  const shot = async (name: string): Promise<RgbaImage> => {
    const png = await page.screenshot({ clip: { x: 0, y: 0, width: W, height: H } });
    writeFileSync(`/tmp/cloth-${name}.png`, png);
    return decodePng(png);
  };
  /** Pixels whose colour differs by more than 24 (of 255) in some channel. */
  const changed = (a: RgbaImage, b: RgbaImage) => {
    let n = 0;
    for (let i = 0; i < a.data.length; i += 4) {
      if (Math.max(Math.abs(a.data[i] - b.data[i]), Math.abs(a.data[i + 1] - b.data[i + 1]), Math.abs(a.data[i + 2] - b.data[i + 2])) > 24) n++;
    }
    return n;
  };

  it('leaves the orbit alone on a press beside the cloth', async () => {
    await page.mouse.move(8, 8);
    await page.mouse.down();
    expect((await state()).orbit).toBe(true);
    expect((await state()).dragging).toBe(false);
    await page.mouse.up();
    expect((await state()).moving).toBe(false);
  });

  it('drags the cloth up, lets it fall back and stop', async () => {
    const before = await state();
    expect(before.threaded).toBe(true);
    expect(before.moving).toBe(false);
    const rest = await positions();
    const restShot = await shot('rest');

    // A point on the front of the cloth, a little above the hem (row 12 of the grid, the middle).
    const [x, y] = await page.evaluate(() => {
      const p = (window as unknown as { clothPage: ClothPage }).clothPage;
      return p.vertexOnScreen(12 * p.grid.nu + Math.floor(p.grid.nu / 2));
    });
    await page.mouse.move(x, y);
    await page.mouse.down();
    const grabbed = await state();
    expect(grabbed.dragging).toBe(true);
    expect(grabbed.orbit).toBe(false);
    for (let k = 1; k <= 10; k++) {
      await page.mouse.move(x, y - 6 * k);
      await page.waitForTimeout(50);
    }
    // Wait for the cloth to have followed (the worker's frames reach the geometry).
    await page.waitForFunction((f0) => (window as unknown as { clothPage: ClothPage }).clothPage.controller.frames > f0 + 5, before.frames, { timeout: 20000, polling: 50 });
    await page.waitForTimeout(500);
    const dragged = await positions();
    let moved = 0;
    for (let k = 0; k < rest.length; k += 3) moved = Math.max(moved, Math.hypot(dragged[k] - rest[k], dragged[k + 1] - rest[k + 1], dragged[k + 2] - rest[k + 2]));
    expect(moved).toBeGreaterThan(0.05);
    expect((await state()).moving).toBe(true);
    const dragShot = await shot('drag');
    expect(changed(restShot, dragShot)).toBeGreaterThan(200);

    await page.mouse.up();
    const released = await state();
    expect(released.dragging).toBe(false);
    expect(released.orbit).toBe(true);
    await page.waitForFunction(() => !(window as unknown as { clothPage: ClothPage }).clothPage.controller.moving, null, { timeout: 30000, polling: 100 });
    const after = await positions();
    let mean = 0;
    for (let k = 0; k < rest.length; k += 3) mean += Math.hypot(after[k] - rest[k], after[k + 1] - rest[k + 1], after[k + 2] - rest[k + 2]);
    mean /= rest.length / 3;
    expect(mean).toBeLessThan(0.04); // back over the box, near its drape
    await shot('after');
    const end = await state();
    console.log(
      `cloth in the browser: worker step ${end.stepMs.toFixed(1)} ms, ${end.frames} frames applied at ${end.updateMs.toFixed(2)} ms each on the main thread; ` +
        `back within ${(100 * mean).toFixed(1)} cm of the drape on average`,
    );
    expect(pageErrors).toEqual([]);
  });
});
