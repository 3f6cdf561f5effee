/**
 * The messages between the displacement lesson's figure (displacement-mapping.ts) and its worker
 * (displacement-worker.ts), and the packed form of the splitter's trace. Plain data only: it all
 * survives structured cloning, and the big typed arrays travel as transferables.
 *
 * A request carries everything the job needs (the patch, the heights, the rule), so the worker keeps
 * no state that matters and can be terminated at any moment: that is how a newer state, Cancel or
 * leaving the step stops an older job.
 */
import type { AdaptiveEvent, MipmapQueryEvent, SplitDecision } from '../../tess/surfaces/adaptive-events.ts';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import type { DisplacementRule } from '../../tess/displacement/displaced-tessellation.ts';
import type { HeightMap } from '../../tess/displacement/height-map.ts';
import type { Mesh } from '../../tess/core/mesh.ts';
import type { ProceduralHeightName } from '../../tess/displacement/procedural-maps.ts';

/** A procedural map by name (the worker rasterises it), or the student's decoded image. */
export type HeightSource =
  { kind: 'procedural'; name: ProceduralHeightName } | { kind: 'image'; name: string; map: HeightMap };

export interface DisplacementJobRequest {
  kind: 'displace';
  id: number;
  patch: BezierPatch;
  source: HeightSource;
  /** Off: the bare patch under the midpoint rule. */
  displace: boolean;
  amplitude: number;
  rule: DisplacementRule;
  tolerance: number;
  /** Record the splitter's trace (the trace view replays it). */
  trace: boolean;
  /** Triangles the page's renderer may draw (view/draw-limit.ts); a bigger mesh gets a stand-in to draw. */
  drawLimit: number;
}

export type DisplacementJobStage = 'tessellating' | 'measuring';

/** Sent while the job runs: which stage, and how far the measurement is (NaN: not known). */
export interface DisplacementProgress {
  kind: 'progress';
  id: number;
  final: false;
  stage: DisplacementJobStage;
  fraction: number;
}

export interface DisplacementJobResult {
  kind: 'result';
  id: number;
  final: true;
  /** The displaced mesh, normals recomputed from the displaced surface. */
  mesh: Mesh;
  /** Per vertex, the base patch's normal at its (s, t): what lighting has without recomputing. */
  carriedOverNormals: Float32Array;
  /** When the mesh has more triangles than drawLimit: the corners of the stand-in to draw (display-decimation.ts). */
  drawnCorners: Uint32Array | null;
  /** Largest measured distance from the mesh to the displaced surface, and where (s, t, patch). */
  error: number;
  worstS: number;
  worstT: number;
  worstPatch: number;
  /** The accepted rectangles as (s0, s1, t0, t1) quadruples. */
  leafRects: Float64Array;
  /** The trace, packed (packTrace); empty unless requested. */
  trace: Float64Array;
  /** Worker time of the two stages. */
  tessellateMs: number;
  measureMs: number;
}

export interface DisplacementJobFailed {
  kind: 'failed';
  id: number;
  final: true;
  message: string;
}

export type DisplacementJobResponse = DisplacementProgress | DisplacementJobResult | DisplacementJobFailed;

// ---------------------------------------------------------------------------------------------
// The trace, one row of numbers per visited rectangle: the visit, what the mipmap said, the verdict.

/** One visited rectangle as the trace view shows it. */
export interface TraceVisit {
  s0: number;
  s1: number;
  t0: number;
  t1: number;
  depth: number;
  patchIndex: number;
  /** null: the rectangle was visited but the trace ends before its verdict. */
  decision: SplitDecision | null;
  /** The mipmap rule's height range read, or null for the rules that do not read the map. */
  query: Pick<
    MipmapQueryEvent,
    'level' | 'i0' | 'i1' | 'j0' | 'j1' | 'exact' | 'minHeight' | 'maxHeight' | 'bound' | 'tolerance'
  > | null;
}

const DECISIONS: readonly SplitDecision[] = ['accept', 'split-s', 'split-t', 'split-both'];
/** s0 s1 t0 t1 depth patch decision | hasQuery level i0 i1 j0 j1 exact min max bound tolerance */
const VISIT_STRIDE = 18;
const NO_DECISION = -1;

/** The visits of an adaptive trace, packed VISIT_STRIDE numbers each (a transferable, not 3 objects per visit). */
export function packTrace(events: readonly AdaptiveEvent[]): Float64Array {
  let visits = 0;
  for (const e of events) if (e.kind === 'visit') visits++;
  const out = new Float64Array(visits * VISIT_STRIDE);
  let o = -VISIT_STRIDE;
  for (const e of events) {
    if (e.kind === 'visit') {
      o += VISIT_STRIDE;
      out.set([e.s0, e.s1, e.t0, e.t1, e.depth, e.patchIndex, NO_DECISION], o);
    } else if (o < 0) {
      continue; // nothing before the first visit belongs to a rectangle
    } else if (e.kind === 'decision') {
      out[o + 6] = DECISIONS.indexOf(e.decision);
    } else if (e.kind === 'mipmap-query') {
      out.set(
        [1, e.level, e.i0, e.i1, e.j0, e.j1, e.exact ? 1 : 0, e.minHeight, e.maxHeight, e.bound, e.tolerance],
        o + 7,
      );
    }
  }
  return out;
}

export function traceLength(trace: Float64Array): number {
  return trace.length / VISIT_STRIDE;
}

/** The verdict on visit k without unpacking the rest (the trace view scans all visits up to the frame). */
export function traceDecisionAt(trace: Float64Array, k: number): SplitDecision | null {
  return DECISIONS[trace[k * VISIT_STRIDE + 6]!] ?? null;
}

export function traceVisitAt(trace: Float64Array, k: number): TraceVisit {
  const o = k * VISIT_STRIDE;
  const v = (i: number) => trace[o + i]!;
  return {
    s0: v(0),
    s1: v(1),
    t0: v(2),
    t1: v(3),
    depth: v(4),
    patchIndex: v(5),
    decision: traceDecisionAt(trace, k),
    query:
      v(7) === 1
        ? {
            level: v(8),
            i0: v(9),
            i1: v(10),
            j0: v(11),
            j1: v(12),
            exact: v(13) === 1,
            minHeight: v(14),
            maxHeight: v(15),
            bound: v(16),
            tolerance: v(17),
          }
        : null,
  };
}
