/**
 * The surface workbench: one model, three ways to tessellate it (uniform, adaptive, mixed), the
 * result drawn in 3D with its measured error, and a chart of error against triangle count for all
 * three modes on the same model and view.
 *
 * Every tessellation runs in a Web Worker (workbench-worker.ts, via workbench-client.ts), so the
 * page never stalls: a newer request cancels an older one, the panel says "tessellating…" while a
 * job runs, and a failed job leaves the previous mesh in place with its message in the panel.
 * The root of the controls carries data-workbench-state (busy | done | error) for tests.
 *
 * This module orchestrates; the parts are: workbench-state.ts (state and worker settings),
 * workbench-controls.ts (controls, numbers, legend DOM), workbench-colouring.ts (colours and
 * legend, pure), workbench-framing.ts (camera framing), workbench-view.ts (the mesh in the view,
 * the draw limit), workbench-measure-pool.ts (the displaced measurement across workers) and
 * workbench-jobs.ts (the worker's jobs).
 */
import { AmbientLight, DirectionalLight, Group, PerspectiveCamera, Scene, type Vector3 } from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { shareOrbit } from '../shared/orbit-share.ts';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, valuesOf } from '../params.ts';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import type { CameraSpec } from '../../tess/core/camera.ts';
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { getModel, isModelName, type UpAxis } from '../../tess/patches/models/index.ts';
import { MAX_PATCH_FILE_BYTES } from '../../tess/patches/models/patch-formats.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { disposeObject } from '../../view/dispose.ts';
import type { ViewRect } from '../../view/viewports.ts';
import { objectBounds } from '../../view/framing.ts';
import { createErrorChart, formatError, maxErrorText, type CurrentPoint } from './error-chart.ts';
import { WorkbenchChannel } from './workbench-client.ts';
import { displayArrays, type DisplayArrays } from './workbench-display.ts';
import { createWorkbenchControls } from './workbench-controls.ts';
import { createMeshView, type Look, type ShownMesh } from './workbench-view.ts';
import { drawLimitFor } from '../../view/draw-limit.ts';
import { cameraSpecOf, placeCamera as placeCameraAt, standUpright, viewAnglesOf } from './workbench-framing.ts';
import type {
  ErrorUnit,
  MeshStats,
  ModelSource,
  TessellationSettings,
  WorkbenchMode,
  WorkbenchResponse,
} from './workbench-protocol.ts';
import { finiteMaximum } from './workbench-finite.ts';
import { MeasurePool } from './workbench-measure-pool.ts';
import {
  FILE_MODEL,
  meshDependsOnView as dependsOnView,
  settingsOf,
  WORKBENCH_SCHEMA as SCHEMA,
  type WorkbenchState,
} from './workbench-state.ts';

const FOV_DEG = 35;
/** Orbiting re-tessellates once the camera rests this long (pixel tolerances depend on the view). */
const RETESSELLATE_DELAY_MS = 160;
const CHART_DELAY_MS = 450;
/** The instant preview (drawn while the worker starts) is a coarse uniform grid, if small enough. */
const PREVIEW_SEGMENTS = 4;
const PREVIEW_MAX_PATCHES = 4000;
/**
 * The 3D view is the stage under the colour legend's strip, so the legend never covers the model;
 * the numbers and the chart are beside the settings, out of the stage.
 */
function viewRect(width: number, height: number, legendHeight: number): ViewRect {
  const top = legendTop(height, legendHeight);
  return { x: 0, y: top, width, height: Math.max(1, height - top) };
}

