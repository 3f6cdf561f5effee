/**
 * Lines wider than one pixel. WebGL draws plain lines 1 px wide whatever linewidth says, which is
 * invisible on a projector; LineSegments2 draws each segment as a screen-space quad instead.
 * LineSegments2 reads the viewport each frame, so widths stay right in split views.
 */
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
