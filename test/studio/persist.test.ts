// Keeping and sharing the studio's document: every preset's document and random valid documents
// survive a link unchanged, a link stays short for a 1024-end draft (its length is printed), a
// damaged, newer or hostile link is refused with a plain message, the work kept in local storage
// comes back (a full or refusing storage says so instead of throwing), and the garment files'
// IndexedDB code keeps and returns files against a small in-memory stand-in and says why the
// garment will not survive a reload when there is no IndexedDB or it is full.
import fc from 'fast-check';
import { afterEach, describe, expect, it } from 'vitest';
import type { TreadlingDraft } from '../../src/model/draft.ts';
import { presetNames } from '../../src/model/presets.ts';
import { DocumentError, documentFromPreset, type StudioDocument } from '../../src/studio/document.ts';
import {
  clearGarmentFiles, clearStorage, decodeDocumentFromUrl, documentFromHash, documentToHash, encodeDocumentForUrl, hashHasDocument, loadFromStorage, loadGarmentFiles, saveGarmentFiles,
  saveToStorage, STORAGE_KEY,
} from '../../src/studio/persist.ts';
import { studioDocument } from './documentArbitraries.ts';

/** The message of the DocumentError `p` rejects with. */
async function rejection(p: Promise<unknown>): Promise<string> {
  try {
    await p;
  } catch (e) {
    expect(e).toBeInstanceOf(DocumentError);
    return (e as Error).message;
  }
  throw new Error('expected a rejection');
}

async function deflate(text: string): Promise<string> {
  const packed = new Uint8Array(await new Response(new Blob([text]).stream().pipeThrough(new CompressionStream('deflate-raw'))).arrayBuffer());
  return 'w1.' + Buffer.from(packed).toString('base64url');
}

