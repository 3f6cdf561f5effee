/**
 * Lesson "Bézier surfaces and the control mesh": one bicubic patch and its 4 × 4 control net, each
 * point labelled p_ij. Every control point can be dragged (mouse, touch) or moved with the arrow
 * keys; the surface is re-evaluated by the core on every move, and the numbers under the figure
 * follow, among them how far the held point is from the surface (0 for a corner, more for an
 * inner point: the claim of the lesson's "pull" and "corners" steps).
 */
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, valuesOf } from '../params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { evaluatePatch, sampledDistanceToPatch, type BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { exportedPatchGrid, createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { controlPointName, createFullViewPatchEditor } from './patch-editor.ts';
import { addCheckbox, addStat } from '../shared/controls.ts';

/** Fine enough that the surface looks smooth; this lesson is not about the triangles. */
const DISPLAY_SEGMENTS = 32;

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-control-mesh'].params;

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  const start = valuesOf(SCHEMA, initial);
  let showSurface = start.surface;
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  stage.scene.add(surface);
  let onPatch: (patch: BezierPatch) => void = () => {};
  const { editor, resize, render, dispose, mainBounds } = createFullViewPatchEditor(
    ctx,
    stage,
    start,
    (patch) => onPatch(patch),
    { labelPoints: true },
  );
  const surfaceBox = addCheckbox(
    ctx.controls,
    'Show the surface',
    showSurface,
    (on) => {
      showSurface = on;
      ctx.setParams({ surface: on });
      surface.visible = on;
      ctx.requestRender();
    },
    ctx.signal,
  );
  const setCentre = addStat(ctx.controls, 'Surface at (½, ½)', 'centre');
  const setGap = addStat(ctx.controls, 'Held point to the surface', 'point-gap');
  const centre = new Float64Array(3);
  let shownGrid: CoreMesh | null = null;
  onPatch = (patch: BezierPatch): void => {
    shownGrid = tessellateUniform([patch], DISPLAY_SEGMENTS);
    setSurfaceGeometry(surface, shownGrid);
    evaluatePatch(patch, 0.5, 0.5, centre);
    setCentre(`(${centre[0]!.toFixed(2)}, ${centre[1]!.toFixed(2)}, ${centre[2]!.toFixed(2)})`);
    const k = editor.selected;
    const held = patch.points.subarray(k * 3, k * 3 + 3);
    const gap = sampledDistanceToPatch(patch, held);
    setGap(
      gap.distance < 5e-4
        ? `${controlPointName(k)} lies on it, at (s, t) = (${gap.s}, ${gap.t})`
        : `${gap.distance.toFixed(2)} from ${controlPointName(k)} to the nearest surface point`,
    );
  };
  onPatch(editor.patch);
  surface.visible = showSurface;

  return {
    exportMesh: () => exportedPatchGrid(shownGrid, 'control-mesh', DISPLAY_SEGMENTS),
    update(params) {
      const next = valuesOf(SCHEMA, params);
      showSurface = next.surface;
      surfaceBox.checked = showSurface;
      surface.visible = showSurface;
      editor.update(next.preset, next.points, next.selected);
    },
    resize,
    render,
    mainBounds,
    dispose,
  };
}
