/**
 * Lines wider than one pixel. WebGL draws plain lines 1 px wide whatever linewidth says, which is
 * invisible on a projector; LineSegments2 draws each segment as a screen-space quad instead.
 * LineSegments2 reads the viewport each frame, so widths stay right in split views.
 */
import { BufferAttribute, BufferGeometry, Group, LineBasicMaterial, LineSegments } from 'three';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { lineWidthScale } from './figure-theme.ts';

export interface LineStyle {
  color: number;
  /** In CSS pixels. */
  width: number;
  dashed?: boolean;
  opacity?: number;
}

/** Segment pairs (x0,y0,z0, x1,y1,z1, ...) drawn thick. */
export function createThickSegments(pairs: ArrayLike<number>, style: LineStyle): LineSegments2 {
  const material = new LineMaterial({
    color: style.color,
    linewidth: style.width * lineWidthScale(),
    worldUnits: false,
    dashed: style.dashed ?? false,
    dashSize: 0.04,
    gapSize: 0.03,
    transparent: (style.opacity ?? 1) < 1,
    opacity: style.opacity ?? 1,
  });
  const line = new LineSegments2(segmentGeometry(pairs), material);
  if (style.dashed) line.computeLineDistances();
  return line;
}

function segmentGeometry(pairs: ArrayLike<number>): LineSegmentsGeometry {
  const geometry = new LineSegmentsGeometry();
  // An empty instanced geometry is legal but three warns about it; one degenerate segment is not drawn.
  geometry.setPositions(pairs.length >= 6 ? Array.from(pairs) : [0, 0, 0, 0, 0, 0]);
  return geometry;
}

/** Replaces the segments. The old geometry is disposed so GPU buffers do not pile up while dragging. */
export function setThickSegments(line: LineSegments2, pairs: ArrayLike<number>): void {
  line.geometry.dispose();
  line.geometry = segmentGeometry(pairs);
  line.visible = pairs.length >= 6;
  if ((line.material as LineMaterial).dashed) line.computeLineDistances();
}

/**
 * A 3D polyline with at most about `maxSegments` segments, for drawing thick: a vertex is kept once
 * it lies a (total length / maxSegments) step past the last kept one, and the ends always. Past the
 * recursion's depth cap a curve can have 25,000 segments, most far below a pixel, and as many thick
 * quads cost the software renderer seconds a frame. The original is returned when already short.
 */
export function polylineForDrawing(
  points: ArrayLike<number>,
  maxSegments = THICK_WIRE_MAX_SEGMENTS,
): ArrayLike<number> {
  const count = Math.floor(points.length / 3);
  if (count - 1 <= maxSegments) return points;
  const at = (i: number, c: number): number => points[i * 3 + c]!;
  let length = 0;
  for (let i = 1; i < count; i++)
    length += Math.hypot(at(i, 0) - at(i - 1, 0), at(i, 1) - at(i - 1, 1), at(i, 2) - at(i - 1, 2));
  const step = length / maxSegments;
  const kept: number[] = [at(0, 0), at(0, 1), at(0, 2)];
  let last = 0;
  for (let i = 1; i < count - 1; i++) {
    const far = Math.hypot(at(i, 0) - at(last, 0), at(i, 1) - at(last, 1), at(i, 2) - at(last, 2)) >= step;
    if (!far) continue;
    kept.push(at(i, 0), at(i, 1), at(i, 2));
    last = i;
  }
  kept.push(at(count - 1, 0), at(count - 1, 1), at(count - 1, 2));
  return kept;
}

/** A polyline (x0,y0,z0, x1,y1,z1, ...) as segment pairs. */
export function polylineToPairs(points: ArrayLike<number>, dimension: 2 | 3 = 3): Float32Array {
  const count = Math.floor(points.length / dimension);
  const pairs = new Float32Array(Math.max(0, count - 1) * 6);
  for (let i = 0; i + 1 < count; i++) {
    for (let k = 0; k < 2; k++) {
      const src = (i + k) * dimension;
      const dst = i * 6 + k * 3;
      pairs[dst] = points[src] ?? 0;
      pairs[dst + 1] = points[src + 1] ?? 0;
      pairs[dst + 2] = dimension === 3 ? (points[src + 2] ?? 0) : 0;
    }
  }
  return pairs;
}

/**
 * Beyond this many segments a mesh's wireframe is drawn as 1 px GL lines. Thousands of thick
 * quads cost the software renderer (a lab PC without a GPU driver, the browser tests) seconds
 * a frame, and that dense a wire reads as a texture at any width.
 */
export const THICK_WIRE_MAX_SEGMENTS = 3000;

/** A mesh's wireframe: thick while it is sparse enough to read, plain GL lines once it is dense. */
export class MeshWire extends Group {
  readonly thick: LineSegments2;
  readonly thin: LineSegments<BufferGeometry, LineBasicMaterial>;

  constructor(style: LineStyle) {
    super();
    this.thick = createThickSegments([], style);
    const opacity = style.opacity ?? 1;
    this.thin = new LineSegments(
      new BufferGeometry(),
      new LineBasicMaterial({ color: style.color, transparent: opacity < 1, opacity }),
    );
    this.thin.visible = false;
    this.add(this.thick, this.thin);
  }

  /** Segment pairs (x0,y0,z0, x1,y1,z1, ...); the old buffers are disposed. */
  setSegments(pairs: ArrayLike<number>): void {
    const dense = pairs.length / 6 > THICK_WIRE_MAX_SEGMENTS;
    setThickSegments(this.thick, dense ? [] : pairs);
    this.thin.geometry.dispose();
    this.thin.geometry = new BufferGeometry();
    if (dense)
      this.thin.geometry.setAttribute(
        'position',
        new BufferAttribute(pairs instanceof Float32Array ? pairs : Float32Array.from(pairs), 3),
      );
    this.thin.visible = dense;
  }
}
