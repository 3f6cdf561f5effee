/**
 * Subdivision rules: the yes/no questions a recursive tessellator asks about one parametric span
 * [t0, t1] of a curve, given the span's end points p0 = C(t0), p1 = C(t1) and the curve C itself.
 * "Split" if any enabled rule says so (the lecture: rules are binary decisions, so they combine
 * with OR).
 *
 *  midpoint   |C(tm) - (p0 + p1) / 2| > tolerance, tm = (t0 + t1) / 2       (the lecture's test)
 *  quarter    the same distance at the fractions 1/4 and 3/4 of the span    (catches a lucky midpoint)
 *  angle      angle between the tangents C'(t0) and C'(t1) > maxAngleDeg
 *  curvature  the bulge of the circle of curvature at tm over the chord, kappa * L^2 / 8 > tolerance
 *             (kappa = |C' x C''| / |C'|^3, L = |p1 - p0|; kappa L^2 / 8 is the small-angle sagitta)
 *  ratio      |C(tm) - (p0 + p1) / 2| / |p1 - p0| > maxRatio                 (scale-free midpoint test)
 *  bound      certified: for the Bezier sub-curve of the span with control points Q0..Qn,
 *             max over s of |Q(s) - ((1 - s) Q0 + s Qn)| <= n (n - 1) / 8 * max_i |Q(i+2) - 2 Q(i+1) + Q(i)|
 *             (Filip, Magedson & Markot 1986, via |C''| <= n (n - 1) max |second difference|).
 *             A span that passes has every point within the tolerance of its chord, guaranteed.
 *
 * "tolerance" has one meaning everywhere: the largest allowed distance between the curve and its
 * chord, either in world units (`tolerance`) or in pixels through a camera (`pixelTolerance`), where
 * a world distance at point p counts worldToPixels(camera, distance, p) pixels and a point at or
 * behind the near plane counts Infinity (forcing a split, still bounded by maxDepth).
 *
 * Everything here is generic over the dimension (2 or 3) and over the curve type, so a surface
 * tessellator can apply the same rules to patch edges (or call tessellateCurve on a border curve).
 */
import { type Camera, pixelsToWorld, worldToPixels } from './camera.ts';
import { TessInputError, requireIntegerIn, requirePositive } from './errors.ts';

export const SUBDIVISION_RULES = ['midpoint', 'quarter', 'angle', 'curvature', 'ratio', 'bound'] as const;
export type SubdivisionRule = (typeof SUBDIVISION_RULES)[number];

/** One-line descriptions for labels and legends. */
export const RULE_DESCRIPTIONS: Readonly<Record<SubdivisionRule, string>> = {
  midpoint: 'curve midpoint vs chord midpoint',
  quarter: 'curve vs chord at 1/4 and 3/4',
  angle: 'angle between the end tangents',
  curvature: 'bulge of the circle of curvature at the midpoint',
  ratio: 'midpoint distance / chord length',
  bound: 'certified bound from control-point second differences',
};

export const DEFAULT_RULES: readonly SubdivisionRule[] = ['midpoint'];
export const DEFAULT_MIN_DEPTH = 0;
export const DEFAULT_MAX_DEPTH = 16;
/** maxDepth may not exceed this: 2^30 spans is far beyond any output cap, and t stays exact in doubles. */
export const MAX_DEPTH_HARD_CAP = 30;
export const DEFAULT_MAX_SEGMENTS = 1 << 16;
/** maxSegments may not exceed this (4 194 304 segments, 100 MB of 3D points in doubles). */
export const MAX_SEGMENTS_HARD_CAP = 1 << 22;
export const DEFAULT_MAX_ANGLE_DEG = 10;
/** For a circular arc, ratio = tan(theta / 4) / 2, so 0.02 is about a 9 degree turn per span. */
export const DEFAULT_MAX_RATIO = 0.02;

export function isSubdivisionRule(name: string): name is SubdivisionRule {
  return (SUBDIVISION_RULES as readonly string[]).includes(name);
}

/** Parses "midpoint,quarter" (commas, optional spaces) into rule names, in the order given, without repeats. */
export function parseRuleList(text: string): SubdivisionRule[] {
  const names = text
    .split(',')
    .map((s) => s.trim())
    .filter((s) => s !== '');
  if (names.length === 0) {
    throw new TessInputError(
      `rules: give at least one of ${SUBDIVISION_RULES.join(', ')} (comma-separated), got "${text}"`,
    );
  }
  const rules: SubdivisionRule[] = [];
  for (const name of names) {
    if (!isSubdivisionRule(name)) {
      throw new TessInputError(`rules: unknown rule "${name}"; choose from ${SUBDIVISION_RULES.join(', ')}`);
    }
    if (!rules.includes(name)) rules.push(name);
  }
  return rules;
}

