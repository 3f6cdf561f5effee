import { describe, expect, it } from 'vitest';
import { bezierCurveFromPoints, makeBezierCurve } from '../../../../src/tess/curves/bezier-curve.ts';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import { measurePolylineError } from '../../../../src/tess/curves/curve-error.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';

// C(t) = (2t, 4t(1 - t)): its chord is y = 0 and it peaks at (1, 1).
const parabola = bezierCurveFromPoints([
  [0, 0],
  [1, 2],
  [2, 0],
]);

describe('measurePolylineError', () => {
  it('finds the peak of a parabola over its chord', () => {
    const e = measurePolylineError(parabola, [0, 1]);
    expect(e.maxError).toBe(1);
    expect(e.worstT).toBe(0.5);
    expect(e.unit).toBe('world');
  });

  it('measures to the chord segment, per segment', () => {
    // two segments (0,0)-(1,1)-(2,0): each half of the parabola bulges sqrt(2)/8 above its chord
    const e = measurePolylineError(parabola, [0, 0.5, 1], undefined, { samplesPerSegment: 256 });
    expect(e.segmentErrors).toHaveLength(2);
    expect(e.segmentErrors[0]).toBeCloseTo(Math.SQRT2 / 8, 6);
    expect(e.segmentErrors[1]).toBeCloseTo(Math.SQRT2 / 8, 6);
    expect(e.maxError).toBeLessThanOrEqual(Math.SQRT2 / 8 + 1e-15);
  });

  it('uses the given points, so a wrong polyline shows a large error', () => {
    const e = measurePolylineError(parabola, [0, 1], [0, 0, 2, 3]);
    expect(e.maxError).toBeGreaterThan(1);
  });

  it('is zero for a polyline that is the curve', () => {
    const line = makeBezierCurve(3, [0, 0, 0, 1, 1, 1, 2, 2, 2]);
    expect(measurePolylineError(line, [0, 1]).maxError).toBeLessThan(1e-15);
  });

  it("converts to pixels at each sample's depth", () => {
    const camera = makeCamera({ eye: [1, 0, 10], target: [1, 0, 0], fovYDeg: 90, heightPx: 200 });
    // the parabola lies in z = 0, depth 10; focal = 100 px, so 1 world unit = 10 px
    const e = measurePolylineError(parabola, [0, 1], undefined, { camera });
    expect(e.unit).toBe('pixels');
    expect(e.maxError).toBeCloseTo(10, 10);
  });

  it.each([
    [() => measurePolylineError(parabola, [0]), /at least 2 vertices/],
    [() => measurePolylineError(parabola, [0, 1], [0, 0, 1]), /2 numbers per parameter: expected 4, got 3/],
    [
      () => measurePolylineError(parabola, [0, 1], undefined, { samplesPerSegment: 1 }),
      /samplesPerSegment must be a whole number from 2 to 4096/,
    ],
  ])('rejects bad input %#', (run, message) => {
    expect(run).toThrow(TessInputError);
    expect(run).toThrow(message);
  });
});
