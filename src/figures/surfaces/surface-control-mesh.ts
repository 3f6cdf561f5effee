/**
 * Lesson "Bézier surfaces and the control mesh": one bicubic patch and its 4 × 4 control net.
 * Every control point can be dragged (mouse, touch) or moved with the arrow keys; the surface is
 * re-evaluated by the core on every move, and the numbers under the figure follow.
 */
import type { FigureContext, FigureInstance } from '../figure.ts';
import type { ParamValues } from '../params.ts';
import { evaluatePatch, type BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { createFullViewPatchEditor } from './patch-editor.ts';
import { addCheckbox, addStat } from '../shared/controls.ts';

/** Fine enough that the surface looks smooth; this lesson is not about the triangles. */
const DISPLAY_SEGMENTS = 32;

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let showSurface = Boolean(initial.surface);
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  stage.scene.add(surface);
  let onPatch: (patch: BezierPatch) => void = () => {};
  const { editor, resize, render, dispose } = createFullViewPatchEditor(ctx, stage, initial, (patch) => onPatch(patch));
  const surfaceBox = addCheckbox(ctx.controls, 'Show the surface', showSurface, (on) => {
    showSurface = on;
    ctx.setParams({ surface: on });
    surface.visible = on;
    ctx.requestRender();
  }, ctx.signal);
  const setCentre = addStat(ctx.controls, 'Surface at (½, ½)', 'centre');
  const centre = new Float64Array(3);
  onPatch = (patch: BezierPatch): void => {
    setSurfaceGeometry(surface, tessellateUniform([patch], DISPLAY_SEGMENTS));
    evaluatePatch(patch, 0.5, 0.5, centre);
    setCentre(`(${centre[0]!.toFixed(2)}, ${centre[1]!.toFixed(2)}, ${centre[2]!.toFixed(2)})`);
  };
  onPatch(editor.patch);
  surface.visible = showSurface;

  return {
    update(params) {
      showSurface = Boolean(params.surface);
      surfaceBox.checked = showSurface;
      surface.visible = showSurface;
      editor.update(String(params.preset), params.points as readonly number[], Number(params.selected));
    },
    resize,
    render,
    dispose,
  };
}
