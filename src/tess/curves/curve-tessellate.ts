/**
 * Recursive tessellation of a curve (the lecture's Curve::Tessellate):
 *
 *   look at the span [t0, t1] with end points p0 = C(t0), p1 = C(t1);
 *   if the chord p0-p1 is a good enough stand-in for the curve there, draw it;
 *   otherwise split at the mid-parameter and do the same for both halves.
 *
 * "Good enough" is decided by the subdivision rules (subdivision-rules.ts), OR-combined. The
 * tolerance means one thing throughout: the largest allowed distance between the curve and its
 * chord, in world units or in pixels. With the `bound` rule that distance is guaranteed for every
 * output span (unless maxDepthReached or capped is reported); the other rules only sample it.
 *
 * The same code returns the polyline and, through an optional callback, a trace of plain events
 * that a figure replays. Without a callback no event is built, so the fast path stays fast.
 * Caps: a span at maxDepth is never split (maxDepthReached), and the output never exceeds
 * maxSegments segments (capped).
 */
import {
  type BezierCurve,
  type CurveDimension,
  curveTangentAt,
  evaluateCurve,
  evaluateCurveDerivatives,
  maxSecondDifferenceOf,
  requireValidCurve,
  subCurvePointsInto,
} from './bezier-curve.ts';
import {
  type ResolvedSubdivision,
  type SubdivisionOptions,
  type SubdivisionRule,
  SUBDIVISION_RULES,
  bezierChordDeviationBound,
  chordDeviationAt,
  chordPointAt,
  curvatureFromDerivatives,
  distanceBetween,
  inToleranceUnits,
  midpointRatio,
  resolveSubdivisionOptions,
  sagittaFromCurvature,
  tangentAngleDeg,
  toleranceRadiusAt,
} from '../core/subdivision-rules.ts';
import { viewDepthXYZ } from '../core/camera.ts';
import type { CurveTraceListener, TracePoint } from './curve-trace.ts';

// The trace's event types live in curve-trace.ts, so that each event kind is written in this file
// exactly once, on the line that emits it (the lesson's source panel finds the line by that text).
export type * from './curve-trace.ts';
export { curveSpanTree, replayCurveTrace, spanIdOf } from './curve-trace.ts';

export interface CurveTessellation {
  /** Parameters of the polyline's vertices, strictly increasing from exactly 0 to exactly 1. */
  params: Float64Array;
  /** The vertices C(params[i]), `dimension` numbers each; the first and last are the end control points exactly. */
  points: Float64Array;
  dimension: CurveDimension;
  /** Number of segments (params.length - 1). */
  segments: number;
  /** True when a span at maxDepth still wanted to split: somewhere the rules' promise may not hold. */
  maxDepthReached: boolean;
  /** True when the output hit maxSegments and spans were left unsplit. */
  capped: boolean;
  /** The depth of the deepest output span. */
  deepestDepth: number;
}

/** What a rule measured, written into buffers made once per tessellation (read by the trace). */
interface RuleProbe {
  count: number;
  tParams: Float64Array;
  curvePoints: Float64Array[];
  chordPoints: Float64Array[];
  distances: Float64Array;
  vectors: Float64Array[];
  hull: Float64Array;
}

/** Grows by doubling; one copy at the end. */
class PolylineBuilder {
  params = new Float64Array(64);
  points: Float64Array;
  count = 0;
  constructor(readonly dimension: number) {
    this.points = new Float64Array(64 * dimension);
  }
  push(t: number, p: Float64Array): void {
    if (this.count === this.params.length) {
      const params = new Float64Array(this.count * 2);
      params.set(this.params);
      this.params = params;
      const points = new Float64Array(this.count * 2 * this.dimension);
      points.set(this.points);
      this.points = points;
    }
    this.params[this.count] = t;
    const base = this.count * this.dimension;
    for (let k = 0; k < this.dimension; k++) this.points[base + k] = p[k]!;
    this.count++;
  }
}

function copyPoint(p: Float64Array, dim: number): TracePoint {
  return Array.from(p.subarray(0, dim));
}

