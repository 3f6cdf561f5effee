/**
 * Lesson "The convex hull property": the patch, its control mesh and the convex hull of the 16
 * control points (translucent). However the points are dragged, every sampled surface point is
 * inside the hull; the figure counts them with the core's hull and says so in numbers.
 */
import { BufferAttribute, BufferGeometry, DoubleSide, Mesh, MeshBasicMaterial } from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import type { ParamValues } from '../params.ts';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { convexHull, isInsideHull } from '../../tess/core/convex-hull.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { createFullViewPatchEditor } from './patch-editor.ts';
import { addCheckbox, addStat } from '../shared/controls.ts';
import { createThickSegments, setThickSegments } from '../../view/thick-lines.ts';
import { PALETTE } from '../../view/palette.ts';

/** The surface is checked at the vertices of this grid (the same points that are drawn). */
const CHECK_SEGMENTS = 32;

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let showHull = Boolean(initial.hull);
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  const hullFaces = new Mesh(
    new BufferGeometry(),
    new MeshBasicMaterial({ color: PALETTE.purple, transparent: true, opacity: 0.18, side: DoubleSide, depthWrite: false }),
  );
  hullFaces.renderOrder = 2;
  const hullEdges = createThickSegments([], { color: PALETTE.purple, width: 2 });
  stage.scene.add(surface, hullFaces, hullEdges);
  let onPatch: (patch: BezierPatch) => void = () => {};
  const { editor, resize, render, dispose } = createFullViewPatchEditor(ctx, stage, initial, (patch) => onPatch(patch));
  const hullBox = addCheckbox(ctx.controls, 'Show the hull', showHull, (on) => {
    showHull = on;
    ctx.setParams({ hull: on });
    hullFaces.visible = hullEdges.visible = on;
    ctx.requestRender();
  }, ctx.signal);
  const setInside = addStat(ctx.controls, 'Surface points inside the hull', 'inside');
  const setHull = addStat(ctx.controls, 'Hull', 'hull');

  onPatch = (patch: BezierPatch): void => {
    const mesh = tessellateUniform([patch], CHECK_SEGMENTS);
    setSurfaceGeometry(surface, mesh);
    const hull = convexHull(patch.points);
    // Faces and their edges (each edge once).
    const positions = new Float32Array(hull.triangles.length * 3);
    const edges: number[] = [];
    const seen = new Set<string>();
    const p = patch.points;
    hull.triangles.forEach((v, k) => positions.set([p[v * 3]!, p[v * 3 + 1]!, p[v * 3 + 2]!], k * 3));
    for (let k = 0; k < hull.triangles.length; k += 3) {
      for (let e = 0; e < 3; e++) {
        const a = hull.triangles[k + e]!, b = hull.triangles[k + ((e + 1) % 3)]!;
        const key = a < b ? `${a},${b}` : `${b},${a}`;
        if (seen.has(key)) continue;
        seen.add(key);
        edges.push(p[a * 3]!, p[a * 3 + 1]!, p[a * 3 + 2]!, p[b * 3]!, p[b * 3 + 1]!, p[b * 3 + 2]!);
      }
    }
    hullFaces.geometry.dispose();
    hullFaces.geometry = new BufferGeometry();
    hullFaces.geometry.setAttribute('position', new BufferAttribute(positions, 3));
    setThickSegments(hullEdges, edges);
    hullFaces.visible = hullEdges.visible = showHull && edges.length > 0;

    // The property, checked: every drawn surface vertex against the hull's planes. The vertices
    // are Float32, so allow their rounding (1e-6 of the net's size) outside a plane.
    let scale = 0;
    for (const v of p) scale = Math.max(scale, Math.abs(v));
    const tolerance = 1e-6 * Math.max(1, scale);
    const P = mesh.positions;
    const total = P.length / 3;
    let inside = 0;
    for (let v = 0; v < total; v++) if (isInsideHull(hull, P[v * 3]!, P[v * 3 + 1]!, P[v * 3 + 2]!, tolerance)) inside++;
    setInside(`${inside} of ${total}`);
    setHull(hull.kind === 'solid' ? `a solid with ${hull.triangles.length / 3} triangular faces` : `${hull.kind} (the control points lie in a ${hull.kind === 'flat' ? 'plane' : 'line'})`);
  };

  onPatch(editor.patch);

  return {
    update(params) {
      showHull = Boolean(params.hull);
      hullBox.checked = showHull;
      editor.update(String(params.preset), params.points as readonly number[], Number(params.selected));
    },
    resize,
    render,
    dispose,
  };
}
