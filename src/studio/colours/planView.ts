// The DOM of one colour plan in the colour editor, the warp's or the weft's: its base colour, the
// sett as text, the threads a repeat, a strip painting the plan one thread a pixel, and a row per
// stripe (colour swatch, hex, thread count, up, down, remove) with "Add stripe". It only shows a
// plan and hands back its elements: ColourEditor.ts listens to them (one delegated listener) and
// makes the edits. Updating reuses the rows in place, so that focus stays where the user is, and
// leaves alone a field the user is typing in (marked data-dirty) until it is committed.
import { expandSequence, type ThreadStripe } from '../../model/threadColours.ts';

export type PlanSide = 'warp' | 'weft';

/** What each side is called and which colourway fields it edits. */
export const PLAN_SIDES = {
  warp: { title: 'Warp (ends)', noun: 'Warp', colours: 'warpColours', base: 'warpDiffuse' },
  weft: { title: 'Weft (picks)', noun: 'Weft', colours: 'weftColours', base: 'weftDiffuse' },
} as const;

/** Internal width of the strip preview, in pixels (one a thread up to this many threads). */
const STRIP_WIDTH = 256;

/** An element with a class, and optionally text. */
export function el<K extends keyof HTMLElementTagNameMap>(tag: K, className: string, text?: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
}

export function button(action: string, text: string, title: string): HTMLButtonElement {
  const b = el('button', `wc-button wc-${action}`, text);
  b.type = 'button';
  b.dataset.action = action;
  b.title = title;
  b.setAttribute('aria-label', title);
  return b;
}

function input(type: string, field: string, className: string, title: string): HTMLInputElement {
  const i = el('input', className);
  i.type = type;
  i.dataset.field = field;
  i.title = title;
  i.setAttribute('aria-label', title);
  i.spellcheck = false;
  i.autocomplete = 'off';
  return i;
}

/** A field's value shown, unless the user is typing in it; showing a value clears its error mark. */
export function showValue(field: HTMLInputElement, value: string): void {
  if (document.activeElement === field && field.dataset.dirty !== undefined) return;
  delete field.dataset.dirty;
  field.classList.remove('wc-invalid');
  field.removeAttribute('aria-invalid');
  if (field.value !== value) field.value = value;
}

/** Marks a field whose text was refused; it keeps the text so that the user can correct it. */
export function markInvalid(field: HTMLInputElement): void {
  field.dataset.dirty = '';
  field.classList.add('wc-invalid');
  field.setAttribute('aria-invalid', 'true');
}

