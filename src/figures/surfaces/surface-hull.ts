/**
 * Lesson "The convex hull property": the patch, its control mesh and the convex hull of the 16
 * control points (translucent). However the points are dragged, every sampled surface point is
 * inside the hull; the figure counts them with the core's hull and says so in numbers. Split the
 * patch (at s = ½, t = ½ or both) and each piece gets its own control points (de Casteljau, the
 * core's subPatchControlPoints) and its own hull: the figure draws those and compares the room
 * they enclose with the whole hull's.
 */
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import { BufferAttribute, BufferGeometry, DoubleSide, Group, Mesh, MeshBasicMaterial } from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, valuesOf } from '../params.ts';
import {
  createPatch,
  evaluatePatch,
  subPatchControlPoints,
  type BezierPatch,
} from '../../tess/patches/bezier-patch.ts';
import { convexHull, hullVolume, isInsideHull, type ConvexHull } from '../../tess/core/convex-hull.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { exportedPatchGrid, createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { createFullViewPatchEditor } from './patch-editor.ts';
import { HULL_SPLITS, SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { addCheckbox, addChoice, addStat } from '../shared/controls.ts';
import { createThickSegments, setThickSegments } from '../../view/thick-lines.ts';
import { PALETTE } from '../../view/palette.ts';

/** The surface is checked at the vertices of this grid (the same points that are drawn). */
const CHECK_SEGMENTS = 32;

export type HullSplit = (typeof HULL_SPLITS)[number];

/** The (s, t) rectangles [s0, s1, t0, t1] a split leaves. */
export function hullPieces(split: HullSplit): [number, number, number, number][] {
  switch (split) {
    case 's':
      return [
        [0, 0.5, 0, 1],
        [0.5, 1, 0, 1],
      ];
    case 't':
      return [
        [0, 1, 0, 0.5],
        [0, 1, 0.5, 1],
      ];
    case 'both':
      return [
        [0, 0.5, 0, 0.5],
        [0.5, 1, 0, 0.5],
        [0, 0.5, 0.5, 1],
        [0.5, 1, 0.5, 1],
      ];
    default:
      return [[0, 1, 0, 1]];
  }
}

export interface HullPiece {
  /** The piece's own 16 control points (teaset order). */
  readonly points: Float64Array;
  readonly hull: ConvexHull;
  /** The volume its hull encloses. */
  readonly room: number;
}

/** Each piece of the split patch with its control points, hull and room: what the figure draws and counts. */
export function splitHulls(patch: BezierPatch, split: HullSplit): HullPiece[] {
  return hullPieces(split).map(([s0, s1, t0, t1]) => {
    const points = subPatchControlPoints(patch, s0, s1, t0, t1, new Float64Array(patch.points.length));
    const hull = convexHull(points);
    return { points, hull, room: hullVolume(hull, points) };
  });
}

/** One hull drawn: translucent faces and each edge once. */
function createHullShape(color: number): {
  group: Group;
  set(points: ArrayLike<number>, hull: ConvexHull | null): void;
} {
  const faces = new Mesh(
    new BufferGeometry(),
    new MeshBasicMaterial({ color, transparent: true, opacity: 0.18, side: DoubleSide, depthWrite: false }),
  );
  faces.renderOrder = 2;
  const edges = createThickSegments([], { color, width: 2 });
  const group = new Group();
  group.add(faces, edges);
  return {
    group,
    set(p, hull) {
      const triangles = hull?.triangles ?? new Uint32Array(0);
      const positions = new Float32Array(triangles.length * 3);
      const pairs: number[] = [];
      const seen = new Set<string>();
      triangles.forEach((v, k) => positions.set([p[v * 3]!, p[v * 3 + 1]!, p[v * 3 + 2]!], k * 3));
      for (let k = 0; k < triangles.length; k += 3) {
        for (let e = 0; e < 3; e++) {
          const a = triangles[k + e]!,
            b = triangles[k + ((e + 1) % 3)]!;
          const key = a < b ? `${a},${b}` : `${b},${a}`;
          if (seen.has(key)) continue;
          seen.add(key);
          pairs.push(p[a * 3]!, p[a * 3 + 1]!, p[a * 3 + 2]!, p[b * 3]!, p[b * 3 + 1]!, p[b * 3 + 2]!);
        }
      }
      faces.geometry.dispose();
      faces.geometry = new BufferGeometry();
      faces.geometry.setAttribute('position', new BufferAttribute(positions, 3));
      setThickSegments(edges, pairs);
      group.visible = pairs.length > 0;
    },
  };
}

/** Whole hull purple; the pieces' hulls in colours that tell neighbours apart. */
const PIECE_COLOURS = [PALETTE.orange, PALETTE.blue, PALETTE.green, PALETTE.vermillion] as const;

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-hull'].params;
const SPLIT_TEXT: Readonly<Record<HullSplit, string>> = {
  none: 'not split',
  s: 'in two at s = ½',
  t: 'in two at t = ½',
  both: 'in four',
};

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  const start = valuesOf(SCHEMA, initial);
  let showHull = start.hull;
  let split: HullSplit = start.split;
  let patch: BezierPatch | null = null;
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  /** The grid drawn as the surface: what Export mesh saves. */
  let shownGrid: CoreMesh | null = null;
  const wholeHull = createHullShape(PALETTE.purple);
  const pieceHulls = PIECE_COLOURS.map((colour) => createHullShape(colour));
  const hulls = new Group();
  hulls.add(wholeHull.group, ...pieceHulls.map((h) => h.group));
  // The cut on the surface: the curves s = ½ and / or t = ½.
  const cuts = createThickSegments([], { color: PALETTE.black, width: 3 });
  stage.scene.add(surface, hulls, cuts);
  // The editor reports its first patch while it is built, before the controls below exist.
  let ready = false;
  const { editor, resize, render, dispose, mainBounds } = createFullViewPatchEditor(ctx, stage, start, (p) => {
    if (ready) show(p);
  });
  const hullBox = addCheckbox(
    ctx.controls,
    'Show the hull',
    showHull,
    (on) => {
      showHull = on;
      ctx.setParams({ hull: on });
      hulls.visible = on;
      ctx.requestRender();
    },
    ctx.signal,
  );
  const splitMenu = addChoice(
    ctx.controls,
    'Split',
    SCHEMA.split,
    (name) => SPLIT_TEXT[name],
    split,
    (value) => {
      split = value;
      ctx.setParams({ split });
      if (patch) show(patch);
    },
    ctx.signal,
  );
  const setInside = addStat(ctx.controls, 'Surface points inside the hull', 'inside');
  const setRoom = addStat(ctx.controls, 'Room inside', 'room');
  const setHull = addStat(ctx.controls, 'The whole hull', 'hull');

  function show(next: BezierPatch): void {
    patch = next;
    const mesh = tessellateUniform([next], CHECK_SEGMENTS);
    shownGrid = mesh;
    setSurfaceGeometry(surface, mesh);
    const whole = splitHulls(next, 'none')[0]!;
    const pieces = split === 'none' ? [] : splitHulls(next, split);
    wholeHull.set(next.points, split === 'none' ? whole.hull : null);
    pieceHulls.forEach((shape, k) => shape.set(pieces[k]?.points ?? [], pieces[k]?.hull ?? null));
    hulls.visible = showHull;
    setThickSegments(cuts, cutPairs(next, split));

    // The property, checked: every drawn surface vertex against the hull's planes (with a split,
    // each piece's vertices against its own hull). The vertices are Float32, so allow their
    // rounding (1e-6 of the net's size) outside a plane.
    let scale = 0;
    for (const v of next.points) scale = Math.max(scale, Math.abs(v));
    const tolerance = 1e-6 * Math.max(1, scale);
    let inside = 0,
      total = 0;
    for (const piece of pieces.length > 0 ? pieces : [whole]) {
      const P =
        pieces.length > 0
          ? tessellateUniform([createPatch(3, 3, piece.points)], CHECK_SEGMENTS / 2).positions
          : mesh.positions;
      for (let v = 0; v < P.length; v += 3)
        if (isInsideHull(piece.hull, P[v]!, P[v + 1]!, P[v + 2]!, tolerance)) inside++;
      total += P.length / 3;
    }
    setInside(`${inside} of ${total}${pieces.length > 0 ? ' (each piece in its own hull)' : ''}`);
    const room = pieces.reduce((sum, piece) => sum + piece.room, 0);
    setRoom(
      pieces.length === 0
        ? `${whole.room.toFixed(2)} (the hull's volume)`
        : `${room.toFixed(2)} in ${pieces.length} hulls, ${whole.room > 0 ? Math.round((100 * room) / whole.room) : 0}% of the whole hull's ${whole.room.toFixed(2)}`,
    );
    setHull(
      whole.hull.kind === 'solid'
        ? `a solid with ${whole.hull.triangles.length / 3} triangular faces`
        : `${whole.hull.kind} (the control points lie in a ${whole.hull.kind === 'flat' ? 'plane' : 'line'})`,
    );
    ctx.requestRender();
  }

  ready = true;
  show(editor.patch);

  return {
    exportMesh: () => exportedPatchGrid(shownGrid, 'hull', CHECK_SEGMENTS),
    update(params) {
      const next = valuesOf(SCHEMA, params);
      showHull = next.hull;
      hullBox.checked = showHull;
      split = next.split;
      splitMenu.value = split;
      // Redraws through the editor's change callback (show).
      editor.update(next.preset, next.points, next.selected);
    },
    resize,
    render,
    mainBounds,
    dispose,
  };
}

/** Segment pairs along the cut curves (s = ½ and / or t = ½) on the surface. */
function cutPairs(patch: BezierPatch, split: HullSplit): number[] {
  const pairs: number[] = [];
  const a = new Float64Array(3),
    b = new Float64Array(3);
  const samples = 32;
  for (const along of split === 'both' ? ['s', 't'] : split === 'none' ? [] : [split]) {
    for (let k = 0; k < samples; k++) {
      const u0 = k / samples,
        u1 = (k + 1) / samples;
      if (along === 's') {
        evaluatePatch(patch, 0.5, u0, a);
        evaluatePatch(patch, 0.5, u1, b);
      } else {
        evaluatePatch(patch, u0, 0.5, a);
        evaluatePatch(patch, u1, 0.5, b);
      }
      pairs.push(a[0]!, a[1]!, a[2]!, b[0]!, b[1]!, b[2]!);
    }
  }
  return pairs;
}
