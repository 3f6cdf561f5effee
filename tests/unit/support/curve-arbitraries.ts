/** fast-check generators for Bezier curves, shared by the curve tests. */
import * as fc from 'fast-check';
import { type BezierCurve, MAX_BEZIER_DEGREE, makeBezierCurve } from '../../../src/tess/curves/bezier-curve.ts';

/** Seeded runs, so a failure reproduces; the seed is printed by fast-check on failure. */
export const FC_PARAMS = { seed: 20261213, numRuns: 200 } as const;

const coordinate = fc.double({ min: -10, max: 10, noNaN: true, noDefaultInfinity: true });

/** Random curves of degree 1..MAX_BEZIER_DEGREE in 2D or 3D with coordinates in [-10, 10]. */
export function arbitraryCurve(minDegree = 1, maxDegree = MAX_BEZIER_DEGREE): fc.Arbitrary<BezierCurve> {
  return fc
    .tuple(fc.constantFrom(2, 3), fc.integer({ min: minDegree, max: maxDegree }))
    .chain(([dimension, degree]) =>
      fc
        .array(coordinate, { minLength: (degree + 1) * dimension, maxLength: (degree + 1) * dimension })
        .map((coords) => makeBezierCurve(dimension, coords)),
    );
}

export const arbitraryT = fc.double({ min: 0, max: 1, noNaN: true });

/** Largest absolute coordinate of the control points (a scale for float comparisons). */
export function curveScale(curve: BezierCurve): number {
  let s = 1;
  for (const v of curve.points) s = Math.max(s, Math.abs(v));
  return s;
}
