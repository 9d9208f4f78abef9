// The limits' messages: a size over a limit is stated so that the reader sees it is over.
import { describe, expect, it } from 'vitest';
import { byteLimitProblem, formatBytes, formatCount, GARMENT_MAX_BYTES } from '../../src/model/limits.ts';

describe('limits', () => {
  it('states sizes in bytes, KiB and MiB, and counts with separators', () => {
    expect([formatBytes(900), formatBytes(1536), formatBytes(GARMENT_MAX_BYTES), formatBytes(135 * 1024 * 1024 + 300_000)]).toEqual(['900 bytes', '1.5 KiB', '128 MiB', '135.3 MiB']);
    expect(formatCount(2_000_000)).toBe('2,000,000');
  });

  it('names the input, its size and the limit, and is silent within it', () => {
    expect(byteLimitProblem('garment file "grid.obj"', 135 * 1024 * 1024, GARMENT_MAX_BYTES)).toBe('garment file "grid.obj" is 135 MiB, over the limit of 128 MiB');
    // Just over: the exact count, where rounding would print the limit itself.
    expect(byteLimitProblem('x.json', 1025, 1024)).toBe('x.json is 1,025 bytes, over the limit of 1 KiB');
    expect(byteLimitProblem('x.json', 1024, 1024)).toBeUndefined();
  });
});
