// The draft editor: the weaver's draft laid out as weaving programs draw it, editable with the
// mouse and the keyboard, with a swatch of the cloth in its thread colours. The threading sits
// above the drawdown (one row per shaft, shaft 1 nearest the drawdown; one column per end), the
// tie-up at the top right (shafts x treadles), the treadling right of the drawdown (one row per
// pick, pick 1 at the top; one column per treadle). A liftplan draft shows its liftplan (picks x
// shafts) in place of tie-up and treadling; a drawdown draft shows only the drawdown.
//
// Each part is one canvas (grid.ts) inside one scrolling area; the threading row stays in view when
// scrolling down the picks and the tie-up, treadling or liftplan stay in view when scrolling along
// the ends (CSS sticky), as in weaving programs. An edit goes through the pure functions of
// src/model/draft.ts; the parts then repaint only the cells that changed and onChange gets the
// new draft at once. A click on a threading or treadling cell puts the end on that shaft (the pick
// on that treadle), or takes it off when it already is; a click on a tie-up, liftplan or drawdown
// cell flips it, and dragging on from there paints the same state. On a four-part or liftplan
// draft the drawdown is not editable (it follows from the other parts): a click there reports
// why through onError. Arrow keys move a cursor in the focused part; Space or Enter acts as a click.
import { checkDraft, convertDraft, copyDraft, draftPattern, draftSize, pointDraw, resizeDraft, setThreading, setTreadling, straightDraw,
  toggleCell, toggleLift, toggleTieup, twillDraft, withThreading, withTwillTieup } from '../../model/draft.ts';
import type { Draft, DraftKind, DraftResize } from '../../model/draft.ts';
import type { WeavePattern } from '../../model/params.ts';
import { DraftControls } from './controls.ts';
import { GridCanvas, type CellGesture } from './grid.ts';
import { checkColours, DEFAULT_WARP, DEFAULT_WEFT, Swatch } from './swatch.ts';

export interface DraftEditorOptions {
  container: HTMLElement;
  /** Called at once on every edit with the new draft (the studio re-weaves the material from it). */
  onChange: (draft: Draft) => void;
  /** A problem with what the user typed (e.g. 2000 ends): one message naming the field. */
  onError?: (message: string) => void;
}

/** The parts of the draft, each a canvas with this `data-part`. */
export type DraftPart = 'threading' | 'tieup' | 'treadling' | 'liftplan' | 'drawdown';
const PARTS: readonly DraftPart[] = ['threading', 'tieup', 'treadling', 'liftplan', 'drawdown'];
const PART_LABELS: Record<DraftPart, string> = { threading: 'Threading', tieup: 'Tie-up', treadling: 'Treadling', liftplan: 'Liftplan', drawdown: 'Drawdown' };

/** Cell sizes in px: at least MIN_CELL however large the draft (it scrolls), at most MAX_CELL. */
const MIN_CELL = 3;
const MAX_CELL = 16;
/** Space between the parts, px. */
const GAP = 6;
/** The grids' area is at most this high before it scrolls (draftEditor.css has the same). */
const MAX_GRID_HEIGHT = 520;
/** Space between the grids and the swatch, px (draftEditor.css has the same). */
const SIDE_GAP = 12;

/** A model error's message with its function name replaced by the field the user sees. */
function relabel(e: unknown, label: string): string {
  const message = e instanceof Error ? e.message : String(e);
  return `${label}: ${message.replace(/^\w+: /, '')}`;
}

export class DraftEditor {
  private readonly root: HTMLElement;
  private readonly scroller: HTMLElement;
  private readonly top: HTMLElement;
  private readonly wraps = new Map<DraftPart, HTMLElement>();
  private readonly grids = new Map<DraftPart, GridCanvas>();
  private readonly controls: DraftControls;
  private readonly swatch: Swatch;
  private readonly body: HTMLElement;
  private readonly side: HTMLElement;
  private readonly resizeObserver: ResizeObserver | undefined;
  private current: Draft;
  private pattern: WeavePattern;
  private warp: string[] = [DEFAULT_WARP];
  private weft: string[] = [DEFAULT_WEFT];
  /** The state a drag paints (set by the press that started it). */
  private paintOn = true;
  /** The shape last laid out: a change of kind or size lays the parts out again. */
  private layoutKey = '';
  private cell = 10;

