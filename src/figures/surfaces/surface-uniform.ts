/**
 * Lesson "Uniform tessellation": an n × n grid on one patch, each triangle coloured by its measured
 * error (the core's dense sampling, surface-error.ts) against a tolerance. Three verdicts, each with
 * a colour, a count and (for "too coarse") a thick outline, shown on the surface and on the (s, t)
 * square: too coarse (error > tolerance), fine (tolerance/4 < error ≤ tolerance), and finer than
 * needed (error ≤ tolerance/4: a grid twice as coarse there would still pass, since the error of a
 * smooth surface shrinks with the square of the triangle size).
 */
import {
  BufferAttribute,
  BufferGeometry,
  DoubleSide,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  OrthographicCamera,
  Scene,
  Color,
} from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { measureSurfaceError } from '../../tess/surfaces/surface-error.ts';
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { createPatchStage } from './patch-stage.ts';
import { patchFromParams, PRESET_POINTS, PRESET_TITLES } from './patch-editor.ts';
import { addCheckbox, addRange, addSelect, addStat, choiceOf } from '../shared/controls.ts';
import { createThickSegments, MeshWire, setThickSegments } from '../../view/thick-lines.ts';
import { meshEdgePairs } from '../../view/mesh-geometry.ts';
import { createLabel, createLabelLayer } from '../../view/labels.ts';
import { frameSquare, renderView, splitSideBySide, type ViewRect } from '../../view/viewports.ts';
import { objectBounds } from '../../view/framing.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE, ROLE, cssColor } from '../../view/palette.ts';

export type Verdict = 'coarse' | 'fine' | 'wasted';
const VERDICT_COLOUR: Record<Verdict, number> = {
  coarse: PALETTE.vermillion,
  fine: PALETTE.skyBlue,
  wasted: PALETTE.yellow,
};
const NEUTRAL = ROLE.surface;
/** Select value shown when a step gives its own 48 control point coordinates. */
const CUSTOM = 'custom';
/** From the front left, so a patch that curls up along s = 1 shows its curl. */
const VIEW_FROM = [-0.9, -1.6, 1.5] as const;

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-uniform'].params;

function verdictOf(error: number, tolerance: number): Verdict {
  return error > tolerance ? 'coarse' : error <= tolerance / 4 ? 'wasted' : 'fine';
}

/** The grid the figure draws and each triangle's verdict by its measured error (what the counts show). */
export function uniformVerdicts(
  patch: BezierPatch,
  n: number,
  tolerance: number,
): { mesh: CoreMesh; maxError: number; verdicts: Verdict[] } {
  const mesh = tessellateUniform([patch], n);
  const report = measureSurfaceError([patch], mesh, { samplesPerEdge: 8 });
  return { mesh, maxError: report.maxError, verdicts: Array.from(report.triangleMax, (e) => verdictOf(e, tolerance)) };
}

/** Flat-coloured triangles (one colour per triangle): in space, or in (s, t) when `flat`. */
function colouredTriangles(mesh: CoreMesh, colours: readonly number[], flat: boolean): BufferGeometry {
  const tris = mesh.indices.length / 3;
  const positions = new Float32Array(tris * 9);
  const normals = new Float32Array(tris * 9);
  const rgb = new Float32Array(tris * 9);
  const colour = new Color();
  for (let k = 0; k < tris; k++) {
    colour.setHex(colours[k]!);
    for (let c = 0; c < 3; c++) {
      const v = mesh.indices[k * 3 + c]!;
      const o = (k * 3 + c) * 3;
      if (flat) positions.set([mesh.params[v * 2]!, mesh.params[v * 2 + 1]!, 0], o);
      else positions.set(mesh.positions.subarray(v * 3, v * 3 + 3), o);
      normals.set(flat ? [0, 0, 1] : mesh.normals.subarray(v * 3, v * 3 + 3), o);
      rgb.set([colour.r, colour.g, colour.b], o);
    }
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions, 3));
  geometry.setAttribute('normal', new BufferAttribute(normals, 3));
  geometry.setAttribute('color', new BufferAttribute(rgb, 3));
  return geometry;
}

