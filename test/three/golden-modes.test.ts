// Golden images of every anti-aliasing mode on the plane scene (every distance in one image),
// plus the LOD debug views. Re-bless only with `make bless`, after looking at them.
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { startHarness, type Harness } from '../../src/cli/harness.ts';
import { decodePng, imageStats } from '../../src/cli/image.ts';
import { RENDER_TONE_MAPPING } from '../../src/cli/main.ts';
import { presets } from '../../src/model/index.ts';
import { aaModes } from '../../src/three/WovenFabricMaterial.ts';
import { expectMatchesGolden } from '../helpers/golden.ts';

describe('golden images of the anti-aliasing modes', () => {
  let harness: Harness;
  beforeAll(async () => {
    harness = await startHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  const cases = [
    ...aaModes.map((aaMode) => ({ name: `plane-denim-${aaMode.replace('+', '-')}`, aaMode, debugView: 'none' as const, coarse: false })),
    // The debug views on a weave 25 times coarser, so that the plane's foreground resolves the
    // yarns and the views show the whole ramp from yarn level to weave level.
    { name: 'plane-coarse-denim-lod-debug', aaMode: 'lod' as const, debugView: 'lod' as const, coarse: true },
    { name: 'plane-coarse-denim-analytic-debug', aaMode: 'analytic' as const, debugView: 'lod' as const, coarse: true },
  ];
  it.each(cases)('$name', async ({ name, aaMode, debugView, coarse }) => {
    const fabric = coarse ? { ...presets.denim, threadsPerUnitU: 36, threadsPerUnitV: 28 } : presets.denim;
    const r = await harness.render({
      width: 256,
      height: 144,
      scene: 'fabric',
      toneMapping: RENDER_TONE_MAPPING,
      params: { fabric, scene: 'plane', distance: 'near', aaMode, debugView },
    });
    expect(r.nanCount).toBe(0);
    expect(imageStats(decodePng(r.pngBuffer)).stddev).toBeGreaterThan(3);
    expect(harness.errors).toEqual([]);
    expectMatchesGolden(`modes/${name}`, r.pngBuffer);
  });
});
