/**
 * The workbench's controls and live numbers: the model, mode, displacement, display and view rows;
 * the stats group with its status line; the colour legend's DOM. Every change goes out through
 * `commit`; `sync` mirrors a state back into the controls (a new step, a link, a view button).
 */
import { PROCEDURAL_HEIGHT_DESCRIPTIONS } from '../../tess/displacement/procedural-maps.ts';
import type { UpAxis } from '../../tess/patches/models/index.ts';
import { type ParamSpec, rangeOf } from '../params.ts';
import { addCheckbox, addChoice, addRange, addSelect, addStat, choiceOf } from '../shared/controls.ts';
import type { Legend } from './workbench-colouring.ts';
import type { ViewAngles } from './workbench-framing.ts';
import { FILE_MODEL, RULE_CHOICES, WORKBENCH_SCHEMA as SCHEMA, type WorkbenchState } from './workbench-state.ts';

const DISPLACE_RULE_TEXT: Readonly<Record<WorkbenchState['displaceRule'], string>> = {
  mipmap: 'min/max mipmap (certified)',
  midpoint: 'midpoint tests on the displaced surface',
  subpixel: 'split to one pixel (brute force)',
};

const MODEL_TEXT: Readonly<Record<(typeof SCHEMA.model.values)[number], string>> = {
  teapot: 'Utah teapot (32 patches)',
  teacup: 'teacup (26 patches)',
  teaspoon: 'teaspoon (16 patches)',
  saddle: 'saddle (1 patch)',
  wave: 'wave (1 patch)',
  bump: 'bump (1 patch)',
  flat: 'flat (1 patch)',
  'collapsed-edge': 'collapsed edge, a pole (1 patch)',
  'four-outcomes': 'four outcomes (1 patch)',
};

const MODE_TEXT: Readonly<Record<WorkbenchState['mode'], string>> = {
  uniform: 'Uniform: N × N per patch',
  adaptive: 'Adaptive: split until flat',
  mixed: 'Mixed: split to size, then dice',
};

const CENTRE_ONLY_TEXT: Readonly<Record<WorkbenchState['centreOnly'], string>> = {
  both: 'split both ways (the lecture)',
  'larger-edge': 'split once, across the larger edge deviation',
};

const COLOUR_TEXT: Readonly<Record<WorkbenchState['colour'], string>> = {
  plain: 'plain',
  patch: 'by patch',
  depth: 'by subdivision depth',
  error: 'by measured error',
};

const UP_AXES = { values: ['z', 'y'] } as const satisfies { values: readonly UpAxis[] };
const UP_AXIS_TEXT: Readonly<Record<UpAxis, string>> = { z: 'z (like the teapot)', y: 'y (like the teacup)' };

/** One press of a view button turns this far, or zooms by this factor. */
const VIEW_TURN_DEG = 15;
const VIEW_ZOOM_STEP = 1.25;

function roundTo2Significant(value: number): number {
  return Number(value.toPrecision(2));
}
const wrapDegrees = (a: number): number => ((((a + 180) % 360) + 360) % 360) - 180;
const clampTo = (v: number, lo: number, hi: number): number => Math.min(hi, Math.max(lo, v));
const labelOf = (input: HTMLElement): HTMLElement => input.closest('label') as HTMLElement;

export interface StatSetters {
  triangles(text: string): void;
  vertices(text: string): void;
  maxError(text: string): void;
  meanError(text: string): void;
  openEdges(text: string): void;
  time(text: string): void;
  status(text: string): void;
  /** A cap that was hit, or a decimated drawing: said under the numbers. */
  note(text: string): void;
}

export interface WorkbenchControls {
  readonly fileInput: HTMLInputElement;
  /** The result beside the settings: the live numbers, with room under them for the chart. */
  readonly result: HTMLElement;
  readonly stats: HTMLElement;
  readonly set: StatSetters;
  /** Which way is up in the user's file. */
  fileUpAxis(): UpAxis;
  /** A problem the student should fix (a failed job, a bad file), or null to clear it. */
  showError(text: string | null): void;
  hasError(): boolean;
  sync(state: WorkbenchState, file: { name: string; patchCount: number } | null): void;
}

export interface ControlHooks {
  signal: AbortSignal;
  state(): WorkbenchState;
  commit(change: Partial<WorkbenchState>): void;
  /** The step's own view, for "Reset view". */
  stepView(): ViewAngles;
  onUpAxis(axis: UpAxis): void;
}

