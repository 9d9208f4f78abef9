// Fuzzing WIF import: drafts written by `weft wif export` and a hand-written liftplan draft,
// mutated as text (numbers made hostile, lines deleted, repeated, swapped, characters changed,
// truncated) and as bytes (read back as UTF-8, as the CLI reads a file), through what the CLI does
// with a file: readWif, then `weft wif info`'s summary and `weft render --wif`'s fabric. readWif
// may refuse with a WifError naming the file on one line; nothing after it may throw.
import fc from 'fast-check';
import { describe, it } from 'vitest';
import { formatWifInfo, wifInfo } from '../../src/cli/wif.ts';
import { presets } from '../../src/model/presets.ts';
import { draftToFabric } from '../../src/model/wif/fabric.ts';
import { readWif, WifError } from '../../src/model/wif/index.ts';
import { byteMutations, mutateBytes, mutateText, textMutations } from './mutate.ts';
import { fuzz, fuzzTimeoutMs, notOneLineNaming } from './runFuzz.ts';
import { wifSeeds } from './seeds.ts';

const FILE = 'fuzzed.wif';
/** The short run's cases (the long run takes LONG_FACTOR times as many). */
const CASES = 1000;
const seeds = wifSeeds();
const encoder = new TextEncoder();
const decoder = new TextDecoder();

/** What the CLI does with a WIF file: read it, summarise it (`wif info`) and weave it (`render --wif`). */
function useWif(text: string): unknown {
  const draft = readWif(text, FILE);
  formatWifInfo(wifInfo(draft));
  return draftToFabric(draft, presets.plain, 50, { endsPerCm: 20, picksPerCm: 20 });
}

function wifRefusal(e: unknown): string | undefined {
  if (!(e instanceof WifError)) return `threw ${e instanceof Error ? `${e.constructor.name}: ${e.message}` : String(e)}, not a WifError`;
  return notOneLineNaming(e, FILE);
}

describe('fuzz: WIF', () => {
  it('mutated drafts are read, or refused with a one-line WifError naming the file', { timeout: fuzzTimeoutMs(CASES) }, async () => {
    const asText = fc.tuple(fc.constantFrom(...seeds), textMutations(6)).map(([seed, m]) => mutateText(seed, m));
    const asBytes = fc.tuple(fc.constantFrom(...seeds), byteMutations(6)).map(([seed, m]) => decoder.decode(mutateBytes(encoder.encode(seed), m)));
    await fuzz({
      format: 'WIF',
      cases: CASES,
      input: fc.oneof({ weight: 3, arbitrary: asText }, { weight: 1, arbitrary: asBytes }),
      parse: useWif,
      refusal: wifRefusal,
    });
  });
});
