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
 * legend, pure), workbench-framing.ts (camera framing), workbench-jobs.ts (the worker's jobs).
 */
import {
  AmbientLight,
  BufferAttribute,
  BufferGeometry,
  Color,
  DirectionalLight,
  DoubleSide,
  LineBasicMaterial,
  LineSegments,
  Mesh as ThreeMesh,
  MeshLambertMaterial,
  PerspectiveCamera,
  Scene,
  Group,
  type Vector3,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import type { FigureContext, FigureInstance } from '../figure.ts';
import type { ParamValues } from '../params.ts';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import type { CameraSpec } from '../../tess/core/camera.ts';
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { getModel, isModelName, type UpAxis } from '../../tess/patches/models/index.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { disposeObject } from '../../view/dispose.ts';
import type { ViewRect } from '../../view/viewports.ts';
import { ROLE } from '../../view/palette.ts';
import { createErrorChart, formatError, type CurrentPoint } from './error-chart.ts';
import { WorkbenchChannel } from './workbench-client.ts';
import { displayArrays, type DisplayArrays } from './workbench-display.ts';
import { effectiveColouring, legendOf, paintTriangles, type ColouredMesh } from './workbench-colouring.ts';
import { createWorkbenchControls, drawLegend } from './workbench-controls.ts';
import { cameraSpecOf, placeCamera as placeCameraAt, standUpright, viewAnglesOf } from './workbench-framing.ts';
import type { ErrorUnit, MeshStats, ModelSource, TessellationSettings, WorkbenchMode, WorkbenchResponse } from './workbench-protocol.ts';
import { finiteMaximum } from './workbench-finite.ts';
import { MeasurePool } from './workbench-measure-pool.ts';
import { FILE_MODEL, meshDependsOnView as dependsOnView, settingsOf, stateFrom, type WorkbenchState } from './workbench-state.ts';

const FOV_DEG = 35;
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
interface ShownMesh extends ColouredMesh {
  mesh: Mesh;
  mode: WorkbenchMode;
}

/**
 * Triangles drawn at most. The software renderer (no GPU, as in the browser tests) blocks the page
 * for seconds uploading and drawing more; a GPU draws every mesh the worker makes (its caps are
 * 2^19 triangles for mixed, about 2^22 for uniform).
 */
const SOFTWARE_DRAW_LIMIT = 12_000;
const GPU_DRAW_LIMIT = 1 << 23;

function drawLimitFor(renderer: FigureContext['renderer']): number {
  const gl = renderer.getContext();
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  return /swiftshader|llvmpipe|softpipe|software/i.test(name) ? SOFTWARE_DRAW_LIMIT : GPU_DRAW_LIMIT;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = stateFrom(initial);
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
  // The teapot's lid and body do not close, so the inside shows: both sides are drawn.
  const surfaceMaterial = new MeshLambertMaterial({ vertexColors: true, side: DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 });
  const surface = new ThreeMesh(new BufferGeometry(), surfaceMaterial);
  // One-pixel GL lines: the same look as a 1 px LineMaterial, but one vertex pair per edge and no
  // instanced quads, which the software renderer draws many times slower.
  const wireMaterial = new LineBasicMaterial({ color: ROLE.wire, transparent: true, opacity: WIRE_OPACITY });
  const wire = new LineSegments(new BufferGeometry(), wireMaterial);
  // Edges only one triangle uses: with stitching off these are the cracks, drawn thick so a
  // sub-pixel gap shows; the model's own openings (the teapot's lid rim, the spout's mouth) too.
  const openEdgeLines = new LineSegments2(new LineSegmentsGeometry(), new LineMaterial({ color: ROLE.fail, linewidth: 3, worldUnits: false }));
  openEdgeLines.visible = false;
  modelGroup.add(surface, wire, openEdgeLines);

  const orbit = new OrbitControls(camera, ctx.canvas);
  orbit.enableDamping = false;
  // The elevation parameter's range (±85°): straight down, "up" would be parallel to the view.
  orbit.minPolarAngle = (5 * Math.PI) / 180;
  orbit.maxPolarAngle = (175 * Math.PI) / 180;

  // ---- overlay: busy badge and colour legend; below the view the numbers and the chart ------
  const badge = document.createElement('p');
  badge.className = 'workbench-badge';
  badge.setAttribute('aria-hidden', 'true');
  const legend = document.createElement('div');
  legend.className = 'workbench-legend';
  // Below the 3D view, inside the figure (so it stays in sight): live numbers and the chart.
  const panel = document.createElement('div');
  panel.className = 'workbench-panel';
  ctx.overlay.append(badge, legend, panel);

  const root = document.createElement('div');
  root.className = 'workbench';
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
  const chart = createErrorChart(panel);
  panel.append(controls.stats);

  function syncControls(): void {
    controls.sync(state, file ? { name: file.name, patchCount: file.patches.length } : null);
  }

  // ---- model and view -----------------------------------------------------------------------
  let model: ModelInfo = modelInfo();
  /** Control points of the model in the view's coordinates (the model centred at the origin). */
  let framePoints: Vector3[] = [];

  function modelInfo(): ModelInfo {
    if (state.model === FILE_MODEL && file) return { source: { kind: 'patches', patches: file.patches }, patches: file.patches, upAxis: controls.fileUpAxis() };
    const name = isModelName(state.model) ? state.model : 'teapot';
    const named = getModel(name);
    return { source: { kind: 'named', name }, patches: named.patches, upAxis: named.upAxis };
  }

  function placeModel(): void {
    framePoints = standUpright(modelGroup, model.patches, model.upAxis);
  }

  function placeCamera(): void {
    const framed = placeCameraAt(camera, framePoints, state);
    // The zoom parameter's range (0.25 to 4), so a link can say where the student scrolled to.
    orbit.minDistance = framed / 4;
    orbit.maxDistance = framed * 4;
    orbit.target.set(0, 0, 0);
    orbit.update();
  }

  function cameraSpec(): CameraSpec {
    const size = ctx.size();
    return cameraSpecOf(camera, orbit.target, modelGroup, viewRect(size.width, size.height).height);
  }

  const settings = () => settingsOf(state);
  const meshDependsOnView = () => dependsOnView(state);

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
    const wireGeometry = new BufferGeometry();
    wireGeometry.setAttribute('position', new BufferAttribute(display.edgePairs, 3));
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

  const plainColour = new Color(ROLE.surface); // linear floats, as the color attribute wants
  /** Colours and wireframe for the current display settings (no new geometry). */
  let painted: { shown: ShownMesh; colouring: string; error: Float32Array | null; colours: BufferAttribute } | null = null;
  function paint(): void {
    if (!shown) return;
    const colours = surface.geometry.getAttribute('color') as BufferAttribute | undefined;
    if (!colours) return;
    // Filling and uploading the colours costs time on a big mesh: only when they change.
    const colouring = effectiveColouring(state.colour, shown);
    const painting = { shown, colouring, error: colouring === 'error' ? shown.triangleError : null, colours };
    if (!painted || Object.entries(painting).some(([key, value]) => painted![key as keyof typeof painting] !== value)) {
      paintTriangles(colours.array as Float32Array, shown, colouring, [plainColour.r, plainColour.g, plainColour.b]);
      colours.needsUpdate = true;
      painted = painting;
    }
    const triangles = triangleCount(shown.mesh);
    wire.visible = state.wireframe;
    openEdgeLines.visible = showsCracks();
    // Many small triangles would paint the surface in the wire's colour: fade the wire as they multiply.
    wireMaterial.opacity = Math.min(WIRE_OPACITY, Math.max(0.12, WIRE_OPACITY * Math.sqrt(WIRE_FULL_TRIANGLES / Math.max(1, triangles))));
    drawLegend(legend, legendOf(state.colour, shown, model.patches.length), showsCracks());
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
    const request = { model: model.source, settings: settings(), camera: cameraSpec() };
    awaiting.edges = true;
    awaiting.error = true;
    meshChannel.send({ kind: 'mesh', ...request, drawLimit, poolMeasure: true }, (response) => {
      if (response.kind === 'mesh' && request.settings.displacement) measureInPool(response.mesh, request, requestedMode);
      onMeshResponse(response, requestedMode);
    });
  }

  // ---- the measured error: from the mesh worker, or under displacement from the pool ----------
  const pool = new MeasurePool();
  /** What the shown mesh still waits for: its open edges (mesh worker) and its error (worker or pool). */
  const awaiting = { edges: false, error: false };

  function showMeasureProgress(fraction: number, workers: number): void {
    const percent = `${Math.floor(fraction * 100)} %`;
    set.maxError(`measuring… ${percent}`);
    const across = workers > 1 ? ` across ${workers} workers` : '';
    set.status(`Measuring the error against the displaced surface${across}: ${percent} of the triangles.`);
  }

  function showMeasured(error: { maxError: number; meanError: number; behindNearPlane: number; unit: ErrorUnit; triangleError: Float32Array }, mode: WorkbenchMode): void {
    if (shown && !shown.preview) {
      shown.triangleError = error.triangleError;
      shown.maxError = error.maxError;
      shown.unit = error.unit;
      paint();
    }
    set.maxError(formatError(error.maxError));
    // Not measured under displacement (NaN): a dash, not "NaN".
    set.meanError(Number.isNaN(error.meanError) ? '—' : formatError(error.meanError));
    if (error.behindNearPlane > 0) {
      const count = error.behindNearPlane.toLocaleString('en-US');
      set.note(`${meshNote} ${count} triangles reach the camera’s near plane and have no size in pixels there; the max error is of the others.`.trim());
    }
    awaiting.error = false;
    current = { mode, triangles: shown ? triangleCount(shown.mesh) : 0, maxError: error.maxError, unit: error.unit };
    chart.setCurrent(current);
    finishIfDone();
  }

  function finishIfDone(): void {
    if (awaiting.edges || awaiting.error) return;
    set.status(`Done. Errors in ${state.pixels ? 'pixels' : 'world units'}.`);
    setBusy(false);
  }

  /** Under displacement the dense measurement goes to the pool, one range of triangles per worker. */
  function measureInPool(mesh: Mesh, request: { model: ModelSource; settings: TessellationSettings; camera: CameraSpec }, mode: WorkbenchMode): void {
    const unit: ErrorUnit = request.settings.pixels ? 'pixels' : 'world units';
    pool.measure(
      { ...request, mesh },
      (fraction) => showMeasureProgress(fraction, pool.workers),
      (triangleError) => {
        const { maxError, nonFinite } = finiteMaximum(triangleError);
        showMeasured({ maxError, meanError: NaN, behindNearPlane: nonFinite, unit, triangleError }, mode);
      },
      (message) => {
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
        showMesh({ mesh: response.mesh, triangleDepth: response.triangleDepth, triangleError: null, maxError: 0, unit: state.pixels ? 'pixels' : 'world units', mode, preview: false, drawn: response.display.drawn }, response.display);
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
        set.openEdges(response.openEdgeCount === null ? 'not counted (too many)' : response.openEdgeCount.toLocaleString('en-US'));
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

  /** The chart waits while the mesh is tessellated, so the two jobs do not share the cores then. */
  let chartWaiting = false;
  function startWaitingChart(): void {
    if (!chartWaiting) return;
    chartWaiting = false;
    requestChart();
  }

  function requestChart(): void {
    if (meshChannel.isBusy && !meshArrived) {
      chartWaiting = true;
      return;
    }
    const key = chartKey();
    if (key === lastChartKey) return;
    lastChartKey = key;
    chart.setBusy(true);
    markJob('chart', true);
    chartChannel.send({ kind: 'chart', model: model.source, settings: settings(), camera: cameraSpec() }, (response) => {
      if (response.kind === 'chart-progress') {
        chart.setData(response.series, response.unit, current);
        chart.setBusy(true, `${response.done} of ${response.total} points`);
        return;
      }
      if (response.kind === 'chart') chart.setData(response.series, response.unit, current);
      else if (response.kind === 'failed') chart.setData([], state.pixels ? 'pixels' : 'world units', null);
      chart.setBusy(false);
      markJob('chart', false);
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
    showMesh({ mesh, triangleDepth: new Uint8Array(triangleCount(mesh)), triangleError: null, maxError: 0, unit: 'world units', mode: 'uniform', preview: true, drawn: null }, displayArrays(mesh));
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
    const view = viewAnglesOf(camera, orbit.target, framePoints);
    Object.assign(state, view);
    ctx.setParams({ ...view });
  });

  // ---- state changes ------------------------------------------------------------------------
  function apply(previous: WorkbenchState): void {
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
  function commit(change: Partial<WorkbenchState>): void {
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
      pool.stop();
      orbit.dispose();
      chart.dispose();
      disposeObject(scene);
      badge.remove();
      legend.remove();
      panel.remove();
    },
  };
}
