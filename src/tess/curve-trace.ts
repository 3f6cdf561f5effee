/**
 * The trace of tessellateCurve: plain, serializable events a figure replays (span visited, rule
 * tested with its points, distances and verdict, split, segment emitted, a cap reached), and
 * replayCurveTrace, which rebuilds the polyline from them.
 *
 * Span ids form a binary tree: the root span [0, 1] is 0; a split event names its two children.
 * Points are copies as plain arrays of `dimension` numbers.
 */
import type { SubdivisionRule } from './subdivision-rules.ts';

/** A point as a plain array (events are copies; the algorithm reuses its buffers). */
export type TracePoint = number[];

/** The recursion entered the span [t0, t1]. Span ids form a binary tree: root 0, children from `split`. */
export interface CurveVisitEvent {
  kind: 'visit';
  id: number;
  parentId: number | null;
  depth: number;
  t0: number;
  t1: number;
  p0: TracePoint;
  p1: TracePoint;
}

/** One rule looked at the span. `fired` means it asks for a split. */
export interface CurveTestEvent {
  kind: 'test';
  spanId: number;
  depth: number;
  rule: SubdivisionRule;
  /** Where the rule looked: midpoint, ratio, curvature [tm]; quarter [t at 1/4, t at 3/4]; angle, bound [t0, t1]. */
  tParams: number[];
  /** C at tParams. */
  curvePoints: TracePoint[];
  /** The chord's points at the same fractions of the span (midpoint, quarter, ratio); [] for the others. */
  chordPoints: TracePoint[];
  /** World distances |curve point - chord point| (midpoint, quarter, ratio); [] for the others. */
  distances: number[];
  /** angle: the tangents at t0 and t1; curvature: C'(tm) and C''(tm); [] for the others. */
  vectors: TracePoint[];
  /** bound: the control points of the span's own Bezier piece (its hull); [] for the others. */
  hull: TracePoint[];
  /** The measured quantity compared with the threshold, in `unit`. */
  value: number;
  threshold: number;
  unit: 'world' | 'pixels' | 'degrees' | 'ratio';
  /** World radius of the tolerance circle at each curve point (tolerance rules; [] for angle and ratio). */
  toleranceRadii: number[];
  fired: boolean;
}

/** The span splits at tMid into the children childIds = [left on [t0, tMid], right on [tMid, t1]]. */
export interface CurveSplitEvent {
  kind: 'split';
  spanId: number;
  depth: number;
  tMid: number;
  pMid: TracePoint;
  /** The rules that fired (empty when the split was forced by minDepth). */
  rules: SubdivisionRule[];
  forcedByMinDepth: boolean;
  childIds: [number, number];
}

/** The chord p0-p1 of the span becomes output segment number segmentIndex. */
export interface CurveEmitEvent {
  kind: 'emit';
  spanId: number;
  depth: number;
  segmentIndex: number;
  t0: number;
  t1: number;
  p0: TracePoint;
  p1: TracePoint;
}

/** The rules asked for a split but the span is at maxDepth; it is emitted as it stands. */
export interface CurveMaxDepthEvent {
  kind: 'max-depth';
  spanId: number;
  depth: number;
  rules: SubdivisionRule[];
}

/** The rules asked for a split but the output already has maxSegments segments; emitted as it stands. */
export interface CurveMaxSegmentsEvent {
  kind: 'max-segments';
  spanId: number;
  depth: number;
  rules: SubdivisionRule[];
}

export type CurveTraceEvent =
  | CurveVisitEvent
  | CurveTestEvent
  | CurveSplitEvent
  | CurveEmitEvent
  | CurveMaxDepthEvent
  | CurveMaxSegmentsEvent;

export type CurveTraceListener = (event: CurveTraceEvent) => void;

/**
 * Rebuilds the polyline from a trace's emit events (they arrive left to right), so a figure or
 * a test can check that the animation shows exactly what tessellateCurve returned.
 */
export function replayCurveTrace(events: readonly CurveTraceEvent[]): {
  params: Float64Array;
  points: Float64Array;
  dimension: number;
  segments: number;
} {
  const emits = events.filter((e): e is CurveEmitEvent => e.kind === 'emit');
  const first = emits[0];
  if (first === undefined) throw new Error('replayCurveTrace: the trace has no emit events');
  const dimension = first.p0.length;
  const params = new Float64Array(emits.length + 1);
  const points = new Float64Array((emits.length + 1) * dimension);
  params[0] = first.t0;
  points.set(first.p0, 0);
  emits.forEach((e, i) => {
    params[i + 1] = e.t1;
    points.set(e.p1, (i + 1) * dimension);
  });
  return { params, points, dimension, segments: emits.length };
}
