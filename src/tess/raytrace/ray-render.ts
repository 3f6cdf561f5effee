/**
 * One share of a traced image, for a single thread or one of several workers: build the tracer,
 * trace every rowStep-th row from rowStart, and say what it cost (the tracer's counters, the most
 * bytes and nodes it held, the times). Plain data in and out, so a worker can run it as it is.
 */
import { type CameraSpec, makeCamera } from '../core/camera.ts';
import type { BezierPatch } from '../patches/bezier-patch.ts';
import { type PixelHits, type RayCounters, type RayStrategy, createPixelHits, traceImageRows } from './ray.ts';
import { LAZY_NODE_BYTES, LazyTracer } from './ray-lazy.ts';
import { PretessellatedTracer } from './ray-pretessellated.ts';
import { createRayTracer } from './ray-strategies.ts';

export interface RenderShareJob {
  strategy: RayStrategy;
  patches: readonly BezierPatch[];
  tolerance: number;
  /** Lazy only: most live nodes. */
  nodeBudget?: number;
  /** The camera; its heightPx is the image height. */
  camera: CameraSpec;
  width: number;
  rowStart: number;
  rowStep: number;
}

export interface RenderShare {
  /** The whole image's size; only this share's rows are filled. */
  hits: PixelHits;
  counters: RayCounters;
  /** Most bytes and nodes the tracer held at once (lazy: its peak live nodes). */
  peakBytes: number;
  peakNodes: number;
  /** Lazy: rays that needed more live nodes than the budget. */
  budgetOverruns: number;
  setupMs: number;
  /** Pre-tessellation: the BVH's part of setupMs (0 otherwise). */
  bvhMs: number;
  traceMs: number;
}

export function renderShare(job: RenderShareJob): RenderShare {
  const camera = makeCamera(job.camera);
  const height = job.camera.heightPx;
  const hits = createPixelHits(job.width, height);
  const started = performance.now();
  const tracer = createRayTracer(job.strategy, job.patches, {
    tolerance: job.tolerance,
    ...(job.nodeBudget === undefined ? {} : { nodeBudget: job.nodeBudget }),
  });
  const setupMs = performance.now() - started;
  let peakBytes = tracer.retainedBytes(),
    peakNodes = tracer.retainedNodes();
  const traceStarted = performance.now();
  for (let row = job.rowStart; row < height; row += job.rowStep) {
    traceImageRows(tracer, camera, hits, row, row + 1);
    peakBytes = Math.max(peakBytes, tracer.retainedBytes());
    peakNodes = Math.max(peakNodes, tracer.retainedNodes());
  }
  const traceMs = performance.now() - traceStarted;
  const lazy = tracer instanceof LazyTracer ? tracer : null;
  if (lazy) {
    // Within a row the live nodes may have peaked higher than between rows.
    peakNodes = Math.max(peakNodes, lazy.peakNodes);
    peakBytes = Math.max(peakBytes, lazy.peakNodes * LAZY_NODE_BYTES);
  }
  return {
    hits,
    counters: { ...tracer.counters },
    peakBytes,
    peakNodes,
    budgetOverruns: lazy?.budgetOverruns ?? 0,
    setupMs,
    bvhMs: tracer instanceof PretessellatedTracer ? tracer.bvhMs : 0,
    traceMs,
  };
}

/** Copies the rows of `share` (every rowStep-th from rowStart) into `image`. */
export function mergeShareRows(image: PixelHits, share: PixelHits, rowStart: number, rowStep: number): void {
  const { width, height } = image;
  for (let row = rowStart; row < height; row += rowStep) {
    const a = row * width,
      b = a + width;
    image.distance.set(share.distance.subarray(a, b), a);
    image.s.set(share.s.subarray(a, b), a);
    image.t.set(share.t.subarray(a, b), a);
    image.patch.set(share.patch.subarray(a, b), a);
    image.normal.set(share.normal.subarray(a * 3, b * 3), a * 3);
    image.newtonSteps.set(share.newtonSteps.subarray(a, b), a);
    image.boxTests.set(share.boxTests.subarray(a, b), a);
  }
}
