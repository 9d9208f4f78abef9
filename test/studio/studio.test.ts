// The studio page as a designer uses it, in headless Chromium: it loads with no console error or
// warning and shows the fabric; a tie-up, threading or colour-sequence edit changes the drawdown,
// the swatch and the viewport without a new shader program; undo and redo across five kinds of
// change; save to JSON and open it back, a malformed JSON or WIF refused with one message that the
// next good action clears; the WIF and PNG exports; a reload restores the fabric, scene and view
// from the URL and from local storage; a lost context comes back with the same picture; the cloth
// can be dragged and settles; the phone layout; the jeans, washes and garment files, with their
// errors; the baked mode's bake in a worker.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { REPO_ROOT, startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng, imageStats, type RgbaImage } from '../../src/cli/image.ts';
import { draftToFabric, readWif, expandSequence } from '../../src/model/index.ts';
import { reducePattern } from '../../src/model/wif/fabric.ts';
import { assertParams, BAKED_CHANNELS, bakeLevel0 } from '../../src/model/index.ts';
import { encodeWashPng } from '../../src/cli/washFile.ts';
import { jeansRegions } from '../../src/three/scenes/index.ts';
import { gltfQuad } from '../helpers/gltf.ts';
import { shotDifference as difference, studioPage, type StudioHandle } from './studioPage.ts';

/** Where the test leaves its screenshots to look at (ignored by git). */
const SHOTS = join(REPO_ROOT, 'test-output', 'studio');


// One Vite server and one Chromium for every page of the file.
let harness: Harness;
beforeAll(async () => {
  harness = await startHarness();
  mkdirSync(SHOTS, { recursive: true });
});
afterAll(async () => {
  await harness?.close();
});

