/**
 * Bezier curves of degree 1..MAX_BEZIER_DEGREE in 2D or 3D.
 *
 *     C(t) = sum_{i=0..n} B_{i,n}(t) P_i,   B_{i,n}(t) = binom(n, i) t^i (1 - t)^(n - i),   t in [0, 1]
 *
 * One primitive, de Casteljau's repeated linear interpolation, gives evaluation, derivatives and
 * splitting; the Bernstein sum is kept only as an independent check for tests.
 *
 * Storage: `points` holds the (degree + 1) control points flat, `dimension` numbers each
 * (x0, y0[, z0], x1, y1[, z1], ...). Functions that return a point write into an `out` the caller
 * owns and allocate nothing.
 */
import { TessInputError } from '../core/errors.ts';
import { bezierChordDeviationBound } from '../core/subdivision-rules.ts';

/** Highest degree accepted (8 control points): enough for every lesson, and keeps scratch buffers fixed. */
export const MAX_BEZIER_DEGREE = 7;

export type CurveDimension = 2 | 3;

export interface BezierCurve {
  readonly dimension: CurveDimension;
  /** Number of control points minus 1. Degree 0 (a constant) appears only as the derivative of a line. */
  readonly degree: number;
  /** (degree + 1) * dimension coordinates, control point i at [i * dimension, (i + 1) * dimension). */
  readonly points: Float64Array;
}

/** De Casteljau works in place on a copy of the control points; one buffer of the largest size serves all calls. */
const scratch = new Float64Array((MAX_BEZIER_DEGREE + 1) * 3);
const scratchSplit = new Float64Array((MAX_BEZIER_DEGREE + 1) * 3);
/** Outputs a caller did not ask for. */
const unusedPoint = new Float64Array(3);
const unusedSecond = new Float64Array(3);
const unusedFirst = new Float64Array(3);

/**
 * Makes a curve from flat coordinates. Rules: dimension 2 or 3; at least 2 and at most
 * MAX_BEZIER_DEGREE + 1 control points; every coordinate finite.
 */
export function makeBezierCurve(dimension: number, coordinates: ArrayLike<number>): BezierCurve {
  if (dimension !== 2 && dimension !== 3) {
    throw new TessInputError(`a curve's points must have 2 or 3 coordinates, got ${String(dimension)}`);
  }
  if (coordinates.length % dimension !== 0) {
    throw new TessInputError(
      `a ${dimension}D curve needs ${dimension} coordinates per control point, got ${coordinates.length} numbers`,
    );
  }
  const count = coordinates.length / dimension;
  if (count < 2) {
    throw new TessInputError(`a curve needs at least 2 control points, got ${count}`);
  }
  if (count > MAX_BEZIER_DEGREE + 1) {
    throw new TessInputError(
      `a curve may have at most ${MAX_BEZIER_DEGREE + 1} control points (degree ${MAX_BEZIER_DEGREE}), got ${count} (degree ${count - 1})`,
    );
  }
  const points = Float64Array.from(coordinates);
  for (let k = 0; k < points.length; k++) {
    if (!Number.isFinite(points[k])) {
      const i = Math.floor(k / dimension);
      throw new TessInputError(`control point ${i} must have finite coordinates, got ${String(coordinates[k])}`);
    }
  }
  return { dimension, degree: count - 1, points };
}

/**
 * Throws TessInputError unless `curve` is a well-formed curve of degree 1..MAX_BEZIER_DEGREE with
 * finite coordinates (for curves built by hand rather than by makeBezierCurve).
 */
export function requireValidCurve(curve: BezierCurve): BezierCurve {
  const { dimension, degree, points } = curve;
  if (!(points instanceof Float64Array) || !Number.isInteger(degree) || points.length !== (degree + 1) * dimension) {
    throw new TessInputError(
      `a curve needs (degree + 1) * dimension coordinates in a Float64Array; make it with makeBezierCurve`,
    );
  }
  makeBezierCurve(dimension, points);
  return curve;
}

