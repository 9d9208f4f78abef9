// GPU faults in the render page: a lost WebGL context brings the same fabric back (the material's
// data textures upload again after a restore; a render that lost its context waits and renders
// again, or fails with a clear message when the context stays lost); a shader that fails to
// compile is reported with the driver's log and drawn in a simpler mode; a GPU without float
// render targets, without linear float filtering or with a small MAX_TEXTURE_SIZE gets each
// path's documented fallback (src/cli/page/faults.ts stages them).
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng } from '../../src/cli/image.ts';
import { presets } from '../../src/model/index.ts';
import type { FabricRenderParams } from '../../src/cli/page/api.ts';

const SIZE = 24;

/** The largest per-channel difference of two PNGs (base64) of one size. */
function maxDifference(a: string, b: string): number {
  const x = decodePng(Buffer.from(a, 'base64'));
  const y = decodePng(Buffer.from(b, 'base64'));
  expect([x.width, x.height]).toEqual([y.width, y.height]);
  let max = 0;
  for (let i = 0; i < x.data.length; i++) max = Math.max(max, Math.abs(x.data[i]! - y.data[i]!));
  return max;
}

/** Makes the next draw call on the page's context lose it (WEBGL_lose_context), and restores it `restoreAfterMs` later (never when null). */
async function loseInNextDraw(harness: Harness, restoreAfterMs: number | null): Promise<void> {
  await harness.page.evaluate((restoreAfter) => {
    const canvas = document.querySelector('canvas')!;
    const gl = canvas.getContext('webgl2')!;
    const lose = gl.getExtension('WEBGL_lose_context')!;
    (window as unknown as { weftTestLose: WEBGL_lose_context }).weftTestLose = lose;
    const own = gl as unknown as { drawElements?: unknown; drawArrays?: unknown };
    const loseNow = () => {
      delete own.drawElements;
      delete own.drawArrays;
      lose.loseContext();
    };
    own.drawElements = (...a: Parameters<WebGL2RenderingContext['drawElements']>) => (loseNow(), gl.drawElements(...a));
    own.drawArrays = (...a: Parameters<WebGL2RenderingContext['drawArrays']>) => (loseNow(), gl.drawArrays(...a));
    if (restoreAfter !== null) canvas.addEventListener('webglcontextlost', () => setTimeout(() => lose.restoreContext(), restoreAfter), { once: true });
  }, restoreAfterMs);
}

