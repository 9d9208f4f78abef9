// The draft editor (src/studio/draft/) in a real browser, on its own test page
// (test/studio/pages/draft-editor.html, a 2/2 twill): a click on a tie-up or threading cell
// changes the drawdown and reports the new draft through onChange; the keyboard cursor toggles a
// cell; a drag paints a drawdown; the sizes resize and a bad size is one message naming the
// field; a four-part draft's drawdown refuses a click with a reason; a 1024-end draft renders
// and takes an edit well under a second.
import { afterAll, beforeAll, beforeEach, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng } from '../../src/cli/image.ts';
import { draftPattern, twillDraft, type Draft, type TreadlingDraft } from '../../src/model/index.ts';

type Part = 'threading' | 'tieup' | 'treadling' | 'liftplan' | 'drawdown' | 'swatch';

describe('draft editor', () => {
  let harness: Harness;
  let page: Page;
  const pageErrors: string[] = [];

  beforeAll(async () => {
    harness = await startHarness();
    page = await harness.browser.newPage({ viewport: { width: 1000, height: 700 } });
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    await page.goto(new URL('/test/studio/pages/draft-editor.html', harness.url).href);
    await page.waitForFunction(() => window.draftTest !== undefined, null, { timeout: 30000 });
  });
  afterAll(async () => {
    await page?.close();
    await harness?.close();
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