/**
 * The direction the curve moves in at t, into out: C'(t), or where C' vanishes (a control point
 * repeated at an end, a cusp) the limit direction side * C''(t): side = +1 leaving t (start of a
 * span), side = -1 arriving at t (end of a span), since C'(t + h) ~ h C''(t). Zero if both vanish.
 */
export function curveTangentAt(curve: BezierCurve, t: number, side: 1 | -1, out: Float64Array): Float64Array {
  evaluateCurveDerivatives(curve, t, unusedPoint, out, unusedSecond);
  let lengthSquared = 0;
  for (let k = 0; k < curve.dimension; k++) lengthSquared += out[k]! * out[k]!;
  if (lengthSquared > 0) return out;
  for (let k = 0; k < curve.dimension; k++) out[k] = side * unusedSecond[k]!;
  return out;
}

/** Makes a curve from a list of points [[x, y], ...] or [[x, y, z], ...] (all the same dimension). */
export function bezierCurveFromPoints(controlPoints: readonly (readonly number[])[]): BezierCurve {
  const first = controlPoints[0];
  if (first === undefined) throw new TessInputError('a curve needs at least 2 control points, got 0');
  const dimension = first.length;
  controlPoints.forEach((p, i) => {
    if (p.length !== dimension) {
      throw new TessInputError(
        `control point ${i} has ${p.length} coordinates but control point 0 has ${dimension}; give all points as x,y or all as x,y,z`,
      );
    }
  });
  return makeBezierCurve(dimension, controlPoints.flat());
}

/** The number of control points. */
export function controlPointCount(curve: BezierCurve): number {
  return curve.degree + 1;
}

/** Copies control point i into out. */
export function controlPoint(curve: BezierCurve, i: number, out: Float64Array): Float64Array {
  const d = curve.dimension;
  for (let k = 0; k < d; k++) out[k] = curve.points[i * d + k]!;
  return out;
}

/** Control points as nested arrays (for JSON and figures). */
export function controlPointList(curve: BezierCurve): number[][] {
  const d = curve.dimension;
  const list: number[][] = [];
  for (let i = 0; i <= curve.degree; i++) list.push(Array.from(curve.points.subarray(i * d, (i + 1) * d)));
  return list;
}

/**
 * Runs `levels` rounds of de Casteljau on the control points in `scratch`: afterwards
 * scratch holds degree + 1 - levels points. Uses (1 - t) a + t b, so t = 0 and t = 1 reproduce the
 * end points exactly.
 */
function deCasteljauLevels(curve: BezierCurve, t: number, levels: number): void {
  const d = curve.dimension;
  const n = curve.degree;
  const src = curve.points;
  const count = (n + 1) * d;
  for (let k = 0; k < count; k++) scratch[k] = src[k]!;
  const s = 1 - t;
  for (let r = 1; r <= levels; r++) {
    const end = (n + 1 - r) * d;
    for (let k = 0; k < end; k++) scratch[k] = s * scratch[k]! + t * scratch[k + d]!;
  }
}

/** C(t) by de Casteljau, into out. */
export function evaluateCurve(curve: BezierCurve, t: number, out: Float64Array): Float64Array {
  deCasteljauLevels(curve, t, curve.degree);
  for (let k = 0; k < curve.dimension; k++) out[k] = scratch[k]!;
  return out;
}

/**
 * C(t), C'(t) and C''(t) in one de Casteljau pass: after n - 2 levels three points Q0..Q2 remain and
 * C'' = n (n - 1) (Q2 - 2 Q1 + Q0); one level more leaves R0, R1 with C' = n (R1 - R0); one more gives C.
 */
