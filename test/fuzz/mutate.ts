// The fuzzer's mutator: fast-check arbitraries of mutations, and the pure functions that apply them
// to a valid file's bytes, text or parsed JSON. A mutation is plain data with positions that wrap
// around the input's length, so one generated list applies to any seed file, fast-check replays it
// from its seed and shrinks a failing list to the fewest, earliest changes, and the same list on
// the same seed always gives the same file.
//
// Bytes: bit flips, bytes set to boundary values, 32-bit words overwritten (lengths and sizes in
// binary headers), chunks inserted, deleted or duplicated, truncation; for PNG, the chunks' CRCs
// made right again afterwards, or the inflated image data mutated and deflated again, so that the
// damage reaches past the CRC and zlib checks. Text: the same at character level, plus numeric
// tokens replaced by huge, negative, fractional or not-quite-numbers, lines deleted, duplicated,
// repeated many times or swapped. JSON: a value anywhere in the tree replaced by a wrong type, a
// huge array or string, a deep nesting, an extreme number, a key dropped or an unknown one added;
// the result is then written back as JSON (and may get text mutations too).
import { deflateSync, inflateSync } from 'node:zlib';
import fc from 'fast-check';

// ---------------------------------------------------------------------------------------------
// Bytes

export type ByteMutation =
  | { kind: 'flip'; at: number; bit: number }
  | { kind: 'set'; at: number; value: number }
  | { kind: 'word'; at: number; value: number; littleEndian: boolean }
  | { kind: 'insert'; at: number; bytes: number[] }
  | { kind: 'delete'; at: number; length: number }
  | { kind: 'duplicate'; at: number; length: number; to: number }
  | { kind: 'truncate'; at: number };

/** Byte values at the edges of signed and unsigned ranges, and markers' first byte. */
const BOUNDARY_BYTES = [0x00, 0x01, 0x7f, 0x80, 0xfe, 0xff];
/** 32-bit values that break sizes, counts and offsets: zero, one, sign bits, all ones, just past a limit. */
const BOUNDARY_WORDS = [0, 1, 0x7f, 0x80, 0xff, 0x100, 0xffff, 0x10000, 0x7fffffff, 0x80000000, 0xfffffffe, 0xffffffff, 60000, 1 << 24];

const position = fc.nat();

export const byteMutation: fc.Arbitrary<ByteMutation> = fc.oneof(
  { weight: 4, arbitrary: fc.record({ kind: fc.constant('flip' as const), at: position, bit: fc.integer({ min: 0, max: 7 }) }) },
  { weight: 2, arbitrary: fc.record({ kind: fc.constant('set' as const), at: position, value: fc.oneof(fc.constantFrom(...BOUNDARY_BYTES), fc.integer({ min: 0, max: 255 })) }) },
  { weight: 2, arbitrary: fc.record({ kind: fc.constant('word' as const), at: position, value: fc.oneof(fc.constantFrom(...BOUNDARY_WORDS), fc.nat()), littleEndian: fc.boolean() }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('insert' as const), at: position, bytes: fc.array(fc.integer({ min: 0, max: 255 }), { minLength: 1, maxLength: 16 }) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('delete' as const), at: position, length: fc.integer({ min: 1, max: 64 }) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('duplicate' as const), at: position, length: fc.integer({ min: 1, max: 256 }), to: position }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('truncate' as const), at: position }) },
);

/** One to `most` byte mutations, applied in order. */
export const byteMutations = (most = 6): fc.Arbitrary<ByteMutation[]> => fc.array(byteMutation, { minLength: 1, maxLength: most });

/** `bytes` with `mutations` applied in order (a new array; the seed is left as it was). */
export function mutateBytes(bytes: Uint8Array, mutations: readonly ByteMutation[]): Uint8Array {
  let out: Uint8Array = Uint8Array.from(bytes);
  for (const m of mutations) {
    const n = out.length;
    if (n === 0 && m.kind !== 'insert') continue;
    const at = m.at % Math.max(1, n);
    switch (m.kind) {
      case 'flip':
        out[at] ^= 1 << m.bit;
        break;
      case 'set':
        out[at] = m.value;
        break;
      case 'word': {
        if (n < 4) break;
        const start = Math.min(at, n - 4);
        new DataView(out.buffer, out.byteOffset, out.byteLength).setUint32(start, m.value >>> 0, m.littleEndian);
        break;
      }
      case 'insert':
        out = concat(out.subarray(0, at), Uint8Array.from(m.bytes), out.subarray(at));
        break;
      case 'delete':
        out = concat(out.subarray(0, at), out.subarray(at + m.length));
        break;
      case 'duplicate': {
        const chunk = out.slice(at, at + m.length);
        const to = m.to % (n + 1);
        out = concat(out.subarray(0, to), chunk, out.subarray(to));
        break;
      }
      case 'truncate':
        out = out.slice(0, at);
        break;
    }
  }
  return out;
}

