/**
 * The workbench's mesh in the 3D view: the surface (one vertex per triangle corner, so each
 * triangle has its own colour), its wireframe, and the open edges (cracks) drawn thick; how many
 * triangles the renderer may be given; and repainting colours, wire and legend when the display
 * settings change (workbench-colouring.ts decides the colours).
 */
import {
  BufferAttribute,
  BufferGeometry,
  Color,
  DoubleSide,
  LineBasicMaterial,
  LineSegments,
  Mesh as ThreeMesh,
  MeshLambertMaterial,
  type Object3D,
} from 'three';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { ROLE } from '../../view/palette.ts';
import {
  effectiveColouring,
  legendOf,
  paintTriangles,
  type ColouredMesh,
  type Colouring,
} from './workbench-colouring.ts';
import { drawLegend } from './workbench-controls.ts';
import type { DisplayArrays } from './workbench-display.ts';
import type { WorkbenchMode } from './workbench-protocol.ts';

/** Up to this many triangles the wireframe is drawn at full strength, beyond it fainter. */
const WIRE_FULL_TRIANGLES = 3000;
const WIRE_OPACITY = 0.55;

/** A mesh as the 3D view draws it. */
export interface ShownMesh extends ColouredMesh {
  mesh: Mesh;
  mode: WorkbenchMode;
}

/** What the display settings say: the colouring, the wire, and whether cracks can exist. */
export interface Look {
  colour: Colouring;
  wireframe: boolean;
  /** Adaptive or mixed with stitching off. */
  cracksPossible: boolean;
  patchCount: number;
}

export interface MeshView {
  shown(): ShownMesh | null;
  show(next: ShownMesh, display: DisplayArrays, look: Look): void;
  setOpenEdges(pairs: Float32Array, look: Look): void;
  /** Colours, wire and legend for these settings (no new geometry). */
  paint(look: Look): void;
}

export function createMeshView(group: Object3D, legendBox: HTMLElement): MeshView {
  // The teapot's lid and body do not close, so the inside shows: both sides are drawn.
  const surfaceMaterial = new MeshLambertMaterial({
    vertexColors: true,
    side: DoubleSide,
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  });
  const surface = new ThreeMesh(new BufferGeometry(), surfaceMaterial);
  // One-pixel GL lines: the same look as a 1 px LineMaterial, but one vertex pair per edge and no
  // instanced quads, which the software renderer draws many times slower.
  const wireMaterial = new LineBasicMaterial({ color: ROLE.wire, transparent: true, opacity: WIRE_OPACITY });
  const wire = new LineSegments(new BufferGeometry(), wireMaterial);
  // Edges only one triangle uses: with stitching off these are the cracks, drawn thick so a
  // sub-pixel gap shows; the model's own openings (the teapot's lid rim, the spout's mouth) too.
  const openEdgeLines = new LineSegments2(
    new LineSegmentsGeometry(),
    new LineMaterial({ color: ROLE.fail, linewidth: 3, worldUnits: false }),
  );
  openEdgeLines.visible = false;
  group.add(surface, wire, openEdgeLines);

  const plainColour = new Color(ROLE.surface); // linear floats, as the color attribute wants
  let shown: ShownMesh | null = null;
  let openEdgePairCount = 0;
  let painted: { shown: ShownMesh; colouring: Colouring; error: Float32Array | null; colours: BufferAttribute } | null =
    null;

  function paint(look: Look): void {
    if (!shown) return;
    const colours = surface.geometry.getAttribute('color') as BufferAttribute | undefined;
    if (!colours) return;
    // Filling and uploading the colours costs time on a big mesh: only when they change.
    const colouring = effectiveColouring(look.colour, shown);
    const painting = { shown, colouring, error: colouring === 'error' ? shown.triangleError : null, colours };
    if (
      !painted ||
      painted.shown !== shown ||
      painted.colouring !== colouring ||
      painted.error !== painting.error ||
      painted.colours !== colours
    ) {
      paintTriangles(colours.array as Float32Array, shown, colouring, [plainColour.r, plainColour.g, plainColour.b]);
      colours.needsUpdate = true;
      painted = painting;
    }
    const cracks = look.cracksPossible && openEdgePairCount > 0;
    wire.visible = look.wireframe;
    openEdgeLines.visible = cracks;
    // Many small triangles would paint the surface in the wire's colour: fade the wire as they multiply.
    const triangles = triangleCount(shown.mesh);
    wireMaterial.opacity = Math.min(
      WIRE_OPACITY,
      Math.max(0.12, WIRE_OPACITY * Math.sqrt(WIRE_FULL_TRIANGLES / Math.max(1, triangles))),
    );
    // The key goes with the settings, not with the count: the legend keeps its height when the
    // open edges arrive, so the view under it does not move (and, in pixels, re-tessellate).
    drawLegend(legendBox, legendOf(look.colour, shown, look.patchCount), look.cracksPossible);
  }

  return {
    shown: () => shown,
    show(next, display, look) {
      shown = next;
      const geometry = new BufferGeometry();
      geometry.setAttribute('position', new BufferAttribute(display.positions, 3));
      geometry.setAttribute('normal', new BufferAttribute(display.normals, 3));
      geometry.setAttribute('color', new BufferAttribute(new Float32Array(display.positions.length), 3));
      geometry.computeBoundingSphere();
      surface.geometry.dispose();
      surface.geometry = geometry;
      const wireGeometry = new BufferGeometry();
      wireGeometry.setAttribute('position', new BufferAttribute(display.edgePairs, 3));
      wire.geometry.dispose();
      wire.geometry = wireGeometry;
      paint(look);
    },
    setOpenEdges(pairs, look) {
      const geometry = new LineSegmentsGeometry();
      if (pairs.length >= 6) geometry.setPositions(pairs);
      openEdgeLines.geometry.dispose();
      openEdgeLines.geometry = geometry;
      openEdgePairCount = pairs.length / 6;
      paint(look);
    },
    paint,
  };
}
