import * as fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  MAX_BEZIER_DEGREE,
  bezierCurveFromPoints,
  chordDeviationBound,
  controlPointList,
  curveDerivativeAt,
  curveSecondDerivativeAt,
  curveSize,
  curveTangentAt,
  derivativeCurve,
  evaluateCurve,
  evaluateCurveBernstein,
  evaluateCurveDerivatives,
  makeBezierCurve,
  maxSecondDifference,
  requireValidCurve,
  splitCurve,
  subCurve,
  wangSegmentCount,
} from '../../../../src/tess/curves/bezier-curve.ts';
import { measurePolylineError } from '../../../../src/tess/curves/curve-error.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { FC_PARAMS, arbitraryCurve, arbitraryT, curveScale } from '../../support/curve-arbitraries.ts';

const v = (n: number): Float64Array => new Float64Array(n);

function expectClose(a: ArrayLike<number>, b: ArrayLike<number>, dim: number, eps: number): void {
  for (let k = 0; k < dim; k++) {
    const x = a[k] ?? NaN;
    const y = b[k] ?? NaN;
    if (!(Math.abs(x - y) <= eps)) {
      throw new Error(`component ${k}: ${x} vs ${y} differ by more than ${eps}`);
    }
  }
}

describe('makeBezierCurve', () => {
  it('stores dimension, degree and flat control points', () => {
    const c = bezierCurveFromPoints([
      [0, 0, 0],
      [1, 2, 3],
      [4, 5, 6],
    ]);
    expect(c.dimension).toBe(3);
    expect(c.degree).toBe(2);
    expect(Array.from(c.points)).toEqual([0, 0, 0, 1, 2, 3, 4, 5, 6]);
    expect(controlPointList(c)).toEqual([
      [0, 0, 0],
      [1, 2, 3],
      [4, 5, 6],
    ]);
  });

  it('accepts degree MAX_BEZIER_DEGREE and rejects one more, naming the cap', () => {
    const pts = (count: number): number[][] => Array.from({ length: count }, (_, i) => [i, i * i]);
    expect(bezierCurveFromPoints(pts(MAX_BEZIER_DEGREE + 1)).degree).toBe(7);
    expect(() => bezierCurveFromPoints(pts(MAX_BEZIER_DEGREE + 2))).toThrow(
      'a curve may have at most 8 control points (degree 7), got 9 (degree 8)',
    );
  });

  it.each([
    [() => makeBezierCurve(4, [0, 0, 0, 0, 1, 1, 1, 1]), /2 or 3 coordinates/],
    [() => makeBezierCurve(2, [0, 0, 1]), /2 coordinates per control point, got 3 numbers/],
    [() => makeBezierCurve(2, [0, 0]), /at least 2 control points, got 1/],
    [() => bezierCurveFromPoints([]), /at least 2 control points, got 0/],
    [() => makeBezierCurve(2, [0, 0, NaN, 1]), /control point 1 must have finite coordinates, got NaN/],
    [() => makeBezierCurve(3, [0, 0, 0, 1, Infinity, 1]), /control point 1 must have finite/],
    [
      () =>
        bezierCurveFromPoints([
          [0, 0],
          [1, 1, 1],
        ]),
      /control point 1 has 3 coordinates but control point 0 has 2/,
    ],
    [() => requireValidCurve({ dimension: 2, degree: 3, points: new Float64Array(4) }), /makeBezierCurve/],
  ])('rejects bad input %#', (make, message) => {
    expect(make).toThrow(TessInputError);
    expect(make).toThrow(message);
  });
});

describe('evaluation', () => {
  it('de Casteljau agrees with the Bernstein form (property, degree 1-7, 2D and 3D)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), arbitraryT, (curve, t) => {
        const a = evaluateCurve(curve, t, v(3));
        const b = evaluateCurveBernstein(curve, t, v(3));
        expectClose(a, b, curve.dimension, 1e-12 * curveScale(curve) * 2 ** curve.degree);
      }),
      FC_PARAMS,
    );
  });

  it('hits the end control points exactly at t = 0 and t = 1', () => {
    fc.assert(
      fc.property(arbitraryCurve(), (curve) => {
        const d = curve.dimension;
        const n = curve.degree;
        // === (not toEqual): -0 and 0 are the same coordinate
        const at0 = evaluateCurve(curve, 0, v(d));
        const at1 = evaluateCurve(curve, 1, v(d));
        for (let k = 0; k < d; k++) {
          expect(at0[k] === curve.points[k]).toBe(true);
          expect(at1[k] === curve.points[n * d + k]).toBe(true);
        }
      }),
      FC_PARAMS,
    );
  });

  it('evaluates a known cubic', () => {
    const c = bezierCurveFromPoints([
      [0, 0],
      [0, 1],
      [1, 1],
      [1, 0],
    ]);
    // C(1/2) = (P0 + 3 P1 + 3 P2 + P3) / 8 = (0.5, 0.75)
    expect(Array.from(evaluateCurve(c, 0.5, v(2)))).toEqual([0.5, 0.75]);
  });
});

