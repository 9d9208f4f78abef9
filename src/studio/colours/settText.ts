// A warping or weft plan as a weaver writes it: the sett, "K4 R24 K24 Y4", each stripe a colour's
// letter and its thread count. The letters are tartan's usual ones (K black, W white, R red, ...);
// a plan's own colours take the letter of the standard colour nearest them (so a navy is B and a
// bottle green G), and a colour no free letter is near is written as its hex, "#1a2b3c×12". A plan
// that mirrors about two pivot stripes, as tartans do, is written as its half sett with the pivots
// marked, "B/22 K2 ... B/4", the form the Scottish register records. settText and parseSettText
// round-trip a plan through that text, with the same palette (settPalette of the plans shown).
import { MAX_SEQUENCE_THREADS, parseSett, SettError, sequenceLength, type ColourSequence, type ThreadStripe } from '../../model/threadColours.ts';

/**
 * Tartan's colour letters as commonly used, each with a shade of this studio's choosing (the
 * letters name a colour family, not one dye): what a letter means when no colour of the plan took it.
 */
export const STANDARD_SETT_COLOURS: Readonly<Record<string, string>> = {
  K: '#101010', // black
  W: '#f0eee8', // white
  R: '#b8262b', // red
  B: '#1f2f66', // blue
  G: '#1e5631', // green
  Y: '#e0b620', // yellow
  N: '#7d7d7d', // grey (neutral)
  P: '#5a2d6e', // purple
  O: '#d8661e', // orange
  T: '#8b6a3e', // tan, brown
  A: '#5c8fc4', // azure, light blue
  M: '#6e1f2e', // maroon
};

/**
 * Farthest a colour may be from a standard one and still take its letter: OKLab distance with
 * hue and chroma counted twice over lightness, since a lighter or darker red is still R.
 */
const NAME_DISTANCE = 0.18;
/** OKLab chroma below which a standard colour is a neutral (K, W, N) ... */
const NEUTRAL_STANDARD = 0.02;
/** ... and below which a plan's colour may take a neutral's letter; above NEUTRAL_STANDARD, a hue's. */
const NEUTRAL_COLOUR = 0.035;

/** sRGB hex to OKLab (Björn Ottosson's), where distances are roughly what the eye sees. */
function oklab(hex: string): [number, number, number] {
  const lin = [1, 3, 5].map((k) => {
    const c = parseInt(hex.slice(k, k + 2), 16) / 255;
    return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
  });
  const [r, g, b] = lin;
  const l = Math.cbrt(0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b);
  const m = Math.cbrt(0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b);
  const s = Math.cbrt(0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b);
  return [
    0.2104542553 * l + 0.793617785 * m - 0.0040720468 * s,
    1.9779984951 * l - 2.428592205 * m + 0.4505937099 * s,
    0.0259040371 * l + 0.7827717662 * m - 0.808675766 * s,
  ];
}

/** How far `colour` is from standard colour `standard` for naming; Infinity where the letter does not fit. */
function nameDistance(colour: string, standard: string): number {
  const [p, q] = [oklab(colour), oklab(standard)];
  const chroma = Math.hypot(p[1], p[2]);
  // A grey is not called by a hue's letter, nor a navy black.
  const fits = Math.hypot(q[1], q[2]) < NEUTRAL_STANDARD ? chroma < NEUTRAL_COLOUR : chroma >= NEUTRAL_STANDARD;
  return fits ? Math.hypot(p[0] - q[0], 2 * (p[1] - q[1]), 2 * (p[2] - q[2])) : Infinity;
}

/**
 * The letters for the colours of `plans`: each distinct colour takes the nearest free standard
 * letter (closest pairs first), when one is near enough; then every letter left keeps its standard
 * colour, so that a designer can type "W4" for a white the plan does not have yet.
 */
export function settPalette(...plans: (ColourSequence | undefined)[]): Record<string, string> {
  const colours = new Map<string, string>(); // lower-case hex -> the colour as the plan writes it
  for (const plan of plans) for (const s of plan ?? []) if (!colours.has(s.diffuse.toLowerCase())) colours.set(s.diffuse.toLowerCase(), s.diffuse);
  const names = Object.keys(STANDARD_SETT_COLOURS);
  const pairs: { colour: string; name: string; d: number }[] = [];
  for (const colour of colours.keys()) {
    for (const name of names) {
      const d = nameDistance(colour, STANDARD_SETT_COLOURS[name]);
      if (d < NAME_DISTANCE) pairs.push({ colour, name, d });
    }
  }
  pairs.sort((x, y) => x.d - y.d);
  const nameOf = new Map<string, string>();
  const taken = new Set<string>();
  for (const { colour, name } of pairs) {
    if (nameOf.has(colour) || taken.has(name)) continue;
    nameOf.set(colour, name);
    taken.add(name);
  }
  const palette: Record<string, string> = {};
  for (const [key, colour] of colours) {
    const name = nameOf.get(key);
    if (name) palette[name] = colour;
  }
  for (const name of names) if (!taken.has(name)) palette[name] = STANDARD_SETT_COLOURS[name];
  return palette;
}

