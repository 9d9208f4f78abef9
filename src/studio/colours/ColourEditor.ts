// The studio's colour editor: colourways (a select of them, Duplicate, Rename, Delete), and for the
// warp and the weft each a plan of stripes, edited row by row or as a weaver's sett ("K4 R24"),
// with a strip preview (planView.ts); a palette of the colours in use, labelled with their sett
// letters, that colours the selected stripe; and a small plain-weave drawdown of the two plans.
// Each edit goes through the pure operations of ../colourways.ts and is handed at once to onChange
// with the new colourways; what the user typed that cannot be used goes to onError as one message
// naming the field, and changes nothing. Plain DOM; styles in colourEditor.css (classes "wc-").
import { expandSequence, MAX_SEQUENCE_THREADS, type ThreadStripe } from '../../model/threadColours.ts';
import {
  activeColourway, checkedColourways, duplicateColourway, insertStripe, moveStripe, parseSettText, removeColourway, removeStripe, renameColourway,
  selectColourway, setStripe, settPalette, settText, updateActive, type Colourway, type Colourways,
} from '../colourways.ts';
import { button, el, markInvalid, normaliseHex, PLAN_SIDES, PlanView, showValue, type PlanSide } from './planView.ts';

export interface ColourEditorOptions {
  container: HTMLElement;
  /** Every edit, at once, with the new colourways (the studio applies the active one and records undo). */
  onChange: (cw: Colourways) => void;
  /** A problem with what the user typed: one message naming the field. */
  onError: (message: string) => void;
}

/** Threads a new stripe gets (fewer where the plan has less room left). */
const NEW_STRIPE_THREADS = 4;
/** Size of the drawdown preview, in threads (one a pixel). */
const CLOTH_SIZE = { width: 128, height: 48 };

function errorText(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}

export class ColourEditor {
  private readonly root: HTMLElement;
  private readonly select: HTMLSelectElement;
  private readonly nameField: HTMLInputElement;
  private readonly deleteButton: HTMLButtonElement;
  private readonly palette: HTMLElement;
  private readonly cloth: HTMLCanvasElement;
  private readonly plans: Record<PlanSide, PlanView>;
  private state: Colourways | undefined;
  /** The stripe the palette colours: the one whose row last had focus. */
  private selected: { side: PlanSide; index: number } | undefined;

  constructor(private readonly options: ColourEditorOptions) {
    this.root = el('div', 'wc-editor');
    this.root.dataset.colourEditor = '';
    this.root.hidden = true; // until set() gives it colourways

    const bar = el('div', 'wc-bar');
    this.select = el('select', 'wc-select');
    this.select.dataset.field = 'colourway';
    this.select.title = 'Colourway the fabric wears';
    this.select.setAttribute('aria-label', 'Colourway');
    this.nameField = el('input', 'wc-text wc-name');
    this.nameField.type = 'text';
    this.nameField.dataset.field = 'colourway-name';
    this.nameField.title = 'Colourway name: Enter renames, Escape cancels';
    this.nameField.setAttribute('aria-label', 'Colourway name');
    this.nameField.hidden = true;
    this.deleteButton = button('delete', 'Delete', 'Delete this colourway');
    const buttons = el('div', 'wc-bar-buttons');
    buttons.append(button('duplicate', 'Duplicate', 'Copy this colourway and edit the copy'), button('rename', 'Rename', 'Rename this colourway'), this.deleteButton);
    bar.append(this.select, this.nameField, buttons);

    this.palette = el('div', 'wc-palette');
    this.palette.dataset.palette = '';

    this.plans = { warp: new PlanView('warp'), weft: new PlanView('weft') };

    const clothRow = el('div', 'wc-cloth');
    this.cloth = el('canvas', 'wc-cloth-canvas');
    this.cloth.width = CLOTH_SIZE.width;
    this.cloth.height = CLOTH_SIZE.height;
    this.cloth.dataset.preview = 'cloth';
    this.cloth.title = 'The two plans woven in plain weave, one thread a pixel';
    clothRow.append(el('span', 'wc-label', 'Plain weave'), this.cloth);

    this.root.append(bar, this.palette, this.plans.warp.root, this.plans.weft.root, clothRow);
    this.root.addEventListener('click', this.onClick);
    this.root.addEventListener('input', this.onInput);
    this.root.addEventListener('change', this.onChangeEvent);
    this.root.addEventListener('keydown', this.onKeyDown);
    this.root.addEventListener('focusin', this.onFocusIn);
    // A palette swatch must not take focus from the stripe it colours.
    this.palette.addEventListener('mousedown', (e) => e.preventDefault());
    this.nameField.addEventListener('blur', () => {
      if (!this.nameField.classList.contains('wc-invalid')) this.endRename();
    });
    options.container.append(this.root);
  }