/**
 * Options shared by the curve and surface tessellators. Give exactly one of `tolerance` (world
 * units) or `pixelTolerance` together with `camera`.
 */
export interface SubdivisionOptions {
  /** Rules OR-combined; default ['midpoint'] (the lecture's algorithm). */
  rules?: readonly SubdivisionRule[];
  /** Largest allowed curve-to-chord distance, in world units. */
  tolerance?: number;
  /** Largest allowed curve-to-chord distance, in pixels through `camera`. */
  pixelTolerance?: number;
  camera?: Camera;
  /** Threshold of the angle rule, degrees in (0, 180]; default DEFAULT_MAX_ANGLE_DEG. */
  maxAngleDeg?: number;
  /** Threshold of the ratio rule, > 0; default DEFAULT_MAX_RATIO. */
  maxRatio?: number;
  /** Spans shallower than this split whatever the rules say (guards against a lucky midpoint); default 0. */
  minDepth?: number;
  /** Spans at this depth never split (reported as maxDepthReached); default 16, at most MAX_DEPTH_HARD_CAP. */
  maxDepth?: number;
  /** Output size cap: no split once the output would exceed this many segments (reported as capped). */
  maxSegments?: number;
}

/** Validated options with every default filled in. */
export interface ResolvedSubdivision {
  /** Enabled rules in canonical order (SUBDIVISION_RULES order), without repeats. */
  readonly rules: readonly SubdivisionRule[];
  readonly tolerance: number;
  readonly unit: 'world' | 'pixels';
  /** The camera when unit is 'pixels', else null. */
  readonly camera: Camera | null;
  readonly maxAngleDeg: number;
  readonly maxRatio: number;
  readonly minDepth: number;
  readonly maxDepth: number;
  readonly maxSegments: number;
}

/** Validates options (TessInputError with an actionable message) and fills in defaults. */
export function resolveSubdivisionOptions(options: SubdivisionOptions): ResolvedSubdivision {
  const requested = options.rules ?? DEFAULT_RULES;
  for (const rule of requested) {
    if (!isSubdivisionRule(rule)) {
      throw new TessInputError(`rules: unknown rule "${String(rule)}"; choose from ${SUBDIVISION_RULES.join(', ')}`);
    }
  }
  if (requested.length === 0) {
    throw new TessInputError(`rules: give at least one of ${SUBDIVISION_RULES.join(', ')}`);
  }
  const rules = SUBDIVISION_RULES.filter((r) => requested.includes(r));

  const hasWorld = options.tolerance !== undefined;
  const hasPixels = options.pixelTolerance !== undefined;
  if (hasWorld && hasPixels) {
    throw new TessInputError('give either tolerance (world units) or pixelTolerance (pixels, with a camera), not both');
  }
  if (!hasWorld && !hasPixels) {
    throw new TessInputError('give a tolerance (world units) or a pixelTolerance with a camera');
  }
  const tolerance = hasWorld ? (options.tolerance as number) : (options.pixelTolerance as number);
  if (!(Number.isFinite(tolerance) && tolerance > 0)) {
    throw new TessInputError(`tolerance must be > 0, got ${String(tolerance)}`);
  }
  let camera: Camera | null = null;
  if (hasPixels) {
    if (options.camera === undefined) {
      throw new TessInputError('pixelTolerance needs a camera (eye, target, fov, height) to convert pixels');
    }
    camera = options.camera;
  }

  const maxAngleDeg = options.maxAngleDeg ?? DEFAULT_MAX_ANGLE_DEG;
  if (!(Number.isFinite(maxAngleDeg) && maxAngleDeg > 0 && maxAngleDeg <= 180)) {
    throw new TessInputError(`maxAngleDeg must be in (0, 180] degrees, got ${String(maxAngleDeg)}`);
  }
  const maxRatio = requirePositive('maxRatio', options.maxRatio ?? DEFAULT_MAX_RATIO);
  const maxDepth = requireIntegerIn('maxDepth', options.maxDepth ?? DEFAULT_MAX_DEPTH, 0, MAX_DEPTH_HARD_CAP);
  const minDepth = requireIntegerIn(
    `minDepth (at most maxDepth = ${maxDepth})`,
    options.minDepth ?? DEFAULT_MIN_DEPTH,
    0,
    maxDepth,
  );
  const maxSegments = requireIntegerIn(
    'maxSegments',
    options.maxSegments ?? DEFAULT_MAX_SEGMENTS,
    1,
    MAX_SEGMENTS_HARD_CAP,
  );

  return {
    rules,
    tolerance,
    unit: hasPixels ? 'pixels' : 'world',
    camera,
    maxAngleDeg,
    maxRatio,
    minDepth,
    maxDepth,
    maxSegments,
  };
}

