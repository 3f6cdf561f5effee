/**
 * Lesson "Normals": at a point (s, t) that can be dragged over the surface (or moved with the
 * arrow keys), the two tangents ∂x/∂s and ∂x/∂t as arrows and their normalised cross product.
 * On the teapot's lid the patches have a collapsed edge (a pole): there one tangent vanishes, the
 * plain cross product is the zero vector, and the figure shows the fallback normal the core uses.
 */
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import { Mesh, MeshLambertMaterial, DoubleSide, Raycaster, Vector2, Vector3 } from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import {
  createPatchDerivatives,
  evaluatePatchDerivatives,
  patchExtent,
  patchNormal,
  type BezierPatch,
} from '../../tess/patches/bezier-patch.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import { exportedPatchGrid, createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { patchFromParams } from './patch-editor.ts';
import { addChoice, addRange, addStat } from '../shared/controls.ts';
import { createArrow, createDot } from '../../view/surface-markers.ts';
import { createLabel } from '../../view/labels.ts';
import { meshToGeometry } from '../../view/mesh-geometry.ts';
import { colourName, PALETTE, ROLE } from '../../view/palette.ts';

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-normals'].params;
type NormalsValues = ValuesOf<typeof SCHEMA>;
const MODEL_TEXT: Readonly<Record<NormalsValues['model'], string>> = {
  patch: 'a single patch',
  teapot: 'one patch of the teapot',
};
const KEY_STEP = 0.02;

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);
  const teapot = getModel('teapot');

  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  /** The grid drawn as the surface: what Export mesh saves. */
  let shownGrid: CoreMesh | null = null;
  // The rest of the teapot, for context, when one of its patches is shown.
  const context = new Mesh(undefined, new MeshLambertMaterial({ color: PALETTE.lightGrey, side: DoubleSide }));
  const dot = createDot(PALETTE.black, 1);
  const arrowS = createArrow(ROLE.isoS, { width: 5 });
  const arrowT = createArrow(ROLE.isoT, { width: 5, dashed: true });
  const arrowN = createArrow(PALETTE.vermillion, { width: 6 });
  const labelS = createLabel('∂x/∂s');
  const labelT = createLabel('∂x/∂t');
  const labelN = createLabel('n');
  stage.scene.add(surface, context, dot, arrowS.group, arrowT.group, arrowN.group, labelS, labelT, labelN);
  // Each label sits at its arrow's tip and is pushed past it along the arrow as seen on screen,
  // so a short arrow (a tangent shrinking towards the pole) is never hidden under its own label.
  const tipOnScreen = new Vector3();
  function besideTip(label: typeof labelS, base: Vector3): void {
    tipOnScreen.copy(label.position).project(stage.camera);
    // In pixels (normalised device units differ across and up by the view's aspect); y runs down.
    const dx = (tipOnScreen.x - base.x) * view.width;
    const dy = (base.y - tipOnScreen.y) * view.height;
    const length = Math.hypot(dx, dy);
    const [ux, uy] = length > 1e-9 ? [dx / length, dy / length] : [0, -1];
    label.center.set(0.5 - 0.62 * ux, 0.5 - 0.62 * uy);
  }

  let patch: BezierPatch = currentPatch();
  function currentPatch(): BezierPatch {
    if (state.model === 'teapot') return teapot.patches[Math.min(state.patch, teapot.patches.length - 1)]!;
    return patchFromParams(state.preset, state.points);
  }

  // ---- controls ---------------------------------------------------------------------------
  const modelSelect = addChoice(
    ctx.controls,
    'Surface',
    SCHEMA.model,
    (model) => MODEL_TEXT[model],
    state.model,
    (model) => commit({ model }, true),
    ctx.signal,
  );
  const patchRange = addRange(
    ctx.controls,
    'Teapot patch',
    rangeOf(SCHEMA.patch),
    state.patch,
    (value) => commit({ patch: value }, true),
    ctx.signal,
  );
  const sRange = addRange(
    ctx.controls,
    's',
    rangeOf(SCHEMA.s, 0.01),
    state.s,
    (value) => commit({ s: value }),
    ctx.signal,
  );
  const tRange = addRange(
    ctx.controls,
    't',
    rangeOf(SCHEMA.t, 0.01),
    state.t,
    (value) => commit({ t: value }),
    ctx.signal,
  );
  const setTangents = addStat(ctx.controls, 'Tangent lengths', 'tangents');
  const setCross = addStat(ctx.controls, '|∂x/∂s × ∂x/∂t|', 'cross');
  const setNormal = addStat(ctx.controls, 'Normal n', 'normal');
  const rule = document.createElement('p');
  rule.className = 'surface-caption';
  rule.dataset.stat = 'normal-rule';
  rule.setAttribute('aria-live', 'polite');
  ctx.controls.append(rule);

  // The point: drag it over the surface, or focus it and use the arrow keys.
  const handle = document.createElement('button');
  handle.type = 'button';
  handle.className = 'patch-handle surface-point-handle';
  handle.dataset.ownsKeys = '';
  ctx.overlay.append(handle);
  handle.addEventListener(
    'keydown',
    (event) => {
      const step = event.shiftKey ? KEY_STEP / 4 : KEY_STEP;
      const moves: Record<string, [number, number]> = {
        ArrowLeft: [-step, 0],
        ArrowRight: [step, 0],
        ArrowUp: [0, step],
        ArrowDown: [0, -step],
      };
      const move = moves[event.key];
      if (!move) return;
      event.preventDefault();
      commit({ s: clamp01(round(state.s + move[0])), t: clamp01(round(state.t + move[1])) });
    },
    { signal: ctx.signal },
  );

  const raycaster = new Raycaster();
  const ndc = new Vector2();
  let dragging = false;
  function stAt(event: PointerEvent): [number, number] | null {
    const rect = ctx.canvas.getBoundingClientRect();
    ndc.set(((event.clientX - rect.left) / rect.width) * 2 - 1, -(((event.clientY - rect.top) / rect.height) * 2 - 1));
    raycaster.setFromCamera(ndc, stage.camera);
    const hit = raycaster.intersectObject(surface, false)[0];
    return hit?.uv ? [clamp01(hit.uv.x), clamp01(hit.uv.y)] : null;
  }
  const startDrag = (event: PointerEvent): void => {
    const st = stAt(event);
    if (!st && event.currentTarget !== handle) return;
    // Capture phase on the canvas: runs before OrbitControls, so a drag on the surface never orbits.
    event.stopImmediatePropagation();
    event.preventDefault();
    dragging = true;
    (event.currentTarget as Element).setPointerCapture(event.pointerId);
    if (st) commit({ s: round(st[0]), t: round(st[1]) });
  };
  const moveDrag = (event: PointerEvent): void => {
    if (!dragging) return;
    const st = stAt(event);
    if (st) commit({ s: round(st[0]), t: round(st[1]) });
  };
  const endDrag = (): void => {
    dragging = false;
  };
  for (const target of [ctx.canvas, handle] as const) {
    target.addEventListener('pointerdown', startDrag as EventListener, { signal: ctx.signal, capture: true });
    target.addEventListener('pointermove', moveDrag as EventListener, { signal: ctx.signal });
    target.addEventListener('pointerup', endDrag, { signal: ctx.signal });
    target.addEventListener('pointercancel', endDrag, { signal: ctx.signal });
  }

  // ---- drawing ----------------------------------------------------------------------------
  const d = createPatchDerivatives();
  const normal = new Float64Array(3);
  const scratch = new Vector3();
  let extent = 1;

  function rebuild(): void {
    patch = currentPatch();
    extent = patchExtent(patch);
    shownGrid = tessellateUniform([patch], 32);
    setSurfaceGeometry(surface, shownGrid);
    context.visible = state.model === 'teapot';
    if (context.visible) {
      // Every other patch of the teapot, so the chosen one is never hidden under its own copy.
      context.geometry.dispose();
      context.geometry = meshToGeometry(
        tessellateUniform(
          teapot.patches.filter((other) => other !== patch),
          12,
        ),
      );
    }
    const material = surface.material as MeshLambertMaterial;
    material.color.setHex(state.model === 'teapot' ? PALETTE.skyBlue : ROLE.surface);
    stage.frame(patch.points, state.model === 'teapot' ? 1.15 : 1.0);
  }

  function draw(): void {
    evaluatePatchDerivatives(patch, state.s, state.t, d);
    patchNormal(patch, state.s, state.t, normal, extent);
    const p = d.point;
    const ds = d.ds;
    const dt = d.dt;
    const lenS = Math.hypot(ds[0]!, ds[1]!, ds[2]!);
    const lenT = Math.hypot(dt[0]!, dt[1]!, dt[2]!);
    const cross = [
      ds[1]! * dt[2]! - ds[2]! * dt[1]!,
      ds[2]! * dt[0]! - ds[0]! * dt[2]!,
      ds[0]! * dt[1]! - ds[1]! * dt[0]!,
    ];
    const crossLength = Math.hypot(cross[0]!, cross[1]!, cross[2]!);
    // Arrows keep the tangents' true proportions; the longer one is drawn 0.35 of the patch size.
    const scale = (0.35 * extent) / Math.max(lenS, lenT, 1e-12);
    const head = 0.06 * extent;
    arrowS.set(p, [ds[0]! * scale, ds[1]! * scale, ds[2]! * scale], head);
    arrowT.set(p, [dt[0]! * scale, dt[1]! * scale, dt[2]! * scale], head);
    const nLength = 0.24 * extent;
    arrowN.set(p, [normal[0]! * nLength, normal[1]! * nLength, normal[2]! * nLength], head);
    dot.position.set(p[0]!, p[1]!, p[2]!);
    dot.scale.setScalar(0.025 * extent);
    const at = (label: typeof labelS, v: ArrayLike<number>, k: number): void => {
      label.visible = Math.hypot(v[0]!, v[1]!, v[2]!) * k > 1e-9;
      label.position.set(p[0]! + v[0]! * k, p[1]! + v[1]! * k, p[2]! + v[2]! * k);
    };
    at(labelS, ds, scale);
    at(labelT, dt, scale);
    at(labelN, normal, nLength);

    setTangents(`|∂x/∂s| = ${lenS.toFixed(3)}, |∂x/∂t| = ${lenT.toFixed(3)}`);
    const pole = crossLength <= 1e-10 * extent * extent;
    setCross(pole ? `${crossLength.toExponential(1)} (zero up to rounding)` : crossLength.toFixed(3));
    setNormal(
      `(${normal[0]!.toFixed(3)}, ${normal[1]!.toFixed(3)}, ${normal[2]!.toFixed(3)}), length ${Math.hypot(normal[0]!, normal[1]!, normal[2]!).toFixed(3)}`,
    );
    const vanished = lenT <= lenS ? '∂x/∂t' : '∂x/∂s';
    rule.dataset.pole = String(pole);
    rule.textContent = pole
      ? `Pole: ${vanished} is zero here, so the cross product is the zero vector and cannot be normalised. ` +
        `The core falls back to the limit of the normal as the point moves off the collapsed edge (${colourName(PALETTE.vermillion)} arrow).`
      : 'n is the cross product ∂x/∂s × ∂x/∂t divided by its length.';

    modelSelect.value = state.model;
    patchRange.input.value = String(state.patch);
    patchRange.output.textContent = String(state.patch);
    patchRange.input.disabled = state.model !== 'teapot';
    sRange.input.value = String(state.s);
    sRange.output.textContent = state.s.toFixed(2);
    tRange.input.value = String(state.t);
    tRange.output.textContent = state.t.toFixed(2);
    handle.setAttribute(
      'aria-label',
      `Point at s ${state.s.toFixed(2)}, t ${state.t.toFixed(2)}. Arrow keys move it; Shift for small steps.`,
    );
    ctx.requestRender();
  }

  function commit(change: Partial<NormalsValues>, rebuildNeeded = false): void {
    state = { ...state, ...change };
    ctx.setParams({ ...change });
    if (rebuildNeeded) rebuild();
    draw();
  }

  let view = { x: 0, y: 0, width: 1, height: 1 };
  function resize(width: number, height: number): void {
    view = { x: 0, y: 0, width, height };
    stage.setAspect(width, height);
  }
  const size = ctx.size();
  resize(size.width, size.height);
  rebuild();
  draw();

  return {
    exportMesh: () => exportedPatchGrid(shownGrid, 'normals', 32),
    update(params) {
      const next = valuesOf(SCHEMA, params);
      const again =
        next.model !== state.model ||
        next.patch !== state.patch ||
        next.preset !== state.preset ||
        next.points.join() !== state.points.join();
      state = next;
      if (again) rebuild();
      draw();
    },
    resize,
    render() {
      scratch.copy(dot.position).project(stage.camera);
      for (const label of [labelS, labelT, labelN]) besideTip(label, scratch);
      stage.render(view, ctx.size().height);
      handle.style.left = `${((scratch.x + 1) / 2) * view.width}px`;
      handle.style.top = `${((1 - scratch.y) / 2) * view.height}px`;
    },
    mainBounds: () => [stage.bounds('surface', surface)],
    dispose() {
      handle.remove();
      stage.dispose();
    },
  };
}

function clamp01(value: number): number {
  return Math.min(1, Math.max(0, value));
}

function round(value: number): number {
  return Math.round(value * 1000) / 1000;
}
