/**
 * Lesson "Cracks": adaptive tessellation with stitching off and on. Where a big rectangle meets two
 * small ones, the small side has a vertex in the middle of the big side's edge (a T-junction);
 * without stitching the big side's triangle ignores it and a sliver of background shows through.
 *
 * The figure measures this on the mesh it uploads with the core's findCracks (mesh-topology.ts):
 * after welding by position, an edge used by one triangle is either a natural opening (on a patch
 * border no other patch shares) or a crack. The counts are shown and exposed as data attributes; crack edges are drawn
 * thick and dashed; the right view magnifies the widest crack, over a dark backdrop so the gap
 * shows as a dark sliver. The hole lies in the plane through the long edge and the vertex that
 * misses it, nearly along the surface normal, so from above it is seen edge-on; the magnified view
 * looks at it face-on instead.
 */
import {
  BufferAttribute,
  BufferGeometry,
  DoubleSide,
  FrontSide,
  Mesh,
  MeshBasicMaterial,
  MeshLambertMaterial,
  PerspectiveCamera,
  Vector3,
  type Material,
} from 'three';
import type { ExportedMesh, FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { addModelChoice } from './model-choice.ts';
import { tessellateAdaptive } from '../../tess/surfaces/adaptive-tessellate.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import { findCracks, type EdgeUse } from '../../tess/patches/mesh-topology.ts';
import { createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { addCheckbox, addRange, addStat } from '../shared/controls.ts';
import { createThickSegments, MeshWire, setThickSegments } from '../../view/thick-lines.ts';
import { meshEdgePairs } from '../../view/mesh-geometry.ts';
import { createLabel, setLabelText } from '../../view/labels.ts';
import { renderView, splitSideBySide, viewsStack, type ViewRect } from '../../view/viewports.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-cracks'].params;
type CracksValues = ValuesOf<typeof SCHEMA>;
const INSET_BACKDROP = 0x2b2b30;
/**
 * The magnified view's frame on the main view is at least this many pixels from centre to top: big
 * enough to find from the back of a room.
 */
const MIN_FRAME_PX = 20;

/**
 * The widest T-junction gap: for each crack edge inside one patch, the vertices of other crack
 * edges on the same parameter line strictly between its ends, and their distance to the edge.
 */
interface Gap {
  centre: [number, number, number];
  length: number;
  width: number;
  /** The hole: the long edge's ends and the vertex that misses it (9 numbers). */
  triangle: number[];
}

/** T-junction holes inside patches: each vertex of a finer side on a longer crack edge. */
function gapsOf(mesh: CoreMesh, cracks: readonly EdgeUse[]): Gap[] {
  const P = mesh.positions,
    ST = mesh.params,
    id = mesh.patchIds;
  const ends = new Set<number>();
  for (const e of cracks) ends.add(e.a).add(e.b);
  const found: Gap[] = [];
  for (const e of cracks) {
    const pa = id[e.a]!;
    if (id[e.b] !== pa) continue;
    const sa = ST[e.a * 2]!,
      ta = ST[e.a * 2 + 1]!,
      sb = ST[e.b * 2]!,
      tb = ST[e.b * 2 + 1]!;
    const alongT = sa === sb;
    if (!alongT && ta !== tb) continue;
    const lo = alongT ? Math.min(ta, tb) : Math.min(sa, sb);
    const hi = alongT ? Math.max(ta, tb) : Math.max(sa, sb);
    const ax = P[e.a * 3]!,
      ay = P[e.a * 3 + 1]!,
      az = P[e.a * 3 + 2]!;
    const dx = P[e.b * 3]! - ax,
      dy = P[e.b * 3 + 1]! - ay,
      dz = P[e.b * 3 + 2]! - az;
    const length2 = dx * dx + dy * dy + dz * dz;
    if (length2 === 0) continue;
    for (const v of ends) {
      if (id[v] !== pa) continue;
      const sv = ST[v * 2]!,
        tv = ST[v * 2 + 1]!;
      const on = alongT ? sv === sa && tv > lo && tv < hi : tv === ta && sv > lo && sv < hi;
      if (!on) continue;
      const vx = P[v * 3]! - ax,
        vy = P[v * 3 + 1]! - ay,
        vz = P[v * 3 + 2]! - az;
      const u = Math.min(1, Math.max(0, (vx * dx + vy * dy + vz * dz) / length2));
      const width = Math.hypot(vx - u * dx, vy - u * dy, vz - u * dz);
      found.push({
        centre: [ax + vx / 2 + (u * dx) / 2, ay + vy / 2 + (u * dy) / 2, az + vz / 2 + (u * dz) / 2],
        length: Math.sqrt(length2),
        width,
        triangle: [ax, ay, az, P[v * 3]!, P[v * 3 + 1]!, P[v * 3 + 2]!, ax + dx, ay + dy, az + dz],
      });
    }
  }
  return found;
}

/**
 * The gap the magnified view shows: of the (nearly) widest, the one whose hole faces the eye most
 * (a hole is a thin triangle; seen edge-on, or from the side where the surface covers it, it hides).
 */
function widestGap(gaps: readonly Gap[], eye: Vector3): Gap | null {
  const widest = Math.max(0, ...gaps.map((g) => g.width));
  const a = new Vector3(),
    b = new Vector3(),
    c = new Vector3(),
    n = new Vector3(),
    toEye = new Vector3();
  const facing = (g: Gap): number => {
    const t = g.triangle;
    a.set(t[0]!, t[1]!, t[2]!);
    b.set(t[3]!, t[4]!, t[5]!).sub(a);
    c.set(t[6]!, t[7]!, t[8]!).sub(a);
    n.crossVectors(b, c).normalize();
    toEye.copy(eye).sub(a).normalize();
    return Math.abs(n.dot(toEye));
  };
  return gaps.filter((g) => g.width >= widest * 0.8).toSorted((x, y) => facing(y) - facing(x))[0] ?? null;
}

function edgePairs(mesh: CoreMesh, edges: readonly EdgeUse[]): number[] {
  const p = mesh.positions;
  const pairs: number[] = [];
  for (const e of edges)
    pairs.push(p[e.a * 3]!, p[e.a * 3 + 1]!, p[e.a * 3 + 2]!, p[e.b * 3]!, p[e.b * 3 + 1]!, p[e.b * 3 + 2]!);
  return pairs;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);

  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  const wire = new MeshWire({ color: ROLE.wire, width: 1 });
  const crackLines = createThickSegments([], { color: PALETTE.vermillion, width: 3, dashed: true });
  // The holes themselves, filled, so that a gap thinner than a pixel still shows.
  const holes = new Mesh(new BufferGeometry(), new MeshBasicMaterial({ color: PALETTE.vermillion, side: DoubleSide }));
  // Where the magnified view looks: its frame drawn on the main view, with a label.
  const insetFrame = createThickSegments([], { color: PALETTE.black, width: 3 });
  // Drawn over the surface, so the whole frame shows even where the surface bulges in front of it.
  insetFrame.material.depthTest = false;
  insetFrame.renderOrder = 5;
  const insetLabel = createLabel('', 'label crack-inset-label');
  stage.scene.add(surface, wire, crackLines, holes, insetFrame, insetLabel);
  // The magnified view draws front faces only: through a crack it then shows the dark backdrop,
  // not the back of the surface behind it, so every hole is unmistakable.
  const frontOnly = new MeshLambertMaterial({
    color: ROLE.surface,
    side: FrontSide,
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  });
  const doubleSided = surface.material as Material;
  const inset = new PerspectiveCamera(30, 1, 0.001, 100);
  inset.up.set(0, 0, 1);
  const focus = new Vector3();
  let focusSize = 0.2;
  const toCamera = new Vector3();

  const root = document.createElement('div');
  root.className = 'surface-cracks';
  ctx.controls.append(root);
  const modelSelect = addModelChoice(root, SCHEMA.model, state.model, (model) => commit({ model }, true), ctx.signal);
  const stitchBox = addCheckbox(root, 'Stitch T-junctions', state.stitch, (on) => commit({ stitch: on }), ctx.signal);
  const toleranceRange = addRange(
    root,
    'Tolerance',
    rangeOf(SCHEMA.tolerance, 0.01),
    state.tolerance,
    (value) => commit({ tolerance: value }, true),
    ctx.signal,
  );
  const zoomRange = addRange(
    root,
    'Magnify ×',
    rangeOf(SCHEMA.zoom),
    state.zoom,
    (value) => commit({ zoom: value }),
    ctx.signal,
  );
  const setTriangles = addStat(root, 'Triangles', 'triangles');
  const setOpen = addStat(root, 'Edges used once', 'open-edges');
  const setCracks = addStat(root, 'Crack edges', 'crack-edges');
  const setWidest = addStat(root, 'Widest gap', 'widest-gap');
  let gapWidth = 0;
  const legend = document.createElement('p');
  legend.className = 'surface-caption';
  root.append(legend);

  function commit(change: Partial<CracksValues>, refocus = false): void {
    state = { ...state, ...change };
    ctx.setParams({ ...change });
    rebuild(refocus);
  }

  let framedModel: CracksValues['model'] | null = null;
  /** The mesh on screen, for Export mesh. */
  let shown: ExportedMesh | null = null;
  function rebuild(refocus: boolean): void {
    const model = getModel(state.model);
    const mesh = tessellateAdaptive(model.patches, { tolerance: state.tolerance, stitch: state.stitch }).mesh;
    // Counted by the core's crack report on exactly the mesh that is uploaded below.
    const { openEdges: open, crackEdges: cracks } = findCracks(model.patches, mesh);
    setSurfaceGeometry(surface, mesh);
    shown = {
      mesh,
      patchCount: model.patches.length,
      name: `${state.model}-adaptive-${state.stitch ? 'stitched' : 'unstitched'}`,
    };
    wire.setSegments(meshEdgePairs(mesh));
    setThickSegments(crackLines, edgePairs(mesh, cracks));
    const holeGaps = gapsOf(mesh, cracks);
    holes.geometry.dispose();
    holes.geometry = new BufferGeometry();
    holes.geometry.setAttribute(
      'position',
      new BufferAttribute(Float32Array.from(holeGaps.flatMap((g) => g.triangle)), 3),
    );
    root.dataset.stitch = String(state.stitch);
    root.dataset.triangles = String(mesh.indices.length / 3);
    root.dataset.openEdges = String(open.length);
    root.dataset.crackEdges = String(cracks.length);
    setTriangles(String(mesh.indices.length / 3));
    setOpen(`${open.length} (${open.length - cracks.length} on the model's open border)`);
    setCracks(cracks.length === 0 ? '0: no gaps' : `${cracks.length}: gaps inside the surface`);
    if (state.stitch)
      legend.textContent =
        'Stitched: each big rectangle next to smaller ones is cut through their vertices, so every inner edge is shared by two triangles.';
    else {
      // "right" beside, "lower" when the views stack: the same pair of words the lesson text uses.
      const wide = document.createElement('span');
      wide.className = 'layout-wide';
      wide.textContent = 'right';
      const stacked = document.createElement('span');
      stacked.className = 'layout-stacked';
      stacked.textContent = 'lower';
      legend.replaceChildren(
        'Not stitched: orange-red dashed edges belong to one triangle only, and the holes between them are filled orange-red so that even the thinnest shows. The black frame marks what the ',
        wide,
        stacked,
        ' view magnifies.',
      );
    }

    if (refocus || framedModel !== state.model) {
      if (framedModel !== state.model) stage.frame(mesh.positions, state.model === 'teapot' ? 0.8 : 1.0);
      framedModel = state.model;
      // Focus the inset on the longest crack edge of the unstitched mesh (the widest gap), so
      // switching stitching on shows the same place closed.
      const unstitched = state.stitch
        ? tessellateAdaptive(model.patches, { tolerance: state.tolerance, stitch: false }).mesh
        : mesh;
      const gaps = state.stitch ? findCracks(model.patches, unstitched).crackEdges : cracks;
      const widest = widestGap(gapsOf(unstitched, gaps), stage.camera.position);
      if (widest) {
        focus.set(...widest.centre);
        focusSize = widest.length;
      }
      gapWidth = widest?.width ?? 0;
      if (!widest) focus.copy(stage.orbit.target);
    }
    setWidest(
      state.stitch
        ? `0 (${gapWidth.toPrecision(2)} without stitching)`
        : `${gapWidth.toPrecision(2)} (tolerance ${state.tolerance.toFixed(2)})`,
    );
    modelSelect.value = state.model;
    stitchBox.checked = state.stitch;
    toleranceRange.input.value = String(state.tolerance);
    toleranceRange.output.textContent = state.tolerance.toFixed(2);
    zoomRange.input.value = String(state.zoom);
    zoomRange.output.textContent = String(state.zoom);
    ctx.requestRender();
  }

  /**
   * The magnified view's rectangle, drawn in the main view around its centre (facing the camera),
   * and never smaller than MIN_FRAME_PX on screen, so the place stays visible at high zoom.
   */
  const right = new Vector3(),
    up = new Vector3(),
    corner = new Vector3();
  function placeInsetFrame(distance: number, mainHeightPx: number): void {
    let halfHeight = distance * Math.tan((inset.fov * Math.PI) / 360);
    const mainDistance = stage.camera.position.distanceTo(focus);
    const worldPerPixel = (2 * mainDistance * Math.tan((stage.camera.fov * Math.PI) / 360)) / Math.max(1, mainHeightPx);
    halfHeight = Math.max(halfHeight, MIN_FRAME_PX * worldPerPixel);
    const halfWidth = halfHeight * inset.aspect;
    right.setFromMatrixColumn(inset.matrixWorld, 0);
    up.setFromMatrixColumn(inset.matrixWorld, 1);
    const at = (sx: number, sy: number): number[] => {
      corner
        .copy(focus)
        .addScaledVector(right, sx * halfWidth)
        .addScaledVector(up, sy * halfHeight);
      return [corner.x, corner.y, corner.z];
    };
    const a = at(-1, -1),
      b = at(1, -1),
      c = at(1, 1),
      d = at(-1, 1);
    setThickSegments(insetFrame, [...a, ...b, ...b, ...c, ...c, ...d, ...d, ...a]);
    // Above the frame's top edge, short enough to stay inside the view near its right border.
    insetLabel.position.set((c[0]! + d[0]!) / 2, (c[1]! + d[1]!) / 2, (c[2]! + d[2]!) / 2);
    setLabelText(insetLabel, `×${state.zoom} ${stacked ? '↓' : '→'}`);
    insetFrame.visible = insetLabel.visible = gapWidth > 0;
  }

  let views: [ViewRect, ViewRect] = splitSideBySide(1, 1, 0.56, 8);
  /** The magnified view is below the main one (a portrait figure), not to its right. */
  let stacked = false;
  function resize(width: number, height: number): void {
    views = splitSideBySide(width, height, 0.56, 8);
    stacked = viewsStack(width, height);
    stage.setAspect(views[0].width, views[0].height);
    inset.aspect = views[1].width / views[1].height;
    inset.updateProjectionMatrix();
  }
  const size = ctx.size();
  resize(size.width, size.height);
  rebuild(true);

  return {
    exportMesh: () => shown,
    update(params) {
      const next = valuesOf(SCHEMA, params);
      const refocus = next.model !== state.model || next.tolerance !== state.tolerance;
      state = next;
      rebuild(refocus);
    },
    resize,
    render() {
      const height = ctx.size().height;
      // The inset looks at the widest crack from the main camera's direction; at zoom 8 the
      // crack's long edge spans about the view.
      const distance = (focusSize * 4) / state.zoom / Math.tan((inset.fov * Math.PI) / 360);
      toCamera.copy(stage.camera.position).sub(stage.orbit.target).normalize();
      inset.position.copy(focus).addScaledVector(toCamera, distance);
      inset.near = distance / 50;
      inset.far = distance * 50;
      inset.updateProjectionMatrix();
      inset.lookAt(focus);
      inset.updateMatrixWorld();
      placeInsetFrame(distance, views[0].height);
      stage.render(views[0], height);
      insetFrame.visible = insetLabel.visible = false;
      ctx.renderer.setClearColor(INSET_BACKDROP, 1);
      surface.material = frontOnly;
      renderView(ctx.renderer, stage.scene, inset, views[1], height);
      surface.material = doubleSided;
      ctx.renderer.setClearColor(0xffffff, 1);
    },
    mainBounds: () => [stage.bounds('surface', surface)],
    dispose() {
      frontOnly.dispose();
      stage.dispose();
    },
  };
}
