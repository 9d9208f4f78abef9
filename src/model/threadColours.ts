// Yarn-dyed cloth: a colour for each warp end and each weft pick, written as a weaver writes a
// warping plan, a list of stripes of colour and thread count (a tartan's sett: "K4 R24 K24 Y4").
// A sequence repeats on its own length, independent of the weave's repeat. This file holds the
// sequence's shape, its expansion to one colour a thread, the sett notation, and the run-length
// encoding of per-thread colours (what a WIF file gives).

/** One stripe of a warping plan: `count` threads of one colour. */
export interface ThreadStripe {
  /** Threads in the stripe (a whole number, at least 1). */
  count: number;
  /** sRGB hex diffuse colour of the stripe's threads, "#rrggbb". */
  diffuse: string;
  /** sRGB hex specular colour; the fabric's warpSpecular or weftSpecular when left out. */
  specular?: string;
}

/** A warping (or weft) plan: stripes in order, repeating. Empty: every thread has the base colour. */
export type ColourSequence = readonly ThreadStripe[];

/** Most threads one sequence may hold before it repeats (one texel pair a thread on the GPU). */
export const MAX_SEQUENCE_THREADS = 4096;

/** Threads in one repeat of a sequence (0 for an empty one). */
export function sequenceLength(seq: ColourSequence | undefined): number {
  let n = 0;
  for (const s of seq ?? []) n += s.count;
  return n;
}

/**
 * One diffuse and one specular colour (sRGB hex) per thread of one repeat; an empty sequence is
 * one thread of the base colours.
 */
export function expandSequence(seq: ColourSequence | undefined, baseDiffuse: string, baseSpecular: string): { diffuse: string[]; specular: string[] } {
  const diffuse: string[] = [];
  const specular: string[] = [];
  for (const s of seq ?? []) {
    for (let k = 0; k < s.count; k++) {
      diffuse.push(s.diffuse);
      specular.push(s.specular ?? baseSpecular);
    }
  }
  if (diffuse.length === 0) {
    diffuse.push(baseDiffuse);
    specular.push(baseSpecular);
  }
  return { diffuse, specular };
}

/** Per-thread colours as stripes: runs of equal colours merged (a WIF file's colour list). */
export function sequenceFromThreads(diffuse: readonly string[], specular?: readonly string[]): ThreadStripe[] {
  const out: ThreadStripe[] = [];
  diffuse.forEach((d, i) => {
    const sp = specular?.[i];
    const last = out[out.length - 1];
    if (last && last.diffuse.toLowerCase() === d.toLowerCase() && last.specular === sp) last.count++;
    else out.push(sp === undefined ? { count: 1, diffuse: d } : { count: 1, diffuse: d, specular: sp });
  });
  return out;
}

/** A sett that cannot be read: names the token and what was wrong. */
export class SettError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'SettError';
  }
}

/**
 * A sett in the weavers' notation, "K4 R24 K24 Y4": a colour name from `palette` followed by its
 * thread count, separated by spaces. A colour outside the palette may be written as its sRGB hex,
 * then an optional "×" (or "x", "*") and the count: "#1a2b3c×12" or "#1a2b3c12". With
 * `symmetric`, the sett is a half sett between two pivots (as tartans are recorded): it is woven
 * forwards then backwards, the pivot stripes not doubled, so "K4 R24 Y4" gives K4 R24 Y4 R24 (the
 * repeat is 2 x 32 - 4 - 4 threads).
 */
export function parseSett(text: string, palette: Readonly<Record<string, string>>, symmetric = false): ThreadStripe[] {
  const tokens = text.trim().split(/\s+/).filter((t) => t.length > 0);
  if (tokens.length === 0) throw new SettError('sett: empty; expected stripes like "K4 R24"');
  const stripes = tokens.map((t) => {
    const hex = /^(#[0-9a-fA-F]{6})[×xX*]?(\d+)$/.exec(t);
    if (hex) {
      const count = Number(hex[2]);
      if (count < 1) throw new SettError(`sett: "${t}" has no threads`);
      return { count, diffuse: hex[1] };
    }
    const m = /^([A-Za-z]+)(\d+)$/.exec(t);
    if (!m) throw new SettError(`sett: "${t}" is not a colour name followed by a thread count, like "R24" (or a colour and its count, like "#1a2b3c×24")`);
    const colour = Object.hasOwn(palette, m[1]) ? palette[m[1]] : undefined;
    if (!colour) throw new SettError(`sett: "${m[1]}" in "${t}" is not in the palette (${Object.keys(palette).join(', ')})`);
    const count = Number(m[2]);
    if (count < 1) throw new SettError(`sett: "${t}" has no threads`);
    return { count, diffuse: colour };
  });
  if (!symmetric || stripes.length < 2) return stripes;
  // Forwards, then back without repeating the two pivots.
  return [...stripes, ...stripes.slice(1, -1).reverse()];
}
