/**
 * The messages between the ray tracing figure (ray-tracing.ts) and its worker (ray-worker.ts).
 * Plain data only; the image rows and the lazy tree's frontier travel as transferables.
 *
 * A request carries everything (strategy, image size, tolerance, budget, camera), so the worker
 * keeps no state between requests and can be terminated at any moment: that is how a newer
 * request, Cancel or leaving the step stops a render (worker-channel.ts).
 *
 * The constants the page and the worker share live here too, so the page's chunk imports no tracer.
 */
import type { CameraSpec } from '../../tess/core/camera.ts';
import type { RayCounters, RayStrategy } from '../../tess/raytrace/ray.ts';

export { MIN_NODE_BUDGET } from '../../tess/raytrace/ray.ts';

/** The teapot (z up) seen from the front right, a little above: the view the lesson and the tests use. */
export const TEAPOT_RAY_VIEW = { eye: [5.0, -5.3, 3.6], target: [0.2, 0, 1.45], up: [0, 0, 1], fovYDeg: 36 } as const;
/** Box tests per ray at which the side map's ramp saturates (a log scale below it). */
export const BOX_TESTS_RAMP_MAX = 400;
/** Newton steps per ray at which the side map's ramp saturates. */
export const NEWTON_RAMP_MAX = 8;
/** Pixels of gap at which the comparison's error ramp saturates. */
export const GAP_RAMP_MAX_PX = 4;

/** Most workers the figure splits one render over (one per core up to this). */
export const MAX_RAY_WORKERS = 4;

export interface TraceRequest {
  kind: 'trace';
  id: number;
  strategy: RayStrategy;
  width: number;
  height: number;
  /** This worker's share of the pool's rows: rowStart, rowStart + rowStep, … (interleaved, so each does similar work). */
  rowStart: number;
  rowStep: number;
  tolerance: number;
  /** Lazy: most live nodes; 0 for no budget. */
  nodeBudget: number;
  camera: CameraSpec;
}

/** The three strategies on the same view, then a coarse uniform pre-tessellation against the direct hits. */
export interface CompareRequest {
  kind: 'compare';
  id: number;
  width: number;
  height: number;
  tolerance: number;
  /** Segments per patch side of the coarse uniform pre-tessellation. */
  coarseSegments: number;
  camera: CameraSpec;
}

export type RayRequest = TraceRequest | CompareRequest;

/** Running totals of one strategy's render: the tracer's own counters, plus what it keeps and the time. */
export interface RayStats extends RayCounters {
  strategy: RayStrategy;
  retainedNodes: number;
  retainedTriangles: number;
  retainedBytes: number;
  /** Lazy with a budget: rays that needed more live nodes than the budget, and the most live at once. */
  budgetOverruns: number;
  peakNodes: number;
  /** Building the tracer (pre-tessellation: tessellating and the BVH) and tracing the rows so far. */
  setupMs: number;
  traceMs: number;
  rowsDone: number;
  /** Workers the render is split over (their counts are summed, their times the slowest one's). */
  workers: number;
}

/** What the coarse-against-direct panel measured. */
export interface ErrorStats {
  coarseSegments: number;
  coarseTriangles: number;
  /** Pixels both hit: the gap between the two hits along the ray, converted to pixels at its depth. */
  maxGapPx: number;
  meanGapPx: number;
  /** Pixels hit by one and not the other (the polygonal silhouette). */
  coverageDifferences: number;
  /** Where the gap ramp saturates. */
  rampMaxPx: number;
  /** Pixels where pre-tessellation and lazy evaluation disagree with direct on hit or miss. */
  preVsDirect: number;
  lazyVsDirect: number;
  /**
   * Pixels where both hit but far apart (more than SURFACE_JUMP_TOLERANCES tolerances along the
   * ray): a ray that went through a gap to a surface behind.
   */
  preBehindDirect: number;
  lazyBehindDirect: number;
}

export const SURFACE_JUMP_TOLERANCES = 10;

/** A few finished rows of one panel (0 for a single render; 0–3 in the comparison). */
export interface RowsResponse {
  kind: 'rows';
  id: number;
  final: false;
  panel: number;
  /** The rows rowStart, rowStart + rowStep, … below rowEnd (rowStep 1: every row of the range). */
  rowStart: number;
  rowEnd: number;
  rowStep: number;
  /** RGBA of those rows, top row first. */
  image: Uint8Array;
  /** RGBA of the same rows of the strategy's side map (box tests or Newton steps per ray), or null. */
  side: Uint8Array | null;
  stats: RayStats | null;
  error: ErrorStats | null;
  /** Lazy: the box tree's frontier now (LazyFrontier.rects), for the (s, t) view. */
  frontier: Float32Array | null;
}

export interface DoneResponse {
  kind: 'done';
  id: number;
  final: true;
}

export interface FailedResponse {
  kind: 'failed';
  id: number;
  final: true;
  message: string;
}

export type RayResponse = RowsResponse | DoneResponse | FailedResponse;