describe('studio', () => {
  let page: Page;
  let s: StudioHandle;
  beforeAll(async () => {
    ({ page, studio: s } = await studioPage(harness, { width: 640, height: 400 }));
  });
  afterAll(async () => {
    await page?.close();
  });

  it('loads with no console error or warning and shows the denim drape', async () => {
    const shot = await s.canvasShot();
    writeFileSync(join(SHOTS, 'desktop.png'), await page.screenshot());
    expect(imageStats(shot).stddev).toBeGreaterThan(10);
    let blue = 0;
    let red = 0;
    for (let i = 0; i < shot.data.length; i += 4) {
      const [r, g, b] = [shot.data[i]!, shot.data[i + 1]!, shot.data[i + 2]!];
      if (b > r + 15 && b > g + 5) blue++;
      if (r > b + 15) red++;
    }
    expect(blue).toBeGreaterThan(shot.width * shot.height * 0.05);
    expect(blue).toBeGreaterThan(red * 5);
    expect(await page.inputValue('#fabric-name')).toBe('3/1 denim twill');
    expect(s.messages).toEqual([]);
  });

  it('re-weaves from a tie-up cell, a threading cell and a colour sequence, with no new program', async () => {
    // Close up, where a thread spans many pixels.
    await page.click('[data-distance="near"]');
    await page.waitForTimeout(500);
    const pattern = () => page.evaluate(() => JSON.stringify(window.weftStudio.material.fabric.pattern.rows));
    const before = { pattern: await pattern(), view: await s.canvasShot(), swatch: await s.partShot('swatch') };
    const programs = await s.programs(); // after frames of the close-up have drawn

    await s.clickCell('tieup', 0, 1);
    const afterTieup = { pattern: await pattern(), view: await s.canvasShot(), swatch: await s.partShot('swatch') };
    expect(afterTieup.pattern).not.toBe(before.pattern);
    expect(difference(afterTieup.swatch, before.swatch)).toBeGreaterThan(1);
    expect(difference(afterTieup.view, before.view)).toBeGreaterThan(2);

    await s.clickCell('threading', 1, 0);
    expect(await pattern()).not.toBe(afterTieup.pattern);
    const afterThreading = await s.canvasShot();
    const swatchThreading = await s.partShot('swatch');
    expect(difference(afterThreading, afterTieup.view)).toBeGreaterThan(2);
    expect(difference(swatchThreading, afterTieup.swatch)).toBeGreaterThan(1);

    const sett = page.locator('[data-colour-plan="warp"] [data-field="sett"]');
    await sett.fill('R4 W4');
    await sett.press('Enter');
    await expect.poll(() => page.evaluate(() => window.weftStudio.material.fabric.warpColours?.map((c) => c.count))).toEqual([4, 4]);
    const afterColours = await s.canvasShot();
    expect(difference(afterColours, afterThreading)).toBeGreaterThan(2);
    expect(difference(await s.partShot('swatch'), swatchThreading)).toBeGreaterThan(1);
    expect(await s.programs()).toBe(programs);
    expect(s.messages).toEqual([]);
  });

  it('undoes and redoes five changes of different kinds', async () => {
    const doc = () => page.evaluate(() => JSON.stringify({ ...window.weftStudio.studio.doc, view: null }));
    const states = [await doc()];
    // 1 the weave, 2 the yarn, 3 the light, 4 the density, 5 the fabric's name.
    await s.clickCell('tieup', 1, 2);
    states.push(await doc());
    const twist = page.locator('#yarn-params [data-param="fibreSlope"] input[type=number]');
    await page.locator('#section-yarn summary').click();
    await twist.fill('-0.5');
    await twist.dispatchEvent('change');
    states.push(await doc());
    await page.locator('#section-light summary').click();
    await page.selectOption('#lighting', 'daylight');
    states.push(await doc());
    await page.fill('#ends', '7');
    await page.dispatchEvent('#ends', 'change');
    states.push(await doc());
    await page.fill('#fabric-name', 'Test weave');
    await page.dispatchEvent('#fabric-name', 'change');
    states.push(await doc());
    expect(new Set(states).size).toBe(6);
    for (let k = 4; k >= 0; k--) {
      await page.click('#undo');
      expect(await doc(), `undo to state ${k}`).toBe(states[k]);
    }
    await page.keyboard.press('Control+Shift+Z');
    expect(await doc()).toBe(states[1]);
    for (let k = 2; k <= 5; k++) {
      await page.click('#redo');
      expect(await doc(), `redo to state ${k}`).toBe(states[k]);
    }
    expect(await page.isDisabled('#redo')).toBe(true);
    expect(JSON.parse(states[5]!).yarn.fibreSlope).toBe(-0.5);
    expect(JSON.parse(states[5]!).scene.lighting).toBe('daylight');
    expect(s.messages).toEqual([]);
  });

  it('saves the fabric as JSON and opens it back; a malformed JSON or WIF leaves the fabric and says why until the next good action', async () => {
    const fabric = () => page.evaluate(() => JSON.stringify(window.weftStudio.material.fabric));
    const saved = await s.download('#save');
    expect(saved.name).toBe('Test-weave.weft.json');
    const before = await fabric();
    // Open a different fabric first, then the saved one: the same fabric comes back.
    await page.selectOption('#preset', 'tartan');
    expect(await fabric()).not.toBe(before);
    await page.setInputFiles('#open-file', { name: 'mine.weft.json', mimeType: 'application/json', buffer: saved.bytes });
    await expect.poll(fabric).toBe(before);
    expect(await page.inputValue('#fabric-name')).toBe('Test weave');

    await page.setInputFiles('#open-file', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"version": 1, "name": ') });
    await expect.poll(() => page.textContent('#status')).toMatch(/^broken\.json: not JSON/);
    expect(await fabric()).toBe(before);
    const bad = JSON.parse(saved.bytes.toString('utf8'));
    bad.yarn.fresnelF0 = 3;
    bad.density.endsPerCm = -1;
    await page.setInputFiles('#open-file', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(bad)) });
    await expect.poll(() => page.textContent('#status')).toMatch(/^bad\.json: 2 problems: .*density\.endsPerCm.*yarn\.fresnelF0: 3 is out of range/);
    expect(await fabric()).toBe(before);
    await page.setInputFiles('#open-file', { name: 'cut.wif', mimeType: 'text/plain', buffer: Buffer.from('[WIF]\nVersion=1.1\n[CONTENTS]\nWEAVING=yes\n') });
    await expect.poll(() => page.textContent('#status')).toMatch(/^cut\.wif/);
    expect(await fabric()).toBe(before);
    await page.selectOption('#background', 'grey');
    expect(await page.textContent('#status')).toBe('');
    expect(s.messages).toEqual([]);
  });

  it('exports a WIF that reads back to the same fabric, and a PNG of the asked size showing the fabric', async () => {
    const fabric = await page.evaluate(() => window.weftStudio.material.fabric);
    await page.locator('#section-export summary').click();
    const wif = await s.download('#export-wif');
    expect(wif.name).toBe('Test-weave.wif');
    const draft = readWif(wif.bytes.toString('utf8'), wif.name);
    const back = draftToFabric(draft, fabric, 160, { endsPerCm: 1, picksPerCm: 1 }).params;
    expect(back.pattern).toEqual(reducePattern(fabric.pattern));
    const colours = (p: typeof fabric) => [expandSequence(p.warpColours, p.warpDiffuse, p.warpSpecular).diffuse, expandSequence(p.weftColours, p.weftDiffuse, p.weftSpecular).diffuse];
    expect(colours(back)).toEqual(colours(fabric));
    expect(back.threadsPerUnitU).toBeCloseTo(fabric.threadsPerUnitU, 6);

    await page.fill('#export-width', '240');
    await page.fill('#export-height', '150');
    const png = await s.download('#export-png', 240000);
    expect(png.name).toBe('Test-weave.png');
    const image = decodePng(png.bytes);
    expect([image.width, image.height]).toEqual([240, 150]);
    writeFileSync(join(SHOTS, 'export.png'), png.bytes);
    const view = imageStats(await s.canvasShot());
    const picture = imageStats(image);
    expect(picture.stddev).toBeGreaterThan(10);
    expect(Math.abs(picture.mean - view.mean)).toBeLessThan(25);
    expect(await page.textContent('#status')).toBe('saved a 240 x 150 picture'.replace(' x ', ' × '));
    expect(s.messages).toEqual([]);
  }, 300000);

  it('restores the fabric, scene and view after a reload, from the URL and from local storage', async () => {
    await page.selectOption('#scene', 'sphere');
    await page.click('[data-distance="mid"]');
    await page.evaluate(() => window.weftStudio.studio.persistNow());
    const kept = await s.documentJson();
    expect(page.url()).toMatch(/#f=w1\./);
    // From the link alone: local storage emptied first.
    await page.evaluate(() => localStorage.clear());
    await s.reload();
    expect(await s.documentJson()).toBe(kept);
    expect(await page.inputValue('#scene')).toBe('sphere');
    // Without the link: the document local storage kept (the studio writes what it opened).
    await page.evaluate(() => window.weftStudio.studio.persistNow());
    await s.reload(new URL('/index.html', harness.url).href);
    expect(await s.documentJson()).toBe(kept);
    const view = JSON.parse(kept).view;
    expect(view).not.toBeNull();
    const camera = await page.evaluate(() => window.weftStudio.viewport.view);
    for (let i = 0; i < 3; i++) expect(camera!.position[i]).toBeCloseTo(view.position[i], 4);
    expect(s.messages).toEqual([]);
  }, 300000);

  it('shows a notice when the WebGL context is lost and brings back the same picture when it returns', async () => {
    const before = await s.canvasShot();
    await page.evaluate(() => {
      const gl = window.weftStudio.renderer.getContext();
      (window as unknown as { lose: WEBGL_lose_context }).lose = gl.getExtension('WEBGL_lose_context')!;
      (window as unknown as { lose: WEBGL_lose_context }).lose.loseContext();
    });
    await expect.poll(() => page.isVisible('#notice')).toBe(true);
    expect(await page.textContent('#notice')).toMatch(/GPU has reset/);
    await page.evaluate(() => (window as unknown as { lose: WEBGL_lose_context }).lose.restoreContext());
    await expect.poll(() => page.isVisible('#notice'), { timeout: 60000 }).toBe(false);
    await page.waitForTimeout(1500);
    const after = await s.canvasShot();
    expect(difference(after, before)).toBeLessThan(1);
    expect(s.messages.filter((m) => !/CONTEXT_LOST|context lost/i.test(m))).toEqual([]);
    s.messages.length = 0;
  }, 300000);

  it('lets the user drag the draped cloth, which settles again', async () => {
    await page.selectOption('#scene', 'drape');
    await page.click('[data-distance="far"]');
    await page.waitForTimeout(500);
    const before = await s.canvasShot();
    const grab = await page.evaluate(() => window.weftStudio.testing.hemPoint());
    const positions = () => page.evaluate(() => window.weftStudio.testing.positionSum());
    const rest = await positions();
    await page.mouse.move(grab.x, grab.y);
    await page.mouse.down();
    for (let k = 1; k <= 8; k++) {
      await page.mouse.move(grab.x, grab.y - 12 * k);
      await page.waitForTimeout(60);
    }
    await page.waitForTimeout(400);
    expect(await page.evaluate(() => window.weftStudio.viewport.resolutionShare)).toBe(0.5);
    // While it moves, the readout gives the frame time and says the view is at half resolution.
    await expect.poll(() => page.textContent('#frame-time')).toMatch(/^\d+(\.\d)? ms \(\d+ fps\)( · moving: half resolution| · idle)?$/);
    const dragged = await positions();
    expect(Math.abs(dragged - rest)).toBeGreaterThan(0.05);
    const during = await s.canvasShot();
    await page.mouse.up();
    expect(difference(during, before)).toBeGreaterThan(0.5);
    await expect.poll(() => page.evaluate(() => window.weftStudio.cloth?.moving), { timeout: 60000, interval: 500 }).toBe(false);
    expect(await page.evaluate(() => window.weftStudio.viewport.resolutionShare)).toBe(1);
    expect(s.messages).toEqual([]);
  }, 300000);

  it('waves the cloth with Animate, and splits the view with the seed paper\'s method in one click', async () => {
    const positions = () => page.evaluate(() => window.weftStudio.testing.positionSum());
    const rest = await positions();
    await page.click('#animate');
    expect(await page.getAttribute('#animate', 'aria-pressed')).toBe('true');
    await expect.poll(async () => Math.abs((await positions()) - rest), { timeout: 60000, interval: 500 }).toBeGreaterThan(0.05);
    await page.click('#animate');
    expect(await page.evaluate(() => window.weftStudio.studio.doc.scene.animate)).toBe(false);
    await expect.poll(() => page.evaluate(() => window.weftStudio.cloth?.moving), { timeout: 60000, interval: 500 }).toBe(false);

    const single = await s.canvasShot();
    const programs = await s.programs();
    await page.click('#compare');
    expect(await page.isVisible('#compare-labels')).toBe(true);
    expect(await page.textContent('#compare-labels')).toMatch(/Seed paper: LOD \+ prefilter.*Weft: analytic/);
    const split = await s.canvasShot();
    await page.click('#compare');
    const again = await s.canvasShot();
    /** Mean absolute RGB difference over the left or right half (2 px off the seam), above the labels and the frame-time readout. */
    const half = (a: RgbaImage, b: RgbaImage, right: boolean) => {
      let sum = 0;
      let n = 0;
      for (let y = 0; y < a.height - 48; y++) {
        for (let x = right ? Math.ceil(a.width / 2) + 2 : 0; x < (right ? a.width : Math.floor(a.width / 2) - 2); x++) {
          const i = (y * a.width + x) * 4;
          for (let c = 0; c < 3; c++) sum += Math.abs(a.data[i + c]! - b.data[i + c]!);
          n += 3;
        }
      }
      return sum / n;
    };
    // The right half is Weft's view as before, within what two frames of the still view differ by;
    // the left half is the seed's, another program, and differs more.
    const noise = Math.max(half(again, single, true), half(again, single, false));
    expect(half(split, single, true)).toBeLessThan(noise + 0.5);
    expect(half(split, single, false)).toBeGreaterThan(half(split, single, true) + 0.5);
    expect(await s.programs()).toBeGreaterThan(programs);
    expect(await page.isVisible('#compare-labels')).toBe(false);
    expect(s.messages).toEqual([]);
  }, 300000);

  it('keeps the orbit above the floor', async () => {
    const box = (await page.locator('#view').boundingBox())!;
    const view = () => page.evaluate(() => window.weftStudio.viewport.view!);
    // From the bottom-left corner of the view (the floor, not the cloth), drag far up: the camera would swing under the floor.
    await page.mouse.move(box.x + 10, box.y + box.height - 10);
    await page.mouse.down();
    for (let k = 1; k <= 6; k++) await page.mouse.move(box.x + 10, box.y + box.height - 10 - 60 * k);
    await page.mouse.up();
    const v = await view();
    expect(v.position[1]).toBeGreaterThanOrEqual(v.target[1] - 1e-6);
    expect(v.position[1]).toBeGreaterThan(0);
    expect(s.messages).toEqual([]);
  }, 300000);

  it('lays out for a 390 x 844 phone: the canvas takes at least half the screen, no control overlaps another', async () => {
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(800);
    writeFileSync(join(SHOTS, 'phone.png'), await page.screenshot());
    // The panel scrolled through, a screenful at a time: each position's visible controls measured.
    const layout = await page.evaluate(() => {
      const panel = document.getElementById('panel')!;
      for (const d of panel.querySelectorAll('details')) d.open = true; // every section's controls
      const view = document.getElementById('view')!.getBoundingClientRect();
      const overlaps: string[] = [];
      const outside: string[] = [];
      let controls = 0;
      for (let top = 0; top < panel.scrollHeight; top += panel.clientHeight) {
      panel.scrollTop = top;
      const boxes: { what: string; r: DOMRect }[] = [];
      for (const el of document.querySelectorAll<HTMLElement>('button, input, select, canvas[data-part], summary')) {
        if (el.id === 'view' || el.hidden || el.closest('[hidden]')) continue;
        // The part of the control its scrolling containers show (the panel scrolls under the toolbar).
        let r = el.getBoundingClientRect();
        for (let p = el.parentElement; p; p = p.parentElement) {
          const style = getComputedStyle(p);
          if (style.overflowX === 'visible' && style.overflowY === 'visible') continue;
          const c = p.getBoundingClientRect();
          const left = Math.max(r.left, c.left);
          const top = Math.max(r.top, c.top);
          r = new DOMRect(left, top, Math.max(0, Math.min(r.right, c.right) - left), Math.max(0, Math.min(r.bottom, c.bottom) - top));
        }
        if (r.width === 0 || r.height === 0) continue;
        if (el.closest('details:not([open])') && el.tagName !== 'SUMMARY') continue;
        boxes.push({ what: el.id || el.dataset.part || el.dataset.action || el.textContent?.trim().slice(0, 20) || el.tagName, r });
      }
      for (let i = 0; i < boxes.length; i++) {
        for (let j = i + 1; j < boxes.length; j++) {
          const a = boxes[i]!.r;
          const b = boxes[j]!.r;
          const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
          const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
          if (w > 1 && h > 1) overlaps.push(`${boxes[i]!.what} / ${boxes[j]!.what}`);
        }
      }
      outside.push(...boxes.filter((b) => b.r.left < -1 || b.r.right > innerWidth + 1).map((b) => b.what));
      controls += boxes.length;
      }
      panel.scrollTop = 0;
      return { canvas: view.width * view.height, screen: innerWidth * innerHeight, overlaps: [...new Set(overlaps)], outside: [...new Set(outside)], controls };
    });
    expect(layout.canvas / layout.screen).toBeGreaterThanOrEqual(0.5);
    expect(layout.controls).toBeGreaterThan(40);
    expect(layout.overlaps).toEqual([]);
    expect(layout.outside).toEqual([]);
    expect(s.messages).toEqual([]);
  }, 300000);
});