/** A deterministic 1024-end, 1024-pick four-part draft on 8 shafts and 8 treadles, threaded and treadled at random. */
function randomDraft1024(): TreadlingDraft {
  let seed = 12345;
  // The high bits of the generator: its low bits repeat with short periods.
  const next = (n: number) => 1 + Math.floor(((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648) * n);
  return {
    kind: 'treadling',
    shafts: 8,
    treadles: 8,
    threading: Array.from({ length: 1024 }, () => next(8)),
    tieup: Array.from({ length: 8 }, (_, t) => [1 + (t % 8), 1 + ((t + 1) % 8), 1 + ((t + 3) % 8)].sort((a, b) => a - b)),
    treadling: Array.from({ length: 1024 }, () => next(8)),
  };
}

describe('a link', () => {
  it('carries every preset\'s document unchanged', async () => {
    for (const name of presetNames) {
      const doc = documentFromPreset(name);
      const text = await encodeDocumentForUrl(doc);
      expect(text, name).toMatch(/^w1\.[A-Za-z0-9_-]+$/);
      expect(await decodeDocumentFromUrl(text), name).toEqual(doc);
      expect(await documentFromHash(await documentToHash(doc)), name).toEqual(doc);
    }
  });

  it('carries random valid documents unchanged', async () => {
    await fc.assert(
      fc.asyncProperty(studioDocument(), async (doc) => {
        expect(await decodeDocumentFromUrl(await encodeDocumentForUrl(doc))).toEqual(doc);
      }),
      { numRuns: 100 },
    );
  });

  it('stays short for a 1024-end draft', async () => {
    const preset = documentFromPreset('denim');
    const lengths: Record<string, number> = { denim: (await encodeDocumentForUrl(preset)).length };
    const doc = { ...preset, draft: randomDraft1024() };
    const text = await encodeDocumentForUrl(doc);
    lengths['1024 x 1024 random four-part draft, 8 shafts'] = text.length;
    const point = { kind: 'treadling' as const, shafts: 8, treadles: 8, threading: Array.from({ length: 1024 }, (_, i) => 1 + Math.min(i % 14, 14 - (i % 14))), tieup: randomDraft1024().tieup, treadling: Array.from({ length: 1024 }, (_, j) => 1 + (j % 8)) };
    lengths['1024 x 1024 point twill, 8 shafts'] = (await encodeDocumentForUrl({ ...preset, draft: point })).length;
    console.log('link lengths (characters):', lengths);
    expect(text.length).toBeLessThan(32_000);
    expect(await decodeDocumentFromUrl(text)).toEqual(doc);
  });

  it('that is damaged, newer or hostile is refused with a plain message', async () => {
    const text = await encodeDocumentForUrl(documentFromPreset('tartan'));
    expect(await rejection(decodeDocumentFromUrl(text.slice(0, text.length - 40)))).toMatch(/^this link's fabric is damaged: /);
    expect(await rejection(decodeDocumentFromUrl(text.slice(0, 3) + '%' + text.slice(3)))).toBe('this link\'s fabric is damaged: "%" at character 1 is not part of a Weft link');
    expect(await rejection(decodeDocumentFromUrl('hello'))).toBe('this link\'s fabric is damaged: it does not start with "w1." as a Weft link does');
    expect(await rejection(decodeDocumentFromUrl('w2.' + text.slice(3)))).toBe("this link's fabric: made by a newer Weft (version 2); this studio reads version 1");
    expect(await rejection(decodeDocumentFromUrl(await deflate('{"version": 1,')))).toMatch(/^this link's fabric is damaged: not JSON: /);
    const bad = { ...documentFromPreset('plain'), yarn: { ...documentFromPreset('plain').yarn, fresnelF0: 3 } };
    expect(await rejection(decodeDocumentFromUrl(await deflate(JSON.stringify(bad))))).toBe("this link's fabric: yarn.fresnelF0: 3 is out of range [0, 1]");
    // 40 MB of spaces deflate to a short link; unpacking stops at the limit.
    expect(await rejection(decodeDocumentFromUrl(await deflate(' '.repeat(40 * 1024 * 1024))))).toBe("this link's fabric is damaged: it unpacks to more than 32 MB");
  });

  it('is found in the page hash, or there is none', async () => {
    expect([hashHasDocument(''), hashHasDocument('#view=3'), hashHasDocument('#f='), hashHasDocument('#f=w1.abc')]).toEqual([false, false, false, true]);
    expect(await rejection(documentFromHash('#view=3'))).toBe('this page\'s address: it holds no fabric (no "f=" in its hash)');
    const doc = documentFromPreset('gingham');
    expect(await documentFromHash('#x=1&' + (await documentToHash(doc)).slice(1))).toEqual(doc);
  });
});

/** A Map-backed Storage; `fail` makes setItem (or getItem) throw what it gives. */
class FakeStorage implements Storage {
  readonly map = new Map<string, string>();
  failSet: (() => unknown) | null = null;
  failGet: (() => unknown) | null = null;
  get length() {
    return this.map.size;
  }
  clear() {
    this.map.clear();
  }
  getItem(key: string) {
    if (this.failGet) throw this.failGet();
    return this.map.get(key) ?? null;
  }
  key(i: number) {
    return [...this.map.keys()][i] ?? null;
  }
  removeItem(key: string) {
    this.map.delete(key);
  }
  setItem(key: string, value: string) {
    if (this.failSet) throw this.failSet();
    this.map.set(key, value);
  }
}

describe('local storage', () => {
  it('keeps the document across a reload', () => {
    const storage = new FakeStorage();
    expect(loadFromStorage(storage)).toBeNull();
    const doc = documentFromPreset('houndstooth');
    expect(saveToStorage(storage, doc)).toBeNull();
    expect([...storage.map.keys()]).toEqual([STORAGE_KEY]);
    expect(loadFromStorage(storage)).toEqual(doc);
    clearStorage(storage);
    expect(loadFromStorage(storage)).toBeNull();
  });

  it('says when the storage is full or refuses, instead of throwing', () => {
    const storage = new FakeStorage();
    storage.failSet = () => new DOMException('The quota has been exceeded.', 'QuotaExceededError');
    expect(saveToStorage(storage, documentFromPreset('plain'))).toMatch(/^the browser's storage is full, so this work is not kept across a reload \(\d+ kB\); save it to a file$/);
    storage.failSet = () => new DOMException('The operation is insecure.', 'SecurityError');
    expect(saveToStorage(storage, documentFromPreset('plain'))).toBe('the browser refused to keep this work across a reload (The operation is insecure.); save it to a file');
    storage.failGet = () => new DOMException('The operation is insecure.', 'SecurityError');
    expect(loadFromStorage(storage)).toEqual({ error: "the browser's storage could not be read (The operation is insecure.)" });
  });

  it('says what is wrong with a document kept there that does not read', () => {
    const storage = new FakeStorage();
    storage.map.set(STORAGE_KEY, '{"version": 1');
    expect(loadFromStorage(storage)).toEqual({ error: expect.stringMatching(/^the work kept in this browser: not JSON: /) });
    storage.map.set(STORAGE_KEY, JSON.stringify({ ...documentFromPreset('plain'), version: 2 }));
    expect(loadFromStorage(storage)).toEqual({ error: 'the work kept in this browser: made by a newer Weft (version 2); this studio reads version 1' });
    const broken = { ...documentFromPreset('plain'), units: 'furlong' } as unknown as StudioDocument;
    expect(saveToStorage(storage, broken)).toBe('the work was not kept in this browser: the studio\'s document: units: "furlong" is not one of "cm", "inch"');
  });
});

// ---------------------------------------------------------------------------------------------
// IndexedDB: Node has none. The stand-in below does what the studio's code asks of one (open with
// an upgrade, one store, put / get / delete in a transaction that completes or aborts), so the
// wrapper's own logic is exercised; the lead checks the real thing in a browser.

type Handler = (() => void) | null;
interface FakeRequest { result: unknown; error: unknown; onsuccess: Handler; onerror: Handler; onupgradeneeded: Handler; onblocked: Handler }
const request = (): FakeRequest => ({ result: undefined, error: null, onsuccess: null, onerror: null, onupgradeneeded: null, onblocked: null });

function fakeIndexedDB(options: { full?: boolean } = {}) {
  const stores = new Map<string, Map<IDBValidKey, unknown>>();
  return {
    open() {
      const open = request();
      setTimeout(() => {
        open.result = {
          createObjectStore: (name: string) => stores.set(name, new Map()),
          close: () => {},
          transaction: (name: string) => {
            const tx = { error: null as unknown, oncomplete: null as Handler, onerror: null as Handler, onabort: null as Handler, objectStore: () => store };
            const act = (f: (s: Map<IDBValidKey, unknown>) => unknown) => {
              const r = request();
              setTimeout(() => {
                try {
                  r.result = f(stores.get(name)!);
                  tx.oncomplete?.();
                } catch (e) {
                  tx.error = e;
                  tx.onabort?.();
                }
              });
              return r;
            };
            const store = {
              put: (value: unknown, key: IDBValidKey) => act((s) => {
                if (options.full) throw new DOMException('quota', 'QuotaExceededError');
                s.set(key, structuredClone(value));
                return key;
              }),
              get: (key: IDBValidKey) => act((s) => structuredClone(s.get(key))),
              delete: (key: IDBValidKey) => act((s) => void s.delete(key)),
            };
            return tx;
          },
        };
        if (!stores.has('garment')) open.onupgradeneeded?.();
        open.onsuccess?.();
      });
      return open;
    },
  };
}

describe('the garment files', () => {
  const global = globalThis as { indexedDB?: unknown };
  afterEach(() => {
    delete global.indexedDB;
  });

  it('say why the garment will not survive a reload where there is no IndexedDB', async () => {
    delete global.indexedDB;
    await expect(saveGarmentFiles([{ name: 'a.glb', bytes: new Uint8Array([1]) }])).rejects.toThrow('the garment will not survive a reload: this browser gives the page no IndexedDB storage');
    await expect(loadGarmentFiles()).rejects.toThrow(/^the garment will not survive a reload: /);
  });

  it('are kept, given back and forgotten', async () => {
    global.indexedDB = fakeIndexedDB();
    expect(await loadGarmentFiles()).toBeNull();
    const files = [{ name: 'jacket.gltf', bytes: new Uint8Array([1, 2, 3]) }, { name: 'jacket.bin', bytes: new Uint8Array(1000).fill(7) }];
    await saveGarmentFiles(files);
    expect(await loadGarmentFiles()).toEqual(files);
    await clearGarmentFiles();
    expect(await loadGarmentFiles()).toBeNull();
  });

  it('say the storage is full when it is', async () => {
    global.indexedDB = fakeIndexedDB({ full: true });
    await expect(saveGarmentFiles([{ name: 'a.glb', bytes: new Uint8Array([1]) }])).rejects.toThrow("the garment will not survive a reload: the browser's storage is full");
  });

  it('say the browser refused when opening throws (private browsing)', async () => {
    global.indexedDB = { open: () => { throw new DOMException('denied', 'SecurityError'); } };
    await expect(saveGarmentFiles([])).rejects.toThrow(/^the garment will not survive a reload: the browser refused the studio's IndexedDB storage, as it does in private browsing \(SecurityError: denied\)$/);
  });
});