  constructor(private readonly o: DraftEditorOptions) {
    this.current = twillDraft(2, 2);
    this.pattern = draftPattern(this.current);
    this.root = document.createElement('div');
    this.root.className = 'weft-draft';

    this.controls = new DraftControls({
      kind: (kind) => this.tryEdit('Draft', () => convertDraft(this.current, kind)),
      size: (field, value) => this.resize(field, value),
      threading: (kind) => this.applyThreading(kind),
      twill: (up, down) => this.tryEdit('Tie-up', () => withTwillTieup(this.current, up, down)),
      error: (message) => this.error(message),
    });

    this.scroller = document.createElement('div');
    this.scroller.className = 'weft-draft-scroll';
    const content = document.createElement('div');
    content.className = 'weft-draft-content';
    this.top = document.createElement('div');
    this.top.className = 'weft-draft-row weft-draft-top';
    const bottom = document.createElement('div');
    bottom.className = 'weft-draft-row';
    for (const part of PARTS) {
      const grid = new GridCanvas(part, PART_LABELS[part], (col, row, gesture) => this.cellInput(part, col, row, gesture));
      grid.onCursorMoved = (col, row) => this.reveal(part, col, row);
      this.grids.set(part, grid);
      const wrap = document.createElement('div');
      wrap.className = `weft-draft-part weft-draft-${part}`;
      wrap.append(grid.canvas);
      this.wraps.set(part, wrap);
    }
    this.top.append(this.wraps.get('threading')!, this.wraps.get('tieup')!);
    bottom.append(this.wraps.get('drawdown')!, this.wraps.get('treadling')!, this.wraps.get('liftplan')!);
    content.append(this.top, bottom);
    this.scroller.append(content);

    this.swatch = new Swatch();
    const side = (this.side = document.createElement('div'));
    side.className = 'weft-draft-side';
    const swatchLabel = document.createElement('div');
    swatchLabel.className = 'weft-draft-caption';
    swatchLabel.textContent = 'Swatch';
    side.append(swatchLabel, this.swatch.canvas);

    const body = (this.body = document.createElement('div'));
    body.className = 'weft-draft-body';
    body.append(this.scroller, side);
    this.root.append(this.controls.element, body);
    o.container.append(this.root);
    this.render();
    // A change of the editor's width (a panel opened or resized) fits the cells again.
    if (typeof ResizeObserver !== 'undefined') {
      this.resizeObserver = new ResizeObserver(() => {
        if (this.cellSize() === this.cell) return;
        this.layoutKey = '';
        this.render();
      });
      this.resizeObserver.observe(body);
    }
  }

  /** Shows `d` (a copy of it); never calls onChange. @throws RangeError naming the first problem of a bad draft. */
  setDraft(d: Draft): void {
    const problems = checkDraft(d);
    if (problems.length > 0) throw new RangeError(`setDraft: ${problems[0]}`);
    this.current = copyDraft(d);
    this.pattern = draftPattern(this.current);
    this.render();
  }

  /** The draft shown (a copy). */
  get draft(): Draft {
    return copyDraft(this.current);
  }

  /** Per-thread colours ('#rrggbb', repeating; empty: the default) for the swatch. @throws RangeError for a colour that is not '#rrggbb'. */
  setColours(warp: readonly string[], weft: readonly string[]): void {
    const w = checkColours(warp, 'warp');
    const f = checkColours(weft, 'weft');
    this.warp = w;
    this.weft = f;
    this.swatch.draw(this.pattern.rows, this.warp, this.weft);
  }

  /**
   * Client-space centre of a cell. `col` and `row` are the draft's 0-based indices: threading
   * (end, shaft - 1), tieup (treadle - 1, shaft - 1), treadling (treadle - 1, pick), liftplan
   * (shaft - 1, pick), drawdown and swatch (end, pick). The cell may be scrolled out of view.
   */
  cellCentre(part: string, col: number, row: number): { x: number; y: number } {
    if (part === 'swatch') {
      const rect = this.swatch.canvas.getBoundingClientRect();
      const t = this.swatch.threadPx;
      return { x: rect.left + (col + 0.5) * t, y: rect.top + (row + 0.5) * t };
    }
    const grid = this.grids.get(part as DraftPart);
    if (!grid) throw new RangeError(`cellCentre: part '${part}' is not one of ${[...PARTS, 'swatch'].join(', ')}`);
    if (!this.visible(part as DraftPart)) throw new RangeError(`cellCentre: a ${this.current.kind} draft shows no ${part}`);
    const screen = this.toScreen(part as DraftPart, col, row);
    if (screen.col < 0 || screen.row < 0 || screen.col >= grid.cols || screen.row >= grid.rows) {
      throw new RangeError(`cellCentre: cell (${col}, ${row}) is outside the ${part} (${grid.cols} x ${grid.rows})`);
    }
    return grid.centre(screen.col, screen.row);
  }

  dispose(): void {
    this.resizeObserver?.disconnect();
    this.root.remove();
  }

  // ---- edits ----

  private error(message: string): void {
    this.o.onError?.(message);
  }