const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});

function crc32(bytes: Uint8Array): number {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff]! ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

/**
 * A mutated PNG with every chunk's CRC made right again, as far as its chunk lengths still lead:
 * without it nearly every mutation stops at the first CRC check, and the decoder behind it (IHDR's
 * fields, the inflate, the filters) is never reached.
 */
export function repairPngChecksums(bytes: Uint8Array): Uint8Array {
  const out = bytes.slice();
  const view = new DataView(out.buffer);
  for (let at = 8; at + 12 <= out.length; ) {
    const length = view.getUint32(at);
    const end = at + 8 + length;
    if (end + 4 > out.length) break;
    view.setUint32(end, crc32(out.subarray(at + 4, end)));
    at = end + 4;
  }
  return out;
}

/**
 * A PNG whose inflated image data (filter bytes and scanlines) got `mutations`, deflated again in
 * one IDAT with right CRCs: damage that reaches pngjs's filters and bitmapper, past zlib's checks.
 */
export function mutatePngImageData(png: Uint8Array, mutations: readonly ByteMutation[]): Uint8Array {
  const view = new DataView(png.buffer, png.byteOffset, png.byteLength);
  const before: Uint8Array[] = [];
  const after: Uint8Array[] = [];
  const data: Uint8Array[] = [];
  for (let at = 8; at + 12 <= png.length; ) {
    const end = at + 12 + view.getUint32(at);
    const type = String.fromCharCode(...png.subarray(at + 4, at + 8));
    if (type === 'IDAT') data.push(png.subarray(at + 8, end - 4));
    else (data.length === 0 ? before : after).push(png.subarray(at, end));
    at = end;
  }
  const image = mutateBytes(inflateSync(concat(...data)), mutations);
  const packed = deflateSync(image);
  const chunk = new Uint8Array(12 + packed.length);
  const chunkView = new DataView(chunk.buffer);
  chunkView.setUint32(0, packed.length);
  chunk.set([0x49, 0x44, 0x41, 0x54], 4);
  chunk.set(packed, 8);
  chunkView.setUint32(8 + packed.length, crc32(chunk.subarray(4, 8 + packed.length)));
  return concat(png.subarray(0, 8), ...before, chunk, ...after);
}

