/**
 * Lesson "Bézier surfaces and the control mesh": one bicubic patch and its 4 × 4 control net.
 * Every control point can be dragged (mouse, touch) or moved with the arrow keys; the surface is
 * re-evaluated by the core on every move, and the numbers under the figure follow.
 */
import type { FigureContext, FigureInstance } from './figure.ts';
import type { ParamValues } from '../app/params.ts';
import { evaluatePatch, type BezierPatch } from '../tess/bezier-patch.ts';
import { tessellateUniform } from '../tess/uniform-tessellate.ts';
import { createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import {
  controlPointName,
  createControlNet,
  createPointHandles,
  patchFromParams,
  pointsForLink,
  PATCH_PRESETS,
  PRESET_TITLES,
  withControlPoint,
} from './patch-editor.ts';
import { addCheckbox, addSelect, addStat } from './controls.ts';

/** Fine enough that the surface looks smooth; this lesson is not about the triangles. */
const DISPLAY_SEGMENTS = 32;

interface State {
  preset: string;
  points: readonly number[];
  surface: boolean;
  selected: number;
}

function stateFrom(params: ParamValues): State {
  return {
    preset: String(params.preset),
    points: params.points as readonly number[],
    surface: Boolean(params.surface),
    selected: Number(params.selected),
  };
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = stateFrom(initial);
  let patch: BezierPatch = patchFromParams(state.preset, state.points);

  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  const net = createControlNet();
  stage.scene.add(surface, net.group);

  const handles = createPointHandles(ctx, {
    onMove(k, xyz) {
      patch = withControlPoint(patch, k, xyz);
      state = { ...state, selected: k, points: pointsForLink(patch) };
      ctx.setParams({ points: state.points, selected: k });
      redraw();
    },
    onSelect(k) {
      if (state.selected === k) return;
      state = { ...state, selected: k };
      ctx.setParams({ selected: k });
      redraw();
    },
  });

  const presetSelect = addSelect(
    ctx.controls,
    'Patch',
    PATCH_PRESETS.map((name) => ({ value: name, text: PRESET_TITLES[name] })),
    state.preset,
    (value) => {
      state = { ...state, preset: value, points: [] };
      patch = patchFromParams(state.preset, state.points);
      ctx.setParams({ preset: value, points: [] });
      stage.frame(patch.points);
      redraw();
    },
    ctx.signal,
  );
  const surfaceBox = addCheckbox(ctx.controls, 'Show the surface', state.surface, (on) => {
    state = { ...state, surface: on };
    ctx.setParams({ surface: on });
    redraw();
  }, ctx.signal);
  const setPoint = addStat(ctx.controls, 'Selected point', 'point');
  const setCentre = addStat(ctx.controls, 'Surface at (½, ½)', 'centre');

  const centre = new Float64Array(3);
  function redraw(): void {
    setSurfaceGeometry(surface, tessellateUniform([patch], DISPLAY_SEGMENTS));
    surface.visible = state.surface;
    net.update(patch, state.selected);
    handles.update(patch);
    const k = state.selected;
    const p = patch.points;
    setPoint(`${controlPointName(k)} = (${fmt(p[k * 3]!)}, ${fmt(p[k * 3 + 1]!)}, ${fmt(p[k * 3 + 2]!)})`);
    evaluatePatch(patch, 0.5, 0.5, centre);
    setCentre(`(${fmt(centre[0]!)}, ${fmt(centre[1]!)}, ${fmt(centre[2]!)})`);
    presetSelect.value = state.preset;
    surfaceBox.checked = state.surface;
    ctx.requestRender();
  }

  let view = { x: 0, y: 0, width: 1, height: 1 };
  function resize(width: number, height: number): void {
    view = { x: 0, y: 0, width, height };
    stage.setAspect(width, height);
  }
  const size = ctx.size();
  resize(size.width, size.height);
  stage.frame(patch.points);
  redraw();

  return {
    update(params) {
      const next = stateFrom(params);
      const newPatch = next.preset !== state.preset || next.points.join() !== state.points.join();
      state = next;
      if (newPatch) {
        patch = patchFromParams(state.preset, state.points);
        stage.frame(patch.points);
      }
      redraw();
    },
    resize,
    render() {
      stage.render(view, ctx.size().height);
      handles.place(stage.camera, view);
    },
    dispose() {
      handles.dispose();
      stage.dispose();
    },
  };
}

function fmt(value: number): string {
  return value.toFixed(2);
}