/** The edges of the given triangles, as segment pairs (in space or in (s, t)). */
function triangleOutlines(mesh: CoreMesh, which: readonly number[], flat: boolean): number[] {
  const pairs: number[] = [];
  const at = (v: number): number[] =>
    flat ? [mesh.params[v * 2]!, mesh.params[v * 2 + 1]!, 0.01] : Array.from(mesh.positions.subarray(v * 3, v * 3 + 3));
  for (const k of which) {
    for (let e = 0; e < 3; e++)
      pairs.push(...at(mesh.indices[k * 3 + e]!), ...at(mesh.indices[k * 3 + ((e + 1) % 3)]!));
  }
  return pairs;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);

  // ---- 3D view --------------------------------------------------------------------------------
  const stage = createPatchStage(ctx);
  const surface = new Mesh(
    new BufferGeometry(),
    new MeshLambertMaterial({
      vertexColors: true,
      side: DoubleSide,
      polygonOffset: true,
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1,
    }),
  );
  const wire = new MeshWire({ color: ROLE.wire, width: 1.2 });
  const coarseOutline = createThickSegments([], { color: PALETTE.black, width: 3.5 });
  stage.scene.add(surface, wire, coarseOutline);

  // ---- (s, t) square --------------------------------------------------------------------------
  const squareScene = new Scene();
  const squareCamera = new OrthographicCamera(-0.2, 1.1, 1.15, -0.15, -10, 10);
  squareCamera.position.z = 5;
  const squareCells = new Mesh(new BufferGeometry(), new MeshBasicMaterial({ vertexColors: true }));
  const squareWire = new MeshWire({ color: ROLE.wire, width: 1 });
  const squareCoarse = createThickSegments([], { color: PALETTE.black, width: 3 });
  squareScene.add(squareCells, squareWire, squareCoarse);
  for (const [text, x, y] of [
    ['s →', 0.5, -0.07],
    ['t ↑', -0.09, 0.5],
  ] as const) {
    const label = createLabel(text);
    label.position.set(x, y, 0);
    squareScene.add(label);
  }
  const squareLabels = createLabelLayer(ctx.overlay);

  // ---- controls -------------------------------------------------------------------------------
  const presetSelect = addSelect(
    ctx.controls,
    'Patch',
    [
      ...SCHEMA.preset.values.map((name) => ({ value: name, text: PRESET_TITLES[name] })),
      { value: CUSTOM, text: 'the lesson’s own control points' },
    ],
    state.preset,
    (value) => {
      if (value !== CUSTOM) commit({ preset: choiceOf(SCHEMA.preset, value), points: PRESET_POINTS }, true);
    },
    ctx.signal,
  );
  const nRange = addRange(
    ctx.controls,
    'Grid n',
    rangeOf(SCHEMA.n),
    state.n,
    (value) => commit({ n: value }),
    ctx.signal,
  );
  const toleranceRange = addRange(
    ctx.controls,
    'Tolerance',
    rangeOf(SCHEMA.tolerance, 0.002),
    state.tolerance,
    (value) => commit({ tolerance: value }),
    ctx.signal,
  );
  const colourBox = addCheckbox(
    ctx.controls,
    'Colour by error',
    state.colour,
    (on) => commit({ colour: on }),
    ctx.signal,
  );
  const setTriangles = addStat(ctx.controls, 'Triangles', 'triangles');
  const setMaxError = addStat(ctx.controls, 'Largest error', 'max-error');
  const setCoarse = addStat(ctx.controls, 'Too coarse', 'too-coarse');
  const setWasted = addStat(ctx.controls, 'Finer than needed', 'wasted');
  const legend = document.createElement('p');
  legend.className = 'surface-legend';
  ctx.controls.append(legend);

  function commit(change: Partial<ValuesOf<typeof SCHEMA>>, reframe = false): void {
    state = { ...state, ...change };
    ctx.setParams({ ...change });
    rebuild(reframe);
  }

  let shownMesh: CoreMesh | null = null;
  function rebuild(reframe: boolean): void {
    const patch = patchFromParams(state.preset, state.points);
    if (reframe) stage.frame(patch.points, 1.0, VIEW_FROM);
    const { mesh, maxError, verdicts } = uniformVerdicts(patch, state.n, state.tolerance);
    shownMesh = mesh;
    const colours = verdicts.map((v) => (state.colour ? VERDICT_COLOUR[v] : NEUTRAL));
    const coarse = verdicts.flatMap((v, k) => (v === 'coarse' ? [k] : []));
    surface.geometry.dispose();
    surface.geometry = colouredTriangles(mesh, colours, false);
    squareCells.geometry.dispose();
    squareCells.geometry = colouredTriangles(mesh, colours, true);
    wire.setSegments(meshEdgePairs(mesh));
    setThickSegments(coarseOutline, state.colour ? triangleOutlines(mesh, coarse, false) : []);
    squareWire.setSegments(
      triangleOutlines(
        mesh,
        verdicts.map((_, k) => k),
        true,
      ),
    );
    setThickSegments(squareCoarse, state.colour ? triangleOutlines(mesh, coarse, true) : []);

    const count = (v: Verdict): number => verdicts.filter((x) => x === v).length;
    const total = verdicts.length;
    setTriangles(`${total} (${state.n} × ${state.n} cells, 2 per cell)`);
    setMaxError(`${maxError.toFixed(4)} (tolerance ${state.tolerance.toFixed(3)})`);
    setCoarse(`${count('coarse')} of ${total}`);
    setWasted(`${count('wasted')} of ${total}`);
    legend.replaceChildren();
    if (state.colour) {
      const items: [Verdict, string][] = [
        ['coarse', `too coarse: error above the tolerance (thick black outline)`],
        ['fine', 'within the tolerance'],
        ['wasted', 'finer than needed: error under a quarter of the tolerance'],
      ];
      for (const [verdict, text] of items) {
        const item = document.createElement('span');
        item.className = 'surface-legend-item';
        const swatch = document.createElement('span');
        swatch.className = 'surface-swatch';
        swatch.style.background = cssColor(VERDICT_COLOUR[verdict]);
        swatch.setAttribute('aria-hidden', 'true');
        item.append(swatch, ` ${text}: ${count(verdict)}`);
        legend.append(item);
      }
    }
    presetSelect.value = state.points.length === 48 ? CUSTOM : state.preset;
    nRange.input.value = String(state.n);
    nRange.output.textContent = String(state.n);
    toleranceRange.input.value = String(state.tolerance);
    toleranceRange.output.textContent = state.tolerance.toFixed(3);
    colourBox.checked = state.colour;
    ctx.requestRender();
  }

  let views: [ViewRect, ViewRect] = splitSideBySide(1, 1, 0.36, 8);
  function resize(width: number, height: number): void {
    views = splitSideBySide(width, height, 0.36, 8);
    const [square, space] = views;
    frameSquare(squareCamera, square, 0.47, 0.5, 1.35);
    stage.setAspect(space.width, space.height);
  }
  const size = ctx.size();
  resize(size.width, size.height);
  rebuild(true);

  return {
    exportMesh: () =>
      shownMesh ? { mesh: shownMesh, patchCount: 1, name: `${state.preset}-uniform-${state.n}` } : null,
    update(params) {
      const next = valuesOf(SCHEMA, params);
      const reframe = next.preset !== state.preset || next.points.join() !== state.points.join();
      state = next;
      rebuild(reframe);
    },
    resize,
    render() {
      const height = ctx.size().height;
      renderView(ctx.renderer, squareScene, squareCamera, views[0], height);
      squareLabels.render(squareScene, squareCamera, views[0]);
      stage.render(views[1], height);
    },
    mainBounds: () => [objectBounds('square', squareCells, squareCamera, views[0]), stage.bounds('surface', surface)],
    dispose() {
      squareLabels.dispose();
      disposeObject(squareScene);
      stage.dispose();
    },
  };
}
