// The simulated drape in a real browser (test/studio/pages/cloth.html): the solver runs in its
// module Worker; the mouse grabs the front of the cloth and drags it up, which turns the orbit off,
// moves the vertices and changes the picture; let go, the cloth falls back and stops (`moving`
// turns false), and the orbit is back on. A press beside the cloth leaves the orbit alone.
// Screenshots are left in /tmp/cloth-{rest,drag,after}.png to look at.
import { writeFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng, type RgbaImage } from '../../src/cli/image.ts';
import type { ClothPage } from './pages/cloth.ts';

const W = 320;
const H = 200;

describe('cloth in the browser', () => {
  let harness: Harness;
  let page: Page;
  const pageErrors: string[] = [];
  beforeAll(async () => {
    harness = await startHarness({ viewport: { width: W, height: H } });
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
    await harness?.close();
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