/** A set of rules as bits (bit i is SUBDIVISION_RULES[i]): a number, so deciding allocates nothing. */
type RuleSet = number;
const RULE_BIT = Object.fromEntries(SUBDIVISION_RULES.map((rule, i) => [rule, 1 << i])) as Record<
  SubdivisionRule,
  number
>;

function ruleNames(rules: RuleSet): SubdivisionRule[] {
  return SUBDIVISION_RULES.filter((rule) => (rules & RULE_BIT[rule]) !== 0);
}

/**
 * Tessellates a Bezier curve into a polyline by recursive midpoint subdivision. Throws
 * TessInputError for an invalid curve or options ("tolerance must be > 0, got 0").
 * `onEvent`, if given, receives the trace: visit, test (one per rule checked), then split, emit,
 * max-depth or max-segments, in the order the recursion runs.
 */
export function tessellateCurve(
  curve: BezierCurve,
  options: SubdivisionOptions,
  onEvent?: CurveTraceListener,
): CurveTessellation {
  requireValidCurve(curve);
  const settings: ResolvedSubdivision = resolveSubdivisionOptions(options);
  const trace = onEvent ?? null;
  const dim = curve.dimension;
  const n = curve.degree;

  // Buffers, made once: the curve point at each depth's mid-parameter (it must survive the
  // recursion into the left half, to be the right half's p0), and scratch for the rules.
  const midpoints = Array.from({ length: settings.maxDepth + 1 }, () => new Float64Array(dim));
  const vec = (): Float64Array => new Float64Array(dim);
  const probe: RuleProbe = {
    count: 0,
    tParams: new Float64Array(2),
    curvePoints: [vec(), vec()],
    chordPoints: [vec(), vec()],
    distances: new Float64Array(2),
    vectors: [vec(), vec()],
    hull: new Float64Array((n + 1) * dim),
  };
  const scratchPoint = vec();

  const output = new PolylineBuilder(dim);
  let leafCount = 1; // spans that will be output if nothing else splits
  let nextId = 1;
  let maxDepthReached = false;
  let capped = false;
  let deepestDepth = 0;

  const start = curve.points.slice(0, dim);
  const end = curve.points.slice(n * dim, (n + 1) * dim);
  output.push(0, start);
  tessellateSpan(0, 1, start, end, 0, 0, null);

  return {
    params: output.params.slice(0, output.count),
    points: output.points.slice(0, output.count * dim),
    dimension: dim,
    segments: output.count - 1,
    maxDepthReached,
    capped,
    deepestDepth,
  };

  /** The lecture's Curve::Tessellate(t0, t1, p0, p1), with rules, caps and a trace. */
  function tessellateSpan(
    t0: number,
    t1: number,
    p0: Float64Array,
    p1: Float64Array,
    depth: number,
    id: number,
    parentId: number | null,
  ): void {
    trace?.({ kind: 'visit', id, parentId, depth, t0, t1, p0: copyPoint(p0, dim), p1: copyPoint(p1, dim) });
    const t05 = 0.5 * (t0 + t1); // mid-parameter
    const c05 = evaluateCurve(curve, t05, midpoints[depth]!); // evaluate the curve at t05

    // Should the chord p0-p1 be split? (minDepth forces it; otherwise any rule that fires)
    const forcedByMinDepth = depth < settings.minDepth;
    const fired = forcedByMinDepth ? 0 : rulesThatFire(t0, t1, t05, p0, p1, c05, depth, id);
    if (forcedByMinDepth || fired !== 0) {
      if (depth >= settings.maxDepth) {
        maxDepthReached = true;
        trace?.({ kind: 'max-depth', spanId: id, depth, rules: ruleNames(fired) });
      } else if (leafCount >= settings.maxSegments) {
        capped = true;
        trace?.({ kind: 'max-segments', spanId: id, depth, rules: ruleNames(fired) });
      } else {
        leafCount++;
        const left = nextId++;
        const right = nextId++;
        // One line per event: the line the source panel highlights.
        // prettier-ignore
        trace?.({ kind: 'split', spanId: id, depth, tMid: t05, pMid: copyPoint(c05, dim), rules: ruleNames(fired), forcedByMinDepth, childIds: [left, right] });
        tessellateSpan(t0, t05, p0, c05, depth + 1, left, id);
        tessellateSpan(t05, t1, c05, p1, depth + 1, right, id);
        return;
      }
    }

    // Good enough (or a cap stopped us): draw the segment p0-p1.
    output.push(t1, p1);
    if (depth > deepestDepth) deepestDepth = depth;
    // One line per event: the line the source panel highlights.
    // prettier-ignore
    trace?.({ kind: 'emit', spanId: id, depth, segmentIndex: output.count - 2, t0, t1, p0: copyPoint(p0, dim), p1: copyPoint(p1, dim) });
  }

  /**
   * Asks each enabled rule whether the span must split and returns the set that fired. Rules are
   * OR-combined, so without a trace the first one that fires ends the questioning; with a trace
   * every rule is asked, so a figure can label each split with all of its reasons.
   */
  function rulesThatFire(
    t0: number,
    t1: number,
    t05: number,
    p0: Float64Array,
    p1: Float64Array,
    c05: Float64Array,
    depth: number,
    spanId: number,
  ): RuleSet {
    let fired: RuleSet = 0;
    for (const rule of settings.rules) {
      const value = measureRule(rule, t0, t1, t05, p0, p1, c05);
      const threshold =
        rule === 'angle' ? settings.maxAngleDeg : rule === 'ratio' ? settings.maxRatio : settings.tolerance;
      const isFired = !(value <= threshold); // a NaN would also split (still bounded by maxDepth)
      if (isFired) fired |= RULE_BIT[rule];
      if (trace !== null) traceTest(rule, value, threshold, isFired, depth, spanId, trace);
      else if (isFired) break;
    }
    return fired;
  }

  /**
   * The quantity a rule compares with its threshold, in the threshold's unit. Distances are
   * converted to pixels at the tested point when the tolerance is in pixels. Records what it
   * looked at in `probe`.
   */
  function measureRule(
    rule: SubdivisionRule,
    t0: number,
    t1: number,
    t05: number,
    p0: Float64Array,
    p1: Float64Array,
    c05: Float64Array,
  ): number {
    const cA = probe.curvePoints[0]!;
    const cB = probe.curvePoints[1]!;
    const hA = probe.chordPoints[0]!;
    const hB = probe.chordPoints[1]!;
    const vA = probe.vectors[0]!;
    const vB = probe.vectors[1]!;
    switch (rule) {
      case 'midpoint': {
        // |C(tm) - (p0 + p1) / 2|, the lecture's test
        probe.count = 1;
        probe.tParams[0] = t05;
        cA.set(c05);
        chordPointAt(p0, p1, 0.5, dim, hA);
        probe.distances[0] = distanceBetween(c05, hA, dim);
        return inToleranceUnits(settings, probe.distances[0], c05);
      }
      case 'quarter': {
        // the same distance at 1/4 and 3/4 of the span; the worse one counts
        probe.count = 2;
        let worst = 0;
        for (let j = 0; j < 2; j++) {
          const u = j === 0 ? 0.25 : 0.75;
          const c = j === 0 ? cA : cB;
          const h = j === 0 ? hA : hB;
          const t = t0 + (t1 - t0) * u;
          probe.tParams[j] = t;
          evaluateCurve(curve, t, c);
          chordPointAt(p0, p1, u, dim, h);
          probe.distances[j] = chordDeviationAt(p0, p1, u, c, dim);
          worst = Math.max(worst, inToleranceUnits(settings, probe.distances[j]!, c));
        }
        return worst;
      }
      case 'angle': {
        // angle between the directions the curve leaves p0 and arrives at p1
        probe.count = 2;
        probe.tParams[0] = t0;
        probe.tParams[1] = t1;
        cA.set(p0);
        cB.set(p1);
        curveTangentAt(curve, t0, 1, vA);
        curveTangentAt(curve, t1, -1, vB);
        return tangentAngleDeg(vA, vB, dim);
      }
      case 'curvature': {
        // the circle of curvature at tm, drawn over the chord, bulges kappa L^2 / 8
        probe.count = 1;
        probe.tParams[0] = t05;
        cA.set(c05);
        evaluateCurveDerivatives(curve, t05, scratchPoint, vA, vB);
        const kappa = curvatureFromDerivatives(vA, vB, dim);
        return inToleranceUnits(settings, sagittaFromCurvature(kappa, distanceBetween(p0, p1, dim)), c05);
      }
      case 'ratio': {
        // midpoint distance per unit of chord length (no unit: the same at any scale or distance)
        probe.count = 1;
        probe.tParams[0] = t05;
        cA.set(c05);
        chordPointAt(p0, p1, 0.5, dim, hA);
        probe.distances[0] = distanceBetween(c05, hA, dim);
        return midpointRatio(probe.distances[0], distanceBetween(p0, p1, dim));
      }
      case 'bound': {
        // certified: the span's own Bezier piece stays within n (n - 1) / 8 max |second difference|
        // of its chord; in pixels, that distance is counted at the hull point nearest the camera
        probe.count = 2;
        probe.tParams[0] = t0;
        probe.tParams[1] = t1;
        cA.set(p0);
        cB.set(p1);
        subCurvePointsInto(curve, t0, t1, probe.hull);
        const bound = bezierChordDeviationBound(n, maxSecondDifferenceOf(probe.hull, dim, n));
        return inToleranceUnits(settings, bound, nearestHullPoint());
      }
    }
  }

  /** The bound rule's tested point: the hull point of least view depth (any one in world units). */
  function nearestHullPoint(): Float64Array {
    const camera = settings.camera;
    let best = 0;
    if (camera !== null) {
      let bestDepth = Infinity;
      const hull = probe.hull;
      for (let i = 0; i <= n; i++) {
        const depth = viewDepthXYZ(camera, hull[i * dim]!, hull[i * dim + 1]!, dim === 3 ? hull[i * dim + 2]! : 0);
        if (depth < bestDepth) {
          bestDepth = depth;
          best = i;
        }
      }
    }
    for (let k = 0; k < dim; k++) scratchPoint[k] = probe.hull[best * dim + k]!;
    return scratchPoint;
  }

  /** Builds the test event from the probe (only called when tracing). */
  function traceTest(
    rule: SubdivisionRule,
    value: number,
    threshold: number,
    fired: boolean,
    depth: number,
    spanId: number,
    listener: CurveTraceListener,
  ): void {
    const count = probe.count;
    const curvePoints = probe.curvePoints.slice(0, count).map((p) => copyPoint(p, dim));
    const hasChord = rule === 'midpoint' || rule === 'quarter' || rule === 'ratio';
    const usesTolerance = rule === 'midpoint' || rule === 'quarter' || rule === 'curvature' || rule === 'bound';
    const unit = rule === 'angle' ? 'degrees' : rule === 'ratio' ? 'ratio' : settings.unit;
    const hull: TracePoint[] = [];
    if (rule === 'bound') {
      for (let i = 0; i <= n; i++) hull.push(Array.from(probe.hull.subarray(i * dim, (i + 1) * dim)));
    }
    // One line per event: the line the source panel highlights.
    // prettier-ignore
    listener({ kind: 'test', spanId, depth, rule,
      tParams: Array.from(probe.tParams.subarray(0, count)),
      curvePoints,
      chordPoints: hasChord ? probe.chordPoints.slice(0, count).map((p) => copyPoint(p, dim)) : [],
      distances: hasChord ? Array.from(probe.distances.subarray(0, count)) : [],
      vectors: rule === 'angle' || rule === 'curvature' ? probe.vectors.map((v) => copyPoint(v, dim)) : [],
      hull,
      value,
      threshold,
      unit,
      toleranceRadii: usesTolerance ? curvePoints.map((p) => toleranceRadiusAt(settings, p)) : [],
      fired,
      });
  }
}