  /** Shows `cw` (no onChange); colourways that do not check out go to onError and change nothing. */
  set(cw: Colourways): void {
    let checked: Colourways;
    try {
      checked = checkedColourways(cw);
    } catch (e) {
      this.options.onError(errorText(e));
      return;
    }
    // The studio sets the document's colourways after every change it makes; when they are the
    // ones shown, nothing needs drawing (and a name being typed stays open).
    if (this.state && JSON.stringify(checked) === JSON.stringify(this.state)) return;
    const renamed = this.state && activeColourway(this.state).name;
    this.state = checked;
    if (renamed !== activeColourway(checked).name) this.endRename();
    this.render();
  }

  dispose(): void {
    this.root.removeEventListener('click', this.onClick);
    this.root.removeEventListener('input', this.onInput);
    this.root.removeEventListener('change', this.onChangeEvent);
    this.root.removeEventListener('keydown', this.onKeyDown);
    this.root.removeEventListener('focusin', this.onFocusIn);
    this.root.remove();
    this.state = undefined;
  }

  // ---- Edits ---------------------------------------------------------------------------------

  /**
   * Makes the edit `edit` computes from the current colourways: shows it and hands it to onChange;
   * an edit that throws goes to onError, prefixed by `field`, and marks `marked` invalid. Whether it was made.
   */
  private edit(edit: (cw: Colourways) => Colourways, field = '', marked?: HTMLInputElement): boolean {
    if (!this.state) return false;
    let next: Colourways;
    try {
      next = edit(this.state);
    } catch (e) {
      if (marked) markInvalid(marked);
      this.options.onError(field + errorText(e));
      return false;
    }
    if (marked) delete marked.dataset.dirty;
    this.state = next;
    this.render();
    this.options.onChange(structuredClone(next));
    return true;
  }

  /** Edits one plan of the active colourway with `change`; messages start with "Warp " or "Weft ". */
  private editPlan(side: PlanSide, change: (plan: ThreadStripe[], c: Colourway) => ThreadStripe[], marked?: HTMLInputElement): boolean {
    const key = PLAN_SIDES[side].colours;
    return this.edit((cw) => {
      const c = activeColourway(cw);
      return updateActive(cw, { [key]: change(c[key], c) });
    }, `${PLAN_SIDES[side].noun} `, marked);
  }

  private sideOf(target: Element): PlanSide | undefined {
    const side = target.closest<HTMLElement>('[data-colour-plan]')?.dataset.colourPlan;
    return side === 'warp' || side === 'weft' ? side : undefined;
  }

  private readonly onClick = (e: MouseEvent): void => {
    const target = e.target as HTMLElement;
    const swatch = target.closest<HTMLElement>('[data-colour]');
    if (swatch) return this.paintSelected(swatch.dataset.colour!);
    const action = target.closest<HTMLButtonElement>('button[data-action]');
    if (!action || action.disabled || !this.state) return;
    const side = this.sideOf(action);
    const index = PlanView.indexOf(action);
    switch (action.dataset.action) {
      case 'duplicate':
        this.edit((cw) => duplicateColourway(cw, cw.active));
        return;
      case 'rename':
        return this.startRename();
      case 'delete':
        this.edit((cw) => removeColourway(cw, cw.active));
        return;
      case 'add-stripe':
        if (side) this.addStripe(side);
        return;
      case 'remove':
        if (side && index !== undefined && this.editPlan(side, (plan) => removeStripe(plan, index))) {
          const left = activeColourway(this.state)[PLAN_SIDES[side].colours].length;
          this.focusStripe(side, left === 0 ? undefined : Math.min(index, left - 1), '[data-action=remove]');
        }
        return;
      case 'up':
      case 'down': {
        if (!side || index === undefined) return;
        const to = action.dataset.action === 'up' ? index - 1 : index + 1;
        if (this.editPlan(side, (plan) => moveStripe(plan, index, to))) this.focusStripe(side, to, `[data-action=${action.dataset.action}]`);
        return;
      }
    }
  };

  /** Selects stripe `index` of `side` and moves focus to its `selector` (or to the plan's sett where none is left). */
  private focusStripe(side: PlanSide, index: number | undefined, selector: string): void {
    this.selected = index === undefined ? undefined : { side, index };
    this.render();
    const target = index === undefined ? undefined : this.plans[side].rowElement(index, selector);
    const focusable = target && !(target as HTMLButtonElement).disabled ? target : index === undefined ? this.plans[side].sett : this.plans[side].rowElement(index, '[data-field=count]');
    focusable?.focus();
  }

