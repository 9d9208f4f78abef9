// The yarn's controls, one per parameter, generated from the parameter declaration
// (src/model/params.ts): a slider and a number field for a number (on a log scale where the
// declaration asks), a colour well for a colour, labelled with the declaration's plain label and
// unit, its precise meaning as the tooltip, placed by its `group` (the yarn section or the advanced
// fold). A control reports a change through `onChange`; `sync` shows given values without one.
import { parameterSpecs, type FabricParams, type NumberSpec, type ParamGroup } from '../model/index.ts';

/** The yarn's keys: every number and colour of FabricParams but the weave's and the colourway's. */
export type YarnKey = Exclude<keyof FabricParams, 'pattern' | 'threadsPerUnitU' | 'threadsPerUnitV' | 'warpDiffuse' | 'weftDiffuse' | 'warpColours' | 'weftColours'>;

export function yarnKeysOf(group: ParamGroup): YarnKey[] {
  return (Object.keys(parameterSpecs) as (keyof FabricParams)[]).filter((k): k is YarnKey => {
    const spec = parameterSpecs[k];
    return spec.group === group && (spec.kind === 'number' || spec.kind === 'color');
  });
}

export interface ParamControls {
  /** Shows `values` in the controls (no onChange). */
  sync(values: Partial<Record<YarnKey, number | string>>): void;
}

/**
 * Builds the controls of `keys` into `root`. `onChange(key, value, final)`: `final` is false while
 * a slider is dragged (the studio coalesces those into one undo step).
 */
export function buildParamControls(root: HTMLElement, keys: readonly YarnKey[], onChange: (key: YarnKey, value: number | string, final: boolean) => void): ParamControls {
  root.replaceChildren();
  const syncs = new Map<YarnKey, (v: number | string) => void>();
  for (const key of keys) {
    const spec = parameterSpecs[key];
    const label = document.createElement('label');
    label.title = spec.meaning;
    label.dataset.param = key;
    const name = document.createElement('span');
    name.textContent = spec.label;
    if (spec.kind === 'number') {
      const s: NumberSpec = spec;
      if (s.unit !== '1') {
        const unit = document.createElement('span');
        unit.className = 'unit';
        unit.textContent = ` ${s.unit}`;
        name.append(unit);
      }
      const row = document.createElement('span');
      row.className = 'row';
      const range = document.createElement('input');
      range.type = 'range';
      const num = document.createElement('input');
      num.type = 'number';
      row.append(range, num);
      label.append(name, row);
      const toSlider = (v: number) => (s.logScale ? Math.log(v) : v);
      const fromSlider = (v: number) => (s.logScale ? Math.exp(v) : v);
      range.min = String(toSlider(s.min));
      range.max = String(toSlider(s.max));
      range.step = s.logScale ? String((toSlider(s.max) - toSlider(s.min)) / 500) : String(s.step);
      num.min = String(s.min);
      num.max = String(s.max);
      num.step = String(s.step);
      const show = (v: number) => {
        num.value = String(+v.toPrecision(4));
        range.value = String(toSlider(v));
      };
      const value = (v: number) => (s.integer ? Math.round(v) : +v.toPrecision(6));
      range.addEventListener('input', () => onChange(key, value(fromSlider(Number(range.value))), false));
      range.addEventListener('change', () => onChange(key, value(fromSlider(Number(range.value))), true));
      num.addEventListener('change', () => onChange(key, num.value.trim() === '' ? Number.NaN : Number(num.value), true));
      syncs.set(key, (v) => show(Number(v)));
    } else {
      const input = document.createElement('input');
      input.type = 'color';
      label.append(name, input);
      input.addEventListener('input', () => onChange(key, input.value, false));
      input.addEventListener('change', () => onChange(key, input.value, true));
      syncs.set(key, (v) => (input.value = String(v)));
    }
    root.append(label);
  }
  return {
    sync(values) {
      for (const [key, set] of syncs) {
        const v = values[key];
        if (v !== undefined) set(v);
      }
    },
  };
}

/** Fills a select with `values`, each shown as `label(value)` (text, never HTML). */
export function fillSelect(select: HTMLSelectElement, values: readonly string[], label: (v: string) => string, keepFirst = false): void {
  const first = keepFirst ? select.options[0] : undefined;
  select.replaceChildren(...(first ? [first] : []));
  for (const v of values) {
    const option = document.createElement('option');
    option.value = v;
    option.textContent = label(v);
    select.append(option);
  }
}
