/**
 * Curves the lessons, tests and benchmarks share. Coordinates are in the lessons' world units
 * (the 2D figures show roughly x, y in [-3, 3]).
 */
import { type BezierCurve, bezierCurveFromPoints } from './bezier-curve.ts';

/**
 * A cubic S whose midpoint fools the midpoint rule: C(1/2) = (P0 + 3 P1 + 3 P2 + P3) / 8 equals the
 * chord midpoint (P0 + P3) / 2 exactly because P1 + P2 = P0 + P3, yet the curve swings about 0.7
 * units to either side of the chord. With the midpoint rule alone the whole curve becomes one
 * segment; the quarter rule (1/4 and 3/4) sees the swing and splits.
 */
export const FOOLED_MIDPOINT_CURVE: BezierCurve = bezierCurveFromPoints([
  [-2, 0],
  [-0.8, 2.4],
  [0.8, -2.4],
  [2, 0],
]);

/** A world tolerance at which FOOLED_MIDPOINT_CURVE shows the failure clearly (error about 7x it). */
export const FOOLED_MIDPOINT_TOLERANCE = 0.1;

/** The lessons' default cubic: an asymmetric arch, so the two halves split to different depths. */
export const DEFAULT_CUBIC: BezierCurve = bezierCurveFromPoints([
  [-2.5, -1],
  [-1.5, 2],
  [1.8, 2.2],
  [2.5, -1.2],
]);

/** A few more cubics worth looking at, by name (for a preset menu). */
export const LESSON_CUBICS: Readonly<Record<string, BezierCurve>> = {
  arch: DEFAULT_CUBIC,
  's-curve': FOOLED_MIDPOINT_CURVE,
  // control polygon crosses itself: the curve makes a loop
  loop: bezierCurveFromPoints([
    [-2, -1],
    [3, 2],
    [-3, 2],
    [2, -1],
  ]),
  // P1 and P2 placed so the curve has a cusp (zero speed) near t = 1/2
  cusp: bezierCurveFromPoints([
    [-2, -1],
    [2, 1.5],
    [-2, 1.5],
    [2, -1],
  ]),
  // nearly straight: every rule emits few segments
  gentle: bezierCurveFromPoints([
    [-2.5, 0],
    [-1, 0.4],
    [1, 0.4],
    [2.5, 0],
  ]),
};