/**
 * A world distance at point p expressed in the tolerance's unit: itself in world mode, pixels in
 * pixel mode (Infinity at or behind the near plane, so the comparison with the tolerance splits).
 */
export function inToleranceUnits(settings: ResolvedSubdivision, worldDistance: number, p: ArrayLike<number>): number {
  return settings.camera === null ? worldDistance : worldToPixels(settings.camera, worldDistance, p);
}

/** The tolerance at point p as a world distance (the radius of the tolerance circle a figure draws). */
export function toleranceRadiusAt(settings: ResolvedSubdivision, p: ArrayLike<number>): number {
  return settings.camera === null ? settings.tolerance : pixelsToWorld(settings.camera, settings.tolerance, p);
}

// ---- Measures the rules compare with their thresholds. Points are the first `dim` entries. ----

/** out = p0 + (p1 - p0) * u: the chord's point at the fraction u of the span. */
export function chordPointAt(
  p0: ArrayLike<number>,
  p1: ArrayLike<number>,
  u: number,
  dim: number,
  out: Float64Array,
): Float64Array {
  for (let k = 0; k < dim; k++) {
    const a = p0[k] ?? 0;
    out[k] = a + ((p1[k] ?? 0) - a) * u;
  }
  return out;
}

export function distanceBetween(a: ArrayLike<number>, b: ArrayLike<number>, dim: number): number {
  let sum = 0;
  for (let k = 0; k < dim; k++) {
    const d = (a[k] ?? 0) - (b[k] ?? 0);
    sum += d * d;
  }
  return Math.sqrt(sum);
}

/** |c - (p0 + (p1 - p0) u)|: the midpoint and quarter rules' distance (u = 1/2, 1/4, 3/4). */
export function chordDeviationAt(
  p0: ArrayLike<number>,
  p1: ArrayLike<number>,
  u: number,
  c: ArrayLike<number>,
  dim: number,
): number {
  let sum = 0;
  for (let k = 0; k < dim; k++) {
    const a = p0[k] ?? 0;
    const d = (c[k] ?? 0) - (a + ((p1[k] ?? 0) - a) * u);
    sum += d * d;
  }
  return Math.sqrt(sum);
}

/** Angle between two tangent vectors in degrees, in [0, 180]; 0 when either has no direction. */
export function tangentAngleDeg(a: ArrayLike<number>, b: ArrayLike<number>, dim: number): number {
  let ab = 0;
  let aa = 0;
  let bb = 0;
  for (let k = 0; k < dim; k++) {
    const x = a[k] ?? 0;
    const y = b[k] ?? 0;
    ab += x * y;
    aa += x * x;
    bb += y * y;
  }
  if (!(aa > 0 && bb > 0)) return 0;
  const cos = Math.min(1, Math.max(-1, ab / Math.sqrt(aa * bb)));
  return (Math.acos(cos) * 180) / Math.PI;
}

/**
 * Curvature kappa = |C' x C''| / |C'|^3 from the first two derivatives, in any dimension via
 * |C' x C''|^2 = |C'|^2 |C''|^2 - (C' . C'')^2 (Lagrange's identity). A vanishing C' (a cusp) gives
 * Infinity, unless C'' vanishes too (a curve that does not move), which gives 0.
 */
export function curvatureFromDerivatives(d1: ArrayLike<number>, d2: ArrayLike<number>, dim: number): number {
  let aa = 0;
  let bb = 0;
  let ab = 0;
  for (let k = 0; k < dim; k++) {
    const x = d1[k] ?? 0;
    const y = d2[k] ?? 0;
    aa += x * x;
    bb += y * y;
    ab += x * y;
  }
  if (aa === 0) return bb === 0 ? 0 : Infinity;
  const crossSquared = Math.max(0, aa * bb - ab * ab);
  return Math.sqrt(crossSquared) / (aa * Math.sqrt(aa));
}

/** Height of a circular arc of curvature kappa over a chord of length L, small-angle form kappa L^2 / 8. */
export function sagittaFromCurvature(kappa: number, chordLength: number): number {
  if (kappa === 0 || chordLength === 0) return 0;
  return (kappa * chordLength * chordLength) / 8;
}

/** The ratio rule's value: midpoint distance / chord length (Infinity for a closed span that bulges). */
export function midpointRatio(midpointDistance: number, chordLength: number): number {
  if (chordLength === 0) return midpointDistance === 0 ? 0 : Infinity;
  return midpointDistance / chordLength;
}

/**
 * The certified bound: max over s of |Q(s) - chord(s)| <= n (n - 1) / 8 * max |second difference|
 * for a Bezier curve Q of degree n (parametric distance, so the distance to the chord segment is
 * no larger).
 */
export function bezierChordDeviationBound(degree: number, maxSecondDifference: number): number {
  return (degree * (degree - 1) * maxSecondDifference) / 8;
}
