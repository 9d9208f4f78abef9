// The colour editor in a real browser (test/studio/pages/colour-editor.html, the tartan preset's
// colourway): a stripe's colour or count, a typed sett, the palette and the row buttons each hand
// onChange the right plan; a bad sett or count goes to onError and leaves the plan as it was;
// duplicate, rename and switching colourways show the right plans. Leaves a screenshot in
// /tmp/colour-editor.png for a look at the layout.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { presets } from '../../src/model/presets.ts';
import type { Colourways } from '../../src/studio/colourways.ts';
import type { ColourEditorPage } from './pages/colour-editor.ts';

const TARTAN_SETT = 'B/22 K2 B2 K2 B2 K16 G16 K2 G16 K16 B16 K2 B/4';

describe('colour editor', () => {
  let harness: Harness;
  let page: Page;
  const pageErrors: string[] = [];
  beforeAll(async () => {
    harness = await startHarness();
    page = await harness.browser.newPage({ viewport: { width: 320, height: 1100 } });
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && pageErrors.push(m.text()));
    await page.goto(new URL('/test/studio/pages/colour-editor.html', harness.url).href);
    await page.waitForFunction(() => 'colourEditorPage' in window, null, { timeout: 30000 });
  });
  afterAll(async () => {
    await page?.close();
    await harness?.close();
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
