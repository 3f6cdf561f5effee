/**
 * Lesson "Parametric surfaces": the unit (s, t) square on the left, its image x = f(s, t) on the
 * right. Moving the point in the square (drag, touch, arrow keys or the sliders) moves its image;
 * lines of constant s and t are drawn on both; the resolution turns the square's grid into the
 * surface's triangles.
 */
import {
  AmbientLight,
  DirectionalLight,
  DoubleSide,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  OrthographicCamera,
  PerspectiveCamera,
  Vector3,
  Scene,
  SphereGeometry,
  CircleGeometry,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { shareOrbit } from '../shared/orbit-share.ts';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { INTRO_FIGURE_CATALOG } from './intro-catalog.ts';
import {
  PARAMETRIC_SURFACES,
  sampleIsoLine,
  tessellateParametricGrid,
  type SurfaceFunction,
} from '../../tess/patches/parametric-surfaces.ts';
import { triangleCount, type Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import { createThickSegments, MeshWire, polylineToPairs, setThickSegments } from '../../view/thick-lines.ts';
import { meshEdgePairs, meshToGeometry } from '../../view/mesh-geometry.ts';
import { containsPoint, frameSquare, renderView, splitSideBySide, type ViewRect } from '../../view/viewports.ts';
import { fitCameraToBox, objectBounds } from '../../view/framing.ts';
import { createLabel, createLabelLayer } from '../../view/labels.ts';
import { disposeObject } from '../../view/dispose.ts';
import { colourName, PALETTE, ROLE } from '../../view/palette.ts';
import { addChoice, addRange, addStat } from '../shared/controls.ts';

const SCHEMA = INTRO_FIGURE_CATALOG['parametric-surface'].params;
type SurfaceValues = ValuesOf<typeof SCHEMA>;
export type ShowMode = SurfaceValues['show'];
const SHOW_TEXT: Record<ShowMode, string> = {
  point: 'the point only',
  lines: 'lines of constant s and t',
  triangles: 'the triangles',
  border: 'the four borders',
};
const ISO_SAMPLES = 64;
/**
 * The borders t = 0, s = 1, t = 1, s = 0. The point's own lines are hidden while the borders show,
 * so the s = 0 border's blue and the t = 0 border's orange mean one thing only.
 */
const BORDERS: readonly { fixed: 's' | 't'; value: number; colour: number }[] = [
  { fixed: 't', value: 0, colour: PALETTE.orange },
  { fixed: 's', value: 1, colour: PALETTE.green },
  { fixed: 't', value: 1, colour: PALETTE.purple },
  { fixed: 's', value: 0, colour: PALETTE.blue },
];
const KEY_STEP = 1 / 40;

/** Iso lines as segment pairs: in the square (z = 0) or on the surface. */
function isoPairs(fn: SurfaceFunction | null, fixed: 's' | 't', values: number[]): Float32Array {
  const chunks: Float32Array[] = values.map((value) => {
    if (fn) return polylineToPairs(sampleIsoLine(fn, fixed, value, ISO_SAMPLES));
    const line = fixed === 's' ? [value, 0, 0, value, 1, 0] : [0, value, 0, 1, value, 0];
    return Float32Array.from(line);
  });
  const out = new Float32Array(chunks.reduce((n, c) => n + c.length, 0));
  let o = 0;
  for (const c of chunks) {
    out.set(c, o);
    o += c.length;
  }
  return out;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);
  let shownS = state.s;
  let shownT = state.t;

  // ---- the (s, t) square --------------------------------------------------------------------
  const squareScene = new Scene();
  const squareCamera = new OrthographicCamera(-0.25, 1.15, 1.15, -0.25, -10, 10);
  squareCamera.position.z = 5;
  const squareOutline = createThickSegments([0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 1, 1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0], {
    color: PALETTE.black,
    width: 2.5,
  });
  const squareIsoS = createThickSegments([], { color: ROLE.isoS, width: 2 });
  const squareIsoT = createThickSegments([], { color: ROLE.isoT, width: 2, dashed: true });
  const squareDiagonals = createThickSegments([], { color: ROLE.wire, width: 1.5 });
  const squarePointS = createThickSegments([], { color: ROLE.isoS, width: 4 });
  const squarePointT = createThickSegments([], { color: ROLE.isoT, width: 4, dashed: true });
  const squareBorders = BORDERS.map(({ colour }) => createThickSegments([], { color: colour, width: 6 }));
  const squareDot = new Mesh(new CircleGeometry(0.028, 24), new MeshBasicMaterial({ color: PALETTE.black }));
  squareDot.position.z = 0.1;
  squareScene.add(
    squareOutline,
    squareIsoS,
    squareIsoT,
    squareDiagonals,
    squarePointS,
    squarePointT,
    squareDot,
    ...squareBorders,
  );
  // Anchored on the square's edge or corner and pushed off it by the label's own size (center),
  // so at any scale, a phone's small square included, no label lies on an edge of the square.
  const axisLabels = [
    ['s →', 0.5, 0, 0.5, -0.15],
    ['t ↑', 0, 0.5, 1.2, 0.5],
    ['(0, 0)', 0, 0, 0.9, -0.15],
    ['(1, 1)', 1, 1, 0.6, 1.15],
  ] as const;
  for (const [text, x, y, centerX, centerY] of axisLabels) {
    const label = createLabel(text);
    label.position.set(x, y, 0);
    label.center.set(centerX, centerY);
    squareScene.add(label);
  }

  // ---- the surface --------------------------------------------------------------------------
  const surfaceScene = new Scene();
  surfaceScene.add(new AmbientLight(0xffffff, 1.1));
  const sun = new DirectionalLight(0xffffff, 2.2);
  sun.position.set(2, 4, 3);
  surfaceScene.add(sun);
  const surfaceCamera = new PerspectiveCamera(40, 1.4, 0.05, 50);
  const viewDirection = new Vector3(0.5, 0.55, 0.8).normalize();
  let fittedSurface = '';
  const surfaceMaterial = new MeshLambertMaterial({
    color: ROLE.surface,
    side: DoubleSide,
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  });
  const surfaceMesh = new Mesh(undefined, surfaceMaterial);
  const surfaceIsoS = createThickSegments([], { color: ROLE.isoS, width: 2 });
  const surfaceIsoT = createThickSegments([], { color: ROLE.isoT, width: 2, dashed: true });
  const surfaceWire = new MeshWire({ color: ROLE.wire, width: 1.2 });
  const surfacePointS = createThickSegments([], { color: ROLE.isoS, width: 4 });
  const surfacePointT = createThickSegments([], { color: ROLE.isoT, width: 4, dashed: true });
  const surfaceBorders = BORDERS.map(({ colour }) => createThickSegments([], { color: colour, width: 6 }));
  const surfaceDot = new Mesh(new SphereGeometry(0.045, 20, 12), new MeshBasicMaterial({ color: PALETTE.black }));
  const pointLabel = createLabel('f(s, t)');
  surfaceScene.add(
    surfaceMesh,
    surfaceIsoS,
    surfaceIsoT,
    surfaceWire,
    surfacePointS,
    surfacePointT,
    surfaceDot,
    pointLabel,
    ...surfaceBorders,
  );

  const orbit = new OrbitControls(surfaceCamera, ctx.canvas);
  orbit.target.set(0, 0, 0);
  orbit.enableDamping = false;
  orbit.addEventListener('change', () => ctx.requestRender());
  shareOrbit(ctx, orbit, surfaceCamera);

  const squareLabels = createLabelLayer(ctx.overlay);
  const surfaceLabels = createLabelLayer(ctx.overlay);

  // ---- controls -------------------------------------------------------------------------------
  const controls = ctx.controls;
  const surfaceSelect = addChoice(
    controls,
    'Surface',
    SCHEMA.surface,
    (name) => `${name}: ${PARAMETRIC_SURFACES[name]?.description ?? ''}`,
    state.surface,
    (value) => commit({ surface: value }),
    ctx.signal,
  );
  const showSelect = addChoice(
    controls,
    'Show',
    SCHEMA.show,
    (show) => SHOW_TEXT[show],
    state.show,
    (value) => commit({ show: value }),
    ctx.signal,
  );
  const resolutionRange = addRange(
    controls,
    'Grid n',
    rangeOf(SCHEMA.resolution),
    state.resolution,
    (value) => commit({ resolution: value }),
    ctx.signal,
  );
  const sRange = addRange(
    controls,
    's',
    rangeOf(SCHEMA.s, 0.01),
    state.s,
    (value) => commit({ s: value }, true),
    ctx.signal,
  );
  const tRange = addRange(
    controls,
    't',
    rangeOf(SCHEMA.t, 0.01),
    state.t,
    (value) => commit({ t: value }, true),
    ctx.signal,
  );
  const setTriangles = addStat(controls, 'Triangles', 'triangles');
  // The count belongs to the triangles view only; in the others it would describe nothing drawn.
  const trianglesStat = controls.querySelector('[data-stat="triangles"]')!.parentElement!;
  const setPoint = addStat(controls, 'Point', 'point');
  const legend = document.createElement('p');
  legend.className = 'legend';
  legend.style.margin = '0';
  controls.append(legend);

  // The keyboard handle for the point: focus it and use the arrow keys.
  const handle = document.createElement('button');
  handle.type = 'button';
  handle.className = 'point-handle';
  handle.dataset.ownsKeys = '';
  Object.assign(handle.style, {
    position: 'absolute',
    width: '34px',
    height: '34px',
    marginLeft: '-17px',
    marginTop: '-17px',
    borderRadius: '50%',
    border: '2px solid transparent',
    background: 'transparent',
    padding: '0',
    // The canvas under it does the dragging: a button on top would swallow the pointer. Clicking
    // the square focuses this handle, so the arrow keys work at once; Tab reaches it too.
    pointerEvents: 'none',
  });
  ctx.overlay.append(handle);
  handle.addEventListener(
    'keydown',
    (event) => {
      const step = event.shiftKey ? KEY_STEP / 5 : KEY_STEP;
      const moves: Record<string, [number, number]> = {
        ArrowLeft: [-step, 0],
        ArrowRight: [step, 0],
        ArrowUp: [0, step],
        ArrowDown: [0, -step],
      };
      const move = moves[event.key];
      if (!move) return;
      event.preventDefault();
      commit({ s: clamp01(state.s + move[0]), t: clamp01(state.t + move[1]) }, true);
    },
    { signal: ctx.signal },
  );

  // ---- dragging in the square -------------------------------------------------------------
  let views: [ViewRect, ViewRect] = layout();
  let dragging = false;
  function layout(): [ViewRect, ViewRect] {
    const { width, height } = ctx.size();
    return splitSideBySide(width, height, 0.42, 8);
  }
  function squareParamsAt(event: PointerEvent): [number, number] {
    const rect = ctx.canvas.getBoundingClientRect();
    const view = views[0];
    const x = (event.clientX - rect.left - view.x) / view.width;
    const y = (event.clientY - rect.top - view.y) / view.height;
    const s = squareCamera.left + x * (squareCamera.right - squareCamera.left);
    const t = squareCamera.top - y * (squareCamera.top - squareCamera.bottom);
    return [clamp01(s), clamp01(t)];
  }
  ctx.canvas.addEventListener(
    'pointerdown',
    (event) => {
      const rect = ctx.canvas.getBoundingClientRect();
      const inSquare = containsPoint(views[0], event.clientX - rect.left, event.clientY - rect.top);
      orbit.enabled = !inSquare;
      if (!inSquare) return;
      dragging = true;
      ctx.canvas.setPointerCapture(event.pointerId);
      // No mousedown default either: it would move the focus off the handle again.
      event.preventDefault();
      handle.focus({ preventScroll: true });
      const [s, t] = squareParamsAt(event);
      commit({ s, t }, true);
    },
    { signal: ctx.signal },
  );
  ctx.canvas.addEventListener(
    'pointermove',
    (event) => {
      if (!dragging) return;
      const [s, t] = squareParamsAt(event);
      commit({ s, t }, true);
    },
    { signal: ctx.signal },
  );
  const endDrag = (): void => {
    dragging = false;
    orbit.enabled = true;
  };
  ctx.canvas.addEventListener('pointerup', endDrag, { signal: ctx.signal });
  ctx.canvas.addEventListener('pointercancel', endDrag, { signal: ctx.signal });

  // ---- state -> scene -----------------------------------------------------------------------
  function surfaceFn(): SurfaceFunction {
    return (PARAMETRIC_SURFACES[state.surface] ?? PARAMETRIC_SURFACES.wave!).evaluate;
  }

  let shownMesh: CoreMesh | null = null;
  function rebuildSurface(): void {
    const fn = surfaceFn();
    const n = state.resolution;
    const mesh = tessellateParametricGrid(fn, n, n);
    shownMesh = mesh;
    surfaceMesh.geometry.dispose();
    surfaceMesh.geometry = meshToGeometry(mesh);
    if (fittedSurface !== state.surface) fitSurfaceCamera();
    const grid = Array.from({ length: n + 1 }, (_, i) => i / n);
    const showLines = state.show === 'lines';
    const showTriangles = state.show === 'triangles';
    setThickSegments(squareIsoS, showLines ? isoPairs(null, 's', grid) : []);
    setThickSegments(squareIsoT, showLines ? isoPairs(null, 't', grid) : []);
    setThickSegments(surfaceIsoS, showLines ? isoPairs(fn, 's', grid) : []);
    setThickSegments(surfaceIsoT, showLines ? isoPairs(fn, 't', grid) : []);
    surfaceWire.setSegments(showTriangles ? meshEdgePairs(mesh) : []);
    const diagonals: number[] = [];
    if (showTriangles) {
      // Each cell is cut along the same diagonal the mesh uses (v00 -> v11).
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++) diagonals.push(i / n, j / n, 0, (i + 1) / n, (j + 1) / n, 0);
      // The grid itself, in the wireframe's colour: the square shows the same triangles as the surface.
      for (const u of grid) diagonals.push(u, 0, 0, u, 1, 0, 0, u, 0, 1, u, 0);
    }
    setThickSegments(squareDiagonals, diagonals);
    BORDERS.forEach(({ fixed, value }, k) => {
      const on = state.show === 'border';
      setThickSegments(squareBorders[k]!, on ? isoPairs(null, fixed, [value]) : []);
      setThickSegments(surfaceBorders[k]!, on ? isoPairs(fn, fixed, [value]) : []);
    });
    const cells = `${n} × ${n} cells`;
    setTriangles(`${triangleCount(mesh)} (${cells}, 2 per cell)`);
    trianglesStat.hidden = !showTriangles;
    legend.textContent = legendText(state.show);
  }

  const point = [0, 0, 0];
  function placePoint(): void {
    const fn = surfaceFn();
    fn(shownS, shownT, point);
    surfaceDot.position.set(point[0]!, point[1]!, point[2]!);
    pointLabel.position.set(point[0]!, point[1]! + 0.16, point[2]!);
    squareDot.position.set(shownS, shownT, 0.1);
    // The point's own lines belong to the lines view; elsewhere the dot alone is the point.
    const lines = state.show === 'lines';
    setThickSegments(squarePointS, lines ? isoPairs(null, 's', [shownS]) : []);
    setThickSegments(squarePointT, lines ? isoPairs(null, 't', [shownT]) : []);
    setThickSegments(surfacePointS, lines ? isoPairs(fn, 's', [shownS]) : []);
    setThickSegments(surfacePointT, lines ? isoPairs(fn, 't', [shownT]) : []);
    const f = point.map((v) => v.toFixed(2)).join(', ');
    setPoint(`(s, t) = (${shownS.toFixed(2)}, ${shownT.toFixed(2)}) → f = (${f})`);
    handle.setAttribute(
      'aria-label',
      `Point in the square at s ${shownS.toFixed(2)}, t ${shownT.toFixed(2)}. Arrow keys move it; Shift moves it less.`,
    );
    placeHandle();
  }

  function placeHandle(): void {
    const view = views[0];
    const x = view.x + ((shownS - squareCamera.left) / (squareCamera.right - squareCamera.left)) * view.width;
    const y = view.y + ((squareCamera.top - shownT) / (squareCamera.top - squareCamera.bottom)) * view.height;
    handle.style.left = `${x}px`;
    handle.style.top = `${y}px`;
  }

  function syncControls(): void {
    surfaceSelect.value = state.surface;
    showSelect.value = state.show;
    resolutionRange.input.value = String(state.resolution);
    resolutionRange.output.textContent = String(state.resolution);
    sRange.input.value = String(state.s);
    sRange.output.textContent = state.s.toFixed(2);
    tRange.input.value = String(state.t);
    tRange.output.textContent = state.t.toFixed(2);
  }

  /** A change from the student: apply at once and mirror into the link. */
  function commit(change: Partial<SurfaceValues>, immediate = false): void {
    const rebuild = change.surface !== undefined || change.resolution !== undefined || change.show !== undefined;
    state = { ...state, ...change };
    if (immediate || rebuild) {
      shownS = state.s;
      shownT = state.t;
    }
    if (rebuild) rebuildSurface();
    placePoint();
    syncControls();
    ctx.setParams({ ...change });
    ctx.requestRender();
  }

  /** Frame the whole surface (a new surface, or a new view shape), seen from the same direction. */
  function fitSurfaceCamera(): void {
    surfaceMesh.geometry.computeBoundingBox();
    const box = surfaceMesh.geometry.boundingBox;
    if (!box || box.isEmpty()) return;
    fittedSurface = state.surface;
    orbit.target.copy(fitCameraToBox(surfaceCamera, box, viewDirection, 0.07));
    orbit.update();
  }

  function fitCameras(width: number, height: number): void {
    views = splitSideBySide(width, height, 0.42, 8);
    const [square, surface] = views;
    frameSquare(squareCamera, square, 0.47, 0.5, 1.36);
    surfaceCamera.aspect = surface.width / surface.height;
    surfaceCamera.updateProjectionMatrix();
    fitSurfaceCamera();
    placeHandle();
  }

  rebuildSurface();
  placePoint();
  syncControls();
  const initialSize = ctx.size();
  fitCameras(initialSize.width, initialSize.height);

  return {
    exportMesh: () =>
      shownMesh ? { mesh: shownMesh, patchCount: 1, name: `${state.surface}-grid-${state.resolution}` } : null,
    update(params) {
      const next = valuesOf(SCHEMA, params);
      const rebuild =
        next.surface !== state.surface || next.resolution !== state.resolution || next.show !== state.show;
      state = next;
      if (rebuild) rebuildSurface();
      syncControls();
      if (ctx.reducedMotion) {
        shownS = state.s;
        shownT = state.t;
        placePoint();
      } else {
        ctx.animate();
      }
      ctx.requestRender();
    },
    tick(dt) {
      // Glide the point to where the new step puts it.
      const k = 1 - Math.exp(-dt / 90);
      shownS += (state.s - shownS) * k;
      shownT += (state.t - shownT) * k;
      const done = Math.abs(state.s - shownS) < 1e-3 && Math.abs(state.t - shownT) < 1e-3;
      if (done) {
        shownS = state.s;
        shownT = state.t;
      }
      placePoint();
      return !done;
    },
    resize(width, height) {
      fitCameras(width, height);
    },
    render() {
      const { height } = ctx.size();
      const [square, surface] = views;
      renderView(ctx.renderer, squareScene, squareCamera, square, height);
      renderView(ctx.renderer, surfaceScene, surfaceCamera, surface, height);
      squareLabels.render(squareScene, squareCamera, square);
      surfaceLabels.render(surfaceScene, surfaceCamera, surface);
    },
    mainBounds: () => [
      objectBounds('square', squareOutline, squareCamera, views[0]),
      objectBounds('surface', surfaceMesh, surfaceCamera, views[1]),
    ],
    dispose() {
      orbit.dispose();
      squareLabels.dispose();
      surfaceLabels.dispose();
      disposeObject(squareScene);
      disposeObject(surfaceScene);
      handle.remove();
    },
  };
}

/** The legend under the figure, with colour names taken from the colours drawn. */
export function legendText(show: ShowMode): string {
  const dot = `The ${colourName(PALETTE.black)} dot is the point (s, t) in the square and its image f(s, t) on the surface.`;
  switch (show) {
    case 'point':
      return dot;
    case 'lines':
      return `Solid ${colourName(ROLE.isoS)}: s held constant. Dashed ${colourName(ROLE.isoT)}: t held constant. The thick pair crosses at the point.`;
    case 'triangles':
      return `Dark lines: the grid's cells, each cut along one diagonal into two triangles, in the square and on the surface.`;
    case 'border': {
      const named = BORDERS.map(({ fixed, value, colour }) => `${fixed} = ${value} ${colourName(colour)}`).join(', ');
      return `Borders: ${named}. Each edge of the square becomes one edge of the surface.`;
    }
  }
}

function clamp01(value: number): number {
  return Math.min(1, Math.max(0, value));
}
