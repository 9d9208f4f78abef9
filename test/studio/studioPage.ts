// The studio page under test: opened in the harness's Chromium at a given size, with every console
// error and warning collected, and the few actions the studio tests repeat (a canvas shot, a click
// on a draft cell, a download, a reload that waits for the studio).
import type { Page } from 'playwright-core';
import type { Harness } from '../../src/cli/harness.ts';
import { decodePng, type RgbaImage } from '../../src/cli/image.ts';
import type { StudioDocument } from '../../src/studio/document.ts';
import type { Studio } from '../../src/studio/studio.ts';
import type { Viewport } from '../../src/studio/viewport.ts';
import type { StudioPanel } from '../../src/studio/panel.ts';
import type { WovenFabricMaterial } from '../../src/three/WovenFabricMaterial.ts';
import type { WebGLRenderer } from 'three';

/** What main.ts puts on window for tests. */
export interface WeftStudioGlobal {
  studio: Studio & { doc: StudioDocument };
  viewport: Viewport;
  material: WovenFabricMaterial;
  renderer: WebGLRenderer;
  panel: StudioPanel;
  cloth: { moving: boolean } | null;
  testing: { hemPoint(): { x: number; y: number }; positionSum(): number };
}

declare global {
  interface Window {
    weftStudio: WeftStudioGlobal;
  }
}

export interface StudioHandle {
  /** Console errors and warnings and page errors since the page opened. */
  messages: string[];
  canvasShot(): Promise<RgbaImage>;
  partShot(part: string): Promise<RgbaImage>;
  programs(): Promise<number>;
  clickCell(part: string, col: number, row: number): Promise<void>;
  download(selector: string, timeout?: number): Promise<{ name: string; bytes: Buffer }>;
  documentJson(): Promise<string>;
  /** Reloads the page (no url) or opens `url`, and waits for the studio. */
  reload(url?: string): Promise<void>;
}

async function ready(page: Page): Promise<void> {
  await page.waitForFunction(() => window.weftStudio !== undefined && window.weftStudio.viewport.current !== null, null, { timeout: 90000 });
  await page.waitForTimeout(800);
}

/** The mean absolute difference of two same-size shots, 0..255. */
export function shotDifference(a: RgbaImage, b: RgbaImage): number {
  let sum = 0;
  for (let i = 0; i < a.data.length; i++) sum += Math.abs(a.data[i]! - b.data[i]!);
  return sum / a.data.length;
}

export async function studioPage(harness: Harness, size: { width: number; height: number }): Promise<{ page: Page; studio: StudioHandle }> {
  const page = await harness.browser.newPage({ viewport: size, acceptDownloads: true });
  page.setDefaultTimeout(120000);
  const messages: string[] = [];
  page.on('pageerror', (e) => messages.push(`page error: ${String(e)}`));
  page.on('console', (m) => (m.type() === 'error' || m.type() === 'warning') && messages.push(`${m.type()}: ${m.text()}`));
  await page.goto(new URL('/index.html', harness.url).href);
  await ready(page);
  // The frame-time readout changes from one moment to the next: kept out of the canvas shots.
  // Through the element's style (CSSOM), which the page's Content Security Policy allows, where
  // an added <style> element would need the policy to trust it.
  const hideReadout = () => page.evaluate(() => document.getElementById('frame-time')?.style.setProperty('visibility', 'hidden'));
  await hideReadout();
  // The studio draws on demand: wait until what changed has been drawn, and one frame more.
  const drawn = () =>
    page.waitForFunction(() => !window.weftStudio.viewport.drawPending, null, { timeout: 120000 }).then(() => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))));
  const shot = async (selector: string) => (await drawn(), decodePng(await page.screenshot({ clip: (await page.locator(selector).boundingBox())!, timeout: 120000 })));
  const handle: StudioHandle = {
    messages,
    canvasShot: () => shot('#view'),
    partShot: async (part) => decodePng(await page.locator(`[data-part="${part}"]`).screenshot({ timeout: 120000 })),
    programs: () => page.evaluate(() => window.weftStudio.renderer.info.programs!.length),
    async clickCell(part, col, row) {
      await page.locator(`[data-part="${part}"]`).scrollIntoViewIfNeeded();
      const p = await page.evaluate(([part, col, row]) => window.weftStudio.panel.draftEditor.cellCentre(part as never, col as number, row as number), [part, col, row] as const);
      await page.mouse.click(p.x, p.y);
      await page.waitForTimeout(300);
    },
    async download(selector, timeout = 60000) {
      const [download] = await Promise.all([page.waitForEvent('download', { timeout }), page.click(selector)]);
      const stream = await download.createReadStream();
      const chunks: Buffer[] = [];
      for await (const c of stream) chunks.push(c as Buffer);
      return { name: download.suggestedFilename(), bytes: Buffer.concat(chunks) };
    },
    documentJson: () => page.evaluate(() => JSON.stringify(window.weftStudio.studio.doc)),
    async reload(url) {
      if (url === undefined) await page.reload();
      else await page.goto(url);
      await ready(page);
      await hideReadout();
    },
  };
  return { page, studio: handle };
}
