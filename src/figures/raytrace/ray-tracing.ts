/**
 * Lesson "Ray tracing curved surfaces": the teapot ray traced into a small image by one of the
 * lecture's three strategies (src/tess/ray-*.ts), in a Web Worker that streams rows back as they
 * are done (ray-jobs.ts). Beside the image, what the strategy did per ray: box tests for
 * pre-tessellation, Newton steps for direct, and for lazy evaluation its box tree in the patches'
 * (s, t) squares, growing as the rows come in. The comparison view traces the same view with all
 * three, then a coarse mesh against the direct hits (the tessellation error in pixels).
 *
 * Every number shown is a counter of the core tracer that made the picture. A newer setting,
 * Cancel or leaving the step stops the worker (worker-channel.ts: latest wins).
 */
import {
  DataTexture,
  Mesh,
  MeshBasicMaterial,
  NearestFilter,
  OrthographicCamera,
  PerspectiveCamera,
  PlaneGeometry,
  RGBAFormat,
  SRGBColorSpace,
  Scene,
  type Texture,
  UnsignedByteType,
  Vector3,
} from 'three';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { RAY_FIGURE_CATALOG } from './ray-catalog.ts';
import type { RayStrategy } from '../../tess/raytrace/ray.ts';
import { disposeObject } from '../../view/dispose.ts';
import { renderView, viewsStack, type ViewRect } from '../../view/viewports.ts';
import { pointBounds } from '../../view/framing.ts';
import { RAY_CAMERA, TEAPOT_POINTS } from './ray-camera.ts';
import { addChoice, addFieldset, addRange, addStat } from '../shared/controls.ts';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { createParameterAtlas } from './ray-atlas.ts';
import {
  BOX_TESTS_RAMP_MAX,
  type ErrorStats,
  GAP_RAMP_MAX_PX,
  MAX_RAY_WORKERS,
  MIN_NODE_BUDGET,
  NEWTON_RAMP_MAX,
  type RayRequest,
  type RayResponse,
  type RayStats,
  type RowsResponse,
} from './ray-protocol.ts';
import { LatestJobChannel } from '../shared/worker-channel.ts';

const SCHEMA = RAY_FIGURE_CATALOG['ray-tracing'].params;
/** `workers`: how many to split a render over; 0: one per core, up to MAX_RAY_WORKERS. */
type State = ValuesOf<typeof SCHEMA>;

const STRATEGY_NAMES: Readonly<Record<RayStrategy, string>> = {
  pretessellate: 'pre-tessellation',
  lazy: 'lazy evaluation',
  direct: 'direct intersection',
};
const VIEW_TEXT: Readonly<Record<State['view'], string>> = { image: 'one strategy', compare: 'all three compared' };
const TOLERANCE_RANGE = SCHEMA.tolerance;
const BUDGET_MAX = SCHEMA.budget.max;
/** Not yet traced: a pale blue-grey, so a render in progress shows where the rows will go. */
const PENDING_RGB = [0xe6, 0xeb, 0xf1] as const;
const TITLE_HEIGHT = 30;
const GAP = 16;

const capitalised = (text: string): string => text.charAt(0).toUpperCase() + text.slice(1);
const imageHeight = (width: number): number => Math.max(12, Math.round((width * 3) / 4));

/** Where the teapot lands in a picture traced with RAY_CAMERA shown in `rect`. */
function teapotBounds(name: string, rect: ViewRect): ReturnType<typeof pointBounds> {
  const camera = new PerspectiveCamera(RAY_CAMERA.fovYDeg, rect.width / Math.max(1, rect.height));
  camera.up.set(RAY_CAMERA.up[0]!, RAY_CAMERA.up[1]!, RAY_CAMERA.up[2]!);
  camera.position.fromArray(RAY_CAMERA.eye);
  camera.lookAt(new Vector3().fromArray(RAY_CAMERA.target));
  camera.updateProjectionMatrix();
  const points: Vector3[] = [];
  for (let k = 0; k < TEAPOT_POINTS.length; k += 3)
    points.push(new Vector3(TEAPOT_POINTS[k], TEAPOT_POINTS[k + 1], TEAPOT_POINTS[k + 2]));
  return pointBounds(name, points, camera, rect);
}