export function evaluateCurveDerivatives(
  curve: BezierCurve,
  t: number,
  outPoint: Float64Array,
  outFirst: Float64Array,
  outSecond: Float64Array,
): void {
  const d = curve.dimension;
  const n = curve.degree;
  const s = 1 - t;
  deCasteljauLevels(curve, t, Math.max(0, n - 2));
  if (n >= 2) {
    const c = n * (n - 1);
    for (let k = 0; k < d; k++) outSecond[k] = c * (scratch[k + 2 * d]! - 2 * scratch[k + d]! + scratch[k]!);
    for (let k = 0; k < 2 * d; k++) scratch[k] = s * scratch[k]! + t * scratch[k + d]!;
  } else {
    for (let k = 0; k < d; k++) outSecond[k] = 0;
  }
  if (n >= 1) {
    for (let k = 0; k < d; k++) outFirst[k] = n * (scratch[k + d]! - scratch[k]!);
    for (let k = 0; k < d; k++) outPoint[k] = s * scratch[k]! + t * scratch[k + d]!;
  } else {
    for (let k = 0; k < d; k++) {
      outFirst[k] = 0;
      outPoint[k] = scratch[k]!;
    }
  }
}

/** C'(t), into out. */
export function curveDerivativeAt(curve: BezierCurve, t: number, out: Float64Array): Float64Array {
  evaluateCurveDerivatives(curve, t, unusedPoint, out, unusedSecond);
  return out;
}

/** C''(t), into out. */
export function curveSecondDerivativeAt(curve: BezierCurve, t: number, out: Float64Array): Float64Array {
  evaluateCurveDerivatives(curve, t, unusedPoint, unusedFirst, out);
  return out;
}

/** The hodograph C'(t) as a Bezier curve of degree n - 1 with control points n (P_{i+1} - P_i). */
export function derivativeCurve(curve: BezierCurve): BezierCurve {
  const d = curve.dimension;
  const n = curve.degree;
  if (n === 0) return { dimension: d, degree: 0, points: new Float64Array(d) };
  const points = new Float64Array(n * d);
  for (let k = 0; k < n * d; k++) points[k] = n * (curve.points[k + d]! - curve.points[k]!);
  return { dimension: d, degree: n - 1, points };
}

const binomials: number[][] = [];
for (let n = 0; n <= MAX_BEZIER_DEGREE; n++) {
  const row = [1];
  for (let i = 1; i <= n; i++) row.push(((row[i - 1] ?? 1) * (n - i + 1)) / i);
  binomials.push(row);
}

/** C(t) from the Bernstein sum (independent of de Casteljau; for tests). */
export function evaluateCurveBernstein(curve: BezierCurve, t: number, out: Float64Array): Float64Array {
  const d = curve.dimension;
  const n = curve.degree;
  const row = binomials[n];
  if (row === undefined) throw new Error(`degree ${n} above MAX_BEZIER_DEGREE`);
  for (let k = 0; k < d; k++) out[k] = 0;
  for (let i = 0; i <= n; i++) {
    const b = row[i]! * t ** i * (1 - t) ** (n - i);
    for (let k = 0; k < d; k++) out[k]! += b * curve.points[i * d + k]!;
  }
  return out;
}

/**
 * Writes the control points of both halves of a split at t: the left half (C on [0, t]) into
 * `left`, the right half (C on [t, 1]) into `right`. They are the two edges of de Casteljau's
 * triangle; they share the point C(t).
 */
export function splitCurveInto(curve: BezierCurve, t: number, left: Float64Array, right: Float64Array): void {
  splitPointsInto(curve.points, curve.dimension, curve.degree, t, left, right);
}

/** splitCurveInto on flat control points (`points` may be `left` or `right`: it is copied first). */
function splitPointsInto(
  points: Float64Array,
  d: number,
  n: number,
  t: number,
  left: Float64Array,
  right: Float64Array,
): void {
  const s = 1 - t;
  for (let k = 0; k < (n + 1) * d; k++) scratchSplit[k] = points[k]!;
  for (let r = 0; r <= n; r++) {
    // scratchSplit holds n + 1 - r points; its first is left[r], its last is right[n - r].
    for (let k = 0; k < d; k++) {
      left[r * d + k] = scratchSplit[k]!;
      right[(n - r) * d + k] = scratchSplit[(n - r) * d + k]!;
    }
    const end = (n - r) * d;
    for (let k = 0; k < end; k++) scratchSplit[k] = s * scratchSplit[k]! + t * scratchSplit[k + d]!;
  }
}