function legendTop(height: number, legendHeight: number): number {
  return Math.min(Math.round(legendHeight), Math.round(height / 2));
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

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state: WorkbenchState = valuesOf(SCHEMA, initial);
  const drawLimit = drawLimitFor(ctx.renderer);
  let stepView = { azimuth: state.azimuth, elevation: state.elevation, zoom: state.zoom };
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
  const orbit = new OrbitControls(camera, ctx.canvas);
  orbit.enableDamping = false;
  shareOrbit(ctx, orbit, camera);
  // The elevation parameter's range (±85°): straight down, "up" would be parallel to the view.
  orbit.minPolarAngle = (5 * Math.PI) / 180;
  orbit.maxPolarAngle = (175 * Math.PI) / 180;

  // ---- overlay: busy badge and the colour legend's strip over the view ----------------------
  const badge = document.createElement('p');
  badge.className = 'workbench-badge';
  badge.setAttribute('aria-hidden', 'true');
  const legend = document.createElement('div');
  legend.className = 'workbench-legend';
  ctx.overlay.append(badge, legend);

  const root = document.createElement('div');
  root.className = 'workbench workbench-surface';
  root.dataset.workbenchState = 'busy';
  ctx.controls.append(root);
  const controls = createWorkbenchControls(root, {
    signal: ctx.signal,
    state: () => state,
    commit,
    stepView: () => stepView,
    onUpAxis: () => {
      model = modelInfo();
      placeModel();
      placeCamera();
      if (meshDependsOnView()) requestMesh();
      ctx.requestRender();
    },
  });
  const { set, fileInput } = controls;
  // The chart under the live numbers, beside the settings (under them on a phone).
  const chart = createErrorChart(controls.result);

  function syncControls(): void {
    controls.sync(state, file ? { name: file.name, patchCount: file.patches.length } : null);
  }

  // ---- model and view -----------------------------------------------------------------------
  let model: ModelInfo = modelInfo();
  /** Control points of the model in the view's coordinates (the model centred at the origin). */
  let framePoints: Vector3[] = [];

  function modelInfo(): ModelInfo {
    if (state.model === FILE_MODEL && file)
      return {
        source: { kind: 'patches', patches: file.patches },
        patches: file.patches,
        upAxis: controls.fileUpAxis(),
      };
    const name = isModelName(state.model) ? state.model : 'teapot';
    const named = getModel(name);
    return { source: { kind: 'named', name }, patches: named.patches, upAxis: named.upAxis };
  }

  function placeModel(): void {
    framePoints = standUpright(modelGroup, model.patches, model.upAxis);
  }

  function placeCamera(): void {
    const framed = placeCameraAt(camera, framePoints, state);
    // The zoom parameter's range, so a link can say where the student scrolled to.
    orbit.minDistance = framed / SCHEMA.zoom.max;
    orbit.maxDistance = framed / SCHEMA.zoom.min;
    orbit.target.set(0, 0, 0);
    orbit.update();
  }

  function cameraSpec(): CameraSpec {
    const size = ctx.size();
    // The projection is the whole canvas's (the legend only shifts the picture): its pixels.
    return cameraSpecOf(camera, orbit.target, modelGroup, size.height);
  }

  const settings = () => settingsOf(state);
  const meshDependsOnView = () => dependsOnView(state);

  // ---- the mesh in the view -----------------------------------------------------------------
  const view = createMeshView(modelGroup, legend);
  const look = (): Look => ({
    colour: state.colour,
    wireframe: state.wireframe,
    cracksPossible: state.mode !== 'uniform' && !state.stitch,
    patchCount: model.patches.length,
  });
  function showMesh(next: ShownMesh, display: DisplayArrays): void {
    view.show(next, display, look());
    ctx.requestRender();
  }
  function setOpenEdgeLines(pairs: Float32Array): void {
    view.setOpenEdges(pairs, look());
    ctx.requestRender();
  }
  function paint(): void {
    view.paint(look());
    ctx.requestRender();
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

  // The figure region is aria-busy while either job runs.
  const jobs = { mesh: false, chart: false };
  function markJob(job: keyof typeof jobs, busy: boolean): void {
    jobs[job] = busy;
    ctx.setBusy(jobs.mesh || jobs.chart);
  }

  function setBusy(busy: boolean): void {
    markJob('mesh', busy);
    root.dataset.workbenchState = busy ? 'busy' : controls.hasError() ? 'error' : 'done';
    badge.textContent = busy ? 'tessellating…' : '';
    badge.hidden = !busy;
    if (busy) set.status('Tessellating…');
  }

  const showError = (text: string | null): void => controls.showError(text);

  function requestMesh(force = false): void {
    const key = meshKey();
    if (!force && key === lastMeshKey) return;
    lastMeshKey = key;
    meshArrived = false;
    setBusy(true);
    const requestedMode = state.mode;
    pool.stop();
    poolMeasuring = false;
    const request = { model: model.source, settings: settings(), camera: cameraSpec() };
    // The pool's workers load while the mesh is tessellated, so measuring starts at once.
    if (request.settings.displacement) pool.warm();
    awaiting.edges = true;
    awaiting.error = true;
    meshChannel.send({ kind: 'mesh', ...request, drawLimit, poolMeasure: true }, (response) => {
      if (response.kind === 'mesh' && request.settings.displacement)
        measureInPool(response.mesh, request, requestedMode);
      onMeshResponse(response, requestedMode);
    });
  }

  // ---- the measured error: from the mesh worker, or under displacement from the pool ----------
  const pool = new MeasurePool();
  /** Whether the pool is measuring the shown mesh (the chart waits for it). */
  let poolMeasuring = false;
  /** What the shown mesh still waits for: its open edges (mesh worker) and its error (worker or pool). */
  const awaiting = { edges: false, error: false };

  function showMeasureProgress(fraction: number, workers: number): void {
    const percent = `${Math.floor(fraction * 100)} %`;
    set.maxError(`measuring… ${percent}`);
    const across = workers > 1 ? ` across ${workers} workers` : '';
    set.status(`Measuring the error against the displaced surface${across}: ${percent} of the triangles.`);
  }

  function showMeasured(
    error: {
      maxError: number;
      meanError: number;
      behindNearPlane: number;
      unit: ErrorUnit;
      triangleError: Float32Array;
      maxErrorBound: number;
    },
    mode: WorkbenchMode,
  ): void {
    const shown = view.shown();
    if (shown && !shown.preview) {
      shown.triangleError = error.triangleError;
      shown.maxError = error.maxError;
      shown.unit = error.unit;
      paint();
    }
    set.maxError(maxErrorText(error.maxError, error.maxErrorBound));
    // Not measured under displacement (NaN): a dash, not "NaN".
    set.meanError(Number.isNaN(error.meanError) ? '—' : formatError(error.meanError));
    if (error.behindNearPlane > 0) {
      const count = error.behindNearPlane.toLocaleString('en-US');
      set.note(
        `${meshNote} ${count} triangles reach the camera’s near plane and have no size in pixels there; the max error is of the others.`.trim(),
      );
    }
    awaiting.error = false;
    current = { mode, triangles: shown ? triangleCount(shown.mesh) : 0, maxError: error.maxError, unit: error.unit };
    // What the lesson's challenge reads: the mesh on screen and its measured error.
    ctx.report?.({ triangles: current.triangles, maxError: error.maxError });
    chart.setCurrent(current);
    finishIfDone();
  }

  function finishIfDone(): void {
    if (awaiting.edges || awaiting.error) return;
    set.status(`Done. Errors in ${state.pixels ? 'pixels' : 'world units'}.`);
    setBusy(false);
  }

  /** Under displacement the dense measurement goes to the pool, one range of triangles per worker. */
  function measureInPool(
    mesh: Mesh,
    request: { model: ModelSource; settings: TessellationSettings; camera: CameraSpec },
    mode: WorkbenchMode,
  ): void {
    const unit: ErrorUnit = request.settings.pixels ? 'pixels' : 'world units';
    poolMeasuring = true;
    pool.measure(
      { ...request, mesh },
      (fraction) => showMeasureProgress(fraction, pool.workers),
      (triangleError, maxErrorBound) => {
        poolMeasuring = false;
        startWaitingChart();
        const { maxError, nonFinite } = finiteMaximum(triangleError);
        showMeasured(
          { maxError, meanError: NaN, behindNearPlane: nonFinite, unit, triangleError, maxErrorBound },
          mode,
        );
      },
      (message) => {
        poolMeasuring = false;
        startWaitingChart();
        showError(`Could not measure: ${message}`);
        set.maxError('—');
        awaiting.error = false;
        finishIfDone();
      },
    );
  }

  function showStats({ triangles, vertices, ms }: MeshStats): void {
    set.triangles(triangles.toLocaleString('en-US'));
    set.vertices(vertices.toLocaleString('en-US'));
    set.time(`${ms < 10 ? ms.toFixed(1) : Math.round(ms)} ms`);
  }

  /** Whether the mesh job in flight has posted its mesh (it is measuring now), or failed. */
  let meshArrived = true;
  /** What the mesh's stats said (a cap that was hit), kept when the measurement adds to it. */
  let meshNote = '';
  function onMeshResponse(response: WorkbenchResponse, mode: WorkbenchMode): void {
    if (response.kind === 'mesh' || response.kind === 'failed') meshArrived = true;
    switch (response.kind) {
      case 'mesh-stats':
        showStats(response.stats);
        set.status('Preparing the mesh for drawing…');
        return;
      case 'mesh': {
        showError(null);
        showMesh(
          {
            mesh: response.mesh,
            triangleDepth: response.triangleDepth,
            triangleError: null,
            maxError: 0,
            unit: state.pixels ? 'pixels' : 'world units',
            mode,
            preview: false,
            drawn: response.display.drawn,
          },
          response.display,
        );
        showStats(response.stats);
        set.maxError('measuring…');
        set.meanError('measuring…');
        set.openEdges('counting…');
        setOpenEdgeLines(new Float32Array(0));
        set.status('Measuring the error…');
        meshNote = response.stats.capNote ?? '';
        set.note(meshNote);
        startWaitingChart();
        return;
      }
      case 'measure-progress':
        showMeasureProgress(response.fraction, 1);
        return;
      case 'measure': {
        set.openEdges(
          response.openEdgeCount === null ? 'not counted (too many)' : response.openEdgeCount.toLocaleString('en-US'),
        );
        setOpenEdgeLines(response.openEdgePairs);
        awaiting.edges = false;
        if (!response.errorPending) showMeasured(response, mode);
        else finishIfDone();
        return;
      }
      case 'failed':
        // The previous mesh stays; the message says what to change.
        showError(`Could not tessellate: ${response.message}`);
        set.status('Failed: the previous mesh is still shown.');
        setBusy(false);
        startWaitingChart();
        return;
      default:
        return;
    }
  }

  /**
   * The chart waits while the mesh is tessellated, and while the pool measures a displaced mesh
   * (it has every core then), so the jobs do not share the cores.
   */
  let chartWaiting = false;
  function startWaitingChart(): void {
    if (!chartWaiting) return;
    chartWaiting = false;
    requestChart();
  }

  function requestChart(): void {
    if ((meshChannel.isBusy && !meshArrived) || poolMeasuring) {
      chartWaiting = true;
      return;
    }
    const key = chartKey();
    if (key === lastChartKey) return;
    lastChartKey = key;
    chart.setBusy(true);
    markJob('chart', true);
    chartChannel.send(
      { kind: 'chart', model: model.source, settings: settings(), camera: cameraSpec() },
      (response) => {
        if (response.kind === 'chart-progress') {
          chart.setData(response.series, response.unit, current);
          chart.setBusy(true, `${response.done} of ${response.total} points`);
          return;
        }
        if (response.kind === 'chart') chart.setData(response.series, response.unit, current);
        else if (response.kind === 'failed') chart.setData([], state.pixels ? 'pixels' : 'world units', null);
        chart.setBusy(false);
        markJob('chart', false);
      },
    );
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
    showMesh(
      {
        mesh,
        triangleDepth: new Uint8Array(triangleCount(mesh)),
        triangleError: null,
        maxError: 0,
        unit: 'world units',
        mode: 'uniform',
        preview: true,
        drawn: null,
      },
      displayArrays(mesh),
    );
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
      // Checked before reading: a file larger than the largest legal model is refused unread, as the CLI does.
      if (chosen.size > MAX_PATCH_FILE_BYTES) {
        showError(
          `Could not load ${chosen.name}: it is ${chosen.size} bytes, more than the ${MAX_PATCH_FILE_BYTES} (${MAX_PATCH_FILE_BYTES / 2 ** 20} MiB) the largest legal model needs`,
        );
        root.dataset.fileState = 'error';
        fileInput.value = '';
        return;
      }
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
    const view = viewAnglesOf(camera, orbit.target, framePoints);
    state = { ...state, ...view };
    ctx.setParams({ ...view });
  });

  // ---- state changes ------------------------------------------------------------------------
  function apply(previous: WorkbenchState): void {
    if (state.model !== previous.model || (state.model === FILE_MODEL && shownFileVersion !== fileVersion)) {
      loadModel();
      placeCamera();
    } else if (
      state.azimuth !== previous.azimuth ||
      state.elevation !== previous.elevation ||
      state.zoom !== previous.zoom
    ) {
      placeCamera();
    }
    syncControls();
    requestMesh();
    scheduleChart(CHART_DELAY_MS);
    paint();
    ctx.requestRender();
  }

  /** A change from the student: apply it and mirror it into the link. */
  function commit(change: Partial<WorkbenchState>): void {
    const previous = state;
    state = { ...state, ...change };
    apply(previous);
    // A user's file cannot travel in a link; the link keeps the model it had.
    const { model: changedModel, ...rest } = change;
    ctx.setParams(changedModel === FILE_MODEL ? rest : change);
  }

  /** The legend's height as last laid out: the view starts under it. */
  let legendHeight = 0;
  const currentView = (width: number, height: number): ViewRect => viewRect(width, height, legendHeight);

  function fitCamera(width: number, height: number): void {
    // The model is framed in the whole canvas and the picture moved down by half the legend, so it
    // centres in the part under the legend. Only a shift: the camera and its pixels stay the same
    // whatever the legend says, so a new legend line never re-tessellates or redraws the chart.
    camera.aspect = width / Math.max(1, height);
    camera.setViewOffset(
      width,
      height,
      0,
      -Math.round(legendTop(height, legendHeight) / 2),
      width,
      Math.max(1, height),
    );
  }

  // The legend's lines change with the colouring (and wrap on a phone): the picture follows its height.
  const legendResizer = new ResizeObserver(() => {
    const height = legend.offsetHeight;
    if (Math.abs(height - legendHeight) < 1) return;
    legendHeight = height;
    const { width: w, height: h } = ctx.size();
    fitCamera(w, h);
    ctx.requestRender();
  });
  legendResizer.observe(legend);

  loadModel();
  legendHeight = legend.offsetHeight;
  const size = ctx.size();
  fitCamera(size.width, size.height);
  placeCamera();
  syncControls();
  requestMesh(true);
  requestChart();

  return {
    exportMesh: () => {
      // The real mesh only: not the quick preview drawn while the first job runs.
      const shown = view.shown();
      return shown && !shown.preview
        ? { mesh: shown.mesh, patchCount: model.patches.length, name: `${state.model}-${shown.mode}` }
        : null;
    },
    update(params) {
      const previous = state;
      state = valuesOf(SCHEMA, params);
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
    mainBounds() {
      // Projected over the whole canvas (the camera's view offset), checked against the part under the legend.
      const { width, height } = ctx.size();
      return [
        {
          ...objectBounds('model', modelGroup, camera, { x: 0, y: 0, width, height }),
          view: currentView(width, height),
        },
      ];
    },
    dispose() {
      clearTimeout(meshTimer);
      clearTimeout(chartTimer);
      meshChannel.stop();
      chartChannel.stop();
      parseChannel.stop();
      pool.dispose();
      orbit.dispose();
      legendResizer.disconnect();
      chart.dispose();
      disposeObject(scene);
      badge.remove();
      legend.remove();
    },
  };
}