/** "#abc", "abc", "#AABBCC" or "aabbcc" as "#aabbcc"; undefined for anything else. */
export function normaliseHex(text: string): string | undefined {
  const t = text.trim().replace(/^#/, '').toLowerCase();
  if (/^[0-9a-f]{6}$/.test(t)) return '#' + t;
  if (/^[0-9a-f]{3}$/.test(t)) return '#' + [...t].map((c) => c + c).join('');
  return undefined;
}

/** Paints the plan along the strip, one thread a pixel and repeating, or squeezed when it is longer. */
function paintStrip(canvas: HTMLCanvasElement, plan: ThreadStripe[], base: string): void {
  const ctx = canvas.getContext('2d');
  if (!ctx) return;
  const threads = expandSequence(plan, base, base).diffuse;
  const n = threads.length;
  for (let x = 0; x < STRIP_WIDTH; x++) {
    ctx.fillStyle = threads[n <= STRIP_WIDTH ? x % n : Math.floor((x * n) / STRIP_WIDTH)];
    ctx.fillRect(x, 0, 1, 1);
  }
}

/** One stripe's row and its fields. */
interface StripeRow {
  row: HTMLElement;
  number: HTMLElement;
  colour: HTMLInputElement;
  hex: HTMLInputElement;
  count: HTMLInputElement;
  up: HTMLButtonElement;
  down: HTMLButtonElement;
}

export class PlanView {
  readonly root: HTMLElement;
  readonly base: HTMLInputElement;
  readonly sett: HTMLInputElement;
  private readonly baseHex: HTMLElement;
  private readonly total: HTMLElement;
  private readonly strip: HTMLCanvasElement;
  private readonly rowList: HTMLElement;
  private readonly empty: HTMLElement;
  private readonly rows: StripeRow[] = [];

  constructor(readonly side: PlanSide) {
    const names = PLAN_SIDES[side];
    this.root = el('section', 'wc-plan');
    this.root.dataset.colourPlan = side;

    const head = el('div', 'wc-plan-head');
    head.append(el('span', 'wc-title', names.title));
    const baseLabel = el('span', 'wc-base', 'Base');
    this.base = input('color', 'base', 'wc-swatch', `${names.noun} base colour: every thread's colour when the plan is empty`);
    this.baseHex = el('span', 'wc-base-hex');
    baseLabel.append(this.base, this.baseHex);
    head.append(baseLabel);

    const settRow = el('div', 'wc-sett');
    settRow.append(el('span', 'wc-label', 'Sett'));
    this.sett = input('text', 'sett', 'wc-text wc-sett-text', `${names.noun} sett: a letter and a thread count a stripe, "K4 R24 K24 Y4"; a half sett marks its pivots, "B/22 K2 B/4"; any colour as "#1a2b3c×12". Enter applies it.`);
    this.sett.placeholder = 'K4 R24 K24 Y4';
    settRow.append(this.sett);

    const info = el('div', 'wc-info');
    this.total = el('span', 'wc-total');
    this.total.dataset.total = side;
    this.strip = el('canvas', 'wc-strip');
    this.strip.width = STRIP_WIDTH;
    this.strip.height = 1;
    this.strip.dataset.preview = side;
    this.strip.title = `${names.noun} plan, one thread a pixel, repeating`;
    info.append(this.strip, this.total);

    this.rowList = el('div', 'wc-rows');
    this.empty = el('div', 'wc-empty', `No stripes: every ${side === 'warp' ? 'end' : 'pick'} has the base colour.`);
    const add = button('add-stripe', 'Add stripe', `Add a stripe to the ${side} plan (after the selected one)`);
    const foot = el('div', 'wc-plan-foot');
    foot.append(add);

    this.root.append(head, settRow, info, this.empty, this.rowList, foot);
  }

  /** The stripe index of a row element (or of an element inside one); undefined outside rows. */
  static indexOf(target: Element): number | undefined {
    const row = target.closest<HTMLElement>('[data-stripe]');
    return row ? Number(row.dataset.stripe) : undefined;
  }

  /** The field or button `selector` of stripe `index`'s row, to move focus there. */
  rowElement(index: number, selector: string): HTMLElement | undefined {
    return this.rows[index]?.row.querySelector<HTMLElement>(selector) ?? undefined;
  }

  private makeRow(index: number): StripeRow {
    const noun = PLAN_SIDES[this.side].noun;
    const row = el('div', 'wc-row');
    row.dataset.stripe = String(index);
    const number = el('span', 'wc-num');
    const colour = input('color', 'colour', 'wc-swatch', `${noun} stripe colour`);
    const hex = input('text', 'hex', 'wc-text wc-hex', `${noun} stripe colour as sRGB hex, "#1a2b3c"`);
    hex.maxLength = 7;
    const count = input('number', 'count', 'wc-count', `${noun} stripe: threads`);
    count.min = '1';
    count.step = '1';
    const up = button('up', '↑', 'Move the stripe up');
    const down = button('down', '↓', 'Move the stripe down');
    const remove = button('remove', '×', 'Remove the stripe');
    row.append(number, colour, hex, count, up, down, remove);
    return { row, number, colour, hex, count, up, down };
  }

  /** Shows `plan` on base colour `base`, its sett text, and which stripe is selected. */
  update(plan: ThreadStripe[], base: string, sett: string, selected: number | undefined): void {
    showValue(this.base, base);
    this.baseHex.textContent = base;
    showValue(this.sett, sett);
    while (this.rows.length < plan.length) {
      const r = this.makeRow(this.rows.length);
      this.rows.push(r);
      this.rowList.append(r.row);
    }
    while (this.rows.length > plan.length) this.rows.pop()!.row.remove();
    plan.forEach((stripe, i) => {
      const r = this.rows[i];
      r.number.textContent = String(i + 1);
      showValue(r.colour, stripe.diffuse.toLowerCase());
      showValue(r.hex, stripe.diffuse.toLowerCase());
      showValue(r.count, String(stripe.count));
      r.up.disabled = i === 0;
      r.down.disabled = i === plan.length - 1;
      r.row.classList.toggle('wc-selected', i === selected);
    });
    this.empty.hidden = plan.length > 0;
    let threads = 0;
    for (const s of plan) threads += s.count;
    this.total.textContent = plan.length === 0 ? 'no plan' : `${threads} thread${threads === 1 ? '' : 's'} a repeat`;
    paintStrip(this.strip, plan, base);
  }
}
