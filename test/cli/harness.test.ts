import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng, imageStats } from '../../src/cli/image.ts';

describe('render harness', () => {
  let harness: Harness;

  beforeAll(async () => {
    harness = await startHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('gets WebGL2 on SwiftShader with EXT_color_buffer_float', () => {
    expect(harness.info.renderer).toMatch(/SwiftShader/);
    expect(harness.info.extColorBufferFloat).toBe(true);
    expect(harness.url).toMatch(/^http:\/\/127\.0\.0\.1:\d+\/src\/cli\/page\/index\.html$/);
  });

  it('renders the demo sphere at 64x64: a real image, no NaN, no page errors', async () => {
    const r = await harness.renderDemo({ width: 64, height: 64 });
    const img = decodePng(r.pngBuffer);
    expect([img.width, img.height]).toEqual([64, 64]);
    const stats = imageStats(img);
    expect(stats.distinctColours).toBeGreaterThan(50);
    expect(stats.stddev).toBeGreaterThan(5);
    // The sphere covers a large, but not the whole, part of the frame.
    const covered = stats.nonBackgroundShare();
    expect(covered).toBeGreaterThan(0.3);
    expect(covered).toBeLessThan(0.7);
    expect(r.nanCount).toBe(0);
    expect(r.nonBackground?.share).toBeGreaterThan(0.3);
    expect(r.programs).toBeGreaterThan(0);
    expect(harness.errors).toEqual([]);
  });

  it('renders the same image twice (deterministic)', async () => {
    const a = await harness.renderDemo({ width: 48, height: 32 });
    const b = await harness.renderDemo({ width: 48, height: 32 });
    expect(Buffer.compare(decodePng(a.pngBuffer).data, decodePng(b.pngBuffer).data)).toBe(0);
  });

  it('counts NaN and infinite pixels in the float render', async () => {
    const bad = await harness.render({ width: 64, height: 16, scene: 'debug-nan' });
    // Left 31 columns NaN, right 31 columns +Inf, 2 finite columns in the middle.
    expect(bad.nanCount).toBe(62 * 16);
    const good = await harness.render({ width: 64, height: 16, scene: 'debug-nan', params: { finite: true } });
    expect(good.nanCount).toBe(0);
    expect(harness.errors).toEqual([]);
  });

  it('disposes scene programs after each render and never reloads the page', async () => {
    await harness.renderDemo({ width: 32, height: 32 });
    expect(await harness.page.evaluate(() => window.weft!.countPrograms())).toBe(0);
    expect(harness.pageLoads).toBe(1);
  });

  it('rejects an unknown page scene with a clear error', async () => {
    await expect(harness.render({ width: 16, height: 16, scene: 'nope' })).rejects.toThrow(/unknown page scene "nope"/);
  });
});

describe('harness lifecycle', () => {
  it('starts and closes repeatedly without leaking, and a cold dependency cache does not reload the page', async () => {
    const before = process.listenerCount('exit') + process.listenerCount('SIGINT') + process.listenerCount('SIGTERM');
    for (let i = 0; i < 2; i++) {
      // The first start re-bundles three as on a fresh clone.
      const h = await startHarness({ viewport: { width: 320, height: 240 }, forceOptimizeDeps: i === 0 });
      const r = await h.renderDemo({ width: 16, height: 16 });
      expect(r.nanCount).toBe(0);
      // Give a (hypothetical) optimizer-triggered reload time to arrive.
      await new Promise((resolve) => setTimeout(resolve, 500));
      expect(h.pageLoads).toBe(1);
      expect(h.errors).toEqual([]);
      await h.close();
      await h.close(); // idempotent
    }
    const after = process.listenerCount('exit') + process.listenerCount('SIGINT') + process.listenerCount('SIGTERM');
    expect(after).toBeLessThanOrEqual(before);
  });
});
