/**
 * Golden-image assertions.
 *
 *   expectMatchesGolden('denim-drape-far', pngBuffer);
 *
 * Goldens live in test/goldens/<name>.png. With WEFT_BLESS=1 the image is
 * written as the golden (`make bless`) and the check passes. Otherwise a
 * missing golden fails, and a mismatch writes test-output/<name>.actual.png,
 * .expected.png and .diff.png and fails with the numbers.
 */
import { existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import {
  compareImages,
  decodePng,
  DEFAULT_MAX_DIFF_SHARE,
  DEFAULT_PIXEL_THRESHOLD,
  type CompareOptions,
  type CompareResult,
} from '../../src/cli/image.ts';

const REPO_ROOT = fileURLToPath(new URL('../../', import.meta.url));
export const GOLDEN_DIR = join(REPO_ROOT, 'test', 'goldens');
export const TEST_OUTPUT_DIR = join(REPO_ROOT, 'test-output');

export interface GoldenOptions extends CompareOptions {
  /** Default: WEFT_BLESS === '1'. */
  bless?: boolean;
  /** Default test/goldens (for testing this helper). */
  goldenDir?: string;
  /** Default test-output (for testing this helper). */
  outputDir?: string;
}

export interface GoldenResult extends CompareResult {
  /** True when WEFT_BLESS=1 wrote (or kept, when pixel-identical) the golden. */
  blessed: boolean;
}

function checkName(name: string): void {
  if (!/^[A-Za-z0-9][A-Za-z0-9._-]*(\/[A-Za-z0-9][A-Za-z0-9._-]*)*$/.test(name) || name.includes('..')) {
    throw new Error(`golden name "${name}" must be letters, digits, '.', '_', '-' (optionally with '/' for folders)`);
  }
}

function write(path: string, data: Uint8Array): void {
  mkdirSync(dirname(path), { recursive: true });
  writeFileSync(path, data);
}

const rel = (p: string): string => relative(REPO_ROOT, p);

/**
 * Check `png` against test/goldens/<name>.png (per-pixel YIQ threshold 0.1,
 * at most 0.5 % of pixels differing, unless opts say otherwise). Throws on
 * failure; returns the comparison on success.
 */
export function expectMatchesGolden(name: string, png: Uint8Array, opts: GoldenOptions = {}): GoldenResult {
  checkName(name);
  const goldenDir = opts.goldenDir ?? GOLDEN_DIR;
  const outputDir = opts.outputDir ?? TEST_OUTPUT_DIR;
  const goldenPath = join(goldenDir, `${name}.png`);
  const actualPath = join(outputDir, `${name}.actual.png`);
  const expectedPath = join(outputDir, `${name}.expected.png`);
  const diffPath = join(outputDir, `${name}.diff.png`);
  const actual = decodePng(png); // also rejects a buffer that is not a PNG
  const pixelThreshold = opts.pixelThreshold ?? DEFAULT_PIXEL_THRESHOLD;
  const maxDiffShare = opts.maxDiffShare ?? DEFAULT_MAX_DIFF_SHARE;

  const clearOutputs = (): void => {
    for (const p of [actualPath, expectedPath, diffPath]) rmSync(p, { force: true });
  };

  if (opts.bless ?? process.env.WEFT_BLESS === '1') {
    // Keep the old bytes when nothing changed, so re-blessing does not churn git.
    if (existsSync(goldenPath)) {
      const same = compareImages(actual, decodePng(readFileSync(goldenPath)), { pixelThreshold: 0, maxDiffShare: 0 });
      if (same.diffCount === 0) {
        clearOutputs();
        return { ...same, blessed: true };
      }
    }
    write(goldenPath, png);
    clearOutputs();
    return { diffCount: 0, diffShare: 0, pass: true, diffPng: Buffer.alloc(0), blessed: true };
  }

  if (!existsSync(goldenPath)) {
    write(actualPath, png);
    throw new Error(
      `golden "${name}" is missing: ${rel(goldenPath)} does not exist. ` +
        `Run \`make bless\` (WEFT_BLESS=1) to create it, then look at ${rel(goldenPath)} ` +
        `and check it is right before committing it. This run's image is in ${rel(actualPath)}.`,
    );
  }

  const compareOpts: CompareOptions = { pixelThreshold, maxDiffShare };
  if (opts.detectAntialiasing !== undefined) compareOpts.detectAntialiasing = opts.detectAntialiasing;
  const result = compareImages(actual, decodePng(readFileSync(goldenPath)), compareOpts);
  if (result.pass) {
    clearOutputs();
    return { ...result, blessed: false };
  }
  write(actualPath, png);
  write(expectedPath, readFileSync(goldenPath));
  write(diffPath, result.diffPng);
  const pct = (x: number): string => `${(x * 100).toFixed(3)} %`;
  throw new Error(
    `image differs from golden "${name}" (${rel(goldenPath)}): ` +
      (result.reason
        ? `${result.reason}. `
        : `${result.diffCount} of ${actual.width * actual.height} pixels (${pct(result.diffShare)}) differ by more than ` +
          `threshold ${pixelThreshold}; at most ${pct(maxDiffShare)} may. `) +
      `See ${rel(actualPath)} and ${rel(diffPath)} (red = differing pixels). ` +
      'If the change is intended, run `make bless` and review the new golden.',
  );
}