function sameStripe(a: ThreadStripe, b: ThreadStripe): boolean {
  return a.count === b.count && a.diffuse.toLowerCase() === b.diffuse.toLowerCase() && a.specular === b.specular;
}

/**
 * Whether the plan is a half sett woven forwards and back about its two pivots (parseSett's
 * `symmetric`): 2m stripes s0..s(2m-1) with s(m+k) = s(m-k). Four stripes at least, since a
 * two-stripe plan reads the same either way.
 */
function mirrored(seq: ColourSequence): boolean {
  const n = seq.length;
  if (n < 4 || n % 2 !== 0) return false;
  const m = n / 2;
  for (let k = 1; k < m; k++) if (!sameStripe(seq[m + k], seq[m - k])) return false;
  return true;
}

/**
 * The plan as sett text: "K4 R24 K24 Y4" with `palette`'s letters, a colour without a letter as
 * "#1a2b3c×12", a mirrored plan as its half sett with the pivots marked ("B/22 K2 B/4"); an
 * empty plan is empty text. Thread colours only: a stripe's own specular is not written.
 */
export function settText(seq: ColourSequence, palette: Readonly<Record<string, string>> = settPalette(seq)): string {
  const nameOf = new Map<string, string>();
  for (const [name, colour] of Object.entries(palette)) if (!nameOf.has(colour.toLowerCase())) nameOf.set(colour.toLowerCase(), name);
  const half = mirrored(seq);
  const stripes = half ? seq.slice(0, seq.length / 2 + 1) : seq;
  return stripes
    .map((s, i) => {
      const pivot = half && (i === 0 || i === stripes.length - 1);
      const name = nameOf.get(s.diffuse.toLowerCase());
      if (name) return `${name}${pivot ? '/' : ''}${s.count}`;
      return `${s.diffuse}${pivot ? '/' : '×'}${s.count}`;
    })
    .join(' ');
}

/**
 * A plan from sett text, as settText writes it or a weaver types it: letters of `palette` (in
 * either case) or hex colours with their counts, separated by spaces or commas; a half sett when
 * its first and last stripes are marked as pivots ("K/4 R24 Y/4"); empty text is an empty plan.
 * Stripes take the specular of `like`'s stripes of the same colour (the yarn is known by its
 * colour), when those agree. Throws a SettError ("sett: ...") naming the token that is wrong.
 */
export function parseSettText(text: string, palette: Readonly<Record<string, string>>, like?: ColourSequence): ThreadStripe[] {
  const tokens = text.split(/[\s,]+/).filter((t) => t.length > 0);
  if (tokens.length === 0) return [];
  const pivots: number[] = [];
  const stripes = tokens.map((token, i) => {
    let t = token;
    const pivot = /^(.*[^/])\/(\d+)$/.exec(t);
    if (pivot) {
      pivots.push(i);
      t = pivot[1] + pivot[2];
    }
    // A letter typed in the other case: the palette's letter, where only that one exists.
    const letters = /^([A-Za-z]+)(\d+)$/.exec(t);
    if (letters && !Object.hasOwn(palette, letters[1])) {
      const other = [letters[1].toUpperCase(), letters[1].toLowerCase()].find((n) => Object.hasOwn(palette, n));
      if (other) t = other + letters[2];
    }
    try {
      return parseSett(t, palette)[0];
    } catch (e) {
      // Name the token as typed, not as normalised here.
      if (e instanceof SettError) throw new SettError(e.message.replace(`"${t}"`, `"${token}"`));
      throw e;
    }
  });
  const last = tokens.length - 1;
  const halfSett = pivots.length > 0 && last > 0;
  if (halfSett && (pivots.length !== 2 || pivots[0] !== 0 || pivots[1] !== last)) {
    const stray = pivots.find((p) => p !== 0 && p !== last);
    throw new SettError(
      stray !== undefined
        ? `sett: "${tokens[stray]}" is marked as a pivot, but only the first and last stripes of a half sett are, like "K/4 R24 Y/4"`
        : `sett: a half sett marks both its pivots, the first and the last stripe, like "K/4 R24 Y/4"; "${tokens[pivots[0] === 0 ? last : 0]}" is not marked`,
    );
  }
  const plan = halfSett ? [...stripes, ...stripes.slice(1, -1).reverse()] : stripes;
  const n = sequenceLength(plan);
  if (n > MAX_SEQUENCE_THREADS) throw new SettError(`sett: ${n} threads in one repeat; at most ${MAX_SEQUENCE_THREADS}`);
  return withSpeculars(plan, like);
}

/** Each stripe given the specular `like`'s stripes of its colour have, where they all have the same one. */
function withSpeculars(plan: ThreadStripe[], like: ColourSequence | undefined): ThreadStripe[] {
  const specularOf = new Map<string, string | undefined | null>(); // null: the stripes disagree
  for (const s of like ?? []) {
    const key = s.diffuse.toLowerCase();
    if (!specularOf.has(key)) specularOf.set(key, s.specular);
    else if (specularOf.get(key) !== s.specular) specularOf.set(key, null);
  }
  return plan.map((s) => {
    const sp = specularOf.get(s.diffuse.toLowerCase());
    return typeof sp === 'string' ? { ...s, specular: sp } : { ...s };
  });
}
