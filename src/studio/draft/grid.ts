// One part of the draft editor drawn on a canvas: a grid of cols x rows square cells, each empty
// (the background) or filled. It owns the canvas and nothing of the draft: the editor gives it the
// filled cells as a Uint8Array in screen order (row 0 at the top) and it repaints only the cells
// that changed, or the whole canvas at once (a few draw calls) when many did, so a
// 1024 x 1024 drawdown stays quick to edit. There is no DOM element per cell. It also turns
// pointer and keyboard input into cell positions (press, drag, the cursor's Space/Enter), and
// draws the keyboard cursor while it has focus.
//
// Grid lines: with cells of 5 px or more each cell has a 1 px line on its right and bottom edge;
// with smaller cells only every 8th cell has one, so the fill is not lost in the lines.

export const BACKGROUND = '#2a2b2e';
export const GRID_LINE = '#555555';
export const FILLED = '#e8e8e8';
export const CURSOR = '#5aa0ff';

/** How a cell was reached: a press (click, Space/Enter) or a drag across it with the button held. */
export type CellGesture = 'press' | 'drag';

/** 0xAABBGGRR, the byte order ImageData has on little-endian machines (all the studio runs on). */
function packed(hex: string): number {
  const v = parseInt(hex.slice(1), 16);
  return (0xff << 24) | ((v & 0xff) << 16) | (v & 0xff00) | ((v >> 16) & 0xff);
}

const PACKED = { background: packed(BACKGROUND), filled: packed(FILLED) };

/** Repaint everything in one go when more cells than this changed (a few draw calls beat many). */
const MOST_CELLS_REPAINTED = 2048;

export class GridCanvas {
  readonly canvas: HTMLCanvasElement;
  private readonly ctx: CanvasRenderingContext2D;
  cols = 0;
  rows = 0;
  cell = 10;
  /** The filled cells as drawn, screen order; undefined until the first draw after a resize. */
  private shown: Uint8Array | undefined;
  private cursor = { col: 0, row: 0 };
  private focused = false;
  private dragging = false;
  private lastCell = -1;
  /** One pixel a cell, scaled up by drawAll. */
  private cellImage: HTMLCanvasElement | undefined;

  constructor(
    readonly part: string,
    label: string,
    /** A cell pressed or dragged over, in screen position (row 0 at the top). */
    private readonly onCell: (col: number, row: number, gesture: CellGesture) => void,
  ) {
    this.canvas = document.createElement('canvas');
    this.canvas.dataset.part = part;
    this.canvas.tabIndex = 0;
    this.canvas.className = 'weft-draft-grid';
    this.canvas.setAttribute('role', 'grid');
    this.canvas.setAttribute('aria-label', label);
    const ctx = this.canvas.getContext('2d');
    if (!ctx) throw new Error(`draft editor: no 2D canvas context for the ${part}`);
    this.ctx = ctx;
    this.canvas.addEventListener('pointerdown', this.pointerDown);
    this.canvas.addEventListener('pointermove', this.pointerMove);
    this.canvas.addEventListener('pointerup', this.pointerUp);
    this.canvas.addEventListener('pointercancel', this.pointerUp);
    this.canvas.addEventListener('keydown', this.keyDown);
    this.canvas.addEventListener('focus', () => {
      this.focused = true;
      this.drawCursor();
    });
    this.canvas.addEventListener('blur', () => {
      this.focused = false;
      this.eraseCursorAt(this.cursor.col, this.cursor.row);
    });
  }

  /** Sets the grid's size; the next setCells repaints everything. */
  resize(cols: number, rows: number, cell: number): void {
    if (cols === this.cols && rows === this.rows && cell === this.cell && this.shown) return;
    this.cols = cols;
    this.rows = rows;
    this.cell = cell;
    this.canvas.width = Math.max(1, cols * cell);
    this.canvas.height = Math.max(1, rows * cell);
    this.shown = undefined;
    this.cursor = { col: Math.min(this.cursor.col, cols - 1), row: Math.min(this.cursor.row, rows - 1) };
  }

  /** Shows `cells` (cols x rows, screen order, 1 = filled), painting only what changed. */
  setCells(cells: Uint8Array): void {
    const shown = this.shown;
    if (!shown) return this.drawAll(cells);
    let changed = 0;
    for (let k = 0; k < cells.length; k++) if (cells[k] !== shown[k]) changed++;
    if (changed === 0) return;
    if (changed > MOST_CELLS_REPAINTED) return this.drawAll(cells);
    for (let k = 0; k < cells.length; k++) {
      if (cells[k] === shown[k]) continue;
      shown[k] = cells[k]!;
      this.paintCell(k % this.cols, Math.floor(k / this.cols));
    }
    this.drawCursor();
  }

  /** The cell's rectangle inside the canvas, without its grid lines. */
  private cellRect(col: number, row: number): { x: number; y: number; w: number; h: number } {
    const c = this.cell;
    const every = c >= 5 ? 1 : 8;
    const right = (col + 1) % every === 0 ? 1 : 0;
    const bottom = (row + 1) % every === 0 ? 1 : 0;
    return { x: col * c, y: row * c, w: c - right, h: c - bottom };
  }

  private paintCell(col: number, row: number): void {
    const r = this.cellRect(col, row);
    this.ctx.fillStyle = this.shown?.[row * this.cols + col] ? FILLED : BACKGROUND;
    this.ctx.fillRect(r.x, r.y, r.w, r.h);
  }

