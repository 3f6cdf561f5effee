/**
 * The trace of tessellateCurve: plain, serializable events a figure replays (span visited, rule
 * tested with its points, distances and verdict, split, segment emitted, a cap reached), and
 * replayCurveTrace, which rebuilds the polyline from them.
 *
 * Span ids form a binary tree: the root span [0, 1] is 0; a split event names its two children.
 * Points are copies as plain arrays of `dimension` numbers.
 */
import type { SubdivisionRule } from '../core/subdivision-rules.ts';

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
  CurveVisitEvent | CurveTestEvent | CurveSplitEvent | CurveEmitEvent | CurveMaxDepthEvent | CurveMaxSegmentsEvent;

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

/** The span an event belongs to (a visit's own id, every other event's spanId). */
export function spanIdOf(event: CurveTraceEvent): number {
  return event.kind === 'visit' ? event.id : event.spanId;
}

/** One node of the recursion tree, for a tree panel. */
export interface CurveSpanNode {
  id: number;
  parentId: number | null;
  depth: number;
  t0: number;
  t1: number;
  /** [left, right] after a split, else null. */
  childIds: [number, number] | null;
  /** How the span ended: split, emitted as a segment, emitted because a cap stopped it. */
  outcome: 'split' | 'emit' | 'max-depth' | 'max-segments';
  /** The rules that fired (empty for a span that was good enough, or split by minDepth). */
  rules: SubdivisionRule[];
  /** Index in the event list of the span's visit event and of its last event. */
  firstEvent: number;
  lastEvent: number;
}

/** The recursion tree of a trace, indexed by span id (ids are 0..count-1). */
export function curveSpanTree(events: readonly CurveTraceEvent[]): CurveSpanNode[] {
  const nodes: CurveSpanNode[] = [];
  events.forEach((e, index) => {
    if (e.kind === 'visit') {
      nodes[e.id] = {
        id: e.id,
        parentId: e.parentId,
        depth: e.depth,
        t0: e.t0,
        t1: e.t1,
        childIds: null,
        outcome: 'emit',
        rules: [],
        firstEvent: index,
        lastEvent: index,
      };
      return;
    }
    const node = nodes[e.spanId];
    if (node === undefined)
      throw new Error(`curveSpanTree: event ${index} refers to span ${e.spanId} before its visit`);
    node.lastEvent = index;
    if (e.kind === 'split') {
      node.outcome = 'split';
      node.childIds = e.childIds;
      node.rules = e.rules;
    } else if (e.kind === 'max-depth' || e.kind === 'max-segments') {
      node.outcome = e.kind;
      node.rules = e.rules;
    }
  });
  return nodes;
}
