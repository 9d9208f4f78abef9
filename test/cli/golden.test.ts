import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { encodePng, type RgbaImage } from '../../src/cli/image.ts';
import { expectMatchesGolden } from '../helpers/golden.ts';

function solid(rgb: [number, number, number], size = 20): RgbaImage {
  const data = new Uint8Array(size * size * 4);
  for (let i = 0; i < data.length; i += 4) data.set([...rgb, 255], i);
  return { width: size, height: size, data };
}

describe('expectMatchesGolden', () => {
  const dirs = () => {
    const root = mkdtempSync(join(tmpdir(), 'weft-golden-'));
    return { goldenDir: join(root, 'goldens'), outputDir: join(root, 'out') };
  };

  it('fails on a missing golden, telling the user to run make bless', () => {
    const d = dirs();
    expect(() => expectMatchesGolden('missing', encodePng(solid([1, 2, 3])), { ...d, bless: false })).toThrow(/make bless/);
    expect(existsSync(join(d.outputDir, 'missing.actual.png'))).toBe(true);
  });

  it('blesses, then matches, then reports a mismatch with files and numbers', () => {
    const d = dirs();
    const png = encodePng(solid([10, 20, 30]));
    expect(expectMatchesGolden('a/b', png, { ...d, bless: true }).blessed).toBe(true);
    expect(readFileSync(join(d.goldenDir, 'a/b.png')).equals(png)).toBe(true);
    expect(expectMatchesGolden('a/b', png, { ...d, bless: false }).pass).toBe(true);

    const other = encodePng(solid([200, 20, 30]));
    expect(() => expectMatchesGolden('a/b', other, { ...d, bless: false })).toThrow(
      /400 of 400 pixels \(100\.000 %\) differ by more than threshold 0\.1; at most 0\.500 % may/,
    );
    expect(existsSync(join(d.outputDir, 'a/b.actual.png'))).toBe(true);
    expect(existsSync(join(d.outputDir, 'a/b.diff.png'))).toBe(true);

    // Passing again clears the stale outputs.
    expectMatchesGolden('a/b', png, { ...d, bless: false });
    expect(existsSync(join(d.outputDir, 'a/b.diff.png'))).toBe(false);
  });

  it('rejects names that escape the golden folder', () => {
    expect(() => expectMatchesGolden('../x', encodePng(solid([0, 0, 0])), { ...dirs(), bless: true })).toThrow(/golden name/);
  });
});