export function createWorkbenchControls(root: HTMLElement, hooks: ControlHooks): WorkbenchControls {
  const { signal, commit } = hooks;
  const initial = hooks.state();
  const result = document.createElement('div');
  result.className = 'workbench-panel';
  const groups = document.createElement('div');
  groups.className = 'workbench-groups';
  root.append(result, groups);
  /**
   * A group of settings that folds away, so the open ones fit beside the result without the
   * controls running on below the screen; a fieldset inside keeps the group's name for screen readers.
   */
  const row = (title: string, open = true): HTMLElement => {
    const details = document.createElement('details');
    details.className = 'workbench-group';
    details.open = open;
    const summary = document.createElement('summary');
    summary.textContent = title;
    const fieldset = document.createElement('fieldset');
    fieldset.className = 'workbench-row';
    fieldset.setAttribute('aria-label', title);
    details.append(summary, fieldset);
    groups.append(details);
    return fieldset;
  };
  const rowModel = row('Which surface');
  const rowMode = row('How to tessellate');
  const rowDisplace = row('Displacement');
  const rowDisplay = row('How to draw');

  // Not addChoice: once a file is loaded the menu also offers it, under FILE_MODEL.
  const modelSelect = addSelect(
    rowModel,
    'Model',
    SCHEMA.model.values.map((name) => ({ value: name, text: MODEL_TEXT[name] })),
    initial.model,
    (value) => commit({ model: value === FILE_MODEL ? FILE_MODEL : choiceOf(SCHEMA.model, value) }),
    signal,
  );
  const fileLabel = document.createElement('label');
  fileLabel.className = 'workbench-file';
  fileLabel.append('Load a patch file (.bpt or teaset) ');
  const fileInput = document.createElement('input');
  fileInput.type = 'file';
  fileInput.accept = '.bpt,.txt,.teaset,text/plain';
  fileLabel.append(fileInput);
  rowModel.append(fileLabel);
  // A file does not say which way is up (the Newell teapot is z-up, its cup and spoon y-up).
  let upAxis: UpAxis = 'z';
  const upSelect = addChoice(
    rowModel,
    'Your file’s up axis',
    UP_AXES,
    (axis) => UP_AXIS_TEXT[axis],
    upAxis,
    (axis) => {
      upAxis = axis;
      hooks.onUpAxis(upAxis);
    },
    signal,
  );

  const modeSelect = addChoice(
    rowMode,
    'Mode',
    SCHEMA.mode,
    (mode) => MODE_TEXT[mode],
    initial.mode,
    (mode) => commit({ mode }),
    signal,
  );
  const segmentsRange = addRange(
    rowMode,
    'Segments N',
    rangeOf(SCHEMA.segments),
    initial.segments,
    (value) => commit({ segments: value }),
    signal,
  );
  const pixelsBox = addCheckbox(
    rowMode,
    'Tolerance and error in pixels',
    initial.pixels,
    (checked) => commit({ pixels: checked }),
    signal,
  );
  const toleranceRange = addLogRange(rowMode, 'Tolerance (world units)', SCHEMA.tolerance, initial.tolerance, (value) =>
    commit({ tolerance: value }),
  );
  const pixelRange = addLogRange(
    rowMode,
    'Tolerance (pixels)',
    SCHEMA.pixelTolerance,
    initial.pixelTolerance,
    (value) => commit({ pixelTolerance: value }),
  );
  const rulesSelect = addChoice(
    rowMode,
    'Rules',
    SCHEMA.rules,
    (rules) => RULE_CHOICES[rules].text,
    initial.rules,
    (rules) => commit({ rules }),
    signal,
  );
  const centreSelect = addChoice(
    rowMode,
    'Only the centre fails',
    SCHEMA.centreOnly,
    (centreOnly) => CENTRE_ONLY_TEXT[centreOnly],
    initial.centreOnly,
    (centreOnly) => commit({ centreOnly }),
    signal,
  );
  const subpatchRange = addRange(
    rowMode,
    'Sub-patch size (pixels)',
    rangeOf(SCHEMA.subpatch, 1),
    initial.subpatch,
    (value) => commit({ subpatch: value }),
    signal,
  );
  const diceRange = addRange(
    rowMode,
    'Dice K',
    rangeOf(SCHEMA.dice),
    initial.dice,
    (value) => commit({ dice: value }),
    signal,
  );
  const stitchBox = addCheckbox(
    rowMode,
    'Crack-free stitching',
    initial.stitch,
    (checked) => commit({ stitch: checked }),
    signal,
  );

  const displaceSelect = addChoice(
    rowDisplace,
    'Displacement map',
    SCHEMA.displace,
    (name) => (name === 'none' ? 'none' : `${name}: ${PROCEDURAL_HEIGHT_DESCRIPTIONS[name]}`),
    initial.displace,
    (displace) => commit({ displace }),
    signal,
  );
  const amplitudeRange = addRange(
    rowDisplace,
    'Displacement amplitude (world units)',
    rangeOf(SCHEMA.amplitude, 0.01),
    initial.amplitude,
    (value) => commit({ amplitude: value }),
    signal,
  );
  const displaceRuleSelect = addChoice(
    rowDisplace,
    'Displacement rule',
    SCHEMA.displaceRule,
    (rule) => DISPLACE_RULE_TEXT[rule],
    initial.displaceRule,
    (displaceRule) => commit({ displaceRule }),
    signal,
  );

  const colourSelect = addChoice(
    rowDisplay,
    'Colour',
    SCHEMA.colour,
    (colour) => COLOUR_TEXT[colour],
    initial.colour,
    (colour) => commit({ colour }),
    signal,
  );
  const wireBox = addCheckbox(
    rowDisplay,
    'Wireframe',
    initial.wireframe,
    (checked) => commit({ wireframe: checked }),
    signal,
  );

  // The view by buttons too (keyboard, presentation clicker); dragging and scrolling do the same.
  // Folded at first: dragging and scrolling do the same, and the buttons take several lines.
  const rowView = row('View buttons (or drag to turn, scroll to zoom)', false);
  const elevationTo = (v: number): number => clampTo(v, SCHEMA.elevation.min, SCHEMA.elevation.max);
  const zoomTo = (v: number): number => clampTo(Number(v.toFixed(3)), SCHEMA.zoom.min, SCHEMA.zoom.max);
  const viewButtons: [string, (s: WorkbenchState) => Partial<WorkbenchState>][] = [
    ['Turn left', (s) => ({ azimuth: wrapDegrees(s.azimuth - VIEW_TURN_DEG) })],
    ['Turn right', (s) => ({ azimuth: wrapDegrees(s.azimuth + VIEW_TURN_DEG) })],
    ['Look from higher', (s) => ({ elevation: elevationTo(s.elevation + VIEW_TURN_DEG) })],
    ['Look from lower', (s) => ({ elevation: elevationTo(s.elevation - VIEW_TURN_DEG) })],
    ['Closer', (s) => ({ zoom: zoomTo(s.zoom * VIEW_ZOOM_STEP) })],
    ['Farther', (s) => ({ zoom: zoomTo(s.zoom / VIEW_ZOOM_STEP) })],
    ['Reset view', () => ({ ...hooks.stepView() })],
  ];
  for (const [text, change] of viewButtons) {
    const button = document.createElement('button');
    button.type = 'button';
    button.textContent = text;
    button.addEventListener('click', () => commit(change(hooks.state())), { signal });
    rowView.append(button);
  }

  const stats = document.createElement('div');
  stats.className = 'workbench-stats';
  stats.setAttribute('aria-label', 'Result');
  stats.setAttribute('role', 'group');
  const triangles = addStat(stats, 'Triangles', 'triangles');
  const vertices = addStat(stats, 'Vertices', 'vertices');
  const maxError = addStat(stats, 'Max error', 'max-error');
  const meanError = addStat(stats, 'Mean error', 'mean-error');
  const openEdges = addStat(stats, 'Open edges', 'open-edges');
  const time = addStat(stats, 'Worker time', 'ms');
  const statusLine = document.createElement('p');
  statusLine.className = 'workbench-status';
  statusLine.dataset.stat = 'status';
  statusLine.setAttribute('role', 'status');
  stats.append(statusLine);
  const note = document.createElement('p');
  note.className = 'workbench-note';
  note.setAttribute('role', 'status');
  const message = document.createElement('p');
  message.className = 'workbench-message';
  message.setAttribute('role', 'alert');
  message.hidden = true;
  stats.append(note);
  const chartNote = document.createElement('p');
  chartNote.className = 'workbench-note';
  chartNote.dataset.stat = 'chart-note';
  chartNote.hidden = true;
  stats.append(chartNote);
  result.append(stats);
  root.prepend(message); // right under the figure, where the student looks

  /** A slider over log10 of the value (tolerances span decades); shows and announces the value. */
  function addLogRange(
    parent: HTMLElement,
    label: string,
    spec: ParamSpec,
    value: number,
    onInput: (value: number) => void,
  ) {
    const { min, max } = rangeOf(spec);
    const range = addRange(
      parent,
      label,
      { min: Math.log10(min), max: Math.log10(max), step: 0.05 },
      Math.log10(value),
      (exponent) => {
        const v = roundTo2Significant(10 ** exponent);
        show(v);
        onInput(v);
      },
      signal,
    );
    const show = (v: number): void => {
      range.output.textContent = String(v);
      range.input.setAttribute('aria-valuetext', String(v));
    };
    show(value);
    return {
      set(v: number): void {
        range.input.value = String(Math.log10(v));
        show(v);
      },
      label: labelOf(range.input),
    };
  }

  function setRange(range: { input: HTMLInputElement; output: HTMLOutputElement }, value: number): void {
    range.input.value = String(value);
    range.output.textContent = String(value);
  }

  return {
    fileInput,
    result,
    stats,
    set: {
      triangles,
      vertices,
      maxError,
      meanError,
      openEdges,
      time,
      status: (text) => {
        if (statusLine.textContent !== text) statusLine.textContent = text;
      },
      note: (text) => {
        note.textContent = text;
      },
    },
    fileUpAxis: () => upAxis,
    showError(text) {
      message.hidden = text === null;
      message.textContent = text ?? '';
    },
    hasError: () => !message.hidden,
    sync(state, file) {
      const fileText = file ? `your file: ${file.name} (${file.patchCount} patches)` : '';
      if (state.model === FILE_MODEL && file && !modelSelect.querySelector(`option[value="${FILE_MODEL}"]`))
        modelSelect.add(new Option(fileText, FILE_MODEL));
      const fileOption = modelSelect.querySelector<HTMLOptionElement>(`option[value="${FILE_MODEL}"]`);
      if (fileOption && file) fileOption.text = fileText;
      modelSelect.value = state.model;
      modeSelect.value = state.mode;
      setRange(segmentsRange, state.segments);
      pixelsBox.checked = state.pixels;
      toleranceRange.set(state.tolerance);
      pixelRange.set(state.pixelTolerance);
      rulesSelect.value = state.rules;
      centreSelect.value = state.centreOnly;
      setRange(subpatchRange, state.subpatch);
      setRange(diceRange, state.dice);
      stitchBox.checked = state.stitch;
      displaceSelect.value = state.displace;
      setRange(amplitudeRange, state.amplitude);
      displaceRuleSelect.value = state.displaceRule;
      colourSelect.value = state.colour;
      wireBox.checked = state.wireframe;
      // Each mode shows only its own parameters.
      labelOf(segmentsRange.input).hidden = state.mode !== 'uniform';
      toleranceRange.label.hidden = state.mode !== 'adaptive' || state.pixels;
      pixelRange.label.hidden = state.mode !== 'adaptive' || !state.pixels;
      labelOf(rulesSelect).hidden = state.mode !== 'adaptive';
      // The certified bound judges the whole sub-rectangle: it has no centre test.
      labelOf(centreSelect).hidden = state.mode !== 'adaptive' || state.rules === 'bound';
      labelOf(subpatchRange.input).hidden = state.mode !== 'mixed';
      labelOf(diceRange.input).hidden = state.mode !== 'mixed';
      labelOf(stitchBox).hidden = state.mode === 'uniform';
      labelOf(amplitudeRange.input).hidden = state.displace === 'none';
      // A uniform grid is only moved onto the displaced surface: the rule changes nothing there.
      labelOf(displaceRuleSelect).hidden = state.displace === 'none' || state.mode === 'uniform';
      chartNote.textContent =
        state.displace === 'none'
          ? ''
          : 'The chart is of the surface without displacement (measuring displaced meshes densely is too slow for a sweep).';
      chartNote.hidden = state.displace === 'none';
      labelOf(upSelect).hidden = state.model !== FILE_MODEL;
    },
  };
}

/** Fills the legend box: a title, its swatches, and the crack key when cracks are drawn. */
export function drawLegend(box: HTMLElement, legend: Legend | null, cracksShown: boolean): void {
  box.replaceChildren();
  if (!legend) return;
  const title = document.createElement('p');
  title.textContent = legend.title;
  const swatches = document.createElement('div');
  swatches.className = 'workbench-swatches';
  for (const { css, text } of legend.swatches) {
    const item = document.createElement('span');
    const swatchBox = document.createElement('span');
    swatchBox.className = 'swatch';
    swatchBox.style.background = css;
    item.append(swatchBox, text);
    swatches.append(item);
  }
  if (legend.more) swatches.append('…');
  box.append(title, swatches);
  if (legend.decimation) {
    const note = document.createElement('p');
    note.className = 'workbench-decimation';
    note.dataset.stat = 'decimation';
    note.textContent = legend.decimation;
    box.append(note);
  }
  if (cracksShown) {
    const cracks = document.createElement('p');
    cracks.className = 'workbench-crack-key';
    cracks.textContent = 'Thick red lines: edges only one triangle uses (cracks, and the model’s own openings)';
    box.append(cracks);
  }
}