/** One picture in the canvas: a textured unit square under its own orthographic camera, with a title above. */
interface Panel {
  scene: Scene;
  camera: OrthographicCamera;
  texture: Texture;
  /** RGBA rows of a DataTexture (bottom row first, as WebGL reads them); null for the atlas. */
  data: Uint8Array | null;
  width: number;
  height: number;
  title: HTMLElement;
  rect: ViewRect;
}

/**
 * The pool's counts as one render's: counts and memory summed (each worker holds its own tree or
 * mesh), the peak the largest, the times the slowest worker's (they run side by side).
 */
function poolStats(shares: readonly (RayStats | null)[]): RayStats | null {
  const present = shares.filter((s): s is RayStats => s !== null);
  if (present.length === 0) return null;
  const total: RayStats = { ...present[0]!, workers: shares.length };
  for (const s of present.slice(1)) {
    for (const key of SUMMED_STATS) total[key] += s[key];
    total.peakNodes = Math.max(total.peakNodes, s.peakNodes);
    total.setupMs = Math.max(total.setupMs, s.setupMs);
    total.traceMs = Math.max(total.traceMs, s.traceMs);
  }
  return total;
}

const SUMMED_STATS = [
  'rays',
  'hits',
  'boxTests',
  'triangleTests',
  'nodesBuilt',
  'trianglesBuilt',
  'newtonSteps',
  'newtonFallbacks',
  'depthCapHits',
  'sizeCapHits',
  'nodesEvicted',
  'retainedNodes',
  'retainedTriangles',
  'retainedBytes',
  'budgetOverruns',
  'rowsDone',
] as const satisfies readonly (keyof RayStats)[];