describe('studio: garments, washes, the baked mode', () => {
  let page: Page;
  let s: StudioHandle;
  beforeAll(async () => {
    ({ page, studio: s } = await studioPage(harness, { width: 720, height: 400 }));
    await page.evaluate(() => localStorage.clear()); // a fresh visit: denim on the drape
    await s.reload(new URL('/index.html', harness.url).href);
  });
  afterAll(async () => {
    await page?.close();
  });

  type State = { scene: string; mode: string; seed: number; garment: string | null; washed: boolean; warp: string };
  const state = () =>
    page.evaluate((): State => {
      const w = window.weftStudio;
      const d = w.studio.doc;
      return { scene: d.scene.name, mode: d.wash.mode, seed: d.wash.seed, garment: w.studio.garment?.name ?? null, washed: w.material.wash !== null, warp: w.material.fabric.warpDiffuse };
    });
  const meanLuma = async () => imageStats(await s.canvasShot()).mean;
  const png = (width: number, height: number, value: (x: number) => number) =>
    encodeWashPng({ width, height, data: Float32Array.from({ length: width * height }, (_, i) => value(i % width)), bounds: { uMin: 0, uMax: 1, vMin: 0, vMax: 1 } });
  const jeans = jeansRegions().bounds;
  const jeansHeight = (w: number) => Math.round((w * (jeans.vMax - jeans.vMin)) / (jeans.uMax - jeans.uMin));

  it('offers the jeans and a procedural wash with a pattern number and a strength, which lighten them', async () => {
    expect(await page.locator('#scene option').evaluateAll((os) => os.map((o) => (o as HTMLOptionElement).value))).toEqual(['drape', 'sphere', 'plane', 'jeans']);
    await page.selectOption('#scene', 'jeans');
    await page.waitForTimeout(500);
    const plain = await meanLuma();
    await page.fill('#wash-seed', '7');
    await page.dispatchEvent('#wash-seed', 'change');
    await expect.poll(state, { timeout: 30000 }).toMatchObject({ scene: 'jeans', mode: 'seed', seed: 7, washed: true });
    const washed = await meanLuma();
    expect(washed).toBeGreaterThan(plain + 1);
    await page.locator('#wash-strength').fill('0');
    await page.waitForTimeout(300);
    expect(await meanLuma()).toBeLessThan(washed - 1);
    await page.locator('#wash-strength').fill('1');
    expect(await page.textContent('#status')).toBe('');
    await page.fill('#wash-seed', '-3');
    await page.dispatchEvent('#wash-seed', 'change');
    expect(await page.textContent('#status')).toBe('wash pattern number: "-3" is not a whole number from 0 up');
    expect(await page.inputValue('#wash-seed')).toBe('7');
    expect(s.messages).toEqual([]);
  }, 300000);

  it('reports a bad wash map file, keeping the fabric and the wash; a fitting one replaces the wash', async () => {
    const before = await state();
    await page.setInputFiles('#wash-file', { name: 'notes.png', mimeType: 'image/png', buffer: Buffer.from('not a picture') });
    await expect.poll(() => page.textContent('#status')).toMatch(/^notes\.png is not a PNG or JPEG image: it starts with 6e 6f 74/);
    expect(await state()).toEqual(before);
    await page.setInputFiles('#wash-file', { name: 'square.png', mimeType: 'image/png', buffer: png(8, 8, () => 0.5) });
    await expect.poll(() => page.textContent('#status')).toMatch(/^square\.png is 8 x 8 \(aspect 1\.000\), but the garment's uv range/);
    expect(await state()).toEqual(before);
    await page.setInputFiles('#wash-file', { name: 'ramp.png', mimeType: 'image/png', buffer: png(64, jeansHeight(64), (x) => x / 63) });
    await expect.poll(state).toMatchObject({ mode: 'file', washed: true, warp: before.warp });
    expect(await page.textContent('#status')).toBe('');
    await page.selectOption('#wash-mode', 'off');
    await expect.poll(state).toMatchObject({ mode: 'off', washed: false });
    expect(s.messages).toEqual([]);
  }, 300000);

  it('loads a garment file, keeps the previous one when the next has no uvs, and restores it after a reload', async () => {
    const quad = ['o quad', 'v -0.5 0 0', 'v 0.5 0 0', 'v 0.5 1 0', 'v -0.5 1 0', 'vt 0 0', 'vt 1 0', 'vt 1 1', 'vt 0 1', 'f 1/1 2/2 3/3', 'f 1/1 3/3 4/4'].join('\n');
    await page.setInputFiles('#garment-file', { name: 'quad.obj', mimeType: 'text/plain', buffer: Buffer.from(quad) });
    await expect.poll(state).toMatchObject({ scene: 'garment', garment: 'quad.obj' });
    expect(await page.inputValue('#scene')).toBe('garment');
    expect(await page.textContent('#scene option[value=garment]')).toBe('Your garment: quad.obj');
    await page.waitForTimeout(500);
    expect(imageStats(await s.canvasShot()).nonBackgroundShare()).toBeGreaterThan(0.1);
    const flat = quad.split('\n').filter((l) => !l.startsWith('vt')).join('\n').replace(/\/\d/g, '');
    await page.setInputFiles('#garment-file', { name: 'flat.obj', mimeType: 'text/plain', buffer: Buffer.from(flat) });
    await expect.poll(() => page.textContent('#status')).toBe('flat.obj has no texture coordinates (vt); Weft needs uvs along the warp');
    expect(await state()).toMatchObject({ scene: 'garment', garment: 'quad.obj' });
    // A .gltf whose buffer is a file beside it: alone it is refused, naming the file; chosen
    // together with its .bin it loads.
    const { json, bin } = gltfQuad({ uri: 'quad%20data.bin' });
    const gltf = { name: 'quad.gltf', mimeType: 'model/gltf+json', buffer: Buffer.from(JSON.stringify(json)) };
    await page.setInputFiles('#garment-file', gltf);
    await expect.poll(() => page.textContent('#status')).toBe('quad.gltf: buffer 0\'s file "quad data.bin" is missing; open it together with the .gltf');
    expect(await state()).toMatchObject({ scene: 'garment', garment: 'quad.obj' });
    await page.setInputFiles('#garment-file', [{ name: 'quad data.bin', mimeType: 'application/octet-stream', buffer: Buffer.from(bin) }, gltf]);
    await expect.poll(state).toMatchObject({ scene: 'garment', garment: 'quad.gltf' });
    expect(await page.textContent('#scene option[value=garment]')).toBe('Your garment: quad.gltf');
    // The garment is kept in IndexedDB: a reload shows it again.
    await page.evaluate(() => window.weftStudio.studio.persistNow());
    await s.reload();
    expect(await state()).toMatchObject({ scene: 'garment', garment: 'quad.gltf' });
    expect(await page.textContent('#status')).toBe('');
    await page.selectOption('#scene', 'drape');
    await expect.poll(state).toMatchObject({ scene: 'drape', garment: 'quad.gltf' });
    expect(s.messages).toEqual([]);
  }, 300000);

  it("bakes the baked mode's statistics in a worker: a yarn-geometry change keeps the old bake until the new one arrives", async () => {
    await page.locator('#section-advanced summary').click();
    await page.selectOption('#aa', 'baked');
    const r = await page.evaluate(async () => {
      const m = window.weftStudio.material;
      const sum = () => {
        const t = m.bakedTextures[0];
        if (!t) return null;
        const d = t.image.data as Float32Array;
        let total = 0;
        for (let i = 0; i < d.length; i++) total += d[i]!;
        return total;
      };
      const first = sum();
      const firstPending = m.bakePending;
      m.setFabric({ yarnCurvature: m.fabric.yarnCurvature * 0.5 });
      const pending = m.bakePending;
      const during = sum();
      await m.whenBaked();
      return { first, firstPending, pending, during, after: sum(), fabric: JSON.parse(JSON.stringify(m.fabric)) };
    });
    // The first bake is made at once; the change goes to the worker.
    expect(r.first).not.toBeNull();
    expect(r.firstPending).toBe(false);
    expect(r.pending).toBe(true);
    expect(r.during).toBe(r.first);
    // What arrives is the model's bake of the new parameters (texture 0: channels 0 to 3).
    const level = bakeLevel0(assertParams(r.fabric));
    let expected = 0;
    for (let i = 0; i < level.data.length / BAKED_CHANNELS; i++) {
      for (let c = 0; c < 4; c++) expected += level.data[i * BAKED_CHANNELS + c]!;
    }
    expect(r.after).not.toBe(r.first);
    expect(Math.abs(r.after! - expected) / expected).toBeLessThan(1e-5);
    await page.selectOption('#aa', 'analytic');
    expect(s.messages).toEqual([]);
  }, 300000);
});

describe('studio without WebGL 2', () => {
  it('says what it needs and what to try instead of a blank page', async () => {
    const page = await harness.browser.newPage({ viewport: { width: 640, height: 400 } });
    try {
      await page.addInitScript(() => {
        const get = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, kind: string, ...rest: unknown[]) {
          return kind === 'webgl2' ? null : (get as (...a: unknown[]) => RenderingContext | null).call(this, kind, ...rest);
        } as typeof get;
      });
      await page.goto(new URL('/index.html', harness.url).href);
      await expect.poll(() => page.textContent('body')).toMatch(/needs WebGL 2, which this browser or GPU does not offer\. Try a current Chrome, Firefox or Safari/);
      expect(await page.locator('.fatal').count()).toBe(1);
    } finally {
      await page.close();
    }
  });
});
