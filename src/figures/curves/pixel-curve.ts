/**
 * The curve and camera of the lesson "Pixel-based error", with no drawing: the figure
 * (curve-pixels.ts) draws what these functions compute, and the lesson's claim tests call them with
 * the steps' own parameters, so text, figure and tests read the same numbers.
 *
 * The curve is a gentle arch standing up from just below eye level, running away from the camera
 * (8 units deep) and a little across its view, so the camera sees it as an arch. It is symmetric about its middle, so its two halves bend equally: any difference in
 * how they are cut comes from their depth alone. Far away the whole arch is about as deep as it is
 * long, so the near half sees a much larger pixel than the far half does only when it is close.
 */
import { makeBezierCurve, type BezierCurve } from '../../tess/curves/bezier-curve.ts';
import { makeCamera, pixelsToWorld, type Camera } from '../../tess/core/camera.ts';
import { tessellateCurve, type CurveTessellation } from '../../tess/curves/curve-tessellate.ts';

/** The pinhole camera: at the origin, looking down -z, a 720-pixel-tall image. */
export const PIXEL_CAMERA: Camera = makeCamera({
  eye: [0, 0, 0],
  target: [0, 0, -1],
  up: [0, 1, 0],
  fovYDeg: 45,
  heightPx: 720,
  near: 0.1,
});

/** How far the curve reaches in depth, in front of and behind its centre. */
export const CURVE_HALF_DEPTH = 4;
/**
 * The curve around its centre (x, y, z per control point; -z is away from the camera; y is up).
 * Its ends are 0.35 below the eye and it rises to about 0.75 above it; P0 is the near end. The
 * numbers keep the near end inside the picture at the lesson's closest distance (5).
 */
const LOCAL_CURVE = [
  -0.8,
  -0.35,
  CURVE_HALF_DEPTH,
  -0.8 / 3,
  1.1,
  CURVE_HALF_DEPTH / 3,
  0.8 / 3,
  1.1,
  -CURVE_HALF_DEPTH / 3,
  0.8,
  -0.35,
  -CURVE_HALF_DEPTH,
];
/** At or below this distance of its centre, the curve's near end is at or behind the near plane. */
export const NEAR_END_AT_NEAR_PLANE = CURVE_HALF_DEPTH + PIXEL_CAMERA.near;

/** The curve with its centre `distance` in front of the camera. */
export function pixelCurveAt(distance: number): BezierCurve {
  return makeBezierCurve(
    3,
    LOCAL_CURVE.map((v, i) => (i % 3 === 2 ? v - distance : v)),
  );
}

export interface HalfCount {
  segments: number;
  /** Mean length in world units of the half's segments. */
  meanLength: number;
}

export interface PixelOutcome {
  curve: BezierCurve;
  result: CurveTessellation;
  /** Segments wholly in t <= 1/2 (the near half) and wholly in t >= 1/2 (the far half). */
  near: HalfCount;
  far: HalfCount;
  /** World size of one pixel at the near end, the centre and the far end of the curve. */
  pixelAt: { near: number; centre: number; far: number };
}

/** What the figure shows for a distance and a pixel tolerance: the real tessellation, counted by half. */
export function pixelOutcome(distance: number, pixels: number): PixelOutcome {
  const curve = pixelCurveAt(distance);
  const result = tessellateCurve(curve, { pixelTolerance: pixels, camera: PIXEL_CAMERA, rules: ['midpoint'] });
  const halves = { near: { segments: 0, total: 0 }, far: { segments: 0, total: 0 } };
  const p = result.points;
  for (let i = 0; i < result.segments; i++) {
    const t0 = result.params[i]!;
    const t1 = result.params[i + 1]!;
    const half = t1 <= 0.5 ? halves.near : t0 >= 0.5 ? halves.far : null;
    if (!half) continue; // with halving, a segment never straddles t = 1/2 unless it is the whole curve
    half.segments++;
    half.total += Math.hypot(p[3 * i + 3]! - p[3 * i]!, p[3 * i + 4]! - p[3 * i + 1]!, p[3 * i + 5]! - p[3 * i + 2]!);
  }
  const mean = (h: { segments: number; total: number }): HalfCount => ({
    segments: h.segments,
    meanLength: h.segments > 0 ? h.total / h.segments : 0,
  });
  return {
    curve,
    result,
    near: mean(halves.near),
    far: mean(halves.far),
    pixelAt: {
      near: pixelsToWorld(PIXEL_CAMERA, 1, [0, 0, CURVE_HALF_DEPTH - distance]),
      centre: pixelsToWorld(PIXEL_CAMERA, 1, [0, 0, -distance]),
      far: pixelsToWorld(PIXEL_CAMERA, 1, [0, 0, -CURVE_HALF_DEPTH - distance]),
    },
  };
}
