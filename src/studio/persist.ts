// Where the studio's work is kept and how it travels: the document in a link (compressed JSON in
// the page's hash, so a fabric can be sent as a URL), in the browser's local storage (the work
// survives a reload), and the garment's files (a glTF and its textures, too large for local
// storage) in IndexedDB. Everything read back is checked as a file is (document.ts), and every way
// it can fail, a damaged link, a full storage, a browser without IndexedDB, gives one plain
// message saying what happened and what it means for the designer's work, never a crash.
import { DocumentError, parseDocument, parseJson, STUDIO_DOCUMENT_VERSION, type StudioDocument } from './document.ts';

// ---------------------------------------------------------------------------------------------
// The link: "w1." then the document's JSON, deflated (raw DEFLATE, the smallest framing), in
// base64url (the alphabet a URL carries unescaped). The number is the document's version, so that
// a studio can tell a newer link from a damaged one.

const LINK_PREFIX = /^w(\d+)\./;
/** Largest document a link may unpack to: a damaged or hostile link cannot fill the memory. */
const MAX_LINK_JSON_BYTES = 32 * 1024 * 1024;
/** Names a link's document in errors. */
const LINK_SOURCE = "this link's fabric";
const DAMAGED = "this link's fabric is damaged";

/** The document's JSON, compact, in the schema's key order, checked. */
function compactJson(doc: StudioDocument, source: string): string {
  return JSON.stringify(parseDocument(doc, source));
}

async function streamBytes(bytes: Uint8Array, transform: CompressionStream | DecompressionStream, limit = Infinity): Promise<Uint8Array> {
  const reader = new Blob([bytes as Uint8Array<ArrayBuffer>]).stream().pipeThrough(transform).getReader();
  const chunks: Uint8Array[] = [];
  let total = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    total += value.length;
    if (total > limit) {
      await reader.cancel();
      throw new RangeError(`it unpacks to more than ${limit / (1024 * 1024)} MB`);
    }
    chunks.push(value);
  }
  const out = new Uint8Array(total);
  let at = 0;
  for (const c of chunks) {
    out.set(c, at);
    at += c.length;
  }
  return out;
}