/** The workers' lazy trees drawn together: each one's frontier rectangles, one after the other. */
function joinFrontiers(frontiers: readonly (Float32Array | null)[]): Float32Array {
  const present = frontiers.filter((f): f is Float32Array => f !== null);
  const joined = new Float32Array(present.reduce((n, f) => n + f.length, 0));
  let at = 0;
  for (const f of present) {
    joined.set(f, at);
    at += f.length;
  }
  return joined;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);
  // A pool: a single strategy's rows are split over min(cores, MAX_RAY_WORKERS) workers, interleaved
  // (row k to worker k mod n), each with a latest-wins channel; the comparison runs on the first.
  const channels: LatestJobChannel<RayRequest, RayResponse>[] = [];
  const channel = (k: number): LatestJobChannel<RayRequest, RayResponse> =>
    (channels[k] ??= new LatestJobChannel<RayRequest, RayResponse>(
      () => new Worker(new URL('./ray-worker.ts', import.meta.url), { type: 'module' }),
      (id, message) => ({ kind: 'failed', id, final: true, message: `the ray tracing worker failed: ${message}` }),
    ));
  const stopAll = (): void => {
    for (const c of channels) c.stop();
  };
  const poolSize = (): number =>
    state.workers > 0
      ? state.workers
      : Math.max(1, Math.min(MAX_RAY_WORKERS, Math.floor(navigator.hardwareConcurrency || 1)));
  const atlas = createParameterAtlas();
  let panels: Panel[] = [];

  // ---- controls
  const root = document.createElement('div');
  root.className = 'workbench';
  ctx.controls.append(root);
  const message = document.createElement('p');
  message.className = 'workbench-message';
  message.setAttribute('role', 'alert');
  message.hidden = true;
  root.append(message);

  const row = (title: string): HTMLElement => addFieldset(root, title, 'workbench-row');
  const settings = row('Settings');
  const strategySelect = addChoice(
    settings,
    'Strategy',
    SCHEMA.strategy,
    (strategy) => STRATEGY_NAMES[strategy],
    state.strategy,
    (strategy) => commit({ strategy }),
    ctx.signal,
  );
  const viewSelect = addChoice(
    settings,
    'View',
    SCHEMA.view,
    (view) => VIEW_TEXT[view],
    state.view,
    (view) => commit({ view }),
    ctx.signal,
  );
  const widthRange = addRange(
    settings,
    'Image width',
    rangeOf(SCHEMA.width, 16),
    state.width,
    (value) => commit({ width: value }),
    ctx.signal,
  );
  const toleranceInput = addNumberInput(settings, 'Tolerance (world units)', state.tolerance, '0.001', (text) => {
    const value = Number(text);
    if (!(
      text.trim() !== '' &&
      Number.isFinite(value) &&
      value >= TOLERANCE_RANGE.min &&
      value <= TOLERANCE_RANGE.max
    )) {
      return `Tolerance must be a number from ${TOLERANCE_RANGE.min} to ${TOLERANCE_RANGE.max} world units, got “${text}”.`;
    }
    commit({ tolerance: value });
    return null;
  });
  const budgetInput = addNumberInput(settings, 'Lazy node budget (0: none)', state.budget, '1', (text) => {
    const value = Number(text);
    if (!(
      text.trim() !== '' &&
      Number.isInteger(value) &&
      (value === 0 || (value >= MIN_NODE_BUDGET && value <= BUDGET_MAX))
    )) {
      return `Node budget must be 0 (no limit) or a whole number from ${MIN_NODE_BUDGET} to ${BUDGET_MAX}, got “${text}”.`;
    }
    commit({ budget: value });
    return null;
  });
  const coarseRange = addRange(
    settings,
    'Coarse mesh N (comparison)',
    rangeOf(SCHEMA.coarse),
    state.coarse,
    (value) => commit({ coarse: value }),
    ctx.signal,
  );

  const run = row('Render');
  const progress = document.createElement('progress');
  progress.setAttribute('aria-label', 'Rows traced');
  const progressLabel = document.createElement('span');
  progressLabel.dataset.stat = 'progress';
  button(run, 'Render again', () => start());
  const cancel = button(run, 'Cancel', () => {
    stopAll();
    finish(
      `Cancelled after ${rowsDone} of ${imageHeight(state.width)} rows; the picture shows the rows that were done.`,
    );
  });
  run.prepend(progress, progressLabel);

  const stats = document.createElement('div');
  stats.className = 'workbench-stats';
  stats.setAttribute('role', 'group');
  stats.setAttribute('aria-label', 'Measured');
  root.append(stats);
  const single = document.createElement('div');
  single.className = 'workbench-stats';
  stats.append(single);
  const setRays = addStat(single, 'Rays', 'rays');
  const setBoxTests = addStat(single, 'Box tests', 'box-tests');
  const setTriangleTests = addStat(single, 'Triangle tests', 'triangle-tests');
  const setBuilt = addStat(single, 'Built', 'built');
  const setRetained = addStat(single, 'Kept', 'retained');
  const setBytes = addStat(single, 'Memory', 'bytes');
  const setNewton = addStat(single, 'Newton steps', 'newton');
  const setTime = addStat(single, 'Time', 'ms');
  // A narrow screen scrolls the comparison table inside its own box, never the page.
  const tableBox = document.createElement('div');
  tableBox.className = 'ray-compare-box';
  // It scrolls sideways when the table is wider than the panel (the projector theme's larger
  // text): a keyboard user can only scroll a region that takes focus.
  tableBox.tabIndex = 0;
  tableBox.setAttribute('role', 'region');
  tableBox.setAttribute('aria-label', 'Comparison of the three strategies');
  stats.append(tableBox);
  const table = statElement(tableBox, 'table', 'workbench-note ray-compare', 'compare');
  const note = statElement(stats, 'p', 'workbench-note', 'note');
  const status = statElement(stats, 'p', 'workbench-status', 'status');
  status.setAttribute('role', 'status');
  // The numbers first, right under the pictures, so they are in view with them; the render and
  // settings rows follow.
  root.insertBefore(stats, settings);

  /** An element that tests and screen readers find by its data-stat name. */
  function statElement<K extends 'table' | 'p'>(
    parent: HTMLElement,
    tag: K,
    className: string,
    name: string,
  ): HTMLElementTagNameMap[K] {
    const element = document.createElement(tag);
    element.className = className;
    element.dataset.stat = name;
    parent.append(element);
    return element;
  }

  function addNumberInput(
    parent: HTMLElement,
    label: string,
    value: number,
    step: string,
    onCommit: (text: string) => string | null,
  ): HTMLInputElement {
    const wrapper = document.createElement('label');
    wrapper.append(`${label} `);
    const input = document.createElement('input');
    input.type = 'number';
    input.step = step;
    input.value = String(value);
    input.style.width = '6.5rem';
    input.addEventListener(
      'change',
      () => {
        const problem = onCommit(input.value);
        input.setAttribute('aria-invalid', problem ? 'true' : 'false');
        showMessage(problem);
      },
      { signal: ctx.signal },
    );
    wrapper.append(input);
    parent.append(wrapper);
    return input;
  }

  function button(parent: HTMLElement, text: string, onClick: () => void): HTMLButtonElement {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = text;
    b.addEventListener('click', onClick, { signal: ctx.signal });
    parent.append(b);
    return b;
  }

  function showMessage(text: string | null): void {
    message.hidden = text === null;
    message.textContent = text ?? '';
  }

  function commit(change: Partial<State>): void {
    state = { ...state, ...change };
    ctx.setParams({ ...change });
    start();
  }

  // ---- panels
  function makePanel(title: string, texture: Texture, data: Uint8Array | null, width: number, height: number): Panel {
    const scene = new Scene();
    const material = new MeshBasicMaterial({ map: texture });
    scene.add(new Mesh(new PlaneGeometry(1, 1), material));
    const camera = new OrthographicCamera(-0.5, 0.5, 0.5, -0.5, -1, 1);
    const heading = document.createElement('div');
    heading.className = 'label';
    heading.textContent = title;
    Object.assign(heading.style, {
      position: 'absolute',
      fontWeight: '600',
      whiteSpace: 'nowrap',
      overflow: 'hidden',
      textOverflow: 'ellipsis',
    });
    ctx.overlay.append(heading);
    return { scene, camera, texture, data, width, height, title: heading, rect: { x: 0, y: 0, width: 1, height: 1 } };
  }

  function imagePanel(title: string, width: number, height: number): Panel {
    const data = new Uint8Array(width * height * 4);
    for (let k = 0; k < width * height * 4; k += 4) {
      data[k] = PENDING_RGB[0];
      data[k + 1] = PENDING_RGB[1];
      data[k + 2] = PENDING_RGB[2];
      data[k + 3] = 255;
    }
    const texture = new DataTexture(data, width, height, RGBAFormat, UnsignedByteType);
    texture.colorSpace = SRGBColorSpace;
    texture.magFilter = NearestFilter;
    texture.minFilter = NearestFilter;
    texture.generateMipmaps = false;
    texture.needsUpdate = true;
    return makePanel(title, texture, data, width, height);
  }

  function disposePanels(): void {
    for (const panel of panels) {
      // The atlas texture outlives its panel (it is reused); every other texture goes with it.
      if (panel.texture === atlas.texture)
        (panel.scene.children[0] as Mesh<PlaneGeometry, MeshBasicMaterial>).material.map = null;
      disposeObject(panel.scene);
      panel.title.remove();
    }
    panels = [];
  }

  function buildPanels(): void {
    disposePanels();
    const width = state.width,
      height = imageHeight(width);
    if (state.view === 'compare') {
      panels = [
        imagePanel('Pre-tessellation', width, height),
        imagePanel('Lazy evaluation', width, height),
        imagePanel('Direct intersection', width, height),
        imagePanel(`${state.coarse} × ${state.coarse} mesh: gap`, width, height),
      ];
    } else {
      const sideTitle =
        state.strategy === 'lazy'
          ? 'Box tree in (s, t), per patch'
          : state.strategy === 'direct'
            ? 'Newton steps per ray'
            : 'Box tests per ray';
      panels = [imagePanel(`${capitalised(STRATEGY_NAMES[state.strategy])}, ${width} × ${height}`, width, height)];
      if (state.strategy === 'lazy') {
        atlas.draw(null, 32);
        panels.push(makePanel(sideTitle, atlas.texture, null, 4, 3));
      } else {
        panels.push(imagePanel(sideTitle, width, height));
      }
    }
    layout();
  }

  let canvasSize = ctx.size();
  function layout(): void {
    const { width: W, height: H } = canvasSize;
    // A picture and its counts side by side, or on a portrait stage (a phone) one above the other,
    // as the lesson's [[left|top]] words say; the four compared pictures in two rows of two.
    const columns = panels.length <= 2 && viewsStack(W, H) ? 1 : 2,
      rows = Math.ceil(panels.length / columns);
    const cellW = (W - GAP * (columns + 1)) / columns;
    const cellH = (H - GAP * (rows - 1) - rows * TITLE_HEIGHT - 8) / rows;
    const w = Math.max(40, Math.min(cellW, (cellH * 4) / 3));
    const h = (w * 3) / 4;
    const totalW = columns * w + (columns - 1) * GAP;
    const totalH = rows * (h + TITLE_HEIGHT) + (rows - 1) * GAP;
    const x0 = (W - totalW) / 2,
      y0 = Math.max(4, (H - totalH) / 2);
    panels.forEach((panel, k) => {
      const cx = k % columns,
        cy = Math.floor(k / columns);
      panel.rect = {
        x: Math.round(x0 + cx * (w + GAP)),
        y: Math.round(y0 + cy * (h + TITLE_HEIGHT + GAP) + TITLE_HEIGHT),
        width: Math.round(w),
        height: Math.round(h),
      };
      Object.assign(panel.title.style, {
        left: `${panel.rect.x}px`,
        top: `${panel.rect.y - TITLE_HEIGHT + 4}px`,
        width: `${panel.rect.width}px`,
      });
    });
    ctx.requestRender();
  }

  // ---- the job
  let rowsDone = 0;
  const compareStats: (RayStats | null)[] = [null, null, null];
  let errorStats: ErrorStats | null = null;
  /** Single strategy: each worker's latest counts and lazy frontier, and how many are still tracing. */
  let shareStats: (RayStats | null)[] = [];
  let shareFrontiers: (Float32Array | null)[] = [];
  let tracing = 0;

  function start(): void {
    showMessage(null);
    syncControls();
    buildPanels();
    rowsDone = 0;
    compareStats.fill(null);
    errorStats = null;
    const width = state.width,
      height = imageHeight(width);
    progress.max = state.view === 'compare' ? height * 4 : height;
    progress.value = 0;
    setStats(null);
    renderCompareTable();
    // style, not the hidden attribute: the workbench classes set display themselves.
    tableBox.style.display = state.view === 'compare' ? '' : 'none';
    single.style.display = state.view === 'compare' ? 'none' : '';
    // The four compared pictures share the stage: the stylesheet gives it more of the figure.
    root.dataset.view = state.view;
    note.textContent = legendText();
    setBusy(true);
    status.textContent = 'Tracing…';
    const camera = { ...RAY_CAMERA, heightPx: height };
    // Latest wins: whatever the pool was doing stops, on every worker, before the new render starts.
    stopAll();
    if (state.view === 'compare') {
      tracing = 1;
      const request = {
        kind: 'compare' as const,
        width,
        height,
        tolerance: state.tolerance,
        coarseSegments: state.coarse,
        camera,
      };
      channel(0).send(request, (response) => onResponse(response, 0));
      return;
    }
    const size = Math.min(poolSize(), height);
    tracing = size;
    shareStats = Array.from({ length: size }, () => null);
    shareFrontiers = Array.from({ length: size }, () => null);
    for (let k = 0; k < size; k++) {
      const request = {
        kind: 'trace' as const,
        strategy: state.strategy,
        width,
        height,
        rowStart: k,
        rowStep: size,
        tolerance: state.tolerance,
        nodeBudget: state.budget,
        camera,
      };
      channel(k).send(request, (response) => onResponse(response, k));
    }
  }

  function onResponse(response: RayResponse, worker: number): void {
    if (response.kind === 'failed') {
      stopAll();
      showMessage(response.message);
      finish('Stopped: see the message above.');
      return;
    }
    if (response.kind === 'done') {
      if (--tracing === 0) finish(doneText());
      return;
    }
    drawRows(response, worker);
  }

  function drawRows(r: RowsResponse, worker: number): void {
    const oneStrategy = state.view === 'image';
    const target = panels[r.panel];
    if (target) copyRows(target, r, r.image);
    if (oneStrategy && r.side && panels[1]) copyRows(panels[1], r, r.side);
    if (oneStrategy && r.frontier) {
      shareFrontiers[worker] = r.frontier;
      atlas.draw(joinFrontiers(shareFrontiers), 32);
    }
    if (r.stats) {
      if (oneStrategy) {
        shareStats[worker] = r.stats;
        setStats(poolStats(shareStats));
      } else compareStats[r.panel] = r.stats;
    }
    if (r.error) errorStats = r.error;
    if (!oneStrategy) renderCompareTable();
    const height = imageHeight(state.width);
    rowsDone = oneStrategy ? rowsDone + Math.ceil((r.rowEnd - r.rowStart) / r.rowStep) : r.rowEnd;
    if (oneStrategy && r.stats) {
      ctx.report?.({ nodesBuilt: poolStats(shareStats)!.nodesBuilt, complete: rowsDone === height ? 1 : 0 });
    }
    progress.value = oneStrategy ? rowsDone : r.panel * height + r.rowEnd;
    progressLabel.textContent = oneStrategy
      ? `rows ${rowsDone} of ${height}`
      : `picture ${r.panel + 1} of 4, rows ${r.rowEnd} of ${height}`;
    ctx.requestRender();
  }

  function copyRows(panel: Panel, rows: RowsResponse, rgba: Uint8Array): void {
    if (!panel.data) return;
    const stride = panel.width * 4;
    for (let y = rows.rowStart, k = 0; y < rows.rowEnd; y += rows.rowStep, k++) {
      // Row 0 is the top of the picture; WebGL's first texture row is the bottom.
      panel.data.set(rgba.subarray(k * stride, (k + 1) * stride), (panel.height - 1 - y) * stride);
    }
    panel.texture.needsUpdate = true;
  }

  function finish(text: string): void {
    setBusy(false);
    status.textContent = text;
  }

  function setBusy(busy: boolean): void {
    ctx.setBusy(busy);
    cancel.disabled = !busy;
  }

  // ---- numbers
  const count = (n: number): string => n.toLocaleString('en-US');
  /** 4,508 stays; 10,955 becomes 11.0k: the table's columns stay narrow. */
  const compactCount = (n: number): string => (n < 10_000 ? count(n) : `${(n / 1000).toFixed(n < 100_000 ? 1 : 0)}k`);
  const kilobytes = (bytes: number): string =>
    bytes < 10_000 ? `${count(bytes)} B` : `${count(Math.round(bytes / 1024))} KB`;
  const raysPerSecond = (s: RayStats): string => (s.traceMs > 0 ? count(Math.round(s.rays / (s.traceMs / 1000))) : '–');

  function setStats(s: RayStats | null): void {
    if (!s) {
      for (const set of [setRays, setBoxTests, setTriangleTests, setBuilt, setRetained, setBytes, setNewton, setTime])
        set('–');
      return;
    }
    setRays(`${count(s.rays)} (${count(s.hits)} hit)`);
    setBoxTests(`${count(s.boxTests)} (${(s.boxTests / Math.max(1, s.rays)).toFixed(1)} per ray)`);
    setTriangleTests(`${count(s.triangleTests)} (${(s.triangleTests / Math.max(1, s.rays)).toFixed(1)} per ray)`);
    const evicted = s.nodesEvicted > 0 ? `, ${count(s.nodesEvicted)} evicted` : '';
    setBuilt(
      s.strategy === 'direct'
        ? `${count(s.nodesBuilt)} temporary nodes`
        : `${count(s.nodesBuilt)} nodes, ${count(s.trianglesBuilt)} triangles${evicted}`,
    );
    setRetained(`${count(s.retainedNodes)} nodes, ${count(s.retainedTriangles)} triangles`);
    setBytes(kilobytes(s.retainedBytes));
    setNewton(
      s.strategy === 'direct'
        ? `${count(s.newtonSteps)} (${(s.newtonSteps / Math.max(1, s.rays)).toFixed(1)} per ray${s.newtonFallbacks ? `; ${s.newtonFallbacks} fell back to the triangle` : ''})`
        : 'none (not direct)',
    );
    const workers = s.workers === 1 ? '1 worker' : `${s.workers} workers`;
    setTime(
      `${Math.round(s.setupMs)} ms set-up + ${Math.round(s.traceMs)} ms tracing on ${workers}, ${raysPerSecond(s)} rays/s`,
    );
    const caps: string[] = [];
    if (s.depthCapHits) caps.push(`${count(s.depthCapHits)} nodes stopped at the depth cap`);
    if (s.sizeCapHits) caps.push(`${count(s.sizeCapHits)} nodes not split at the size cap`);
    if (s.budgetOverruns)
      caps.push(`${count(s.budgetOverruns)} rays needed more than the budget (peak ${count(s.peakNodes)} nodes)`);
    note.textContent = [legendText(), ...caps].filter(Boolean).join(' ');
  }

  function renderCompareTable(): void {
    // Short headers that stay on one line; the caption says what the pairs are.
    const head = ['', 'rays/s', 'tests/ray', 'built', 'kept'];
    const rowsOf = compareStats.map((s, k) => {
      const name = (['pre-tessellation', 'lazy', 'direct'] as const)[k]!;
      if (!s) return [name, '…', '', '', ''];
      const perRay = (n: number): string => (n / Math.max(1, s.rays)).toFixed(1);
      return [
        name,
        raysPerSecond(s),
        `${perRay(s.boxTests)} · ${perRay(s.triangleTests)}`,
        `${compactCount(s.nodesBuilt)} · ${compactCount(s.trianglesBuilt)}`,
        kilobytes(s.retainedBytes),
      ];
    });
    table.replaceChildren();
    table.style.fontSize = '1em';
    table.style.borderCollapse = 'collapse';
    const caption = table.createCaption();
    caption.textContent = `The same rays, three ways (tolerance ${state.tolerance}). Tests per ray: boxes · triangles; built: nodes · triangles; kept: the memory left at the end.`;
    caption.style.textAlign = 'left';
    const headRow = table.createTHead().insertRow();
    for (const text of head) {
      const th = document.createElement('th');
      th.scope = 'col';
      th.textContent = text;
      Object.assign(th.style, { padding: '0 0.4rem', whiteSpace: 'nowrap', textAlign: text === '' ? 'left' : 'right' });
      headRow.append(th);
    }
    const body = table.createTBody();
    for (const cells of rowsOf) {
      const tr = body.insertRow();
      cells.forEach((text, k) => {
        const cell = k === 0 ? document.createElement('th') : document.createElement('td');
        if (k === 0) (cell as HTMLTableCellElement).scope = 'row';
        cell.textContent = text;
        Object.assign(cell.style, { padding: '0 0.4rem', whiteSpace: 'nowrap', textAlign: k > 0 ? 'right' : 'left' });
        tr.append(cell);
      });
    }
    if (errorStats) {
      const e = errorStats;
      note.textContent = `${legendText()} Against the direct hits, pre-tessellation differs in ${count(e.preVsDirect)} and lazy evaluation in ${count(e.lazyVsDirect)} of ${count(compareStats[2]?.rays ?? 0)} pixels (hit or miss); they see another surface behind in ${count(e.preBehindDirect)} and ${count(e.lazyBehindDirect)} (the ray went through a gap). Coarse ${e.coarseSegments} × ${e.coarseSegments} mesh (${count(e.coarseTriangles)} triangles): largest gap ${e.maxGapPx.toFixed(2)} px, mean ${e.meanGapPx.toFixed(2)} px, ${count(e.coverageDifferences)} pixels covered by only one of them.`;
    }
  }

  function legendText(): string {
    if (state.view === 'compare') {
      return `Gap picture: pale yellow = no gap, dark blue = ${GAP_RAMP_MAX_PX} px or more; orange-red = a pixel only one of the two covers.`;
    }
    if (state.strategy === 'lazy') {
      const budget =
        state.budget > 0 ? ' Each worker grows its own tree for its rows, so the node budget holds per worker.' : '';
      return `One square per patch in file order (rows: rim and body; body and handle; spout and lid; lid and bottom). Filled and outlined = leaves split down to the tolerance (darker = smaller); pale = never split, no ray came near.${budget}`;
    }
    if (state.strategy === 'direct')
      return `Light = few Newton steps, dark = ${NEWTON_RAMP_MAX} or more (misses near the pot solve too, and fail); white = no flat piece met, no Newton step.`;
    return `Light = few box tests, dark = ${BOX_TESTS_RAMP_MAX} or more (log scale); white = the ray missed the whole BVH.`;
  }

  function doneText(): string {
    const height = imageHeight(state.width);
    return state.view === 'compare'
      ? `Done: four pictures of ${state.width} × ${height} rays.`
      : `Done: ${count(state.width * height)} rays by ${STRATEGY_NAMES[state.strategy]}.`;
  }

  function syncControls(): void {
    strategySelect.value = state.strategy;
    strategySelect.disabled = state.view === 'compare';
    viewSelect.value = state.view;
    widthRange.input.value = String(state.width);
    widthRange.output.textContent = String(state.width);
    toleranceInput.value = String(state.tolerance);
    budgetInput.value = String(state.budget);
    budgetInput.disabled = state.view === 'compare' || state.strategy !== 'lazy';
    coarseRange.input.value = String(state.coarse);
    coarseRange.output.textContent = String(state.coarse);
    coarseRange.input.disabled = state.view !== 'compare';
  }

  start();

  return {
    update(params) {
      const next = valuesOf(SCHEMA, params);
      if (JSON.stringify(next) === JSON.stringify(state)) return;
      state = next;
      start();
    },
    resize(width, height) {
      canvasSize = { width, height };
      layout();
    },
    render() {
      const renderer = ctx.renderer;
      renderer.setScissorTest(false);
      renderer.clear();
      for (const panel of panels) renderView(renderer, panel.scene, panel.camera, panel.rect, canvasSize.height);
    },
    mainBounds: () =>
      panels
        .filter((panel) => panel.data !== null)
        .map((panel) => teapotBounds(panel.title.textContent ?? 'picture', panel.rect)),
    dispose() {
      stopAll();
      disposePanels();
      atlas.dispose();
    },
  };
}
