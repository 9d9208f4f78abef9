// Fuzzing fabric JSON: `weft render --params` override files (src/model/params.ts mergeParams,
// as src/cli/args.ts applies them), studio fabric documents (src/studio/document.ts
// documentFromJson), the work kept in local storage and `#f=w1.` links (src/studio/persist.ts).
// Seeds are presets' parameters and documents, mutated as JSON trees (wrong types, huge arrays and
// strings, deep nestings, extreme numbers, keys dropped or added, "__proto__" among them) and as
// text; links are also mutated as link text. A params file is refused with one-line messages, never
// a throw; a document or a link with a one-line DocumentError naming where it came from.
import fc from 'fast-check';
import { describe, it } from 'vitest';
import { presets } from '../../src/model/presets.ts';
import { mergeParams, validateParams } from '../../src/model/params.ts';
import { DocumentError, documentFromJson, documentFromPreset, type StudioDocument } from '../../src/studio/document.ts';
import { decodeDocumentFromUrl, documentFromHash, encodeDocumentForUrl, loadFromStorage, STORAGE_KEY } from '../../src/studio/persist.ts';
import { jsonTextMutation, mutateJsonText, mutateText, textMutations } from './mutate.ts';
import { fuzz, fuzzTimeoutMs, notOneLineNaming } from './runFuzz.ts';
import { documentSeeds, paramsSeeds } from './seeds.ts';

/** The short run's cases per format (the long run takes LONG_FACTOR times as many). */
const CASES = { params: 800, document: 600, link: 500 } as const;

/** Throws unless `text` is one line. */
function oneLine(text: string, what: string): void {
  if (/[\r\n]/.test(text)) throw new Error(`${what} is not one line: ${JSON.stringify(text.slice(0, 300))}`);
}

/** A --params file the CLI refuses: not JSON, not an object, or parameters mergeParams reports problems in. */
class ParamsRefused extends Error {}

/**
 * What `weft render --params file.json` does with the file's text (src/cli/args.ts readParams):
 * JSON.parse, then only an object is laid over the preset by mergeParams. A result that is not
 * ok must say why in one-line messages; one that is ok must validate on its own.
 */
function useParams(text: string): unknown {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch {
    throw new ParamsRefused('not JSON');
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value)) throw new ParamsRefused('not an object');
  const merged = mergeParams(presets.denim, value);
  if (!merged.ok) {
    if (merged.errors.length === 0) throw new Error('mergeParams refused the file without saying why');
    for (const e of merged.errors) oneLine(e, 'a --params problem');
    throw new ParamsRefused(merged.errors.join('; '));
  }
  if (!validateParams(merged.params).ok) throw new Error('mergeParams accepted parameters that do not validate');
  return merged;
}

const DOCUMENT_FILE = 'fuzzed.weft.json';
const LINK_SOURCE = "this link's fabric";

function documentRefusal(source: string): (e: unknown) => string | undefined {
  return (e) => {
    if (!(e instanceof DocumentError)) return `threw ${e instanceof Error ? `${e.constructor.name}: ${e.message.slice(0, 300)}` : String(e)}, not a DocumentError`;
    return notOneLineNaming(e, source);
  };
}

/** A document the studio accepted can be saved again (documentToJson checks it whole). */
function wholeDocument(result: unknown): void {
  const doc = result as StudioDocument;
  if (typeof doc !== 'object' || doc === null || typeof doc.name !== 'string') throw new Error(`an accepted document is ${JSON.stringify(doc).slice(0, 100)}`);
}

/** A Storage holding `text` under the studio's key. */
function storageHolding(text: string): Storage {
  return { getItem: (key: string) => (key === STORAGE_KEY ? text : null), setItem() {}, removeItem() {}, clear() {}, key: () => null, length: 1 };
}

const documents = documentSeeds();
const links = await Promise.all((['denim', 'tartan'] as const).map((name) => encodeDocumentForUrl(documentFromPreset(name))));

async function deflatedLink(json: string): Promise<string> {
  const packed = new Uint8Array(await new Response(new Blob([json]).stream().pipeThrough(new CompressionStream('deflate-raw'))).arrayBuffer());
  return 'w1.' + Buffer.from(packed).toString('base64url');
}

type LinkInput = { link: string } | { json: string };

describe('fuzz: fabric JSON', () => {
  it('mutated --params files are merged, or refused with one-line messages, never a throw', { timeout: fuzzTimeoutMs(CASES.params) }, async () => {
    await fuzz({
      format: '--params JSON',
      cases: CASES.params,
      input: fc.tuple(fc.constantFrom(...paramsSeeds()), jsonTextMutation).map(([seed, m]) => mutateJsonText(seed, m)),
      parse: useParams,
      refusal: (e) => (e instanceof ParamsRefused ? undefined : `threw ${e instanceof Error ? `${e.constructor.name}: ${e.message.slice(0, 300)}` : String(e)}`),
    });
  });

  it('mutated studio documents open, or are refused with a one-line DocumentError naming the file', { timeout: fuzzTimeoutMs(CASES.document) }, async () => {
    await fuzz({
      format: 'studio document',
      cases: CASES.document,
      input: fc.tuple(fc.constantFrom(...documents), jsonTextMutation).map(([seed, m]) => mutateJsonText(seed, m)),
      parse: (text: string) => {
        const kept = loadFromStorage(storageHolding(text));
        if (kept !== null && 'error' in kept) oneLine(kept.error, 'the kept work\'s error');
        return documentFromJson(text, DOCUMENT_FILE);
      },
      refusal: documentRefusal(DOCUMENT_FILE),
      accepted: wholeDocument,
    });
  });

  it('mutated #f=w1. links open, or are refused with a one-line DocumentError naming the link', { timeout: fuzzTimeoutMs(CASES.link) }, async () => {
    const asLink = fc.tuple(fc.constantFrom(...links), textMutations(4)).map(([seed, m]): LinkInput => ({ link: mutateText(seed, m) }));
    const asJson = fc.tuple(fc.constantFrom(...documents), jsonTextMutation).map(([seed, m]): LinkInput => ({ json: mutateJsonText(seed, m) }));
    await fuzz({
      format: 'studio link',
      cases: CASES.link,
      input: fc.oneof(asLink, asJson),
      parse: async (input: LinkInput) => {
        const link = 'link' in input ? input.link : await deflatedLink(input.json);
        return 'link' in input ? decodeDocumentFromUrl(link) : documentFromHash(`#f=${link}`);
      },
      refusal: documentRefusal(LINK_SOURCE),
      accepted: wholeDocument,
    });
  });
});