  /** A new stripe of the base colour after the selected one of this plan, or at the end. */
  private addStripe(side: PlanSide): void {
    const c = activeColourway(this.state!);
    const plan = c[PLAN_SIDES[side].colours];
    const at = this.selected?.side === side && this.selected.index < plan.length ? this.selected.index + 1 : plan.length;
    let threads = 0;
    for (const s of plan) threads += s.count;
    const count = Math.max(1, Math.min(NEW_STRIPE_THREADS, MAX_SEQUENCE_THREADS - threads));
    if (this.editPlan(side, (p, colourway) => insertStripe(p, at, { count, diffuse: colourway[PLAN_SIDES[side].base] }))) {
      this.focusStripe(side, at, '[data-field=count]');
    }
  }

  /** A palette colour given to the selected stripe. */
  private paintSelected(colour: string): void {
    const sel = this.selected;
    if (!sel) {
      this.options.onError('Palette: select a stripe first (click in its row), then a colour');
      return;
    }
    this.editPlan(sel.side, (plan) => setStripe(plan, sel.index, { ...plan[sel.index], diffuse: colour }));
  }

  private readonly onInput = (e: Event): void => {
    const field = e.target as HTMLInputElement;
    const side = this.sideOf(field);
    if (field.type !== 'color') {
      // Typed text is applied on change (Enter or leaving the field); until then it is the user's.
      if (field.dataset.field) field.dataset.dirty = '';
      return;
    }
    // Colour pickers apply as they move.
    if (!side) return;
    this.applyColour(side, field, field.value);
  };

  private applyColour(side: PlanSide, field: HTMLInputElement, colour: string): void {
    if (field.dataset.field === 'base') {
      const base = PLAN_SIDES[side].base;
      if (activeColourway(this.state!)[base] !== colour) this.edit((cw) => updateActive(cw, { [base]: colour }), `${PLAN_SIDES[side].noun} base `, field);
      return;
    }
    const index = PlanView.indexOf(field);
    if (index === undefined) return;
    const plan = activeColourway(this.state!)[PLAN_SIDES[side].colours];
    if (plan[index]?.diffuse === colour) return;
    this.editPlan(side, (p) => setStripe(p, index, { ...p[index], diffuse: colour }), field);
  }

  private readonly onChangeEvent = (e: Event): void => {
    const field = e.target as HTMLInputElement | HTMLSelectElement;
    if (!this.state) return;
    if (field === this.select) {
      this.selected = undefined;
      this.edit((cw) => selectColourway(cw, Number(this.select.value)), '');
      return;
    }
    if (field === this.nameField) {
      const name = this.nameField.value;
      if (name.trim() === activeColourway(this.state).name) return this.endRename();
      if (this.edit((cw) => renameColourway(cw, cw.active, name), '', this.nameField)) this.endRename();
      return;
    }
    if (!(field instanceof HTMLInputElement)) return;
    const side = this.sideOf(field);
    if (!side) return;
    const noun = PLAN_SIDES[side].noun;
    const index = PlanView.indexOf(field);
    switch (field.dataset.field) {
      case 'sett': {
        const text = field.value;
        this.edit((cw) => {
          const c = activeColourway(cw);
          const key = PLAN_SIDES[side].colours;
          return updateActive(cw, { [key]: parseSettText(text, settPalette(c.warpColours, c.weftColours), c[key]) });
        }, `${noun} `, field);
        return;
      }
      case 'hex': {
        if (index === undefined) return;
        const hex = normaliseHex(field.value);
        if (!hex) {
          markInvalid(field);
          this.options.onError(`${noun} stripe ${index + 1} colour: ${JSON.stringify(field.value.trim())} is not an sRGB colour like "#1a2b3c"`);
          return;
        }
        this.editPlan(side, (p) => setStripe(p, index, { ...p[index], diffuse: hex }), field);
        return;
      }
      case 'count': {
        if (index === undefined) return;
        const raw = field.value.trim();
        if (raw === '') {
          markInvalid(field);
          this.options.onError(`${noun} stripe ${index + 1} count: empty; expected a whole number of threads`);
          return;
        }
        this.editPlan(side, (p) => setStripe(p, index, { ...p[index], count: Number(raw) }), field);
        return;
      }
      case 'colour':
      case 'base':
        this.applyColour(side, field, field.value);
        return;
    }
  };

  private readonly onKeyDown = (e: KeyboardEvent): void => {
    if (e.target === this.nameField && e.key === 'Escape') {
      e.preventDefault();
      this.endRename();
      this.select.focus();
    }
  };

