// The swatch beside the draft: the drawdown painted in thread colours, as the cloth would look
// from the face: the end's colour where the warp is up, the pick's colour where the weft is. The
// weave repeats on its own size and each colour list on its own length (like a warping plan), so
// the swatch shows two repeats of the weave and a whole colour repeat where they fit. A thread's last pixel row or column is shaded a little,
// so neighbouring threads of one colour stay apart. Redrawn whole on each edit: it is small.

/** CSS size of the swatch, px. */
export const SWATCH_SIZE = 192;

export const DEFAULT_WARP = '#3d5a8c';
export const DEFAULT_WEFT = '#d9d2c3';

const HEX = /^#[0-9a-f]{6}$/i;

/** '#rrggbb' as 0xAABBGGRR (ImageData's little-endian order), darkened by `shade` (0..1). */
function packed(hex: string, shade = 0): number {
  const v = parseInt(hex.slice(1), 16);
  const k = 1 - shade;
  const r = Math.round(((v >> 16) & 0xff) * k);
  const g = Math.round(((v >> 8) & 0xff) * k);
  const b = Math.round((v & 0xff) * k);
  return ((0xff << 24) | (b << 16) | (g << 8) | r) >>> 0;
}

/** The colours as given, checked: each '#rrggbb'; an empty list is the default colour. */
export function checkColours(colours: readonly string[], side: 'warp' | 'weft'): string[] {
  if (colours.length === 0) return [side === 'warp' ? DEFAULT_WARP : DEFAULT_WEFT];
  colours.forEach((c, k) => {
    if (!HEX.test(c)) throw new RangeError(`setColours: ${side} colour ${k + 1} is ${JSON.stringify(c)}, not '#rrggbb'`);
  });
  return colours.slice();
}

export class Swatch {
  readonly canvas: HTMLCanvasElement;
  private readonly ctx: CanvasRenderingContext2D;
  /** Pixels a thread is wide in the swatch (set by draw). */
  threadPx = 1;

  constructor() {
    this.canvas = document.createElement('canvas');
    this.canvas.dataset.part = 'swatch';
    this.canvas.className = 'weft-draft-swatch';
    this.canvas.width = SWATCH_SIZE;
    this.canvas.height = SWATCH_SIZE;
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', 'Swatch: the drawdown in thread colours');
    const ctx = this.canvas.getContext('2d');
    if (!ctx) throw new Error('draft editor: no 2D canvas context for the swatch');
    this.ctx = ctx;
  }

  /** Paints `rows` (rows[pick][end], 1 = warp up) tiled, with `warp` colours per end and `weft` per pick. */
  draw(rows: readonly (readonly number[])[], warp: readonly string[], weft: readonly string[]): void {
    const picks = rows.length;
    const ends = rows[0]?.length ?? 0;
    if (ends === 0 || picks === 0) return;
    // Threads of 1..12 px: two repeats of the weave and one of each colour plan where they fit (a
    // tartan's sett is much longer than its twill), as much of them as fits where they do not.
    const span = Math.max(2 * Math.max(ends, picks), warp.length, weft.length);
    const t = Math.max(1, Math.min(12, Math.floor(SWATCH_SIZE / span)));
    this.threadPx = t;
    const shade = t >= 4 ? 0.22 : 0;
    const warpPx = warp.map((c) => [packed(c), packed(c, shade)] as const);
    const weftPx = weft.map((c) => [packed(c), packed(c, shade)] as const);
    const size = SWATCH_SIZE;
    const image = this.ctx.createImageData(size, size);
    const px = new Uint32Array(image.data.buffer);
    for (let y = 0; y < size; y++) {
      const pick = Math.floor(y / t);
      const row = rows[pick % picks]!;
      const weftEdge = shade > 0 && y % t === t - 1;
      const weftColour = weftPx[pick % weftPx.length]!;
      for (let x = 0; x < size; x++) {
        const end = Math.floor(x / t);
        if (row[end % ends]) {
          // Warp up: the end runs down the cloth, its right edge shaded.
          px[y * size + x] = warpPx[end % warpPx.length]![shade > 0 && x % t === t - 1 ? 1 : 0];
        } else {
          px[y * size + x] = weftColour[weftEdge ? 1 : 0];
        }
      }
    }
    this.ctx.putImageData(image, 0, 0);
  }
}
