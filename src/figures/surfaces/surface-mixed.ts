/**
 * Lesson "Mixed uniform/adaptive tessellation" (REYES): split each patch adaptively until every
 * subpatch is about a target size in pixels on screen (through the figure's own camera), then dice
 * every subpatch into a K × K grid. Subpatch borders are drawn thick (colours only tell neighbours
 * apart), the diced grid thin. Orbiting or zooming re-tessellates when the camera comes to rest,
 * so near parts get more subpatches than far ones.
 */
import type { ExportedMesh, FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { addModelChoice } from './model-choice.ts';
import { tessellateMixed } from '../../tess/surfaces/mixed-tessellate.ts';
import { makeCamera } from '../../tess/core/camera.ts';
import { evaluatePatch } from '../../tess/patches/bezier-patch.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import { createPatchStage, createSurfaceMesh, DEFAULT_VIEW_FROM, setSurfaceGeometry } from './patch-stage.ts';
import { addChoice, addRange, addStat } from '../shared/controls.ts';
import { createThickSegments, MeshWire, setThickSegments } from '../../view/thick-lines.ts';
import { meshEdgePairs } from '../../view/mesh-geometry.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-mixed'].params;
type MixedValues = ValuesOf<typeof SCHEMA>;
const VIEW_TEXT: Readonly<Record<MixedValues['view'], string>> = {
  front: 'from the front',
  spout: 'close to the spout',
};
/** Close to the spout, looking past it at the body: the spout is near, the handle far. */
const SPOUT_VIEW = { direction: [0.85, -1, 0.45] as const, target: [0.5, 0, 1.3] as const };
/** Parts of the Newell teapot, by patch index: two parts of about the same size, far apart. */
const TEAPOT_PARTS = { handle: [12, 16], spout: [16, 20] } as const;
/** Neighbouring subpatches get different colours; their borders are what matters, not the hue. */
const BORDER_COLOURS = [PALETTE.vermillion, PALETTE.blue, PALETTE.green, PALETTE.purple];
const BORDER_SAMPLES = 8;
/** Keeps the main thread responsive when the camera comes close (the split is capped, and says so). */
const MAX_TRIANGLES = 120_000;
/** Thin grid lines stop being readable (and cheap) beyond this many triangles. */
const MAX_GRID_TRIANGLES = 40_000;

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh({ color: 0xdfe8f1 });
  const grid = new MeshWire({ color: ROLE.wire, width: 0.8, opacity: 0.6 });
  const borders = BORDER_COLOURS.map((color) => createThickSegments([], { color, width: 2.5 }));
  stage.scene.add(surface, grid, ...borders);

  const root = document.createElement('div');
  root.className = 'surface-cracks surface-mixed';
  ctx.controls.append(root);
  const modelSelect = addModelChoice(root, SCHEMA.model, state.model, (model) => commit({ model }, true), ctx.signal);
  const pixelsRange = addRange(
    root,
    'Subpatch size (pixels)',
    rangeOf(SCHEMA.pixels, 5),
    state.pixels,
    (value) => commit({ pixels: value }),
    ctx.signal,
  );
  const diceRange = addRange(
    root,
    'Dice rate K',
    rangeOf(SCHEMA.dice),
    state.dice,
    (value) => commit({ dice: value }),
    ctx.signal,
  );
  const viewSelect = addChoice(
    root,
    'Camera',
    SCHEMA.view,
    (view) => VIEW_TEXT[view],
    state.view,
    (view) => commit({ view }, true),
    ctx.signal,
  );
  const setSubpatches = addStat(root, 'Subpatches', 'subpatches');
  const setNearFar = addStat(root, 'Near against far', 'near-far');
  const setTriangles = addStat(root, 'Triangles', 'triangles');
  const setTriangleSize = addStat(root, 'Triangle size on screen', 'triangle-pixels');
  const note = document.createElement('p');
  note.className = 'surface-caption';
  note.textContent =
    'Thick lines: subpatch borders (colours only tell neighbours apart). Thin lines: the K × K dicing grid. Orbit or zoom, and the split follows the camera once it stops.';
  root.append(note);

  function commit(change: Partial<MixedValues>, reframe = false): void {
    state = { ...state, ...change };
    ctx.setParams({ ...change });
    rebuild(reframe);
  }

  const point = new Float64Array(3);
  let view = { x: 0, y: 0, width: 1, height: 1 };
  let framed: MixedValues['model'] | null = null;
  /** The mesh on screen, for Export mesh. */
  let shown: ExportedMesh | null = null;
  function rebuild(reframe: boolean): void {
    const model = getModel(state.model);
    if (reframe || framed !== state.model) {
      const all: number[] = [];
      for (const patch of model.patches) all.push(...patch.points);
      if (state.model === 'teapot' && state.view === 'spout') {
        // Aimed at the spout, as near as the whole teapot still fits (refitted when the view changes shape).
        stage.frame(all, 0.8, SPOUT_VIEW.direction, SPOUT_VIEW.target);
      } else stage.frame(all, state.model === 'teapot' ? 0.8 : 1.0, DEFAULT_VIEW_FROM);
      // Never into the model: a camera inside it would ask for endless splits at the near plane.
      stage.orbit.minDistance = stage.camera.position.distanceTo(stage.orbit.target) * 0.35;
      framed = state.model;
    }
    const cam = stage.camera;
    const camera = makeCamera({
      eye: [cam.position.x, cam.position.y, cam.position.z],
      target: [stage.orbit.target.x, stage.orbit.target.y, stage.orbit.target.z],
      up: [0, 0, 1],
      fovYDeg: cam.fov,
      heightPx: Math.max(1, Math.round(view.height)),
      near: cam.near,
    });
    const bordersBySlot: number[][] = BORDER_COLOURS.map(() => []);
    let subpatchCount = 0;
    const perPatch = Array.from({ length: model.patches.length }, () => 0);
    const result = tessellateMixed(model.patches, {
      camera,
      subpatchPixels: state.pixels,
      dice: state.dice,
      maxTriangles: MAX_TRIANGLES,
      onSubpatch(sp) {
        const pairs = bordersBySlot[subpatchCount++ % BORDER_COLOURS.length]!;
        perPatch[sp.patchIndex]!++;
        const patch = model.patches[sp.patchIndex]!;
        const edges: [number, number, number, number][] = [
          [sp.s0, sp.t0, sp.s1, sp.t0],
          [sp.s1, sp.t0, sp.s1, sp.t1],
          [sp.s1, sp.t1, sp.s0, sp.t1],
          [sp.s0, sp.t1, sp.s0, sp.t0],
        ];
        for (const [sa, ta, sb, tb] of edges) {
          let previous: number[] | null = null;
          for (let k = 0; k <= BORDER_SAMPLES; k++) {
            const u = k / BORDER_SAMPLES;
            evaluatePatch(patch, sa + (sb - sa) * u, ta + (tb - ta) * u, point);
            const current = [point[0]!, point[1]!, point[2]!];
            if (previous) pairs.push(...previous, ...current);
            previous = current;
          }
        }
      },
    });
    setSurfaceGeometry(surface, result.mesh);
    shown = {
      mesh: result.mesh,
      patchCount: model.patches.length,
      name: `${state.model}-mixed-${state.pixels}px-k${state.dice}`,
    };
    grid.setSegments(result.mesh.indices.length / 3 <= MAX_GRID_TRIANGLES ? meshEdgePairs(result.mesh) : []);
    borders.forEach((line, k) => setThickSegments(line, bordersBySlot[k]!));
    const triangles = result.mesh.indices.length / 3;
    root.dataset.subpatches = String(result.report.subpatches);
    root.dataset.triangles = String(triangles);
    ctx.report?.({ triangles, subpatches: result.report.subpatches });
    setSubpatches(String(result.report.subpatches));
    if (state.model === 'teapot') {
      const [spout, handle] = [TEAPOT_PARTS.spout, TEAPOT_PARTS.handle].map(([from, to]) =>
        perPatch.slice(from, to).reduce((a, b) => a + b, 0),
      );
      root.dataset.spout = String(spout);
      root.dataset.handle = String(handle);
      setNearFar(`spout ${spout} subpatches, handle ${handle} (four patches each)`);
    } else {
      setNearFar('one patch: choose the teapot');
    }
    const capped =
      result.report.sizeCapHits > 0 ? `; capped at ${MAX_TRIANGLES} here, so some subpatches stay bigger` : '';
    setTriangles(
      `${triangles} (${result.report.subpatches} × ${state.dice} × ${state.dice} × 2, plus stitching${capped})`,
    );
    setTriangleSize(`about ${(state.pixels / state.dice).toFixed(1)} px or less`);
    modelSelect.value = state.model;
    pixelsRange.input.value = String(state.pixels);
    pixelsRange.output.textContent = String(state.pixels);
    diceRange.input.value = String(state.dice);
    diceRange.output.textContent = String(state.dice);
    viewSelect.value = state.view;
    ctx.requestRender();
  }

  // Re-split for the new view once the camera comes to rest (not on every drag or wheel event).
  let pending: ReturnType<typeof setTimeout> | undefined;
  stage.orbit.addEventListener('end', () => {
    clearTimeout(pending);
    pending = setTimeout(() => rebuild(false), 150);
  });

  function resize(width: number, height: number): void {
    view = { x: 0, y: 0, width, height };
    stage.setAspect(width, height);
  }
  const size = ctx.size();
  resize(size.width, size.height);
  rebuild(true);

  return {
    exportMesh: () => shown,
    update(params) {
      const next = valuesOf(SCHEMA, params);
      const reframe = next.model !== state.model || next.view !== state.view;
      state = next;
      rebuild(reframe);
    },
    resize(width, height) {
      resize(width, height);
      rebuild(false);
    },
    render() {
      stage.render(view, ctx.size().height);
    },
    mainBounds: () => [stage.bounds('surface', surface)],
    dispose() {
      clearTimeout(pending);
      stage.dispose();
    },
  };
}