  /** Applies an edit, or reports its RangeError as `label: reason` and keeps the draft. */
  private tryEdit(label: string, edit: () => Draft): void {
    let next: Draft;
    try {
      next = edit();
    } catch (e) {
      this.error(relabel(e, label));
      this.controls.show(this.current);
      return;
    }
    this.current = next;
    this.pattern = draftPattern(next);
    this.render();
    this.o.onChange(copyDraft(next));
  }

  private resize(field: keyof DraftResize, value: number): void {
    const label = field[0]!.toUpperCase() + field.slice(1);
    this.tryEdit(label, () => resizeDraft(this.current, { [field]: value }));
  }

  private applyThreading(kind: 'straight' | 'point'): void {
    const d = this.current;
    if (d.kind === 'drawdown') return this.error('Threading: a drawdown draft has no threading; choose a four-part or liftplan draft');
    const draw = kind === 'straight' ? straightDraw : pointDraw;
    this.tryEdit('Threading', () => withThreading(d, draw(d.threading.length, d.shafts)));
  }

  /** A press or drag on a screen cell of `part`: the edit it means (see the top of this file). */
  private cellInput(part: DraftPart, col: number, row: number, gesture: CellGesture): void {
    const d = this.current;
    const at = this.fromScreen(part, col, row);
    const press = gesture === 'press';
    if (part === 'threading' && d.kind !== 'drawdown') {
      const shaft = at.row + 1;
      const on = d.threading[at.col] === shaft;
      if (press || !on) this.tryEdit('Threading', () => setThreading(d, at.col, on && press ? 0 : shaft));
    } else if (part === 'treadling' && d.kind === 'treadling') {
      const treadle = at.col + 1;
      const on = d.treadling[at.row] === treadle;
      if (press || !on) this.tryEdit('Treadling', () => setTreadling(d, at.row, on && press ? 0 : treadle));
    } else if (part === 'tieup' && d.kind === 'treadling') {
      const on = d.tieup[at.col]!.includes(at.row + 1);
      if (press) this.paintOn = !on;
      if (on !== this.paintOn) this.tryEdit('Tie-up', () => toggleTieup(d, at.col + 1, at.row + 1));
    } else if (part === 'liftplan' && d.kind === 'liftplan') {
      const on = d.liftplan[at.row]!.includes(at.col + 1);
      if (press) this.paintOn = !on;
      if (on !== this.paintOn) this.tryEdit('Liftplan', () => toggleLift(d, at.row, at.col + 1));
    } else if (part === 'drawdown') {
      const on = this.pattern.rows[at.row]![at.col] === 1;
      if (press) this.paintOn = !on;
      // On a four-part or liftplan draft toggleCell refuses, and the press reports why (once, not on each drag step).
      if (d.kind !== 'drawdown' && !press) return;
      if (on !== this.paintOn) this.tryEdit('Drawdown', () => toggleCell(d, at.col, at.row));
    }
  }

  // ---- layout and drawing ----

  private visible(part: DraftPart): boolean {
    const kind = this.current.kind;
    if (part === 'drawdown') return true;
    if (kind === 'drawdown') return false;
    if (part === 'threading') return true;
    return kind === 'liftplan' ? part === 'liftplan' : part !== 'liftplan';
  }

  /** Rows of `part` whose screen order is reversed (shaft 1 at the bottom, next to the drawdown). */
  private flipped(part: DraftPart): boolean {
    return part === 'threading' || part === 'tieup';
  }

  private toScreen(part: DraftPart, col: number, row: number): { col: number; row: number } {
    const rows = this.grids.get(part)!.rows;
    return { col, row: this.flipped(part) ? rows - 1 - row : row };
  }

  private fromScreen(part: DraftPart, col: number, row: number): { col: number; row: number } {
    return this.toScreen(part, col, row); // the flip is its own inverse
  }

  /** Cell size for the draft: as large as fits the grids' area, MIN_CELL..MAX_CELL px. */
  private cellSize(): number {
    const s = draftSize(this.current);
    const side = this.current.kind === 'treadling' ? s.treadles : this.current.kind === 'liftplan' ? s.shafts : 0;
    const above = this.current.kind === 'drawdown' ? 0 : s.shafts;
    // The room the grids may take: the body's width less the swatch beside them (the scrolling
    // area itself is only as wide as the grids it holds). Before the editor is laid out (in a
    // hidden panel, say), 640 px; the resize observer fits the cells again once it is.
    const bodyWidth = this.body.clientWidth;
    const width = bodyWidth > 0 ? bodyWidth - this.side.getBoundingClientRect().width - SIDE_GAP : 640;
    const scrollbar = 16;
    const byWidth = Math.floor((width - scrollbar - (side > 0 ? GAP : 0)) / (s.ends + side));
    const byHeight = Math.floor((MAX_GRID_HEIGHT - scrollbar - (above > 0 ? GAP : 0)) / (s.picks + above));
    return Math.max(MIN_CELL, Math.min(MAX_CELL, byWidth, byHeight));
  }

