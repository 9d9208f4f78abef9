// Colourways: one weave, several sets of colours. A colourway is the fabric's base warp and weft
// colours and its warping and weft plans (stripes of colour and count, as a weaver writes a sett);
// the studio keeps a list of them, one active, and the active one is what the fabric wears. This
// file holds the pure operations the colour editor makes on them: the colourway list (duplicate,
// rename, delete, select, edit the active one), the stripes of a plan (set, insert, remove, move)
// and the plan as sett text (colours/settText.ts). Every operation returns new objects and throws an Error
// with one plain message naming the field for bad input, leaving its arguments as they were.
import type { FabricParams } from '../model/params.ts';
import { MAX_SEQUENCE_THREADS, sequenceLength, type ColourSequence, type ThreadStripe } from '../model/threadColours.ts';

export { parseSettText, settPalette, settText, STANDARD_SETT_COLOURS } from './colours/settText.ts';

export interface Colourway {
  /** Shown in the colourway list; unique within a document. */
  name: string;
  /** sRGB '#rrggbb' of every end (pick) when its plan is empty, and the specular tint's base. */
  warpDiffuse: string;
  weftDiffuse: string;
  /** The warping plan: stripes in order, repeating along the cloth's width; empty: all warpDiffuse. */
  warpColours: ThreadStripe[];
  /** The weft plan, repeating along the cloth's length; empty: all weftDiffuse. */
  weftColours: ThreadStripe[];
}

export interface Colourways {
  list: Colourway[];
  /** Index into list of the colourway the fabric wears. */
  active: number;
}

/** Longest colourway name, in characters (the list is a narrow select). */
export const MAX_COLOURWAY_NAME = 60;
/** Most colourways in one list (document.ts's MAX_COLOURWAYS, which a saved document keeps to). */
export const MAX_COLOURWAYS = 64;

const HEX = /^#[0-9a-fA-F]{6}$/;

/** A copy of a plan, each stripe its own object (so that no edit reaches a preset's stripes). */
function copyPlan(seq: ColourSequence | undefined): ThreadStripe[] {
  return (seq ?? []).map((s) => ({ ...s }));
}

function copyColourway(c: Colourway): Colourway {
  return { ...c, warpColours: copyPlan(c.warpColours), weftColours: copyPlan(c.weftColours) };
}

/** The colours a fabric wears, as a colourway called `name`. */
export function colourwayOf(fabric: FabricParams, name: string): Colourway {
  return {
    name: checkedName(name),
    warpDiffuse: fabric.warpDiffuse,
    weftDiffuse: fabric.weftDiffuse,
    warpColours: copyPlan(fabric.warpColours),
    weftColours: copyPlan(fabric.weftColours),
  };
}

/** A document's first colourways: the fabric's own colours, the only one and active. */
export function colourwaysOf(fabric: FabricParams, name = 'Colourway 1'): Colourways {
  return { list: [colourwayOf(fabric, name)], active: 0 };
}

/** What the fabric wears in colourway `c`: lay it over the fabric's other parameters. */
export function colourwayParams(c: Colourway): Pick<FabricParams, 'warpDiffuse' | 'weftDiffuse' | 'warpColours' | 'weftColours'> {
  return { warpDiffuse: c.warpDiffuse, weftDiffuse: c.weftDiffuse, warpColours: copyPlan(c.warpColours), weftColours: copyPlan(c.weftColours) };
}

/** The active colourway. */
export function activeColourway(cw: Colourways): Colourway {
  return cw.list[checkedIndex(cw, cw.active)];
}

/** A name trimmed and checked: not empty, not too long. */
function checkedName(name: unknown): string {
  if (typeof name !== 'string') throw new Error(`colourway name: expected text, got ${typeof name}`);
  const t = name.trim();
  if (t.length === 0) throw new Error('colourway name: empty; a colourway needs a name');
  if (t.length > MAX_COLOURWAY_NAME) throw new Error(`colourway name: ${t.length} characters; at most ${MAX_COLOURWAY_NAME}`);
  return t;
}

/** Whether `name` is taken by a colourway other than `except` (names compare ignoring case). */
function nameTaken(cw: Colourways, name: string, except = -1): boolean {
  const key = name.toLowerCase();
  return cw.list.some((c, i) => i !== except && c.name.toLowerCase() === key);
}

function checkedIndex(cw: Colourways, index: unknown): number {
  const n = cw.list.length;
  if (typeof index !== 'number' || !Number.isInteger(index) || index < 0 || index >= n) {
    throw new Error(`colourway: index ${String(index)} is out of range; there ${n === 1 ? 'is 1 colourway' : `are ${n} colourways`} (0 to ${n - 1})`);
  }
  return index;
}