function toBase64Url(bytes: Uint8Array): string {
  let s = '';
  const chunk = 0x8000;
  for (let i = 0; i < bytes.length; i += chunk) s += String.fromCharCode(...bytes.subarray(i, i + chunk));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text: string): Uint8Array {
  const bad = /[^A-Za-z0-9_-]/.exec(text);
  if (bad) throw new DocumentError(DAMAGED, [`${JSON.stringify(bad[0])} at character ${bad.index + 1} is not part of a Weft link`]);
  if (text.length % 4 === 1) throw new DocumentError(DAMAGED, ['it is cut short (its length is not that of a whole link)']);
  const binary = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

/** The document as link text: "w1." and its compressed JSON in base64url. */
export async function encodeDocumentForUrl(doc: StudioDocument): Promise<string> {
  const json = new TextEncoder().encode(compactJson(doc, "the studio's document"));
  return `w${STUDIO_DOCUMENT_VERSION}.` + toBase64Url(await streamBytes(json, new CompressionStream('deflate-raw')));
}

/** The document a link's text holds; a DocumentError says what is wrong with a damaged or newer link. */
export async function decodeDocumentFromUrl(text: string): Promise<StudioDocument> {
  const prefix = LINK_PREFIX.exec(text);
  if (!prefix) throw new DocumentError(DAMAGED, [`it does not start with "w${STUDIO_DOCUMENT_VERSION}." as a Weft link does`]);
  const version = Number(prefix[1]);
  if (version > STUDIO_DOCUMENT_VERSION) {
    throw new DocumentError(LINK_SOURCE, [`made by a newer Weft (version ${version}); this studio reads version ${STUDIO_DOCUMENT_VERSION}`]);
  }
  if (version !== STUDIO_DOCUMENT_VERSION) throw new DocumentError(DAMAGED, [`"w${version}." is not a version of Weft link`]);
  const packed = fromBase64Url(text.slice(prefix[0].length));
  let json: string;
  try {
    json = new TextDecoder('utf-8', { fatal: true }).decode(await streamBytes(packed, new DecompressionStream('deflate-raw'), MAX_LINK_JSON_BYTES));
  } catch (e) {
    const why = e instanceof RangeError ? e.message : 'it does not unpack (part of the link may be missing)';
    throw new DocumentError(DAMAGED, [why]);
  }
  return parseDocument(parseJson(json, DAMAGED), LINK_SOURCE);
}

/** The page hash that opens the document: "#f=w1.…". */
export async function documentToHash(doc: StudioDocument): Promise<string> {
  return `#f=${await encodeDocumentForUrl(doc)}`;
}

/** The link text in a page hash ("#f=…", among other fields or alone), or null when there is none. */
function hashLink(hash: string): string | null {
  const f = new URLSearchParams(hash.replace(/^#/, '')).get('f');
  return f === null || f === '' ? null : f;
}

/** Whether a page hash (location.hash) holds a document. */
export function hashHasDocument(hash: string): boolean {
  return hashLink(hash) !== null;
}

/** The document of a page hash (location.hash); a DocumentError when it holds none or a damaged one. */
export async function documentFromHash(hash: string): Promise<StudioDocument> {
  const link = hashLink(hash);
  if (link === null) throw new DocumentError("this page's address", ['it holds no fabric (no "f=" in its hash)']);
  return decodeDocumentFromUrl(link);
}

// ---------------------------------------------------------------------------------------------
// Local storage: the work in progress, kept across reloads.

export const STORAGE_KEY = 'weft.studio.document.v1';
const STORAGE_SOURCE = 'the work kept in this browser';

/** Whether `e` is a browser's "storage full" (QuotaExceededError; Firefox's old name and code too). */
function isQuotaError(e: unknown): boolean {
  const x = e as { name?: unknown; code?: unknown } | null;
  return typeof x === 'object' && x !== null && (x.name === 'QuotaExceededError' || x.name === 'NS_ERROR_DOM_QUOTA_REACHED' || x.code === 22 || x.code === 1014);
}

const errorText = (e: unknown): string => (e instanceof Error ? e.message : String(e));

/**
 * Keeps the document in `storage`: null when kept, else a message saying why not (a full
 * storage, a storage the browser refuses, a document that does not check).
 */
export function saveToStorage(storage: Storage, doc: StudioDocument): string | null {
  let json: string;
  try {
    json = compactJson(doc, "the studio's document");
  } catch (e) {
    return `the work was not kept in this browser: ${errorText(e)}`;
  }
  try {
    storage.setItem(STORAGE_KEY, json);
    return null;
  } catch (e) {
    if (isQuotaError(e)) return `the browser's storage is full, so this work is not kept across a reload (${Math.ceil(json.length / 1024)} kB); save it to a file`;
    return `the browser refused to keep this work across a reload (${errorText(e)}); save it to a file`;
  }
}

/** The document kept in `storage`, null when none is, or what is wrong with the one kept. */
export function loadFromStorage(storage: Storage): StudioDocument | { error: string } | null {
  let text: string | null;
  try {
    text = storage.getItem(STORAGE_KEY);
  } catch (e) {
    return { error: `the browser's storage could not be read (${errorText(e)})` };
  }
  if (text === null) return null;
  try {
    return parseDocument(parseJson(text, STORAGE_SOURCE), STORAGE_SOURCE);
  } catch (e) {
    return { error: errorText(e) };
  }
}

/** Forgets the kept document (the designer starts afresh). */
export function clearStorage(storage: Storage): void {
  try {
    storage.removeItem(STORAGE_KEY);
  } catch {
    // A storage that cannot be written keeps nothing to forget.
  }
}

// ---------------------------------------------------------------------------------------------
// The garment's files in IndexedDB: one record holding every file the garment was opened from.

export interface GarmentFile {
  name: string;
  bytes: Uint8Array;
}

const DB_NAME = 'weft-studio';
const DB_STORE = 'garment';
const DB_KEY = 'files';
const NOT_KEPT = 'the garment will not survive a reload';

/** An Error saying why the garment is not kept, from what the browser said. */
function refusal(e: unknown): Error {
  if (isQuotaError(e)) return new Error(`${NOT_KEPT}: the browser's storage is full`);
  const name = (e as { name?: unknown } | null)?.name;
  const said = e ? ` (${typeof name === 'string' ? `${name}: ` : ''}${errorText(e)})` : '';
  return new Error(`${NOT_KEPT}: the browser refused the studio's IndexedDB storage, as it does in private browsing${said}`);
}

function openDatabase(): Promise<IDBDatabase> {
  const idb = (globalThis as { indexedDB?: IDBFactory }).indexedDB;
  if (!idb) return Promise.reject(new Error(`${NOT_KEPT}: this browser gives the page no IndexedDB storage`));
  return new Promise((resolve, reject) => {
    let request: IDBOpenDBRequest;
    try {
      request = idb.open(DB_NAME, 1);
    } catch (e) {
      reject(refusal(e));
      return;
    }
    request.onupgradeneeded = () => request.result.createObjectStore(DB_STORE);
    request.onsuccess = () => resolve(request.result);
    request.onerror = () => reject(refusal(request.error));
    request.onblocked = () => reject(new Error(`${NOT_KEPT}: another tab of the studio holds its storage open; close it and try again`));
  });
}

/** Runs one request on the garment store and resolves with its result once the transaction is done. */
async function inStore<T>(mode: IDBTransactionMode, act: (store: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  const db = await openDatabase();
  return new Promise<T>((resolve, reject) => {
    let request: IDBRequest<T>;
    try {
      const tx = db.transaction(DB_STORE, mode);
      request = act(tx.objectStore(DB_STORE));
      tx.oncomplete = () => resolve(request.result);
      tx.onerror = () => reject(refusal(tx.error ?? request.error));
      tx.onabort = () => reject(refusal(tx.error ?? request.error));
    } catch (e) {
      reject(refusal(e));
    }
  }).finally(() => db.close());
}

/** Keeps the garment's files; rejects with a plain message when the browser will not. */
export async function saveGarmentFiles(files: GarmentFile[]): Promise<void> {
  const record = files.map((f) => ({ name: f.name, bytes: f.bytes }));
  await inStore('readwrite', (store) => store.put(record, DB_KEY));
}

/** The garment's kept files, or null when none are kept (or the record is not one this studio wrote). */
export async function loadGarmentFiles(): Promise<GarmentFile[] | null> {
  const record: unknown = await inStore('readonly', (store) => store.get(DB_KEY));
  const isFiles = Array.isArray(record) && record.length > 0 && record.every((f) => typeof f?.name === 'string' && f?.bytes instanceof Uint8Array);
  return isFiles ? (record as GarmentFile[]) : null;
}

/** Forgets the kept garment files. */
export async function clearGarmentFiles(): Promise<void> {
  await inStore('readwrite', (store) => store.delete(DB_KEY));
}
