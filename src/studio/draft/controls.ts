// The draft editor's controls, above its grids: the kind of draft (four-part, liftplan, drawdown
// only), the four sizes as number inputs with their limits, the threading quick buttons (straight
// and point draw) and the twill tie-up buttons. They hold no draft: the editor passes each user
// action to its handlers and calls show() with the draft after every change, which sets the
// values and disables what the draft's kind does not have (no treadles on a liftplan, no loom on
// a drawdown). A typed size is read here and handed on as a number, or reported by name when it is
// not a whole number in range, and the input goes back to the draft's value.
import { MAX_PATTERN_SIZE } from '../../model/params.ts';
import { MAX_DRAFT_SHAFTS, MAX_DRAFT_TREADLES, draftSize } from '../../model/draft.ts';
import type { Draft, DraftKind, DraftSize } from '../../model/draft.ts';

export type SizeField = keyof DraftSize;

export interface ControlHandlers {
  kind(kind: DraftKind): void;
  size(field: SizeField, value: number): void;
  threading(kind: 'straight' | 'point'): void;
  twill(up: number, down: number): void;
  /** A typed value that is not usable: one message naming the field. */
  error(message: string): void;
}

const KIND_LABELS: readonly [DraftKind, string][] = [
  ['treadling', 'four-part'],
  ['liftplan', 'liftplan'],
  ['drawdown', 'drawdown only'],
];

const SIZE_FIELDS: readonly { field: SizeField; label: string; max: number }[] = [
  { field: 'ends', label: 'Ends', max: MAX_PATTERN_SIZE },
  { field: 'picks', label: 'Picks', max: MAX_PATTERN_SIZE },
  { field: 'shafts', label: 'Shafts', max: MAX_DRAFT_SHAFTS },
  { field: 'treadles', label: 'Treadles', max: MAX_DRAFT_TREADLES },
];

const TWILLS: readonly { label: string; up: number; down: number }[] = [
  { label: 'Plain', up: 1, down: 1 },
  { label: '2/1 twill', up: 2, down: 1 },
  { label: '2/2 twill', up: 2, down: 2 },
  { label: '3/1 twill', up: 3, down: 1 },
];

/** The message for a typed size that is not a whole number in 1..max, or undefined when it is. */
export function sizeProblem(label: string, raw: string, max: number): string | undefined {
  const text = raw.trim();
  const v = Number(text);
  if (text === '' || !Number.isInteger(v)) return `${label}: '${text.length > 20 ? `${text.slice(0, 17)}...` : text}' is not a whole number (1..${max})`;
  if (v < 1 || v > max) return `${label}: ${v} is out of range 1..${max}`;
  return undefined;
}

function button(text: string, onClick: () => void): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.addEventListener('click', onClick);
  return b;
}

export class DraftControls {
  readonly element: HTMLElement;
  private readonly kindSelect: HTMLSelectElement;
  private readonly inputs = new Map<SizeField, HTMLInputElement>();
  private readonly threadingButtons: HTMLButtonElement[];
  private readonly twillButtons: HTMLButtonElement[];
  private draft: Draft | undefined;

  constructor(private readonly on: ControlHandlers) {
    this.element = document.createElement('div');
    this.element.className = 'weft-draft-controls';

    const kindLabel = document.createElement('label');
    kindLabel.textContent = 'Draft ';
    this.kindSelect = document.createElement('select');
    this.kindSelect.name = 'kind';
    for (const [value, text] of KIND_LABELS) this.kindSelect.add(new Option(text, value));
    this.kindSelect.addEventListener('change', () => this.on.kind(this.kindSelect.value as DraftKind));
    kindLabel.append(this.kindSelect);
    this.element.append(kindLabel);

    const sizes = document.createElement('span');
    sizes.className = 'weft-draft-sizes';
    for (const { field, label, max } of SIZE_FIELDS) {
      const l = document.createElement('label');
      l.textContent = `${label} `;
      const input = document.createElement('input');
      input.type = 'number';
      input.name = field;
      input.min = '1';
      input.max = String(max);
      input.step = '1';
      input.addEventListener('change', () => this.sizeChanged(field, label, max, input));
      this.inputs.set(field, input);
      l.append(input);
      sizes.append(l);
    }
    this.element.append(sizes);

    const threading = document.createElement('span');
    threading.className = 'weft-draft-group';
    threading.setAttribute('role', 'group');
    threading.setAttribute('aria-label', 'Threading');
    this.threadingButtons = [button('Straight draw', () => this.on.threading('straight')), button('Point draw', () => this.on.threading('point'))];
    threading.append(...this.threadingButtons);
    this.element.append(threading);

    const tieup = document.createElement('span');
    tieup.className = 'weft-draft-group';
    tieup.setAttribute('role', 'group');
    tieup.setAttribute('aria-label', 'Tie-up');
    const tieupLabel = document.createElement('span');
    tieupLabel.textContent = 'Tie-up';
    this.twillButtons = TWILLS.map(({ label, up, down }) => button(label, () => this.on.twill(up, down)));
    tieup.append(tieupLabel, ...this.twillButtons);
    this.element.append(tieup);
  }

  private sizeChanged(field: SizeField, label: string, max: number, input: HTMLInputElement): void {
    const problem = sizeProblem(label, input.value, max);
    if (problem) {
      this.on.error(problem);
      if (this.draft) this.show(this.draft);
      return;
    }
    this.on.size(field, Number(input.value));
  }

  /** Shows `d`'s kind and sizes, and enables what its kind has. */
  show(d: Draft): void {
    this.draft = d;
    this.kindSelect.value = d.kind;
    const size = draftSize(d);
    const has: Record<SizeField, boolean> = { ends: true, picks: true, shafts: d.kind !== 'drawdown', treadles: d.kind === 'treadling' };
    for (const [field, input] of this.inputs) {
      input.disabled = !has[field];
      input.value = has[field] ? String(size[field]) : '';
    }
    for (const b of this.threadingButtons) b.disabled = d.kind === 'drawdown';
    for (const b of this.twillButtons) b.disabled = d.kind !== 'treadling';
  }
}