/** The first free name of "<name> copy", "<name> copy 2", ... (a copy's copy counts on from its original). */
function copyName(cw: Colourways, name: string): string {
  const base = name.replace(/ copy( \d+)?$/, '');
  const fits = (suffix: string) => (base.slice(0, MAX_COLOURWAY_NAME - suffix.length) + suffix);
  for (let k = 1; ; k++) {
    const candidate = fits(k === 1 ? ' copy' : ` copy ${k}`);
    if (!nameTaken(cw, candidate)) return candidate;
  }
}

/** A copy of colourway `index`, named "<name> copy" (or "copy 2", ...), placed after it and made active. */
export function duplicateColourway(cw: Colourways, index: number): Colourways {
  const i = checkedIndex(cw, index);
  if (cw.list.length >= MAX_COLOURWAYS) throw new Error(`colourway: ${cw.list.length} colourways already; at most ${MAX_COLOURWAYS}`);
  const copy = { ...copyColourway(cw.list[i]), name: copyName(cw, cw.list[i].name) };
  const list = cw.list.map(copyColourway);
  list.splice(i + 1, 0, copy);
  return { list, active: i + 1 };
}

/** Colourway `index` renamed; refuses an empty name or one another colourway has. */
export function renameColourway(cw: Colourways, index: number, name: string): Colourways {
  const i = checkedIndex(cw, index);
  const t = checkedName(name);
  if (nameTaken(cw, t, i)) throw new Error(`colourway name: "${t}" is already the name of another colourway`);
  const list = cw.list.map(copyColourway);
  list[i].name = t;
  return { list, active: cw.active };
}

/** Colourway `index` deleted; the last one stays (a fabric wears one). The active one stays active, or its neighbour takes over. */
export function removeColourway(cw: Colourways, index: number): Colourways {
  const i = checkedIndex(cw, index);
  if (cw.list.length === 1) throw new Error(`colourway: "${cw.list[0].name}" is the only colourway; a fabric needs one, so it cannot be deleted`);
  const list = cw.list.map(copyColourway);
  list.splice(i, 1);
  const active = i < cw.active ? cw.active - 1 : Math.min(cw.active, list.length - 1);
  return { list, active };
}

/**
 * Colourways from outside (a document, the studio): every colourway checked (a name, colours,
 * plans within MAX_SEQUENCE_THREADS), names unique, the active index in range; a checked copy.
 */
export function checkedColourways(input: unknown): Colourways {
  const cw = input as Partial<Colourways> | null;
  if (typeof cw !== 'object' || cw === null || !Array.isArray(cw.list)) throw new Error('colourways: expected { list: [colourway, ...], active }');
  if (cw.list.length === 0) throw new Error('colourways: the list is empty; a fabric needs one colourway');
  if (cw.list.length > MAX_COLOURWAYS) throw new Error(`colourways: ${cw.list.length} colourways; at most ${MAX_COLOURWAYS}`);
  const list: Colourway[] = [];
  cw.list.forEach((c: unknown, i) => {
    const where = `colourways.list[${i}]`;
    if (typeof c !== 'object' || c === null) throw new Error(`${where}: expected a colourway { name, warpDiffuse, weftDiffuse, warpColours, weftColours }`);
    const given = c as Record<string, unknown>;
    const name = checkedName(given.name);
    if (list.some((o) => o.name.toLowerCase() === name.toLowerCase())) throw new Error(`${where} name: "${name}" is already the name of colourway ${list.findIndex((o) => o.name.toLowerCase() === name.toLowerCase())}`);
    for (const key of ['warpDiffuse', 'weftDiffuse'] as const) {
      if (typeof given[key] !== 'string' || !HEX.test(given[key] as string)) throw new Error(`${where} ${key}: ${JSON.stringify(given[key]) ?? 'nothing'} is not an sRGB colour like "#1a2b3c"`);
    }
    list.push({
      name,
      warpDiffuse: given.warpDiffuse as string,
      weftDiffuse: given.weftDiffuse as string,
      warpColours: checkedPlan(given.warpColours ?? [], `${where} warpColours`),
      weftColours: checkedPlan(given.weftColours ?? [], `${where} weftColours`),
    });
  });
  const out = { list, active: 0 };
  out.active = checkedIndex(out, cw.active);
  return out;
}

/** Colourway `index` made active. */
export function selectColourway(cw: Colourways, index: number): Colourways {
  return { list: cw.list.map(copyColourway), active: checkedIndex(cw, index) };
}

/** The active colourway with `change` laid over it, every changed field checked. */
export function updateActive(cw: Colourways, change: Partial<Colourway>): Colourways {
  const i = checkedIndex(cw, cw.active);
  const next = copyColourway(cw.list[i]);
  if (change.name !== undefined) {
    next.name = checkedName(change.name);
    if (nameTaken(cw, next.name, i)) throw new Error(`colourway name: "${next.name}" is already the name of another colourway`);
  }
  for (const key of ['warpDiffuse', 'weftDiffuse'] as const) {
    const v = change[key];
    if (v === undefined) continue;
    if (typeof v !== 'string' || !HEX.test(v)) throw new Error(`${key}: ${JSON.stringify(v)} is not an sRGB colour like "#1a2b3c"`);
    next[key] = v;
  }
  for (const key of ['warpColours', 'weftColours'] as const) {
    const v = change[key];
    if (v === undefined) continue;
    next[key] = checkedPlan(v, key);
  }
  const list = cw.list.map(copyColourway);
  list[i] = next;
  return { list, active: i };
}