function concat(...parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((s, p) => s + p.length, 0));
  let at = 0;
  for (const p of parts) {
    out.set(p, at);
    at += p.length;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Text

export type TextMutation =
  | { kind: 'char'; at: number; text: string }
  | { kind: 'insert'; at: number; text: string }
  | { kind: 'delete'; at: number; length: number }
  | { kind: 'duplicate'; at: number; length: number; to: number }
  | { kind: 'truncate'; at: number }
  /** The first number token at or after character `nth` (wrapping round) becomes `value`. */
  | { kind: 'number'; nth: number; value: string }
  | { kind: 'deleteLine'; line: number }
  | { kind: 'duplicateLine'; line: number; times: number }
  | { kind: 'swapLines'; line: number; other: number };

/**
 * What a number in a file may become: huge, negative, zero, fractional where whole is meant,
 * past 32 and 53 bits, overflowing to Infinity, and things that only look like numbers.
 */
export const HOSTILE_NUMBERS = [
  '0', '-0', '-1', '1', '2', '0.5', '-0.5', '1.5', '255', '256', '1023', '1024', '1025', '4096', '4097', '8192', '60000', '65535', '65536',
  '2147483647', '2147483648', '4294967295', '4294967296', '9007199254740993', '99999999999999999999', '1e9', '1e308', '1e309', '-1e309',
  '1e-320', '5e-324', 'NaN', 'Infinity', '-Infinity', '0x10', '1_000', '+3', '00000000000000000001', '9'.repeat(400), '', ' ', '-', '.', 'e5',
];

/** Characters that mean something to one format or another (structure, separators, line ends, escapes). */
const SIGNIFICANT_CHARS = ['\n', '\r', '\r\n', '\t', ' ', '\0', '=', ',', ';', '/', '#', '[', ']', '{', '}', '"', "'", ':', '\\', '\\u0000', '\\ud800', '-', '.', 'e', '\u00e9', '\ufffd', '\u{1f9f5}'];

export const textMutation: fc.Arbitrary<TextMutation> = fc.oneof(
  { weight: 3, arbitrary: fc.record({ kind: fc.constant('number' as const), nth: fc.nat(), value: fc.constantFrom(...HOSTILE_NUMBERS) }) },
  { weight: 2, arbitrary: fc.record({ kind: fc.constant('char' as const), at: position, text: fc.oneof(fc.constantFrom(...SIGNIFICANT_CHARS), fc.string({ minLength: 1, maxLength: 1, unit: 'binary' })) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('insert' as const), at: position, text: fc.oneof(fc.constantFrom(...SIGNIFICANT_CHARS), fc.string({ maxLength: 12 })) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('delete' as const), at: position, length: fc.integer({ min: 1, max: 40 }) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('duplicate' as const), at: position, length: fc.integer({ min: 1, max: 200 }), to: position }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('truncate' as const), at: position }) },
  { weight: 2, arbitrary: fc.record({ kind: fc.constant('deleteLine' as const), line: position }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('duplicateLine' as const), line: position, times: fc.oneof(fc.constant(1), fc.integer({ min: 2, max: 2000 })) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('swapLines' as const), line: position, other: position }) },
);

/** One to `most` text mutations, applied in order. */
export const textMutations = (most = 6): fc.Arbitrary<TextMutation[]> => fc.array(textMutation, { minLength: 1, maxLength: most });

/** Characters one duplicateLine may add. */
const MAX_REPEATED_CHARS = 1 << 20;

/** A number token: an optional sign, digits with an optional fraction and exponent. */
const NUMBER_TOKEN = /-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?/g;

