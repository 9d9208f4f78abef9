// The studio page as a user opens it: the denim drape draws, controls exist for every parameter,
// a preset change and a slider move apply, and a bad value is reported without losing the fabric.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng, imageStats } from '../../src/cli/image.ts';
import { numberParamKeys, colorParamKeys } from '../../src/model/index.ts';

describe('studio', () => {
  let harness: Harness;
  let page: Page;
  const errors: string[] = [];
  beforeAll(async () => {
    harness = await startHarness();
    page = await harness.browser.newPage({ viewport: { width: 800, height: 500 } });
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await page.goto(new URL('/index.html', harness.url).href);
    await page.waitForFunction(() => (window as unknown as { weftStudio?: unknown }).weftStudio !== undefined, null, { timeout: 60000 });
    await page.waitForTimeout(1500);
  });
  afterAll(async () => {
    await page?.close();
    await harness?.close();
  });

  it('shows the denim drape', async () => {
    expect(await page.inputValue('#preset')).toBe('denim');
    expect(await page.inputValue('#scene')).toBe('drape');
    const shot = decodePng(await page.locator('#view').screenshot());
    const stats = imageStats(shot);
    expect(stats.stddev).toBeGreaterThan(10);
    // Blue dominates where the cloth is: more pixels are clearly blue than clearly red.
    let blue = 0;
    let red = 0;
    for (let i = 0; i < shot.data.length; i += 4) {
      const [r, g, b] = [shot.data[i], shot.data[i + 1], shot.data[i + 2]];
      if (b > r + 15 && b > g + 5) blue++;
      if (r > b + 15) red++;
    }
    expect(blue).toBeGreaterThan(shot.width * shot.height * 0.05);
    expect(blue).toBeGreaterThan(red * 5);
    expect(errors).toEqual([]);
  });

  it('has a control for every parameter, generated from the schema', async () => {
    const n = await page.locator('#params label').count();
    expect(n).toBe(numberParamKeys.length + colorParamKeys.length);
  });

  it('applies a preset change and a typed value without compiling a new program', async () => {
    const programs = () => page.evaluate(() => (window as unknown as { weftStudio: { renderer: { info: { programs: unknown[] } } } }).weftStudio.renderer.info.programs.length);
    const before = await programs();
    await page.selectOption('#preset', 'redTwill');
    const noise = page.locator('#params label', { hasText: 'Per-yarn noise' }).locator('input[type=number]');
    await noise.fill('0.5');
    await noise.dispatchEvent('change');
    await page.waitForTimeout(500);
    const fabric = await page.evaluate(() => (window as unknown as { weftStudio: { material: { fabric: { noiseAmount: number; warpDiffuse: string } } } }).weftStudio.material.fabric);
    expect(fabric.noiseAmount).toBe(0.5);
    expect(fabric.warpDiffuse).toBe('#a3161c');
    expect(await programs()).toBe(before);
  });

  it('reports an out-of-range value and keeps the fabric', async () => {
    const f0 = page.locator('#params label', { hasText: 'Fresnel reflectance' }).locator('input[type=number]');
    await f0.fill('3');
    await f0.dispatchEvent('change');
    await expect.poll(() => page.textContent('#status')).toMatch(/fresnelF0: 3 is out of range \[0, 1\]/);
    const value = await page.evaluate(() => (window as unknown as { weftStudio: { material: { fabric: { fresnelF0: number } } } }).weftStudio.material.fabric.fresnelF0);
    expect(value).toBe(0.04);
    expect(errors).toEqual([]);
  });
});