  /**
   * The whole canvas at once: the cells one pixel each into a small canvas, scaled up without
   * smoothing onto this one, then the grid lines over it. A few draw calls however many cells.
   */
  private drawAll(cells: Uint8Array): void {
    this.shown = cells.slice();
    const { cols, rows, cell } = this;
    if (cols === 0 || rows === 0) return;
    const small = (this.cellImage ??= document.createElement('canvas'));
    small.width = cols;
    small.height = rows;
    const smallCtx = small.getContext('2d')!;
    const image = smallCtx.createImageData(cols, rows);
    const px = new Uint32Array(image.data.buffer);
    for (let k = 0; k < cells.length; k++) px[k] = cells[k] ? PACKED.filled : PACKED.background;
    smallCtx.putImageData(image, 0, 0);
    const ctx = this.ctx;
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(small, 0, 0, cols * cell, rows * cell);
    ctx.fillStyle = GRID_LINE;
    const every = cell >= 5 ? 1 : 8;
    for (let c = every; c <= cols; c += every) ctx.fillRect(c * cell - 1, 0, 1, rows * cell);
    for (let r = every; r <= rows; r += every) ctx.fillRect(0, r * cell - 1, cols * cell, 1);
    this.drawCursor();
  }

  /**
   * Erases the cursor at (col, row): repaints its cell, and on small cells (where the cursor ring
   * reaches over the neighbours) the cells and grid lines around it.
   */
  private eraseCursorAt(col: number, row: number): void {
    if (!this.shown || col >= this.cols || row >= this.rows) return;
    if (this.cursorPad() === 0) return this.paintCell(col, row);
    const c0 = Math.max(0, col - 1);
    const r0 = Math.max(0, row - 1);
    const c1 = Math.min(this.cols - 1, col + 1);
    const r1 = Math.min(this.rows - 1, row + 1);
    const c = this.cell;
    this.ctx.fillStyle = GRID_LINE;
    this.ctx.fillRect(c0 * c, r0 * c, (c1 - c0 + 1) * c, (r1 - r0 + 1) * c);
    for (let r = r0; r <= r1; r++) for (let k = c0; k <= c1; k++) this.paintCell(k, r);
  }

  /** How far the cursor ring reaches past its cell: small cells get a ring around them, to be seen. */
  private cursorPad(): number {
    return this.cell < 6 ? 2 : 0;
  }

  private drawCursor(): void {
    if (!this.focused || !this.shown || this.cols === 0 || this.rows === 0) return;
    const r = this.cellRect(this.cursor.col, this.cursor.row);
    const pad = this.cursorPad();
    this.ctx.strokeStyle = CURSOR;
    this.ctx.lineWidth = pad > 0 ? 1 : Math.min(2, Math.max(1, Math.floor(this.cell / 4)));
    const inset = this.ctx.lineWidth / 2 - pad;
    this.ctx.strokeRect(r.x + inset, r.y + inset, Math.max(0, r.w - 2 * inset), Math.max(0, r.h - 2 * inset));
  }

  /** Moves the keyboard cursor to a screen cell (clamped), e.g. to the cell last clicked. */
  moveCursor(col: number, row: number): void {
    const next = { col: Math.max(0, Math.min(this.cols - 1, col)), row: Math.max(0, Math.min(this.rows - 1, row)) };
    if (next.col === this.cursor.col && next.row === this.cursor.row) return;
    this.eraseCursorAt(this.cursor.col, this.cursor.row);
    this.cursor = next;
    this.drawCursor();
  }

  get cursorCell(): { col: number; row: number } {
    return { ...this.cursor };
  }

  /** The screen cell under a client-space point, or undefined outside the grid. */
  private cellAt(e: PointerEvent): { col: number; row: number } | undefined {
    const rect = this.canvas.getBoundingClientRect();
    const col = Math.floor((e.clientX - rect.left) / this.cell);
    const row = Math.floor((e.clientY - rect.top) / this.cell);
    if (col < 0 || row < 0 || col >= this.cols || row >= this.rows) return undefined;
    return { col, row };
  }

  /** The client-space centre of a screen cell. */
  centre(col: number, row: number): { x: number; y: number } {
    const rect = this.canvas.getBoundingClientRect();
    return { x: rect.left + (col + 0.5) * this.cell, y: rect.top + (row + 0.5) * this.cell };
  }

  private readonly pointerDown = (e: PointerEvent): void => {
    if (e.button !== 0) return;
    const at = this.cellAt(e);
    if (!at) return;
    e.preventDefault();
    this.canvas.focus({ preventScroll: true });
    this.canvas.setPointerCapture?.(e.pointerId);
    this.dragging = true;
    this.lastCell = at.row * this.cols + at.col;
    this.moveCursor(at.col, at.row);
    this.onCell(at.col, at.row, 'press');
  };

  private readonly pointerMove = (e: PointerEvent): void => {
    if (!this.dragging || (e.buttons & 1) === 0) return;
    const at = this.cellAt(e);
    if (!at) return;
    const k = at.row * this.cols + at.col;
    if (k === this.lastCell) return;
    this.lastCell = k;
    this.moveCursor(at.col, at.row);
    this.onCell(at.col, at.row, 'drag');
  };

  private readonly pointerUp = (e: PointerEvent): void => {
    this.dragging = false;
    this.lastCell = -1;
    if (this.canvas.hasPointerCapture?.(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
  };

  private readonly keyDown = (e: KeyboardEvent): void => {
    const step: Record<string, [number, number]> = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, -1], ArrowDown: [0, 1] };
    const move = step[e.key];
    if (move) {
      e.preventDefault();
      this.moveCursor(this.cursor.col + move[0], this.cursor.row + move[1]);
      this.onCursorMoved?.(this.cursor.col, this.cursor.row);
    } else if (e.key === ' ' || e.key === 'Enter') {
      e.preventDefault();
      this.onCell(this.cursor.col, this.cursor.row, 'press');
    }
  };

  /** Called when the keyboard moves the cursor (the editor scrolls it into view). */
  onCursorMoved: ((col: number, row: number) => void) | undefined;
}
