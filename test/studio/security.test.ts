// The studio page against what it cannot trust, in one page under Vite: it loads no code, style,
// font or image from another origin and runs under its strict Content Security Policy with no
// violation; a WIF whose title and notes hold markup, in a file whose name is markup, shows as
// text and creates no element; and the GPU: a context lost while a new mode's program compiles
// comes back with the same fabric, and a program that fails to compile is reported with its log
// and drawn in a simpler mode instead of a blank view.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { imageStats } from '../../src/cli/image.ts';
import { shotDifference as difference, studioPage, type StudioHandle } from './studioPage.ts';

const MARKUP = '<img src=x onerror=alert(1)>';
const MARKUP_FILE_NAME = '<b>x</b>.wif';

/** A four-shaft twill WIF whose title, author and notes are MARKUP. */
const HOSTILE_WIF = [
  '[WIF]', 'Version=1.1', 'Date=December 22, 2026', 'Developers=weft@example.invalid', 'Source Program=test',
  '[CONTENTS]', 'WEAVING=true', 'WARP=true', 'WEFT=true', 'TEXT=true', 'NOTES=true', 'THREADING=true', 'TIEUP=true', 'TREADLING=true',
  '[TEXT]', `Title=${MARKUP}`, `Author=${MARKUP}`,
  '[NOTES]', `1=${MARKUP}`, `2=<script>alert(2)</script>`,
  '[WEAVING]', 'Shafts=4', 'Treadles=4', 'Rising Shed=true',
  '[WARP]', 'Threads=8', 'Color=1',
  '[WEFT]', 'Threads=8', 'Color=1',
  '[THREADING]', ...Array.from({ length: 8 }, (_, i) => `${i + 1}=${(i % 4) + 1}`),
  '[TIEUP]', '1=1,2', '2=2,3', '3=3,4', '4=4,1',
  '[TREADLING]', ...Array.from({ length: 8 }, (_, i) => `${i + 1}=${(i % 4) + 1}`),
  '',
].join('\n');


let harness: Harness;
beforeAll(async () => {
  harness = await startHarness();
});
afterAll(async () => {
  await harness?.close();
});