/** `text` with `mutations` applied in order. */
export function mutateText(text: string, mutations: readonly TextMutation[]): string {
  let out = text;
  for (const m of mutations) {
    const n = out.length;
    switch (m.kind) {
      case 'char': {
        if (n === 0) break;
        const at = m.at % n;
        out = out.slice(0, at) + m.text + out.slice(at + 1);
        break;
      }
      case 'insert': {
        const at = m.at % (n + 1);
        out = out.slice(0, at) + m.text + out.slice(at);
        break;
      }
      case 'delete': {
        if (n === 0) break;
        const at = m.at % n;
        out = out.slice(0, at) + out.slice(at + m.length);
        break;
      }
      case 'duplicate': {
        if (n === 0) break;
        const at = m.at % n;
        const to = m.to % (n + 1);
        out = out.slice(0, to) + out.slice(at, at + m.length) + out.slice(to);
        break;
      }
      case 'truncate':
        out = out.slice(0, m.at % (n + 1));
        break;
      case 'number': {
        // The first number token at or after a point of the text (wrapping round): one regex step, however long the text.
        const from = m.nth % (n + 1);
        NUMBER_TOKEN.lastIndex = from;
        let found = NUMBER_TOKEN.exec(out);
        if (!found && from > 0) {
          NUMBER_TOKEN.lastIndex = 0;
          found = NUMBER_TOKEN.exec(out);
        }
        if (found) out = out.slice(0, found.index) + m.value + out.slice(found.index + found[0].length);
        break;
      }
      case 'deleteLine':
      case 'duplicateLine':
      case 'swapLines': {
        const lines = out.split('\n');
        const i = m.line % lines.length;
        if (m.kind === 'deleteLine') lines.splice(i, 1);
        else if (m.kind === 'duplicateLine') {
          // Repeated lines stress a parser's counts, not the machine's memory: a long line is repeated less.
          const times = Math.min(m.times, Math.floor(MAX_REPEATED_CHARS / (lines[i]!.length + 1)));
          lines.splice(i, 0, ...Array<string>(times).fill(lines[i]!));
        }
        else {
          const j = m.other % lines.length;
          [lines[i], lines[j]] = [lines[j]!, lines[i]!];
        }
        out = lines.join('\n');
        break;
      }
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// JSON

/** What a JSON value is replaced by. */
export type JsonReplacement =
  | { kind: 'value'; value: unknown }
  | { kind: 'hugeArray'; length: number; item: unknown }
  | { kind: 'hugeString'; length: number }
  | { kind: 'deep'; depth: number; container: 'array' | 'object' }
  | { kind: 'wrap' }
  | { kind: 'dropKey' }
  | { kind: 'addKey'; key: string };

export interface JsonMutation {
  /** Which node of the tree, in depth-first order (wrapping around the node count). */
  node: number;
  replacement: JsonReplacement;
}

/** Values of every JSON type, and numbers JSON can carry that parsers choke on. */
const WRONG_VALUES: unknown[] = [
  null, true, false, 0, -1, 1, 0.5, -0, 1e308, -1e308, 5e-324, 2 ** 53 + 2, 2 ** 31, 1024, 1025, 65536, '', 'x', '0', '1', '#zzzzzz', '#ffffff',
  'NaN', 'Infinity', '__proto__', 'constructor', [], [0], [[]], [null], {}, { rows: [] }, JSON.parse('{"__proto__":1}'), { constructor: {} },
];

/** Keys a hostile file might add: prototype names, empty, very long, unicode. */
const ODD_KEYS = ['__proto__', 'constructor', 'prototype', 'toString', 'hasOwnProperty', '', ' ', 'x'.repeat(1000), '\u0000', '\ud83e\uddf5', 'kind', 'rows', 'version', 'name'];

export const jsonReplacement: fc.Arbitrary<JsonReplacement> = fc.oneof(
  { weight: 6, arbitrary: fc.record({ kind: fc.constant('value' as const), value: fc.oneof({ weight: 3, arbitrary: fc.constantFrom(...WRONG_VALUES) }, { weight: 1, arbitrary: fc.jsonValue({ maxDepth: 2 }) }) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('hugeArray' as const), length: fc.constantFrom(1025, 5000, 100_000), item: fc.constantFrom<unknown>(0, 1, null, 'x', [0, 1], { count: 1, diffuse: '#000000' }) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('hugeString' as const), length: fc.constantFrom(1000, 100_000, 1_000_000) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('deep' as const), depth: fc.constantFrom(100, 2000, 20_000), container: fc.constantFrom('array' as const, 'object' as const) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('wrap' as const) }) },
  { weight: 2, arbitrary: fc.record({ kind: fc.constant('dropKey' as const) }) },
  { weight: 1, arbitrary: fc.record({ kind: fc.constant('addKey' as const), key: fc.oneof(fc.constantFrom(...ODD_KEYS), fc.string({ maxLength: 8 })) }) },
);

export const jsonMutations = (most = 3): fc.Arbitrary<JsonMutation[]> =>
  fc.array(fc.record({ node: fc.nat(), replacement: jsonReplacement }), { minLength: 1, maxLength: most });

/**
 * Deep nestings and huge arrays are written into the text, not built as trees: JSON.stringify
 * recurses and would overflow the stack on a deep one before the parser under test is reached,
 * and a tree of 100,000 nodes makes every later mutation slow. The tree holds a marker string in
 * their place, and mutateJsonText swaps it for the text of `depth` levels of arrays or objects, or
 * of `length` copies of an item.
 */
const MARKER = /"\\u0000(deep|huge):(\d+):([^\\]*)\\u0000"/g;

function deepMarker(depth: number, container: 'array' | 'object'): string {
  return `\u0000deep:${depth}:${container}\u0000`;
}

/** The marker of `length` copies of `item`; the item's JSON is kept base64, so that it holds no quote or backslash. */
function hugeMarker(length: number, item: unknown): string {
  return `\u0000huge:${length}:${Buffer.from(JSON.stringify(item)).toString('base64')}\u0000`;
}

function markedText(kind: string, size: number, detail: string): string {
  if (kind === 'deep') return deepText(size, detail as 'array' | 'object');
  const item = Buffer.from(detail, 'base64').toString();
  return `[${Array<string>(size).fill(item).join(',')}]`;
}

/** The JSON text of a value nested `depth` levels in arrays or objects: what a recursive reader overflows its stack on. */
function deepText(depth: number, container: 'array' | 'object'): string {
  return container === 'array' ? '['.repeat(depth) + '0' + ']'.repeat(depth) : '{"a":'.repeat(depth) + '0' + '}'.repeat(depth);
}

function replacementValue(r: JsonReplacement, old: unknown): unknown {
  switch (r.kind) {
    case 'value': return r.value;
    case 'hugeArray': return hugeMarker(r.length, r.item);
    case 'hugeString': return 'x'.repeat(r.length);
    case 'deep': return deepMarker(r.depth, r.container);
    case 'wrap': return [old];
    default: return old;
  }
}

interface Slot {
  parent: Record<string, unknown> | unknown[] | null;
  key: string | number;
}

/** Every node of the tree with where it hangs (the root's parent is null), depth first; no recursion, for deep trees. */
function slots(root: unknown): Slot[] {
  const out: Slot[] = [];
  const stack: Slot[] = [{ parent: null, key: 0 }];
  while (stack.length > 0) {
    const slot = stack.pop()!;
    out.push(slot);
    const v = slot.parent === null ? root : (slot.parent as Record<string | number, unknown>)[slot.key];
    const children: Slot[] = Array.isArray(v)
      ? v.map((_, i) => ({ parent: v, key: i }))
      : typeof v === 'object' && v !== null ? Object.keys(v).map((k) => ({ parent: v as Record<string, unknown>, key: k })) : [];
    for (let i = children.length - 1; i >= 0; i--) stack.push(children[i]!);
  }
  return out;
}

/**
 * `value` (a parsed JSON tree, not changed) with `mutations` applied in order; a deep nesting or a
 * huge array is a marker string until mutateJsonText writes it out. Keys go in with defineProperty, so that
 * "__proto__" becomes an own key as JSON.parse would make it.
 */
export function mutateJson(value: unknown, mutations: readonly JsonMutation[]): unknown {
  let root = structuredClone(value);
  for (const m of mutations) {
    const all = slots(root);
    const { parent, key } = all[m.node % all.length]!;
    const old = parent === null ? root : (parent as Record<string | number, unknown>)[key];
    const r = m.replacement;
    if (r.kind === 'dropKey' || r.kind === 'addKey') {
      // On the node itself when it is an object or array, else on the object or array it sits in.
      const target = typeof old === 'object' && old !== null ? old : parent;
      if (target === null) continue;
      if (Array.isArray(target)) {
        if (r.kind === 'dropKey') target.splice(typeof key === 'number' && target === parent ? key : 0, 1);
        else target.push(null);
      } else if (r.kind === 'dropKey') {
        const keys = Object.keys(target);
        if (keys.length > 0) delete (target as Record<string, unknown>)[target === parent ? String(key) : keys[m.node % keys.length]!];
      } else {
        Object.defineProperty(target, r.key, { value: 1, enumerable: true, writable: true, configurable: true });
      }
      continue;
    }
    const next = replacementValue(r, old);
    if (parent === null) root = next;
    else Object.defineProperty(parent, key, { value: next, enumerable: true, writable: true, configurable: true });
  }
  return root;
}

/** A JSON text mutated: the tree changed (JSON-aware), written back, and possibly changed as text too. */
export const jsonTextMutation = fc.record({
  json: fc.oneof({ weight: 3, arbitrary: jsonMutations() }, { weight: 1, arbitrary: fc.constant<JsonMutation[]>([]) }),
  text: fc.oneof({ weight: 2, arbitrary: fc.constant<TextMutation[]>([]) }, { weight: 1, arbitrary: textMutations(3) }),
}).filter((m) => m.json.length > 0 || m.text.length > 0);

export type JsonTextMutation = { json: JsonMutation[]; text: TextMutation[] };

/** The JSON text of `value` with `m` applied: tree mutations, then JSON.stringify (deep nestings and huge arrays put in), then text mutations. */
export function mutateJsonText(value: unknown, m: JsonTextMutation): string {
  const tree = m.json.length > 0 ? mutateJson(value, m.json) : value;
  const text = JSON.stringify(tree).replace(MARKER, (_, kind: string, size: string, detail: string) => markedText(kind, Number(size), detail));
  return mutateText(text, m.text);
}