describe('derivatives', () => {
  it("C'(t) equals the hodograph at t and a central difference (property)", () => {
    fc.assert(
      fc.property(arbitraryCurve(), fc.double({ min: 0.01, max: 0.99, noNaN: true }), (curve, t) => {
        const d = curve.dimension;
        const scale = curveScale(curve);
        const d1 = curveDerivativeAt(curve, t, v(d));
        expectClose(d1, evaluateCurve(derivativeCurve(curve), t, v(d)), d, 1e-10 * scale * 8 ** curve.degree);
        const h = 1e-6;
        const a = evaluateCurve(curve, t + h, v(d));
        const b = evaluateCurve(curve, t - h, v(d));
        const fd = Array.from({ length: d }, (_, k) => ((a[k] ?? 0) - (b[k] ?? 0)) / (2 * h));
        expectClose(d1, fd, d, 1e-4 * scale * 8 ** curve.degree);
      }),
      FC_PARAMS,
    );
  });

  it("C''(t) equals the derivative of the hodograph; the combined pass gives the same three values", () => {
    fc.assert(
      fc.property(arbitraryCurve(), arbitraryT, (curve, t) => {
        const d = curve.dimension;
        const eps = 1e-10 * curveScale(curve) * 8 ** curve.degree;
        const d2 = curveSecondDerivativeAt(curve, t, v(d));
        expectClose(d2, evaluateCurve(derivativeCurve(derivativeCurve(curve)), t, v(d)), d, eps);
        const p = v(d);
        const d1 = v(d);
        const dd = v(d);
        evaluateCurveDerivatives(curve, t, p, d1, dd);
        expectClose(p, evaluateCurve(curve, t, v(d)), d, eps);
        expectClose(d1, curveDerivativeAt(curve, t, v(d)), d, eps);
        expectClose(dd, d2, d, eps);
      }),
      FC_PARAMS,
    );
  });

  it('a line has a constant derivative and no second derivative', () => {
    const line = bezierCurveFromPoints([
      [1, 2],
      [4, 6],
    ]);
    expect(Array.from(curveDerivativeAt(line, 0.3, v(2)))).toEqual([3, 4]);
    expect(Array.from(curveSecondDerivativeAt(line, 0.3, v(2)))).toEqual([0, 0]);
    expect(derivativeCurve(line).degree).toBe(0);
  });

  it("a repeated end control point (zero C') still gives a tangent direction", () => {
    const c = bezierCurveFromPoints([
      [0, 0],
      [0, 0],
      [1, 1],
      [2, 0],
    ]);
    expect(Array.from(curveDerivativeAt(c, 0, v(2)))).toEqual([0, 0]);
    const tan = curveTangentAt(c, 0, 1, v(2));
    // leaving P0 towards P2 = (1, 1)
    expect((tan[0] ?? 0) > 0 && Math.abs((tan[0] ?? 0) - (tan[1] ?? 0)) < 1e-12).toBe(true);
    const end = bezierCurveFromPoints([
      [0, 0],
      [1, 1],
      [2, 0],
      [2, 0],
    ]);
    const arriving = curveTangentAt(end, 1, -1, v(2));
    // arriving at P3 from P1 = (1, 1): direction (1, -1)
    expect((arriving[0] ?? 0) > 0 && (arriving[1] ?? 0) < 0).toBe(true);
  });
});