/** Splits at t into the curves on [0, t] and [t, 1] (reparametrized to [0, 1] each). */
export function splitCurve(curve: BezierCurve, t: number): [BezierCurve, BezierCurve] {
  const size = (curve.degree + 1) * curve.dimension;
  const left = new Float64Array(size);
  const right = new Float64Array(size);
  splitCurveInto(curve, t, left, right);
  return [
    { dimension: curve.dimension, degree: curve.degree, points: left },
    { dimension: curve.dimension, degree: curve.degree, points: right },
  ];
}

const subScratch = new Float64Array((MAX_BEZIER_DEGREE + 1) * 3);
const subScratchUnused = new Float64Array((MAX_BEZIER_DEGREE + 1) * 3);

/**
 * Control points of the piece of the curve on [t0, t1] (reparametrized to [0, 1]), into out:
 * split at t1 and keep the left part, then split that at t0 / t1 and keep the right part.
 */
export function subCurvePointsInto(curve: BezierCurve, t0: number, t1: number, out: Float64Array): Float64Array {
  if (t1 === 1) {
    for (let k = 0; k < curve.points.length; k++) subScratch[k] = curve.points[k]!;
  } else {
    splitCurveInto(curve, t1, subScratch, subScratchUnused);
  }
  if (t0 === 0) {
    for (let k = 0; k < curve.points.length; k++) out[k] = subScratch[k]!;
    return out;
  }
  splitPointsInto(subScratch, curve.dimension, curve.degree, t0 / t1, subScratchUnused, out);
  return out;
}

/** The piece of the curve on [t0, t1] as its own Bezier curve. */
export function subCurve(curve: BezierCurve, t0: number, t1: number): BezierCurve {
  const points = new Float64Array(curve.points.length);
  subCurvePointsInto(curve, t0, t1, points);
  return { dimension: curve.dimension, degree: curve.degree, points };
}

/** max_i |P_{i+2} - 2 P_{i+1} + P_i| over flat control points (0 for degree < 2). */
export function maxSecondDifferenceOf(points: ArrayLike<number>, dimension: number, degree: number): number {
  let best = 0;
  for (let i = 0; i + 2 <= degree; i++) {
    let sum = 0;
    for (let k = 0; k < dimension; k++) {
      const v = points[(i + 2) * dimension + k]! - 2 * points[(i + 1) * dimension + k]! + points[i * dimension + k]!;
      sum += v * v;
    }
    if (sum > best) best = sum;
  }
  return Math.sqrt(best);
}

export function maxSecondDifference(curve: BezierCurve): number {
  return maxSecondDifferenceOf(curve.points, curve.dimension, curve.degree);
}

/** Certified max |C(t) - ((1 - t) P0 + t Pn)| <= n (n - 1) / 8 * max |second difference|. */
export function chordDeviationBound(curve: BezierCurve): number {
  return bezierChordDeviationBound(curve.degree, maxSecondDifference(curve));
}

/**
 * Wang's formula: the number of equal parameter steps after which every piece is within
 * `tolerance` of its chord. A piece of width h has second differences scaled by h^2, so its bound
 * is n (n - 1) / 8 * M h^2 <= tolerance when 1 / h >= sqrt(n (n - 1) M / (8 tolerance)).
 */
export function wangSegmentCount(curve: BezierCurve, tolerance: number): number {
  if (!(Number.isFinite(tolerance) && tolerance > 0)) {
    throw new TessInputError(`tolerance must be > 0, got ${String(tolerance)}`);
  }
  const bound = chordDeviationBound(curve);
  return Math.max(1, Math.ceil(Math.sqrt(bound / tolerance)));
}

/** The diagonal of the control points' bounding box: the "size" tolerances are quoted against. */
export function curveSize(curve: BezierCurve): number {
  const d = curve.dimension;
  let sum = 0;
  for (let k = 0; k < d; k++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i <= curve.degree; i++) {
      const v = curve.points[i * d + k]!;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
    sum += (hi - lo) * (hi - lo);
  }
  return Math.sqrt(sum);
}
