/**
 * Flat point markers for the 2D curve figures, so a point's role shows by its shape as well as its
 * colour: filled discs (points on the curve), hollow squares (points on the chord), circles
 * (tolerance radii). Outlines come back as segment pairs for createThickSegments; discs as one
 * merged geometry (one draw call however many vertices a polyline has).
 */
import { BufferAttribute, BufferGeometry } from 'three';

/** A circle of radius r around (cx, cy) in the plane z, as `sides` segment pairs. */
export function circlePairs(cx: number, cy: number, r: number, sides = 64, z = 0): number[] {
  const pairs: number[] = [];
  for (let i = 0; i < sides; i++) {
    const a0 = (i / sides) * Math.PI * 2;
    const a1 = ((i + 1) / sides) * Math.PI * 2;
    pairs.push(cx + r * Math.cos(a0), cy + r * Math.sin(a0), z, cx + r * Math.cos(a1), cy + r * Math.sin(a1), z);
  }
  return pairs;
}

/** The outline of an axis-aligned square of half-size h around (cx, cy). */
export function squarePairs(cx: number, cy: number, h: number, z = 0): number[] {
  const corners = [
    [cx - h, cy - h],
    [cx + h, cy - h],
    [cx + h, cy + h],
    [cx - h, cy + h],
  ] as const;
  const pairs: number[] = [];
  for (let i = 0; i < 4; i++) {
    const a = corners[i]!;
    const b = corners[(i + 1) % 4]!;
    pairs.push(a[0], a[1], z, b[0], b[1], z);
  }
  return pairs;
}

/** Filled discs of radius r at the planar points (x0, y0, x1, y1, ...), in the plane z. */
export function discsGeometry(points: ArrayLike<number>, r: number, z = 0, sides = 20): BufferGeometry {
  const count = Math.floor(points.length / 2);
  const positions = new Float32Array(count * sides * 9);
  let o = 0;
  for (let p = 0; p < count; p++) {
    const x = points[p * 2]!;
    const y = points[p * 2 + 1]!;
    for (let i = 0; i < sides; i++) {
      const a0 = (i / sides) * Math.PI * 2;
      const a1 = ((i + 1) / sides) * Math.PI * 2;
      positions.set(
        [x, y, z, x + r * Math.cos(a0), y + r * Math.sin(a0), z, x + r * Math.cos(a1), y + r * Math.sin(a1), z],
        o,
      );
      o += 9;
    }
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions, 3));
  return geometry;
}