describe('splitting', () => {
  it('the halves of a split at t reproduce the curve on [0, t] and [t, 1] (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), fc.double({ min: 0.05, max: 0.95, noNaN: true }), arbitraryT, (curve, t, s) => {
        const d = curve.dimension;
        const eps = 1e-11 * curveScale(curve) * 4 ** curve.degree;
        const [left, right] = splitCurve(curve, t);
        expectClose(evaluateCurve(left, s, v(d)), evaluateCurve(curve, s * t, v(d)), d, eps);
        expectClose(evaluateCurve(right, s, v(d)), evaluateCurve(curve, t + s * (1 - t), v(d)), d, eps);
        // the halves share C(t) exactly: it is the apex of de Casteljau's triangle
        expect(Array.from(left.points.subarray(curve.degree * d))).toEqual(Array.from(right.points.subarray(0, d)));
      }),
      FC_PARAMS,
    );
  });

  it('subCurve(t0, t1) reproduces the curve on [t0, t1] (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), arbitraryT, arbitraryT, arbitraryT, (curve, a, b, s) => {
        const t0 = Math.min(a, b);
        const t1 = Math.max(a, b);
        fc.pre(t1 - t0 > 1e-3);
        const d = curve.dimension;
        const piece = subCurve(curve, t0, t1);
        expectClose(
          evaluateCurve(piece, s, v(d)),
          evaluateCurve(curve, t0 + s * (t1 - t0), v(d)),
          d,
          1e-9 * curveScale(curve) * 4 ** curve.degree,
        );
      }),
      FC_PARAMS,
    );
  });
});

describe("certified bound and Wang's formula", () => {
  it('|C(t) - chord(t)| <= n (n - 1) / 8 max |second difference| at 257 samples (property)', () => {
    fc.assert(
      fc.property(arbitraryCurve(), (curve) => {
        const d = curve.dimension;
        const bound = chordDeviationBound(curve);
        const p = v(d);
        let worst = 0;
        for (let j = 0; j <= 256; j++) {
          const t = j / 256;
          evaluateCurve(curve, t, p);
          let sum = 0;
          for (let k = 0; k < d; k++) {
            const chord = (1 - t) * curve.points[k]! + t * curve.points[curve.degree * d + k]!;
            sum += (p[k]! - chord) ** 2;
          }
          worst = Math.max(worst, Math.sqrt(sum));
        }
        expect(worst).toBeLessThanOrEqual(bound * (1 + 1e-12) + 1e-12);
      }),
      FC_PARAMS,
    );
  });

  it('the bound is tight for a parabola (the 1/8 is not slack)', () => {
    // quadratic: C(t) - chord(t) = -2 t (1 - t) (P0 - 2 P1 + P2) / 2 ... peaks at t = 1/2 with |P0 - 2 P1 + P2| / 4
    const c = bezierCurveFromPoints([
      [0, 0],
      [1, 2],
      [2, 0],
    ]);
    expect(maxSecondDifference(c)).toBe(4);
    expect(chordDeviationBound(c)).toBe(1);
    expect(Array.from(evaluateCurve(c, 0.5, v(2)))).toEqual([1, 1]);
  });

  it("uniform steps by Wang's count meet the tolerance (property, tolerances 1e-1..1e-4 of size)", () => {
    fc.assert(
      fc.property(arbitraryCurve(), fc.constantFrom(1e-1, 1e-2, 1e-3, 1e-4), (curve, relative) => {
        const size = curveSize(curve);
        fc.pre(size > 1e-6);
        const tolerance = relative * size;
        const count = wangSegmentCount(curve, tolerance);
        fc.pre(count <= 2000);
        const params = Float64Array.from({ length: count + 1 }, (_, i) => i / count);
        const { maxError } = measurePolylineError(curve, params, undefined, { samplesPerSegment: 16 });
        expect(maxError).toBeLessThanOrEqual(tolerance);
      }),
      { ...FC_PARAMS, numRuns: 100 },
    );
  });

  it("Wang's count grows as 1 / sqrt(tolerance) and is 1 for a line", () => {
    const c = bezierCurveFromPoints([
      [0, 0],
      [1, 2],
      [2, 0],
    ]);
    expect(wangSegmentCount(c, 1)).toBe(1);
    expect(wangSegmentCount(c, 0.01)).toBe(10);
    expect(
      wangSegmentCount(
        bezierCurveFromPoints([
          [0, 0],
          [5, 5],
        ]),
        1e-9,
      ),
    ).toBe(1);
    expect(() => wangSegmentCount(c, 0)).toThrow('tolerance must be > 0, got 0');
  });

  it("curveSize is the control points' bounding-box diagonal", () => {
    expect(
      curveSize(
        bezierCurveFromPoints([
          [0, 0],
          [3, 0],
          [3, 4],
        ]),
      ),
    ).toBe(5);
  });
});
