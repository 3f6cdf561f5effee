/**
 * Measured error of a polyline that approximates a curve: how far the curve really strays from it.
 *
 * Which distance: for each segment i (the span [t_i, t_{i+1}] with chord P_i-P_{i+1}), the curve is
 * sampled at `samplesPerSegment` equal parameter steps inside the span, and each sample's distance
 * to the chord *segment* (the nearest point of the segment, not the point at the same parameter) is
 * taken; the segment's error is the largest, the overall error the largest over segments. This is
 * the one-sided distance from the curve to its own span's chord, so it never exceeds the parametric
 * deviation |C(t) - chord(t)| that the certified rule bounds. Sampling can miss a peak between
 * samples, so it is a lower estimate of the true maximum that converges as samples grow
 * (the error between samples is O(h^2) in the sample step h).
 *
 * With a camera, each sample's distance is converted to pixels at the sample's depth
 * (worldToPixels: Infinity at or behind the near plane).
 */
import { type BezierCurve, evaluateCurve } from './bezier-curve.ts';
import { type Camera, worldToPixels } from '../core/camera.ts';
import { TessInputError, requireIntegerIn } from '../core/errors.ts';

export const DEFAULT_ERROR_SAMPLES_PER_SEGMENT = 64;
/** Hard cap on samples (all segments together), so a measurement always ends. */
export const MAX_ERROR_SAMPLES = 1 << 24;

export interface PolylineErrorOptions {
  /** Samples per segment (2..4096), default DEFAULT_ERROR_SAMPLES_PER_SEGMENT. */
  samplesPerSegment?: number;
  /** Measure in pixels through this camera instead of world units. */
  camera?: Camera;
}

export interface PolylineError {
  /** The largest sampled distance over all segments, in `unit`. */
  maxError: number;
  /** The largest sampled distance per segment. */
  segmentErrors: Float64Array;
  /** The segment holding maxError and the parameter where it was found. */
  worstSegment: number;
  worstT: number;
  unit: 'world' | 'pixels';
}

const samplePoint = new Float64Array(3);

/** Distance from point c to the segment a-b (all `dim` numbers at the given offsets). */
function distanceToSegment(c: Float64Array, pts: ArrayLike<number>, ia: number, ib: number, dim: number): number {
  let ab2 = 0;
  let acab = 0;
  for (let k = 0; k < dim; k++) {
    const ab = pts[ib + k]! - pts[ia + k]!;
    ab2 += ab * ab;
    acab += (c[k]! - pts[ia + k]!) * ab;
  }
  const u = ab2 > 0 ? Math.min(1, Math.max(0, acab / ab2)) : 0;
  let sum = 0;
  for (let k = 0; k < dim; k++) {
    const a = pts[ia + k]!;
    const d = c[k]! - (a + (pts[ib + k]! - a) * u);
    sum += d * d;
  }
  return Math.sqrt(sum);
}

/**
 * The measured error of the polyline (params[i], points[i]) against `curve` (see the file comment
 * for the distance). `points` defaults to C(params[i]).
 */
export function measurePolylineError(
  curve: BezierCurve,
  params: ArrayLike<number>,
  points?: ArrayLike<number>,
  options: PolylineErrorOptions = {},
): PolylineError {
  const dim = curve.dimension;
  const segments = params.length - 1;
  if (segments < 1) throw new TessInputError(`a polyline needs at least 2 vertices, got ${params.length}`);
  const samples = requireIntegerIn(
    'samplesPerSegment',
    options.samplesPerSegment ?? DEFAULT_ERROR_SAMPLES_PER_SEGMENT,
    2,
    4096,
  );
  if (segments * samples > MAX_ERROR_SAMPLES) {
    throw new TessInputError(
      `measuring ${segments} segments at ${samples} samples each exceeds ${MAX_ERROR_SAMPLES} samples; use fewer samplesPerSegment`,
    );
  }
  let vertices: ArrayLike<number>;
  if (points === undefined) {
    const evaluated = new Float64Array(params.length * dim);
    for (let i = 0; i < params.length; i++)
      evaluateCurve(curve, params[i]!, evaluated.subarray(i * dim, (i + 1) * dim));
    vertices = evaluated;
  } else {
    if (points.length !== params.length * dim) {
      throw new TessInputError(
        `points must hold ${dim} numbers per parameter: expected ${params.length * dim}, got ${points.length}`,
      );
    }
    vertices = points;
  }
  const camera = options.camera ?? null;
  samplePoint[2] = 0; // a 2D curve lies in the plane z = 0 (evaluateCurve writes only x, y)

  const segmentErrors = new Float64Array(segments);
  let maxError = 0;
  let worstSegment = 0;
  let worstT = params[0]!;
  for (let i = 0; i < segments; i++) {
    const t0 = params[i]!;
    const t1 = params[i + 1]!;
    let worst = 0;
    for (let j = 1; j < samples; j++) {
      const t = t0 + ((t1 - t0) * j) / samples;
      evaluateCurve(curve, t, samplePoint);
      const world = distanceToSegment(samplePoint, vertices, i * dim, (i + 1) * dim, dim);
      const e = camera === null ? world : worldToPixels(camera, world, samplePoint);
      if (e > worst) worst = e;
      if (e > maxError) {
        maxError = e;
        worstSegment = i;
        worstT = t;
      }
    }
    segmentErrors[i] = worst;
  }
  return { maxError, segmentErrors, worstSegment, worstT, unit: camera === null ? 'world' : 'pixels' };
}