  private readonly onFocusIn = (e: FocusEvent): void => {
    const target = e.target as HTMLElement;
    const side = this.sideOf(target);
    const index = PlanView.indexOf(target);
    if (!side || index === undefined) return;
    if (this.selected?.side === side && this.selected.index === index) return;
    this.selected = { side, index };
    this.render();
  };

  // ---- Rename ---------------------------------------------------------------------------------

  private startRename(): void {
    if (!this.state) return;
    this.nameField.hidden = false;
    this.select.hidden = true;
    showValue(this.nameField, activeColourway(this.state).name);
    this.nameField.focus();
    this.nameField.select();
  }

  private endRename(): void {
    this.nameField.hidden = true;
    this.nameField.classList.remove('wc-invalid');
    delete this.nameField.dataset.dirty;
    this.select.hidden = false;
  }

  // ---- Showing the state ------------------------------------------------------------------------

  private render(): void {
    const cw = this.state;
    this.root.hidden = !cw;
    if (!cw) return;
    const c = activeColourway(cw);

    // The colourway select: options rebuilt only when the names change.
    const names = cw.list.map((x) => x.name);
    const shown = [...this.select.options].map((o) => o.text);
    if (names.join('\n') !== shown.join('\n')) {
      this.select.replaceChildren(...names.map((name, i) => new Option(name, String(i))));
    }
    this.select.value = String(cw.active);
    this.deleteButton.disabled = cw.list.length === 1;

    if (this.selected && this.selected.index >= c[PLAN_SIDES[this.selected.side].colours].length) this.selected = undefined;
    const letters = settPalette(c.warpColours, c.weftColours);
    for (const side of ['warp', 'weft'] as const) {
      const plan = c[PLAN_SIDES[side].colours];
      this.plans[side].update(plan, c[PLAN_SIDES[side].base], settText(plan, letters), this.selected?.side === side ? this.selected.index : undefined);
    }
    this.renderPalette(c, letters);
    this.paintCloth(c);
  }

  /** Swatches of the colours in use (base colours and stripes), each with its sett letter. */
  private renderPalette(c: Colourway, letters: Record<string, string>): void {
    const letterOf = new Map<string, string>();
    for (const [name, colour] of Object.entries(letters)) if (!letterOf.has(colour.toLowerCase())) letterOf.set(colour.toLowerCase(), name);
    const colours = new Set<string>();
    for (const s of [...c.warpColours, ...c.weftColours]) colours.add(s.diffuse.toLowerCase());
    colours.add(c.warpDiffuse.toLowerCase());
    colours.add(c.weftDiffuse.toLowerCase());
    const swatches = [...colours].map((colour) => {
      const b = el('button', 'wc-chip');
      b.type = 'button';
      b.dataset.colour = colour;
      b.style.background = colour;
      const letter = letterOf.get(colour) ?? '';
      b.textContent = letter;
      b.classList.toggle('wc-chip-light', lightness(colour) > 0.6);
      b.title = `${colour}${letter ? ` (${letter} in the sett)` : ''}: colour the selected stripe`;
      b.setAttribute('aria-label', b.title);
      return b;
    });
    this.palette.replaceChildren(el('span', 'wc-label', 'Palette'), ...swatches);
  }

  /** The two plans woven in plain weave: warp on top where end + pick is even. */
  private paintCloth(c: Colourway): void {
    const ctx = this.cloth.getContext('2d');
    if (!ctx) return;
    const warp = expandSequence(c.warpColours, c.warpDiffuse, c.warpDiffuse).diffuse;
    const weft = expandSequence(c.weftColours, c.weftDiffuse, c.weftDiffuse).diffuse;
    const image = ctx.createImageData(CLOTH_SIZE.width, CLOTH_SIZE.height);
    const rgb = new Map<string, number[]>();
    const channels = (hex: string) => rgb.get(hex) ?? rgb.set(hex, [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16))).get(hex)!;
    for (let y = 0; y < CLOTH_SIZE.height; y++) {
      for (let x = 0; x < CLOTH_SIZE.width; x++) {
        const [r, g, b] = channels((x + y) % 2 === 0 ? warp[x % warp.length] : weft[y % weft.length]);
        const o = 4 * (y * CLOTH_SIZE.width + x);
        image.data.set([r, g, b, 255], o);
      }
    }
    ctx.putImageData(image, 0, 0);
  }
}

/** Rough lightness of an sRGB hex colour in [0, 1] (for a legible letter on a swatch). */
function lightness(hex: string): number {
  const [r, g, b] = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16) / 255);
  return 0.299 * r + 0.587 * g + 0.114 * b;
}
