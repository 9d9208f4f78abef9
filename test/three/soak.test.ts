// A long session in one page: material rebuilds (new material, render, dispose), preset switches
// and garment loads (src/cli/page/soak.ts) bring renderer.info's geometries, textures and programs
// back to where they were, and the JS heap after a garbage collection stays bounded: dispose()
// frees what the material made. The short version runs by default; WEFT_SOAK_LONG=1 runs ten
// times as many. One line of figures goes to stdout for the docs.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { CDPSession } from 'playwright-core';
import { startHarness, type Harness } from '../../src/cli/harness.ts';

const LONG = process.env.WEFT_SOAK_LONG === '1';
const COUNTS = LONG ? { materials: 10000, presetSwitches: 2000, garmentLoads: 500 } : { materials: 1000, presetSwitches: 200, garmentLoads: 50 };
/** Growth of the JS heap after a GC that counts as bounded: well under one material's share of a leak (the soak's ~1000 weave tables, SATs and bakes would be tens of MB). */
const HEAP_GROWTH_LIMIT = 4 * 1024 * 1024;
const SIZE = 16;

describe('a long session', () => {
  let harness: Harness;
  let cdp: CDPSession;
  beforeAll(async () => {
    harness = await startHarness();
    cdp = await harness.page.context().newCDPSession(harness.page);
  });
  afterAll(async () => {
    await cdp?.detach();
    await harness?.close();
  });

  /** The JS heap in use after a full garbage collection, bytes. */
  async function heapAfterGc(): Promise<number> {
    await cdp.send('HeapProfiler.collectGarbage');
    await cdp.send('HeapProfiler.collectGarbage');
    return (await cdp.send('Runtime.getHeapUsage')).usedSize;
  }

  it(`${COUNTS.materials} material rebuilds, ${COUNTS.presetSwitches} preset switches and ${COUNTS.garmentLoads} garment loads free what they allocate`, async () => {
    const before = await harness.page.evaluate((size) => window.weftSoak!.begin(size), SIZE);
    const heapBefore = await heapAfterGc();
    const run = await harness.page.evaluate((counts) => window.weftSoak!.run(counts), COUNTS);
    const after = await harness.page.evaluate(() => window.weftSoak!.snapshot());
    const heapAfter = await heapAfterGc();
    const mb = (b: number) => (b / (1024 * 1024)).toFixed(2);
    console.log(
      `soak: ${COUNTS.materials} material rebuilds, ${COUNTS.presetSwitches} preset switches, ${COUNTS.garmentLoads} garment loads (${run.rendered} renders of ${SIZE}x${SIZE}) in ${(run.ms / 1000).toFixed(1)} s; ` +
        `renderer.info geometries ${before.geometries} -> ${after.geometries}, textures ${before.textures} -> ${after.textures}, programs ${before.programs} -> ${after.programs}; ` +
        `JS heap after GC ${mb(heapBefore)} MB -> ${mb(heapAfter)} MB`,
    );
    expect(run.rendered).toBe(COUNTS.materials + COUNTS.presetSwitches + COUNTS.garmentLoads);
    expect(after).toEqual(before);
    expect(heapAfter - heapBefore).toBeLessThan(HEAP_GROWTH_LIMIT);
    const ended = await harness.page.evaluate(() => window.weftSoak!.end());
    expect(ended.textures).toBeLessThan(before.textures);
    expect(harness.errors).toEqual([]);
  }, LONG ? 1_800_000 : 120_000);
});
