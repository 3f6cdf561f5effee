/**
 * What the lazy and the direct strategy share: a node is a rectangle [s0,s1]×[t0,t1] of one patch,
 * its control net (de Casteljau, subPatchControlPoints), the net's box (by the convex hull property
 * the box holds the whole sub-patch), and whether it is flat enough to be two triangles.
 *
 * Flat enough means certifiedDeviationBound(net) ≤ tolerance: then every point of the two triangles
 * (c00, c10, c11) and (c00, c11, c01) on the net's corners lies within `tolerance` of the surface
 * point with the same (s, t). Both triangles lie in the net's hull, so the box holds them too.
 */
import { certifiedDeviationBound } from '../patches/deviation-bound.ts';
import { type BezierPatch, MAX_PATCH_DEGREE, subPatchControlPoints } from '../patches/bezier-patch.ts';
import { type Ray, boxOfPoints, rayTriangle } from './ray.ts';

/** Binary splits from a whole patch to a leaf, at most (2^-20 of the patch each way, about). */
export const MAX_RAY_SUBDIVISION_DEPTH = 40;

/** Room for one net of the largest degree. */
export const NET_NUMBERS = (MAX_PATCH_DEGREE + 1) * (MAX_PATCH_DEGREE + 1) * 3;

const directions = new Float64Array(2);

export interface NodeShape {
  /** certifiedDeviationBound of the node's net. */
  bound: number;
  /** Which way to split when it is not flat: the direction in which the net is further from straight. */
  splitS: boolean;
}

/**
 * Writes the net of the patch over the rectangle into `net`, its box into box[boxOffset..+5], and
 * returns the bound and split direction in `shape`.
 */
export function measureNode(
  patch: BezierPatch,
  s0: number,
  s1: number,
  t0: number,
  t1: number,
  net: Float64Array,
  box: Float64Array,
  boxOffset: number,
  shape: NodeShape,
): NodeShape {
  subPatchControlPoints(patch, s0, s1, t0, t1, net);
  const count = (patch.degreeS + 1) * (patch.degreeT + 1);
  boxOfPoints(net, count, box, boxOffset);
  shape.bound = certifiedDeviationBound(net, patch.degreeS, patch.degreeT, directions);
  const epsS = directions[0]!,
    epsT = directions[1]!;
  // Straight both ways but twisted (a saddle): halve the longer side in (s, t).
  shape.splitS = epsS === epsT ? s1 - s0 >= t1 - t0 : epsS > epsT;
  return shape;
}

/** Copies the four corner points of a net (c00, c10, c01, c11: surface points) into out[offset..+11]. */
export function copyNetCorners(
  net: Float64Array,
  degreeS: number,
  degreeT: number,
  out: Float64Array,
  offset: number,
): void {
  const cs = degreeS + 1;
  copyPoint(net, 0, out, offset);
  copyPoint(net, degreeS * 3, out, offset + 3);
  copyPoint(net, degreeT * cs * 3, out, offset + 6);
  copyPoint(net, (degreeT * cs + degreeS) * 3, out, offset + 9);
}

function copyPoint(src: Float64Array, from: number, out: Float64Array, to: number): void {
  out[to] = src[from]!;
  out[to + 1] = src[from + 1]!;
  out[to + 2] = src[from + 2]!;
}

/** [d, u, v] of the last triangle hit. */
const bary = new Float64Array(3);

/**
 * The ray against a leaf's two triangles (corners as copyNetCorners writes them, c00 c10 c01 c11):
 * the nearer hit with distance in (dMin, dMax), as [distance, fs, ft] in out where (fs, ft) ∈ [0,1]²
 * is the position within the leaf's rectangle. Returns how many triangles were tested (always 2),
 * and sets out[0] to Infinity on a miss.
 */
export function rayLeafTriangles(
  ray: Ray,
  c: Float64Array,
  o: number,
  dMin: number,
  dMax: number,
  out: Float64Array,
): number {
  out[0] = Infinity;
  // (c00, c10, c11): x = c00 + u(c10 − c00) + v(c11 − c00) sits at (fs, ft) = (u + v, v).
  if (
    rayTriangle(
      ray,
      c[o]!,
      c[o + 1]!,
      c[o + 2]!,
      c[o + 3]!,
      c[o + 4]!,
      c[o + 5]!,
      c[o + 9]!,
      c[o + 10]!,
      c[o + 11]!,
      dMin,
      dMax,
      bary,
    )
  ) {
    out[0] = bary[0]!;
    out[1] = bary[1]! + bary[2]!;
    out[2] = bary[2]!;
    dMax = bary[0]!;
  }
  // (c00, c11, c01): x = c00 + u(c11 − c00) + v(c01 − c00) sits at (fs, ft) = (u, u + v).
  if (
    rayTriangle(
      ray,
      c[o]!,
      c[o + 1]!,
      c[o + 2]!,
      c[o + 9]!,
      c[o + 10]!,
      c[o + 11]!,
      c[o + 6]!,
      c[o + 7]!,
      c[o + 8]!,
      dMin,
      dMax,
      bary,
    )
  ) {
    out[0] = bary[0]!;
    out[1] = bary[1]!;
    out[2] = bary[1]! + bary[2]!;
  }
  return 2;
}

/** The box holding the first `count` boxes (6 numbers each) of `boxes`. */
export function unionOfBoxes(boxes: Float64Array, count: number): Float64Array {
  const out = new Float64Array([Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity]);
  for (let b = 0; b < count * 6; b += 6) {
    for (let a = 0; a < 3; a++) {
      out[a] = Math.min(out[a]!, boxes[b + a]!);
      out[a + 3] = Math.max(out[a + 3]!, boxes[b + a + 3]!);
    }
  }
  return out;
}