describe('GPU faults', () => {
  let harness: Harness;
  beforeAll(async () => {
    harness = await startHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  const fabricRender = (aaMode: FabricRenderParams['aaMode']) => ({
    width: SIZE,
    height: SIZE,
    scene: 'fabric',
    toneMapping: 'neutral' as const,
    params: { fabric: presets.denim, scene: 'plane', distance: 'near', aaMode, environment: false } satisfies FabricRenderParams,
  });

  it('draws the same fabric after a lost context is restored: the weave, its tables, the thread colours, the baked statistics and the wash upload again', async () => {
    // The analytic mode reads the summed-area table and the crimp ends, the baked mode its statistics; both the weave, the thread colours and the wash.
    const results = await harness.page.evaluate((fabric) => window.weftFaults!.restoreRoundTrip(fabric, ['analytic', 'baked'], 32), presets.gingham);
    for (const r of results) {
      expect(r.sameTextures).toBe(true);
      let spread = 0;
      let diff = 0;
      for (let i = 0; i < r.before.length; i++) {
        diff = Math.max(diff, Math.abs(r.before[i]! - r.after[i]!));
        spread = Math.max(spread, Math.abs(r.before[i]! - r.before[i % 4]!));
      }
      expect(spread).toBeGreaterThan(20); // a picture, not a cleared canvas
      expect(diff).toBeLessThanOrEqual(1);
    }
    expect(harness.errors).toEqual([]);
  });

  it('a render that loses its context waits for the restore and renders the same image again', async () => {
    const reference = await harness.render(fabricRender('none'));
    await loseInNextDraw(harness, 100);
    const again = await harness.render(fabricRender('none'));
    expect(maxDifference(again.png, reference.png)).toBeLessThanOrEqual(1);
    expect(harness.errors).toEqual([]);
  });

  it('a render whose context stays lost fails with a clear error, and the page renders again once it is back', async () => {
    await harness.page.evaluate(() => (window.weftContextRestoreWaitMs = 300));
    await loseInNextDraw(harness, null);
    await expect(harness.render(fabricRender('none'))).rejects.toThrow(/the WebGL context was lost during the render \(it did not come back within 300 ms\)/);
    await harness.page.evaluate(() => {
      delete window.weftContextRestoreWaitMs;
      const canvas = document.querySelector('canvas')!;
      const back = new Promise((resolve) => canvas.addEventListener('webglcontextrestored', () => setTimeout(resolve, 0), { once: true }));
      (window as unknown as { weftTestLose: WEBGL_lose_context }).weftTestLose.restoreContext();
      return back;
    });
    const r = await harness.render(fabricRender('none'));
    expect(r.nanCount).toBe(0);
    harness.errors.length = 0; // the failed render's own report
  });

  it("a fabric shader that fails to compile is reported once with the driver's log, and the render shows the seed's lod mode instead of a blank", async () => {
    const lod = await harness.render(fabricRender('lod'));
    // The analytic mode's fragment shader gets a syntax error (and its own program key, so no
    // program compiled before is reused).
    // A string, so that the page's own module loader imports the material (the page's instance of it).
    await harness.page.evaluate(`(async () => {
      const { WovenFabricMaterial } = await import('/src/three/WovenFabricMaterial.ts');
      const proto = WovenFabricMaterial.prototype;
      const { onBeforeCompile, customProgramCacheKey } = proto;
      window.weftTestUnbreak = () => Object.assign(proto, { onBeforeCompile, customProgramCacheKey });
      proto.customProgramCacheKey = function () {
        return customProgramCacheKey.call(this) + (this.aaMode === 'analytic' ? ':broken' : '');
      };
      proto.onBeforeCompile = function (shader, renderer) {
        onBeforeCompile.call(this, shader, renderer);
        if (this.aaMode === 'analytic') shader.fragmentShader = shader.fragmentShader.replace('void main() {', 'void main() {\\n\\tweft_test_syntax_error;');
      };
    })()`);
    try {
      const r = await harness.render(fabricRender('analytic'));
      expect(maxDifference(r.png, lod.png)).toBeLessThanOrEqual(1);
      expect(harness.errors).toHaveLength(1);
      expect(harness.errors[0]).toMatch(/failed to compile or link on this GPU; WovenFabricMaterial \(weft-fabric-\d+:analytic:.*:broken\) falls back/);
      expect(harness.errors[0]).toMatch(/fragment shader: .*weft_test_syntax_error/);
      expect(harness.errors[0]).toMatch(/>\s*\d+: \tweft_test_syntax_error;/); // the source line, marked
    } finally {
      await harness.page.evaluate(() => (window as unknown as { weftTestUnbreak: () => void }).weftTestUnbreak());
      harness.errors.length = 0;
    }
  });

  describe('a GPU that lacks what a path needs', () => {
    it('without float or half-float render targets: the baked mode says so and draws the analytic mode, the scene goes without its environment map, the render page refuses with the reason', async () => {
      const r = await harness.page.evaluate((fabric) => window.weftFaults!.limitedGpu({ hideExtensions: ['EXT_color_buffer_float', 'EXT_color_buffer_half_float'], fabric, modes: ['baked'], size: 16, environment: true }), presets.denim);
      expect(r.floatRenderTargets).toBe(false);
      expect(r.draws).toEqual([expect.objectContaining({ asked: 'baked', drawn: 'analytic', bakedType: null })]);
      expect(r.draws[0]!.greySpread).toBeGreaterThan(10);
      expect(r.messages.filter((m) => m.startsWith('WovenFabricMaterial'))).toEqual([expect.stringMatching(/baked mode needs the WebGL2 extension EXT_color_buffer_float .* using the analytic mode instead/)]);
      expect(r.messages.filter((m) => m.startsWith('Weft:'))).toEqual([expect.stringMatching(/cannot render to half-float targets .* lit without its image-based environment/)]);
      expect(r.renderToPngError).toMatch(/EXT_color_buffer_float is not available on this WebGL2 context/);
      expect(r.glErrors).toEqual([]);
    });

    it('without OES_texture_float_linear: the baked mode bakes half floats', async () => {
      const r = await harness.page.evaluate((fabric) => window.weftFaults!.limitedGpu({ hideExtensions: ['OES_texture_float_linear'], fabric, modes: ['baked'], size: 16 }), presets.denim);
      expect(r.draws).toEqual([expect.objectContaining({ asked: 'baked', drawn: 'baked', bakedType: 1016 /* THREE.HalfFloatType */ })]);
      expect(r.draws[0]!.greySpread).toBeGreaterThan(10);
      expect(r.messages).toEqual([]);
      expect(r.glErrors).toEqual([]);
    });

    it('with a small MAX_TEXTURE_SIZE: a wash map over it is scaled to fit, and a summed-area table over it sends the analytic mode to the seed\'s', async () => {
      // 1024 stands for WebGL 2's least, 2048: a 512-pick repeat's weave table (2 x 512 rows) fits,
      // its summed-area table (2 x 512 + 1 rows) does not, as a 1024-pick one on such a GPU.
      const tall = { ...presets.denim, pattern: { rows: Array.from({ length: 512 }, (_, j) => presets.denim.pattern.rows[j % presets.denim.pattern.rows.length]!) } };
      const r = await harness.page.evaluate(
        (fabric) => window.weftFaults!.limitedGpu({ hideExtensions: [], maxTextureSize: 1024, fabric, modes: ['analytic', 'none'], washSize: { width: 2048, height: 1024 }, size: 16 }),
        tall,
      );
      expect(r.maxTextureSize).toBe(1024);
      expect(r.draws.map((d) => [d.asked, d.drawn, d.washBound])).toEqual([
        ['analytic', 'lod+prefilter', [1024, 512]],
        ['none', 'none', [1024, 512]],
      ]);
      for (const d of r.draws) expect(d.greySpread).toBeGreaterThan(10);
      expect(r.messages.filter((m) => /summed-area table, 4 x 1025 texels, over this GPU's MAX_TEXTURE_SIZE 1024; using the seed's 'lod\+prefilter' mode/.test(m))).toHaveLength(1);
      expect(r.messages.filter((m) => /wash map's 2048 x 1024 texels exceed this GPU's MAX_TEXTURE_SIZE 1024; drawing it from a copy scaled to 1024 x 512/.test(m))).toHaveLength(2);
      expect(r.messages, r.messages.join("\n")).toHaveLength(3);
      expect(r.glErrors).toEqual([]);
    });
  });
});