  /** The filled cells of `part`, screen order (row 0 at the top). */
  private cellsOf(part: DraftPart): Uint8Array {
    const d = this.current;
    const grid = this.grids.get(part)!;
    const cols = grid.cols;
    const cells = new Uint8Array(grid.cols * grid.rows);
    if (part === 'drawdown') {
      this.pattern.rows.forEach((r, j) => cells.set(r, j * cols));
      return cells;
    }
    if (d.kind === 'drawdown') return cells;
    const shafts = d.shafts;
    if (part === 'threading') d.threading.forEach((s, i) => s > 0 && (cells[(shafts - s) * cols + i] = 1));
    if (d.kind === 'liftplan' && part === 'liftplan') d.liftplan.forEach((l, j) => l.forEach((s) => (cells[j * cols + s - 1] = 1)));
    if (d.kind === 'treadling' && part === 'tieup') d.tieup.forEach((l, t) => l.forEach((s) => (cells[(shafts - s) * cols + t] = 1)));
    if (d.kind === 'treadling' && part === 'treadling') d.treadling.forEach((t, j) => t > 0 && (cells[j * cols + t - 1] = 1));
    return cells;
  }

  /** Grid size (cols, rows) of each part for the current draft. */
  private partSize(part: DraftPart): [number, number] {
    const s = draftSize(this.current);
    switch (part) {
      case 'threading': return [s.ends, s.shafts];
      case 'tieup': return [s.treadles, s.shafts];
      case 'treadling': return [s.treadles, s.picks];
      case 'liftplan': return [s.shafts, s.picks];
      case 'drawdown': return [s.ends, s.picks];
    }
  }

  /** Lays the parts out again when the kind or a size changed, then repaints what changed, and the swatch. */
  private render(): void {
    const d = this.current;
    const s = draftSize(d);
    const key = `${d.kind} ${s.ends} ${s.picks} ${s.shafts} ${s.treadles}`;
    if (key !== this.layoutKey) {
      this.layoutKey = key;
      this.cell = this.cellSize();
      this.top.hidden = d.kind === 'drawdown';
      for (const part of PARTS) {
        const show = this.visible(part);
        this.wraps.get(part)!.hidden = !show;
        const [cols, rows] = show ? this.partSize(part) : [0, 0];
        this.grids.get(part)!.resize(cols, rows, this.cell);
      }
    }
    for (const part of PARTS) if (this.visible(part)) this.grids.get(part)!.setCells(this.cellsOf(part));
    this.controls.show(d);
    this.swatch.draw(this.pattern.rows, this.warp, this.weft);
  }

  /** Scrolls so the keyboard cursor's cell is in view, clear of the parts pinned over the scrolling area. */
  private reveal(part: DraftPart, col: number, row: number): void {
    const grid = this.grids.get(part)!;
    const area = this.scroller.getBoundingClientRect();
    const c = grid.centre(col, row);
    // Half the cell and a margin, so the cursor ring stays clear of the edges and the pinned parts.
    const half = this.cell / 2 + Math.max(2 * this.cell, 8);
    const pinnedRight = part === 'threading' || part === 'drawdown' ? this.pinnedWidth() : 0;
    const pinnedTop = part === 'drawdown' || part === 'treadling' || part === 'liftplan' ? (this.top.hidden ? 0 : this.top.getBoundingClientRect().height) : 0;
    if (part === 'threading' || part === 'drawdown') {
      const right = area.left + this.scroller.clientWidth - pinnedRight;
      if (c.x + half > right) this.scroller.scrollLeft += c.x + half - right;
      else if (c.x - half < area.left) this.scroller.scrollLeft -= area.left - (c.x - half);
    }
    if (part !== 'threading' && part !== 'tieup') {
      const bottom = area.top + this.scroller.clientHeight;
      const top = area.top + pinnedTop;
      if (c.y + half > bottom) this.scroller.scrollTop += c.y + half - bottom;
      else if (c.y - half < top) this.scroller.scrollTop -= top - (c.y - half);
    }
  }

  /** Width of the part pinned at the right of the drawdown (treadling or liftplan), gap included. */
  private pinnedWidth(): number {
    const part = this.current.kind === 'liftplan' ? 'liftplan' : this.current.kind === 'treadling' ? 'treadling' : undefined;
    return part ? this.wraps.get(part)!.getBoundingClientRect().width : 0;
  }}