describe('the studio page', () => {
  let page: Page;
  let s: StudioHandle;
  /** Every request the page made after it loaded (what it loaded is in its resource timing). */
  const requests: string[] = [];
  const dialogs: string[] = [];
  beforeAll(async () => {
    ({ page, studio: s } = await studioPage(harness, { width: 640, height: 400 }));
    page.on('request', (r) => requests.push(r.url()));
    page.on('dialog', (d) => {
      dialogs.push(d.message());
      void d.dismiss();
    });
    // Violations from now on, as they happen (the load's are read from the reporting buffer).
    await page.evaluate(() => {
      const seen: string[] = ((window as unknown as { weftTestViolations: string[] }).weftTestViolations = []);
      document.addEventListener('securitypolicyviolation', (e) => seen.push(`${e.effectiveDirective} ${e.blockedURI}`));
    });
  });
  afterAll(async () => {
    await page?.close();
  });

  const violations = () => page.evaluate(() => (window as unknown as { weftTestViolations: string[] }).weftTestViolations);
  const select = async (mode: string) => {
    if (!(await page.isVisible('#aa'))) await page.click('#section-advanced summary');
    await page.selectOption('#aa', mode);
    await page.waitForTimeout(300);
  };

  it('loads from its own origin only, under a strict Content Security Policy, with no violation', async () => {
    const origin = new URL(harness.url).origin;
    const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
    const directives = new Map(csp!.split(';').map((d) => d.trim().split(/\s+/)).map(([name, ...sources]) => [name!, sources]));
    expect(directives.get('default-src')).toEqual(["'self'"]);
    expect(directives.get('script-src')).toEqual(["'self'"]);
    expect(directives.get('object-src')).toEqual(["'none'"]);
    expect(csp).not.toMatch(/unsafe-eval|unsafe-inline|https?:|\*/);
    // What the load fetched (scripts, styles, the bake worker, fonts, images), and any request since.
    const loaded = await page.evaluate(() => performance.getEntriesByType('resource').map((e) => e.name));
    expect(loaded.length).toBeGreaterThan(5);
    const buffered = await page.evaluate(
      () =>
        new Promise<string[]>((resolve) => {
          const seen: string[] = [];
          const observer = new ReportingObserver((reports) => {
            for (const r of reports) seen.push(JSON.stringify(r.body));
          }, { types: ['csp-violation'], buffered: true });
          observer.observe();
          setTimeout(() => (observer.disconnect(), resolve(seen)), 300);
        }),
    );
    expect(buffered).toEqual([]);
    expect(await violations()).toEqual([]);
    expect([...loaded, ...requests].filter((u) => new URL(u).origin !== origin && !/^(data|blob):/.test(u))).toEqual([]);
    expect(s.messages.filter((m) => /Refused to|Content Security Policy/i.test(m))).toEqual([]);
    expect(s.messages).toEqual([]);
  });

  it('shows the markup in a WIF and in its file name as text, creating no element from it', async () => {
    await page.evaluate(() => {
      const added: string[] = ((window as unknown as { weftTestAdded: string[] }).weftTestAdded = []);
      new MutationObserver((records) => {
        for (const r of records) for (const n of r.addedNodes) if (n instanceof Element) for (const e of [n, ...n.querySelectorAll('*')]) added.push(e.tagName);
      }).observe(document, { subtree: true, childList: true });
    });
    const scripts = await page.locator('script').count();
    await page.setInputFiles('#open-file', { name: MARKUP_FILE_NAME, mimeType: 'text/plain', buffer: Buffer.from(HOSTILE_WIF) });
    await expect.poll(() => page.inputValue('#fabric-name')).toBe(MARKUP);
    // A broken draft under the same name: the message names the file, as text.
    await page.setInputFiles('#open-file', { name: MARKUP_FILE_NAME, mimeType: 'text/plain', buffer: Buffer.from('[WIF]\nVersion=1.1\n[WEAVING]\nShafts=banana\n') });
    await expect.poll(() => page.textContent('#status')).toContain(MARKUP_FILE_NAME);
    await page.waitForTimeout(300);
    const added = await page.evaluate(() => (window as unknown as { weftTestAdded: string[] }).weftTestAdded);
    expect(added.filter((t) => ['IMG', 'B', 'SCRIPT'].includes(t))).toEqual([]);
    expect(await page.locator('img, b, [onerror]').count()).toBe(0);
    expect(await page.locator('script').count()).toBe(scripts);
    expect(await page.evaluate(() => document.body.innerText)).toContain(MARKUP); // the colourway's name, in text
    expect(dialogs).toEqual([]);
    expect(await violations()).toEqual([]);
    expect(s.messages).toEqual([]);
  });

  it('comes back with the same fabric when the context is lost while a new mode compiles', async () => {
    await select('none');
    const before = await s.canvasShot();
    // The next shader compile (the 'lod' mode's program, compiled at the next frame) loses the context.
    await page.evaluate(() => {
      const gl = window.weftStudio.renderer.getContext() as WebGL2RenderingContext & { compileShader: WebGL2RenderingContext['compileShader'] };
      const lose = gl.getExtension('WEBGL_lose_context')!;
      (window as unknown as { weftTestLose: WEBGL_lose_context }).weftTestLose = lose;
      gl.compileShader = (shader) => {
        delete (gl as Partial<typeof gl>).compileShader;
        lose.loseContext();
        gl.compileShader(shader);
      };
    });
    await select('lod');
    await expect.poll(() => page.isVisible('#notice')).toBe(true);
    await page.evaluate(() => (window as unknown as { weftTestLose: WEBGL_lose_context }).weftTestLose.restoreContext());
    await expect.poll(() => page.isVisible('#notice'), { timeout: 60000 }).toBe(false);
    expect(await page.evaluate(() => window.weftStudio.material.aaMode)).toBe('lod');
    expect(imageStats(await s.canvasShot()).stddev).toBeGreaterThan(10);
    await select('none');
    expect(difference(await s.canvasShot(), before)).toBeLessThan(1);
    expect(s.messages.filter((m) => !/CONTEXT_LOST|context lost/i.test(m))).toEqual([]);
    s.messages.length = 0;
  });

  it("reports a shader that fails to compile with the driver's log and draws the seed's lod mode instead", async () => {
    await select('lod');
    const lod = await s.canvasShot();
    await select('none');
    // The 'prefilter' mode's fragment shader gets a syntax error, and its own program key. A
    // string, so that the page's module loader imports the studio's instance of the material.
    await page.evaluate(`(async () => {
      const { WovenFabricMaterial } = await import('/src/three/WovenFabricMaterial.ts');
      const proto = WovenFabricMaterial.prototype;
      const { onBeforeCompile, customProgramCacheKey } = proto;
      window.weftTestUnbreak = () => Object.assign(proto, { onBeforeCompile, customProgramCacheKey });
      proto.customProgramCacheKey = function () {
        return customProgramCacheKey.call(this) + (this.aaMode === 'prefilter' ? ':broken' : '');
      };
      proto.onBeforeCompile = function (shader, renderer) {
        onBeforeCompile.call(this, shader, renderer);
        if (this.aaMode === 'prefilter') shader.fragmentShader = shader.fragmentShader.replace('void main() {', 'void main() {\\n\\tweft_test_syntax_error;');
      };
    })()`);
    try {
      await select('prefilter');
      await expect.poll(() => page.evaluate(() => window.weftStudio.material.aaMode)).toBe('lod');
      const shot = await s.canvasShot();
      expect(difference(shot, lod)).toBeLessThan(1);
      // The report, and Chromium's word on the one draw that found the failure with the broken program.
      const reports = s.messages.filter((m) => !/WebGL: INVALID_OPERATION: useProgram: program not valid/.test(m));
      expect(reports, s.messages.join('\n----\n')).toHaveLength(1);
      expect(s.messages.length).toBeLessThanOrEqual(2);
      expect(reports[0]).toMatch(/failed to compile or link on this GPU; WovenFabricMaterial \(weft-fabric-\d+:prefilter:.*:broken\) falls back/);
      expect(reports[0]).toMatch(/fragment shader: .*weft_test_syntax_error/);
    } finally {
      await page.evaluate(() => (window as unknown as { weftTestUnbreak: () => void }).weftTestUnbreak());
      s.messages.length = 0;
    }
  });

  it('the violation listeners see a violation (so their silence above means none)', async () => {
    await page.evaluate(() => {
      const img = document.createElement('img');
      img.src = 'https://example.invalid/pixel.png';
    });
    await expect.poll(violations).toEqual([expect.stringMatching(/^img-src https:\/\/example\.invalid/)]);
    s.messages.length = 0;
  });
});