// ---- Stripes of a plan ----------------------------------------------------------------------
// Stripes are numbered from 1 in messages (as a person counts the rows) and indexed from 0 in code.

/** One stripe checked: a whole count in [1, MAX_SEQUENCE_THREADS] and sRGB hex colours. */
function checkedStripe(stripe: unknown, where: string): ThreadStripe {
  if (typeof stripe !== 'object' || stripe === null) throw new Error(`${where}: expected a stripe { count, diffuse, specular? }`);
  const s = stripe as Record<string, unknown>;
  const unknown = Object.keys(s).filter((k) => k !== 'count' && k !== 'diffuse' && k !== 'specular');
  if (unknown.length > 0) throw new Error(`${where}: unknown field ${unknown.join(', ')}; a stripe is { count, diffuse, specular? }`);
  const count = s.count;
  if (typeof count !== 'number' || !Number.isInteger(count) || count < 1 || count > MAX_SEQUENCE_THREADS) {
    const shown = typeof count === 'number' ? String(count) : count === undefined ? 'nothing' : JSON.stringify(count);
    throw new Error(`${where} count: ${shown} is not a whole number of threads in [1, ${MAX_SEQUENCE_THREADS}]`);
  }
  for (const key of ['diffuse', 'specular'] as const) {
    const v = s[key];
    if (key === 'specular' && v === undefined) continue;
    if (typeof v !== 'string' || !HEX.test(v)) throw new Error(`${where} ${key === 'diffuse' ? 'colour' : 'specular colour'}: ${JSON.stringify(v) ?? 'nothing'} is not an sRGB colour like "#1a2b3c"`);
  }
  const out: ThreadStripe = { count, diffuse: s.diffuse as string };
  if (s.specular !== undefined) out.specular = s.specular as string;
  return out;
}

/** A plan checked stripe by stripe and in total. */
function checkedPlan(seq: unknown, key: string): ThreadStripe[] {
  if (!Array.isArray(seq)) throw new Error(`${key}: expected a list of stripes`);
  const plan = seq.map((s, i) => checkedStripe(s, `${key} stripe ${i + 1}`));
  return checkedTotal(plan, key);
}

/** `plan` if its repeat fits the GPU's colour table, else the message saying by how much it does not. */
function checkedTotal(plan: ThreadStripe[], field = 'plan'): ThreadStripe[] {
  const n = sequenceLength(plan);
  if (n > MAX_SEQUENCE_THREADS) throw new Error(`${field}: ${n} threads in one repeat; at most ${MAX_SEQUENCE_THREADS}`);
  return plan;
}

function checkedStripeIndex(seq: ColourSequence, index: unknown, allowEnd: boolean): number {
  const last = allowEnd ? seq.length : seq.length - 1;
  if (typeof index !== 'number' || !Number.isInteger(index) || index < 0 || index > last) {
    throw new Error(`stripe: index ${String(index)} is out of range; the plan has ${seq.length} stripe${seq.length === 1 ? '' : 's'}${last >= 0 ? ` (0 to ${last})` : ''}`);
  }
  return index;
}

/** The plan with stripe `index` replaced. */
export function setStripe(seq: ColourSequence, index: number, stripe: ThreadStripe): ThreadStripe[] {
  const i = checkedStripeIndex(seq, index, false);
  const plan = copyPlan(seq);
  plan[i] = checkedStripe(stripe, `stripe ${i + 1}`);
  return checkedTotal(plan);
}

/** The plan with `stripe` inserted before stripe `index` (index = the plan's length appends it). */
export function insertStripe(seq: ColourSequence, index: number, stripe: ThreadStripe): ThreadStripe[] {
  const i = checkedStripeIndex(seq, index, true);
  const plan = copyPlan(seq);
  plan.splice(i, 0, checkedStripe(stripe, `stripe ${i + 1}`));
  return checkedTotal(plan);
}

/** The plan without stripe `index` (an empty plan is allowed: every thread has the base colour). */
export function removeStripe(seq: ColourSequence, index: number): ThreadStripe[] {
  const i = checkedStripeIndex(seq, index, false);
  const plan = copyPlan(seq);
  plan.splice(i, 1);
  return plan;
}

/** The plan with stripe `from` moved to position `to` (the others close up around it). */
export function moveStripe(seq: ColourSequence, from: number, to: number): ThreadStripe[] {
  const f = checkedStripeIndex(seq, from, false);
  const t = checkedStripeIndex(seq, to, false);
  const plan = copyPlan(seq);
  const [moved] = plan.splice(f, 1);
  plan.splice(t, 0, moved);
  return plan;
}
