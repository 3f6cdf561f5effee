/**
 * The surface workbench: one model, three ways to tessellate it (uniform, adaptive, mixed), the
 * result drawn in 3D with its measured error, and a chart of error against triangle count for all
 * three modes on the same model and view.
 *
 * Every tessellation runs in a Web Worker (workbench-worker.ts, via workbench-client.ts), so the
 * page never stalls: a newer request cancels an older one, the panel says "tessellating…" while a
 * job runs, and a failed job leaves the previous mesh in place with its message in the panel.
 * The root of the controls carries data-workbench-state (busy | done | error) for tests.
 */
import {
  AmbientLight,
  BufferAttribute,
  BufferGeometry,
  Color,
  DirectionalLight,
  DoubleSide,
  Matrix4,
  Mesh as ThreeMesh,
  MeshLambertMaterial,
  PerspectiveCamera,
  Scene,
  Group,
  Vector3,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { shareOrbit } from '../shared/orbit-share.ts';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import type { FigureContext, FigureInstance } from '../figure.ts';
import type { ParamValues } from '../params.ts';
import type { SurfaceRule } from '../../tess/surfaces/adaptive-events.ts';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import type { CameraSpec } from '../../tess/core/camera.ts';
import { DISPLACEMENT_RULES, type DisplacementRule } from '../../tess/displacement/displaced-tessellation.ts';
import { PROCEDURAL_HEIGHT_DESCRIPTIONS, PROCEDURAL_HEIGHT_NAMES, type ProceduralHeightName } from '../../tess/displacement/procedural-maps.ts';
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { getModel, isModelName, MODEL_NAMES, type UpAxis } from '../../tess/patches/models/index.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { disposeObject } from '../../view/dispose.ts';
import type { ViewRect } from '../../view/viewports.ts';
import { ROLE, cssColor } from '../../view/palette.ts';
import { CATEGORY_HEX, categoryColour, levelAmount, sequentialColour, sequentialCss } from '../../view/colour-ramps.ts';
import { addCheckbox, addFieldset, addRange, addSelect, addStat } from '../shared/controls.ts';
import { createErrorChart, formatError, type CurrentPoint } from './error-chart.ts';
import { WorkbenchChannel } from './workbench-client.ts';
import { displayArrays, type DisplayArrays } from './workbench-display.ts';
import type { ErrorUnit, ModelSource, TessellationSettings, WorkbenchMode, WorkbenchResponse } from './workbench-protocol.ts';

type Colouring = 'plain' | 'patch' | 'depth' | 'error';
type DisplaceChoice = 'none' | ProceduralHeightName;

const DISPLACE_RULE_TEXT: Readonly<Record<DisplacementRule, string>> = {
  mipmap: 'min/max mipmap (certified)',
  midpoint: 'midpoint tests on the displaced surface',
  subpixel: 'split to one pixel (brute force)',
};
/** The procedural maps' seed (only the noise map uses it). */
const DISPLACE_SEED = 1;
type RuleChoice = 'midpoint' | 'quarter' | 'angle' | 'ratio' | 'bound';

/** The rule menu: the lecture's midpoint test alone, with one extra rule, or the certified bound. */
const RULE_CHOICES: Readonly<Record<RuleChoice, { rules: SurfaceRule[]; text: string }>> = {
  midpoint: { rules: ['midpoint'], text: 'midpoint (the lecture’s 5 tests)' },
  quarter: { rules: ['midpoint', 'quarter'], text: 'midpoint + quarter points' },
  angle: { rules: ['midpoint', 'angle'], text: 'midpoint + tangent angle' },
  ratio: { rules: ['midpoint', 'ratio'], text: 'midpoint + distance/length ratio' },
  bound: { rules: ['bound'], text: 'certified bound (guaranteed)' },
};

const MODEL_TEXT: Readonly<Record<string, string>> = {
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
const FILE_MODEL = 'file';

const FOV_DEG = 35;
/** At zoom 1 the model's control points fill this fraction of the view. */
const FRAME_FILL = 0.94;
const MAX_FRAME_POINTS = 4096;
/** One press of a view button turns this far, or zooms by this factor. */
const VIEW_TURN_DEG = 15;
const VIEW_ZOOM_STEP = 1.25;
/** Orbiting re-tessellates once the camera rests this long (pixel tolerances depend on the view). */
const RETESSELLATE_DELAY_MS = 160;
const CHART_DELAY_MS = 450;
/** Up to this many triangles the wireframe is drawn at full strength, beyond it fainter. */
const WIRE_FULL_TRIANGLES = 3000;
const WIRE_OPACITY = 0.55;
/** The instant preview (drawn while the worker starts) is a coarse uniform grid, if small enough. */
const PREVIEW_SEGMENTS = 4;
const PREVIEW_MAX_PATCHES = 4000;
/** The 3D view takes the top of the stage; the numbers and the chart the rest. */
const VIEW_FRACTION = 0.6;

function viewRect(width: number, height: number): ViewRect {
  return { x: 0, y: 0, width, height: Math.round(height * VIEW_FRACTION) };
}

interface State {
  model: string;
  mode: WorkbenchMode;
  segments: number;
  pixels: boolean;
  tolerance: number;
  pixelTolerance: number;
  rules: RuleChoice;
  centreOnly: 'both' | 'larger-edge';
  subpatch: number;
  dice: number;
  stitch: boolean;
  displace: DisplaceChoice;
  amplitude: number;
  displaceRule: DisplacementRule;
  colour: Colouring;
  wireframe: boolean;
  azimuth: number;
  elevation: number;
  zoom: number;
}

function stateFrom(params: ParamValues): State {
  return {
    model: String(params.model),
    mode: params.mode as WorkbenchMode,
    segments: Number(params.segments),
    pixels: Boolean(params.pixels),
    tolerance: Number(params.tolerance),
    pixelTolerance: Number(params.pixelTolerance),
    rules: params.rules as RuleChoice,
    centreOnly: params.centreOnly as State['centreOnly'],
    subpatch: Number(params.subpatch),
    dice: Number(params.dice),
    stitch: Boolean(params.stitch),
    displace: params.displace as DisplaceChoice,
    amplitude: Number(params.amplitude),
    displaceRule: params.displaceRule as DisplacementRule,
    colour: params.colour as Colouring,
    wireframe: Boolean(params.wireframe),
    azimuth: Number(params.azimuth),
    elevation: Number(params.elevation),
    zoom: Number(params.zoom),
  };
}

/** What a user's file became: its patches, shown under the name "file". */
interface LoadedFile {
  name: string;
  patches: readonly BezierPatch[];
}

interface ModelInfo {
  source: ModelSource;
  patches: readonly BezierPatch[];
  upAxis: UpAxis;
}

/** A mesh as the 3D view draws it: one vertex per triangle corner, so colours can be per triangle. */
interface ShownMesh {
  mesh: Mesh;
  triangleDepth: Uint8Array;
  triangleError: Float32Array | null;
  maxError: number;
  unit: ErrorUnit;
  mode: WorkbenchMode;
  preview: boolean;
}

function roundTo2Significant(value: number): number {
  return Number(value.toPrecision(2));
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = stateFrom(initial);
  let file: LoadedFile | null = null;
  /** Counts uploads, so a second file (even of the same name) replaces the first. */
  let fileVersion = 0;
  let shownFileVersion = 0;

  // ---- scene --------------------------------------------------------------------------------
  const scene = new Scene();
  const camera = new PerspectiveCamera(FOV_DEG, 1.3, 0.02, 50);
  scene.add(camera, new AmbientLight(0xffffff, 1.15));
  const headlight = new DirectionalLight(0xffffff, 2.0);
  headlight.position.set(1.2, 2, 1); // over the viewer's shoulder, moving with the camera
  camera.add(headlight);
  const modelGroup = new Group();
  scene.add(modelGroup);
  // The teapot's lid and body do not close, so the inside shows: both sides are drawn.
  const surfaceMaterial = new MeshLambertMaterial({ vertexColors: true, side: DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
  const surface = new ThreeMesh(new BufferGeometry(), surfaceMaterial);
  const wireMaterial = new LineMaterial({ color: ROLE.wire, linewidth: 1, worldUnits: false, transparent: true, opacity: WIRE_OPACITY });
  const wire = new LineSegments2(new LineSegmentsGeometry(), wireMaterial);
  // Edges only one triangle uses: with stitching off these are the cracks, drawn thick so a
  // sub-pixel gap shows; the model's own openings (the teapot's lid rim, the spout's mouth) too.
  const openEdgeLines = new LineSegments2(new LineSegmentsGeometry(), new LineMaterial({ color: ROLE.fail, linewidth: 3, worldUnits: false }));
  openEdgeLines.visible = false;
  modelGroup.add(surface, wire, openEdgeLines);

  const orbit = new OrbitControls(camera, ctx.canvas);
  orbit.enableDamping = false;
  shareOrbit(ctx, orbit, camera);
  // The elevation parameter's range (±85°): straight down, "up" would be parallel to the view.
  orbit.minPolarAngle = (5 * Math.PI) / 180;
  orbit.maxPolarAngle = (175 * Math.PI) / 180;

  // ---- overlay: busy badge and colour legend ------------------------------------------------
  const badge = document.createElement('p');
  badge.className = 'workbench-badge';
  badge.setAttribute('aria-hidden', 'true');
  const legend = document.createElement('div');
  legend.className = 'workbench-legend';
  // Below the 3D view, inside the figure (so it stays in sight): live numbers and the chart.
  const panel = document.createElement('div');
  panel.className = 'workbench-panel';
  ctx.overlay.append(badge, legend, panel);

  // ---- controls -----------------------------------------------------------------------------
  const root = document.createElement('div');
  root.className = 'workbench';
  root.dataset.workbenchState = 'busy';
  ctx.controls.append(root);
  const rowModel = row('Which surface');
  const rowMode = row('How to tessellate');
  const rowDisplace = row('Displacement');
  const rowDisplay = row('How to draw');

  const modelSelect = addSelect(rowModel, 'Model', MODEL_NAMES.map((name) => ({ value: name, text: MODEL_TEXT[name] ?? name })), state.model, (value) => commit({ model: value }), ctx.signal);
  const fileLabel = document.createElement('label');
  fileLabel.className = 'workbench-file';
  fileLabel.append('Load a patch file (.bpt or teaset) ');
  const fileInput = document.createElement('input');
  fileInput.type = 'file';
  fileInput.accept = '.bpt,.txt,.teaset,text/plain';
  fileLabel.append(fileInput);
  rowModel.append(fileLabel);
  // A file does not say which way is up (the Newell teapot is z-up, its cup and spoon y-up).
  let fileUpAxis: UpAxis = 'z';
  const upSelect = addSelect(
    rowModel,
    'Your file’s up axis',
    [
      { value: 'z', text: 'z (like the teapot)' },
      { value: 'y', text: 'y (like the teacup)' },
    ],
    fileUpAxis,
    (value) => {
      fileUpAxis = value as UpAxis;
      model = modelInfo();
      placeModel();
      placeCamera();
      if (meshDependsOnView()) requestMesh();
      ctx.requestRender();
    },
    ctx.signal,
  );

  const modeSelect = addSelect(
    rowMode,
    'Mode',
    [
      { value: 'uniform', text: 'Uniform: N × N per patch' },
      { value: 'adaptive', text: 'Adaptive: split until flat' },
      { value: 'mixed', text: 'Mixed: split to size, then dice' },
    ],
    state.mode,
    (value) => commit({ mode: value as WorkbenchMode }),
    ctx.signal,
  );
  const segmentsRange = addRange(rowMode, 'Segments N', { min: 1, max: 64, step: 1 }, state.segments, (value) => commit({ segments: value }), ctx.signal);
  const pixelsBox = addCheckbox(rowMode, 'Tolerance and error in pixels', state.pixels, (checked) => commit({ pixels: checked }), ctx.signal);
  const toleranceRange = addLogRange(rowMode, 'Tolerance (world units)', -4, 0, state.tolerance, (value) => commit({ tolerance: value }));
  const pixelRange = addLogRange(rowMode, 'Tolerance (pixels)', -1, Math.log10(20), state.pixelTolerance, (value) => commit({ pixelTolerance: value }));
  const rulesSelect = addSelect(rowMode, 'Rules', Object.entries(RULE_CHOICES).map(([value, c]) => ({ value, text: c.text })), state.rules, (value) => commit({ rules: value as RuleChoice }), ctx.signal);
  const centreSelect = addSelect(
    rowMode,
    'Only the centre fails',
    [
      { value: 'both', text: 'split both ways (the lecture)' },
      { value: 'larger-edge', text: 'split once, across the larger edge deviation' },
    ],
    state.centreOnly,
    (value) => commit({ centreOnly: value as State['centreOnly'] }),
    ctx.signal,
  );
  const subpatchRange = addRange(rowMode, 'Sub-patch size (pixels)', { min: 2, max: 64, step: 1 }, state.subpatch, (value) => commit({ subpatch: value }), ctx.signal);
  const diceRange = addRange(rowMode, 'Dice K', { min: 1, max: 16, step: 1 }, state.dice, (value) => commit({ dice: value }), ctx.signal);
  const stitchBox = addCheckbox(rowMode, 'Crack-free stitching', state.stitch, (checked) => commit({ stitch: checked }), ctx.signal);

  const displaceSelect = addSelect(
    rowDisplace,
    'Displacement map',
    [{ value: 'none', text: 'none' }, ...PROCEDURAL_HEIGHT_NAMES.map((name) => ({ value: name, text: `${name}: ${PROCEDURAL_HEIGHT_DESCRIPTIONS[name]}` }))],
    state.displace,
    (value) => commit({ displace: value as DisplaceChoice }),
    ctx.signal,
  );
  const amplitudeRange = addRange(rowDisplace, 'Displacement amplitude (world units)', { min: 0, max: 1, step: 0.01 }, state.amplitude, (value) => commit({ amplitude: value }), ctx.signal);
  const displaceRuleSelect = addSelect(
    rowDisplace,
    'Displacement rule',
    DISPLACEMENT_RULES.map((rule) => ({ value: rule, text: DISPLACE_RULE_TEXT[rule] })),
    state.displaceRule,
    (value) => commit({ displaceRule: value as DisplacementRule }),
    ctx.signal,
  );

  const colourSelect = addSelect(
    rowDisplay,
    'Colour',
    [
      { value: 'plain', text: 'plain' },
      { value: 'patch', text: 'by patch' },
      { value: 'depth', text: 'by subdivision depth' },
      { value: 'error', text: 'by measured error' },
    ],
    state.colour,
    (value) => commit({ colour: value as Colouring }),
    ctx.signal,
  );
  const wireBox = addCheckbox(rowDisplay, 'Wireframe', state.wireframe, (checked) => commit({ wireframe: checked }), ctx.signal);

  // The view by buttons too (keyboard, presentation clicker); dragging and scrolling do the same.
  const rowView = row('View: drag the figure to turn it, scroll to zoom, or');
  let stepView = { azimuth: state.azimuth, elevation: state.elevation, zoom: state.zoom };
  const wrapDegrees = (a: number): number => ((((a + 180) % 360) + 360) % 360) - 180;
  const clampTo = (v: number, lo: number, hi: number): number => Math.min(hi, Math.max(lo, v));
  const viewButtons: [string, () => Partial<State>][] = [
    ['Turn left', () => ({ azimuth: wrapDegrees(state.azimuth - VIEW_TURN_DEG) })],
    ['Turn right', () => ({ azimuth: wrapDegrees(state.azimuth + VIEW_TURN_DEG) })],
    ['Look from higher', () => ({ elevation: clampTo(state.elevation + VIEW_TURN_DEG, -85, 85) })],
    ['Look from lower', () => ({ elevation: clampTo(state.elevation - VIEW_TURN_DEG, -85, 85) })],
    ['Closer', () => ({ zoom: clampTo(Number((state.zoom * VIEW_ZOOM_STEP).toFixed(3)), 0.25, 4) })],
    ['Farther', () => ({ zoom: clampTo(Number((state.zoom / VIEW_ZOOM_STEP).toFixed(3)), 0.25, 4) })],
    ['Reset view', () => ({ ...stepView })],
  ];
  for (const [text, change] of viewButtons) {
    const button = document.createElement('button');
    button.type = 'button';
    button.textContent = text;
    button.addEventListener('click', () => commit(change()), { signal: ctx.signal });
    rowView.append(button);
  }

  const stats = document.createElement('div');
  stats.className = 'workbench-stats';
  stats.setAttribute('aria-label', 'Result');
  stats.setAttribute('role', 'group');
  const setTriangles = addStat(stats, 'Triangles', 'triangles');
  const setVertices = addStat(stats, 'Vertices', 'vertices');
  const setMaxError = addStat(stats, 'Max error', 'max-error');
  const setMeanError = addStat(stats, 'Mean error', 'mean-error');
  const setOpenEdges = addStat(stats, 'Open edges', 'open-edges');
  const setTime = addStat(stats, 'Worker time', 'ms');
  const statusLine = document.createElement('p');
  statusLine.className = 'workbench-status';
  statusLine.dataset.stat = 'status';
  statusLine.setAttribute('role', 'status');
  stats.append(statusLine);
  const setStatus = (text: string): void => {
    if (statusLine.textContent !== text) statusLine.textContent = text;
  };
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
  root.prepend(message); // right under the figure, where the student looks
  const chart = createErrorChart(panel);
  panel.append(stats);

  function row(title: string): HTMLElement {
    return addFieldset(root, title, 'workbench-row');
  }

  /** A slider over log10 of the value (tolerances span decades); shows and announces the value. */
  function addLogRange(parent: HTMLElement, label: string, minExp: number, maxExp: number, value: number, onInput: (value: number) => void) {
    const range = addRange(parent, label, { min: minExp, max: maxExp, step: 0.05 }, Math.log10(value), (exponent) => {
      const v = roundTo2Significant(10 ** exponent);
      show(v);
      onInput(v);
    }, ctx.signal);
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
      label: range.input.closest('label') as HTMLElement,
    };
  }

  function labelOf(input: HTMLElement): HTMLElement {
    return input.closest('label') as HTMLElement;
  }

  function syncControls(): void {
    if (state.model === FILE_MODEL && file && !modelSelect.querySelector(`option[value="${FILE_MODEL}"]`)) {
      modelSelect.add(new Option(`your file: ${file.name} (${file.patches.length} patches)`, FILE_MODEL));
    }
    const fileOption = modelSelect.querySelector<HTMLOptionElement>(`option[value="${FILE_MODEL}"]`);
    if (fileOption && file) fileOption.text = `your file: ${file.name} (${file.patches.length} patches)`;
    modelSelect.value = state.model;
    modeSelect.value = state.mode;
    segmentsRange.input.value = String(state.segments);
    segmentsRange.output.textContent = String(state.segments);
    pixelsBox.checked = state.pixels;
    toleranceRange.set(state.tolerance);
    pixelRange.set(state.pixelTolerance);
    rulesSelect.value = state.rules;
    centreSelect.value = state.centreOnly;
    subpatchRange.input.value = String(state.subpatch);
    subpatchRange.output.textContent = String(state.subpatch);
    diceRange.input.value = String(state.dice);
    diceRange.output.textContent = String(state.dice);
    stitchBox.checked = state.stitch;
    displaceSelect.value = state.displace;
    amplitudeRange.input.value = String(state.amplitude);
    amplitudeRange.output.textContent = String(state.amplitude);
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
    chartNote.textContent = state.displace === 'none' ? '' : 'The chart is of the surface without displacement (measuring displaced meshes densely is too slow for a sweep).';
    chartNote.hidden = state.displace === 'none';
    labelOf(upSelect).hidden = state.model !== FILE_MODEL;
  }

  // ---- model and view -----------------------------------------------------------------------
  let model: ModelInfo = modelInfo();

  function modelInfo(): ModelInfo {
    if (state.model === FILE_MODEL && file) return { source: { kind: 'patches', patches: file.patches }, patches: file.patches, upAxis: fileUpAxis };
    const name = isModelName(state.model) ? state.model : 'teapot';
    const named = getModel(name);
    return { source: { kind: 'named', name }, patches: named.patches, upAxis: named.upAxis };
  }

  /** Stand the model upright (y up on screen), centred at the origin and scaled to radius 1. */
  function placeModel(): void {
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (const patch of model.patches) {
      for (let k = 0; k < patch.points.length; k += 3) {
        for (let c = 0; c < 3; c++) {
          lo[c] = Math.min(lo[c]!, patch.points[k + c]!);
          hi[c] = Math.max(hi[c]!, patch.points[k + c]!);
        }
      }
    }
    const centre = new Vector3((lo[0]! + hi[0]!) / 2, (lo[1]! + hi[1]!) / 2, (lo[2]! + hi[2]!) / 2);
    const radius = Math.max(1e-9, Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!) / 2);
    modelGroup.rotation.set(model.upAxis === 'z' ? -Math.PI / 2 : 0, 0, 0);
    modelGroup.scale.setScalar(1 / radius);
    modelGroup.position.set(0, 0, 0);
    modelGroup.updateMatrix();
    modelGroup.position.copy(centre.clone().applyMatrix4(modelGroup.matrix).negate());
    modelGroup.updateMatrixWorld(true);
    // The control points hold the surface (convex hull property) and hug it far closer than the
    // bounding box, so framing them fits the model snugly; a big file is sampled, not read whole.
    framePoints = [];
    const total = model.patches.reduce((n, p) => n + p.points.length / 3, 0);
    const stride = Math.max(1, Math.ceil(total / MAX_FRAME_POINTS));
    let k = 0;
    for (const patch of model.patches) {
      for (let i = 0; i < patch.points.length; i += 3, k++) {
        if (k % stride !== 0) continue;
        framePoints.push(new Vector3(patch.points[i]!, patch.points[i + 1]!, patch.points[i + 2]!).applyMatrix4(modelGroup.matrixWorld));
      }
    }
  }

  /** Control points of the model in the view's coordinates (the model centred at the origin). */
  let framePoints: Vector3[] = [];

  /**
   * The distance at which the model just fits the view from this direction: each control point p
   * must satisfy |p·up| ≤ tan(fovY/2)·depth and |p·right| ≤ tan(fovX/2)·depth, depth = d + p·forward.
   */
  function framedDistance(azimuth: number, elevation: number): number {
    const toEye = new Vector3(Math.cos(elevation) * Math.sin(azimuth), Math.sin(elevation), Math.cos(elevation) * Math.cos(azimuth));
    const forward = toEye.clone().negate();
    const right = new Vector3().crossVectors(forward, new Vector3(0, 1, 0)).normalize();
    const up = new Vector3().crossVectors(right, forward);
    const tanY = Math.tan((camera.fov * Math.PI) / 360) * FRAME_FILL;
    const tanX = tanY * camera.aspect;
    let distance = 0.5;
    for (const p of framePoints) {
      const along = p.dot(forward);
      distance = Math.max(distance, Math.abs(p.dot(up)) / tanY - along, Math.abs(p.dot(right)) / tanX - along);
    }
    return distance;
  }

  function placeCamera(): void {
    const azimuth = (state.azimuth * Math.PI) / 180;
    const elevation = (state.elevation * Math.PI) / 180;
    const framed = framedDistance(azimuth, elevation);
    const distance = framed / state.zoom;
    // The zoom parameter's range (0.25 to 4), so a link can say where the student scrolled to.
    orbit.minDistance = framed / 4;
    orbit.maxDistance = framed * 4;
    orbit.target.set(0, 0, 0);
    camera.position.set(distance * Math.cos(elevation) * Math.sin(azimuth), distance * Math.sin(elevation), distance * Math.cos(elevation) * Math.cos(azimuth));
    camera.lookAt(orbit.target);
    orbit.update();
  }

  /** The three.js camera in the model's own coordinates, as the core's pinhole camera wants it. */
  function cameraSpec(): CameraSpec {
    camera.updateMatrixWorld();
    const toModel = new Matrix4().copy(modelGroup.matrixWorld).invert();
    const eye = camera.position.clone().applyMatrix4(toModel);
    const target = orbit.target.clone().applyMatrix4(toModel);
    const up = camera.up.clone().transformDirection(toModel);
    const scale = 1 / modelGroup.scale.x;
    return {
      eye: [eye.x, eye.y, eye.z],
      target: [target.x, target.y, target.z],
      up: [up.x, up.y, up.z],
      fovYDeg: camera.fov,
      heightPx: Math.max(1, Math.round(viewRect(ctx.size().width, ctx.size().height).height)),
      near: camera.near * scale,
    };
  }

  function settings(): TessellationSettings {
    return {
      mode: state.mode,
      segments: state.segments,
      pixels: state.pixels,
      tolerance: state.tolerance,
      pixelTolerance: state.pixelTolerance,
      rules: RULE_CHOICES[state.rules]?.rules ?? ['midpoint'],
      centreOnly: state.centreOnly,
      subpatchPixels: state.subpatch,
      dice: state.dice,
      stitch: state.stitch,
      displacement:
        state.displace === 'none'
          ? null
          : { source: { kind: 'procedural', name: state.displace, seed: DISPLACE_SEED }, amplitude: state.amplitude, rule: state.displaceRule },
    };
  }

  /** Whether the mesh changes when only the camera moves (pixel tolerances, mixed sizing, pixel error). */
  function meshDependsOnView(): boolean {
    // The subpixel displacement rule sizes adaptive triangles in pixels through the camera too.
    return state.pixels || state.mode === 'mixed' || (state.displace !== 'none' && state.mode === 'adaptive' && state.displaceRule === 'subpixel');
  }

  // ---- the mesh in the view -----------------------------------------------------------------
  let shown: ShownMesh | null = null;

  function showMesh(next: ShownMesh, display: DisplayArrays): void {
    shown = next;
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(display.positions, 3));
    geometry.setAttribute('normal', new BufferAttribute(display.normals, 3));
    geometry.setAttribute('color', new BufferAttribute(new Float32Array(display.positions.length), 3));
    geometry.computeBoundingSphere();
    surface.geometry.dispose();
    surface.geometry = geometry;
    const wireGeometry = new LineSegmentsGeometry();
    if (display.edgePairs.length >= 6) wireGeometry.setPositions(display.edgePairs);
    wire.geometry.dispose();
    wire.geometry = wireGeometry;
    paint();
  }

  function setOpenEdgeLines(pairs: Float32Array): void {
    const geometry = new LineSegmentsGeometry();
    if (pairs.length >= 6) geometry.setPositions(pairs);
    openEdgeLines.geometry.dispose();
    openEdgeLines.geometry = geometry;
    openEdgePairCount = pairs.length / 6;
    paint();
  }
  let openEdgePairCount = 0;

  /** The cracks are shown when they can exist: adaptive or mixed with stitching off. */
  function showsCracks(): boolean {
    return state.mode !== 'uniform' && !state.stitch && openEdgePairCount > 0;
  }

  /** Colours and wireframe for the current display settings (no new geometry). */
  function paint(): void {
    if (!shown) return;
    const colours = surface.geometry.getAttribute('color') as BufferAttribute | undefined;
    if (!colours) return;
    const out = colours.array as Float32Array;
    const { mesh, triangleDepth, triangleError, maxError } = shown;
    const triangles = triangleCount(mesh);
    const colouring = state.colour === 'error' && !triangleError ? 'plain' : state.colour;
    const depths = sampleDepths(triangleDepth);
    const deepest = Math.max(1, ...depths);
    const shallowest = Math.min(deepest, ...depths);
    for (let tri = 0; tri < triangles; tri++) {
      const o = tri * 9;
      switch (colouring) {
        case 'plain':
          surfacePlainColour(out, o);
          break;
        case 'patch':
          categoryColour(mesh.patchIds[mesh.indices[tri * 3]!]!, out, o);
          break;
        case 'depth':
          sequentialColour(levelAmount(triangleDepth[tri]!, shallowest, deepest), out, o);
          break;
        case 'error':
          sequentialColour(maxError > 0 ? triangleError![tri]! / maxError : 0, out, o);
          break;
      }
      out.copyWithin(o + 3, o, o + 3);
      out.copyWithin(o + 6, o, o + 3);
    }
    colours.needsUpdate = true;
    wire.visible = state.wireframe;
    openEdgeLines.visible = showsCracks();
    // Many small triangles would paint the surface in the wire's colour: fade the wire as they multiply.
    wireMaterial.opacity = Math.min(WIRE_OPACITY, Math.max(0.12, WIRE_OPACITY * Math.sqrt(WIRE_FULL_TRIANGLES / Math.max(1, triangles))));
    drawLegend(colouring, deepest);
    ctx.requestRender();
  }

  const plainColour = new Color(ROLE.surface); // linear floats, as the color attribute wants
  function surfacePlainColour(out: Float32Array, o: number): void {
    out[o] = plainColour.r;
    out[o + 1] = plainColour.g;
    out[o + 2] = plainColour.b;
  }

  /** The depths present (for the legend), without spreading a huge array into Math.max. */
  function sampleDepths(depths: Uint8Array): number[] {
    const seen = new Set<number>();
    for (let k = 0; k < depths.length; k++) seen.add(depths[k]!);
    return [...seen];
  }

  function drawLegend(colouring: Colouring, deepest: number): void {
    legend.replaceChildren();
    if (!shown) return;
    const title = document.createElement('p');
    const swatches = document.createElement('div');
    swatches.className = 'workbench-swatches';
    const swatch = (css: string, text: string): void => {
      const item = document.createElement('span');
      const box = document.createElement('span');
      box.className = 'swatch';
      box.style.background = css;
      item.append(box, text);
      swatches.append(item);
    };
    switch (colouring) {
      case 'plain':
        title.textContent = shown.preview ? 'Coarse preview while the worker starts' : 'Plain surface';
        break;
      case 'patch': {
        const count = model.patches.length;
        title.textContent = `Colour = patch (${count} in all)`;
        CATEGORY_HEX.slice(0, Math.min(count, 4)).forEach((hex, k) => swatch(cssColor(hex), String(k)));
        if (count > 4) swatches.append('…');
        break;
      }
      case 'depth': {
        title.textContent = 'Colour = subdivision depth';
        const present = sampleDepths(shown.triangleDepth).toSorted((a, b) => a - b);
        for (const d of present.slice(0, 10)) swatch(sequentialCss(levelAmount(d, present[0]!, deepest)), String(d));
        break;
      }
      case 'error': {
        title.textContent = `Colour = measured error (${shown.unit})`;
        for (const u of [0, 0.25, 0.5, 0.75, 1]) swatch(sequentialCss(u), formatError(u * shown.maxError));
        break;
      }
    }
    if (state.colour === 'error' && !shown.triangleError) title.textContent = 'Colour by error: measuring…';
    legend.append(title, swatches);
    if (showsCracks()) {
      const cracks = document.createElement('p');
      cracks.className = 'workbench-crack-key';
      cracks.textContent = 'Thick red lines: edges only one triangle uses (cracks, and the model’s own openings)';
      legend.append(cracks);
    }
  }

  // ---- jobs ---------------------------------------------------------------------------------
  const meshChannel = new WorkbenchChannel();
  const chartChannel = new WorkbenchChannel();
  const parseChannel = new WorkbenchChannel();
  let meshTimer: ReturnType<typeof setTimeout> | undefined;
  let chartTimer: ReturnType<typeof setTimeout> | undefined;
  let lastMeshKey = '';
  let lastChartKey = '';
  let current: CurrentPoint | null = null;

  function meshKey(): string {
    const view = meshDependsOnView() ? JSON.stringify(cameraSpec()) : '';
    return JSON.stringify([state.model, fileVersion, settings(), view]);
  }

  function chartKey(): string {
    // The mixed sweep always depends on the view.
    const s = settings();
    return JSON.stringify([state.model, fileVersion, s.pixels, s.rules, s.centreOnly, s.dice, s.stitch, cameraSpec()]);
  }

  function setBusy(busy: boolean): void {
    root.dataset.workbenchState = busy ? 'busy' : message.hidden ? 'done' : 'error';
    badge.textContent = busy ? 'tessellating…' : '';
    badge.hidden = !busy;
    if (busy) setStatus('Tessellating…');
  }

  function showError(text: string | null): void {
    message.hidden = text === null;
    message.textContent = text ?? '';
  }

  function requestMesh(force = false): void {
    const key = meshKey();
    if (!force && key === lastMeshKey) return;
    lastMeshKey = key;
    setBusy(true);
    const requestedMode = state.mode;
    meshChannel.send({ kind: 'mesh', model: model.source, settings: settings(), camera: cameraSpec() }, (response) => onMeshResponse(response, requestedMode));
  }

  function onMeshResponse(response: WorkbenchResponse, mode: WorkbenchMode): void {
    switch (response.kind) {
      case 'mesh': {
        showError(null);
        showMesh({ mesh: response.mesh, triangleDepth: response.triangleDepth, triangleError: null, maxError: 0, unit: state.pixels ? 'pixels' : 'world units', mode, preview: false }, response.display);
        const { triangles, vertices, ms, capNote } = response.stats;
        setTriangles(triangles.toLocaleString('en-US'));
        setVertices(vertices.toLocaleString('en-US'));
        setTime(`${ms < 10 ? ms.toFixed(1) : Math.round(ms)} ms`);
        setMaxError('measuring…');
        setMeanError('measuring…');
        setOpenEdges('counting…');
        setOpenEdgeLines(new Float32Array(0));
        setStatus('Measuring the error…');
        note.textContent = capNote ?? '';
        return;
      }
      case 'measure-progress': {
        const percent = `${Math.floor(response.fraction * 100)} %`;
        setMaxError(`measuring… ${percent}`);
        setStatus(`Measuring the error against the displaced surface: ${percent} of the triangles.`);
        return;
      }
      case 'measure': {
        if (shown && !shown.preview) {
          shown.triangleError = response.triangleError;
          shown.maxError = response.maxError;
          shown.unit = response.unit;
          paint();
        }
        setMaxError(formatError(response.maxError));
        // Not measured under displacement (NaN): a dash, not "NaN".
        setMeanError(Number.isNaN(response.meanError) ? '—' : formatError(response.meanError));
        setOpenEdges(response.openEdgeCount === null ? 'not counted (too many)' : response.openEdgeCount.toLocaleString('en-US'));
        setOpenEdgeLines(response.openEdgePairs);
        setStatus(`Done. Errors in ${response.unit}.`);
        setBusy(false);
        current = { mode, triangles: shown ? triangleCount(shown.mesh) : 0, maxError: response.maxError, unit: response.unit };
        ctx.report?.({ triangles: current.triangles, maxError: response.maxError });
        chart.setCurrent(current);
        return;
      }
      case 'failed':
        // The previous mesh stays; the message says what to change.
        showError(`Could not tessellate: ${response.message}`);
        setStatus('Failed: the previous mesh is still shown.');
        setBusy(false);
        return;
      default:
        return;
    }
  }

  function requestChart(): void {
    const key = chartKey();
    if (key === lastChartKey) return;
    lastChartKey = key;
    chart.setBusy(true);
    chartChannel.send({ kind: 'chart', model: model.source, settings: settings(), camera: cameraSpec() }, (response) => {
      if (response.kind === 'chart') {
        chart.setData(response.series, response.unit, current);
        chart.setBusy(false);
      } else if (response.kind === 'failed') {
        chart.setBusy(false);
        chart.setData([], state.pixels ? 'pixels' : 'world units', null);
      }
    });
  }

  function scheduleMesh(delay: number): void {
    clearTimeout(meshTimer);
    meshTimer = setTimeout(() => requestMesh(), delay);
  }
  function scheduleChart(delay: number): void {
    clearTimeout(chartTimer);
    chartTimer = setTimeout(requestChart, delay);
  }

  /** Shows a coarse uniform grid at once (main thread, a few hundred triangles) until the worker answers. */
  function showPreview(): void {
    if (model.patches.length > PREVIEW_MAX_PATCHES) return;
    const mesh = tessellateUniform(model.patches, PREVIEW_SEGMENTS);
    showMesh({ mesh, triangleDepth: new Uint8Array(triangleCount(mesh)), triangleError: null, maxError: 0, unit: 'world units', mode: 'uniform', preview: true }, displayArrays(mesh));
  }

  function loadModel(): void {
    shownFileVersion = fileVersion;
    model = modelInfo();
    placeModel();
    current = null;
    showPreview();
  }

  // ---- user files ---------------------------------------------------------------------------
  fileInput.addEventListener(
    'change',
    () => {
      const chosen = fileInput.files?.[0];
      if (!chosen) return;
      root.dataset.fileState = 'reading';
      void chosen.text().then((text) => {
        if (ctx.signal.aborted) return;
        parseChannel.send({ kind: 'parse', text }, (response) => {
          if (response.kind === 'parsed') {
            file = { name: chosen.name, patches: response.patches };
            fileVersion++;
            showError(null);
            root.dataset.fileState = 'loaded';
            commit({ model: FILE_MODEL });
          } else if (response.kind === 'failed') {
            // A bad file changes nothing but the message: the parser's words, with the line number.
            showError(`Could not load ${chosen.name}: ${response.message}`);
            root.dataset.fileState = 'error';
          }
          fileInput.value = '';
        });
      });
    },
    { signal: ctx.signal },
  );

  // ---- orbiting -----------------------------------------------------------------------------
  orbit.addEventListener('change', () => {
    ctx.requestRender();
    if (meshDependsOnView()) scheduleMesh(RETESSELLATE_DELAY_MS);
    scheduleChart(CHART_DELAY_MS);
  });
  orbit.addEventListener('end', () => {
    const offset = camera.position.clone().sub(orbit.target);
    const distance = offset.length();
    state.azimuth = Number(((Math.atan2(offset.x, offset.z) * 180) / Math.PI).toFixed(1));
    state.elevation = Number(((Math.asin(offset.y / distance) * 180) / Math.PI).toFixed(1));
    state.zoom = Number((framedDistance((state.azimuth * Math.PI) / 180, (state.elevation * Math.PI) / 180) / distance).toFixed(3));
    ctx.setParams({ azimuth: state.azimuth, elevation: state.elevation, zoom: state.zoom });
  });

  // ---- state changes ------------------------------------------------------------------------
  function apply(previous: State): void {
    if (state.model !== previous.model || (state.model === FILE_MODEL && shownFileVersion !== fileVersion)) {
      loadModel();
      placeCamera();
    } else if (state.azimuth !== previous.azimuth || state.elevation !== previous.elevation || state.zoom !== previous.zoom) {
      placeCamera();
    }
    syncControls();
    requestMesh();
    scheduleChart(CHART_DELAY_MS);
    paint();
    ctx.requestRender();
  }

  /** A change from the student: apply it and mirror it into the link. */
  function commit(change: Partial<State>): void {
    const previous = state;
    state = { ...state, ...change };
    apply(previous);
    // A user's file cannot travel in a link; the link keeps the model it had.
    const { model: changedModel, ...rest } = change;
    ctx.setParams(changedModel === FILE_MODEL ? rest : change);
  }

  function fitCamera(width: number, height: number): void {
    // The whole canvas is drawn, but the projection is that of the top rectangle alone (the rest
    // lies under the panel), so the model centres in what the student sees.
    const view = viewRect(width, height);
    camera.aspect = view.width / Math.max(1, view.height);
    camera.setViewOffset(view.width, view.height, 0, 0, width, Math.max(1, height));
    panel.style.height = `${height - view.height}px`;
  }

  loadModel();
  const size = ctx.size();
  fitCamera(size.width, size.height);
  placeCamera();
  syncControls();
  requestMesh(true);
  requestChart();

  return {
    exportMesh: () =>
      shown ? { mesh: shown.mesh, patchCount: model.patches.length, name: `${state.model}-${shown.mode}` } : null,
    update(params) {
      const previous = state;
      state = stateFrom(params);
      stepView = { azimuth: state.azimuth, elevation: state.elevation, zoom: state.zoom };
      apply(previous);
    },
    render() {
      ctx.renderer.render(scene, camera);
    },
    resize(width, height) {
      fitCamera(width, height);
      placeCamera();
      if (meshDependsOnView()) scheduleMesh(RETESSELLATE_DELAY_MS);
    },
    dispose() {
      clearTimeout(meshTimer);
      clearTimeout(chartTimer);
      meshChannel.stop();
      chartChannel.stop();
      parseChannel.stop();
      orbit.dispose();
      chart.dispose();
      disposeObject(scene);
      badge.remove();
      legend.remove();
      panel.remove();
    },
  };
}
