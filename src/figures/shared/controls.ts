/**
 * Small labelled form controls for figure panels. Every control has a visible label that is also
 * its accessible name, and reports changes through one callback.
 */
export function addSelect(
  parent: HTMLElement,
  label: string,
  options: readonly { value: string; text: string }[],
  value: string,
  onChange: (value: string) => void,
  signal: AbortSignal,
): HTMLSelectElement {
  const wrapper = document.createElement('label');
  wrapper.append(`${label} `);
  const select = document.createElement('select');
  for (const option of options) select.add(new Option(option.text, option.value));
  select.value = value;
  select.addEventListener('change', () => onChange(select.value), { signal });
  wrapper.append(select);
  parent.append(wrapper);
  return select;
}

/** The name among an enum parameter's own that equals `raw`; a menu can only offer those, so another is a bug. */
export function choiceOf<V extends string>(spec: { readonly values: readonly V[] }, raw: string): V {
  const value = spec.values.find((v) => v === raw);
  if (value === undefined) throw new Error(`"${raw}" is not one of ${spec.values.join(', ')}`);
  return value;
}

/**
 * A menu of an enum parameter's names, in the catalog's order, so no figure repeats the list;
 * `text` words each name for the student. Reports the chosen name typed.
 */
export function addChoice<V extends string>(
  parent: HTMLElement,
  label: string,
  spec: { readonly values: readonly V[] },
  text: (value: V) => string,
  value: V,
  onChange: (value: V) => void,
  signal: AbortSignal,
): HTMLSelectElement {
  const options = spec.values.map((v) => ({ value: v, text: text(v) }));
  return addSelect(parent, label, options, value, (raw) => onChange(choiceOf(spec, raw)), signal);
}

export function addRange(
  parent: HTMLElement,
  label: string,
  range: { min: number; max: number; step: number },
  value: number,
  onInput: (value: number) => void,
  signal: AbortSignal,
): { input: HTMLInputElement; output: HTMLOutputElement } {
  const wrapper = document.createElement('label');
  wrapper.append(`${label} `);
  const input = document.createElement('input');
  input.type = 'range';
  input.min = String(range.min);
  input.max = String(range.max);
  input.step = String(range.step);
  input.value = String(value);
  const output = document.createElement('output');
  output.textContent = String(value);
  input.addEventListener(
    'input',
    () => {
      output.textContent = input.value;
      onInput(Number(input.value));
    },
    { signal },
  );
  wrapper.append(input, output);
  parent.append(wrapper);
  return { input, output };
}

export function addCheckbox(
  parent: HTMLElement,
  label: string,
  checked: boolean,
  onChange: (checked: boolean) => void,
  signal: AbortSignal,
): HTMLInputElement {
  const wrapper = document.createElement('label');
  const input = document.createElement('input');
  input.type = 'checkbox';
  input.checked = checked;
  input.addEventListener('change', () => onChange(input.checked), { signal });
  wrapper.append(input, ` ${label}`);
  parent.append(wrapper);
  return input;
}

/** A live number: "Triangles: 72". Returns a setter. */
export function addStat(parent: HTMLElement, label: string, testId?: string): (text: string) => void {
  const wrapper = document.createElement('span');
  const name = document.createElement('span');
  name.className = 'stat-label';
  name.textContent = `${label}: `;
  const value = document.createElement('span');
  value.className = 'stat';
  if (testId) value.dataset.stat = testId;
  wrapper.append(name, value);
  parent.append(wrapper);
  return (text) => {
    if (value.textContent !== text) value.textContent = text;
  };
}

/** A titled group of controls (fieldset + legend) appended to parent; returns the fieldset to fill. */
export function addFieldset(parent: HTMLElement, title: string, className: string): HTMLFieldSetElement {
  const fieldset = document.createElement('fieldset');
  fieldset.className = className;
  const legend = document.createElement('legend');
  legend.textContent = title;
  fieldset.append(legend);
  parent.append(fieldset);
  return fieldset;
}
