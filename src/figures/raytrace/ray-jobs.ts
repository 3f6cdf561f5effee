/**
 * The ray tracing figure's jobs, run in its worker (ray-worker.ts) and testable in Node: build a
 * tracer with the core (src/tess/ray-strategies.ts), trace the image a few rows at a time, shade
 * the rows and post them as they are done, with the tracer's own counters.
 *
 * Shading: one light near the eye, both sides lit (the teapot is open); a miss is white, so the
 * picture reads on a projector. Side maps: pre-tessellation shows box tests per ray, direct shows
 * Newton steps per ray (both on the viridis ramp of colour-ramps.ts, light = little), lazy sends
 * its box tree's frontier instead.
 */
import { type Camera, makeCamera } from '../../tess/core/camera.ts';
import { TessInputError } from '../../tess/core/errors.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import {
  type PixelHits,
  type RayStrategy,
  type RayTracer,
  createPixelHits,
  traceImageRows,
} from '../../tess/raytrace/ray.ts';
import { LazyTracer } from '../../tess/raytrace/ray-lazy.ts';
import { createRayTracer } from '../../tess/raytrace/ray-strategies.ts';
import { shadeRows } from '../../tess/raytrace/ray-shading.ts';
import { SEQUENTIAL_HEX } from '../../view/colour-ramps.ts';
import {
  BOX_TESTS_RAMP_MAX,
  type CompareRequest,
  type ErrorStats,
  GAP_RAMP_MAX_PX,
  NEWTON_RAMP_MAX,
  type RayRequest,
  type RayResponse,
  type RayStats,
  type RowsResponse,
  SURFACE_JUMP_TOLERANCES,
  type TraceRequest,
} from './ray-protocol.ts';

export type Post = (message: RayResponse, transfer?: Transferable[]) => void;

/** Colour of pixels that one image covers and the other does not (Okabe–Ito vermillion). */
const COVERAGE_RGB = [0xd5, 0x5e, 0x00] as const;

export function runRayJob(request: RayRequest, post: Post): void {
  try {
    if (request.kind === 'trace') runTrace(request, post);
    else runCompare(request, post);
    post({ kind: 'done', id: request.id, final: true });
  } catch (error) {
    const message = error instanceof TessInputError ? error.message : `ray tracing failed: ${String(error)}`;
    post({ kind: 'failed', id: request.id, final: true, message });
  }
}

function runTrace(request: TraceRequest, post: Post): void {
  const { width, height, strategy } = request;
  const camera = makeCamera({ ...request.camera, heightPx: height });
  const started = performance.now();
  const tracer = createRayTracer(strategy, getModel('teapot').patches, {
    tolerance: request.tolerance,
    ...(request.nodeBudget > 0 ? { nodeBudget: request.nodeBudget } : {}),
  });
  const setupMs = performance.now() - started;
  const rows = { start: request.rowStart, step: request.rowStep };
  traceProgressively(tracer, camera, createPixelHits(width, height), rows, 0, setupMs, request.id, post, true);
}

function runCompare(request: CompareRequest, post: Post): void {
  const { width, height } = request;
  const camera = makeCamera({ ...request.camera, heightPx: height });
  const patches = getModel('teapot').patches;
  const [pre, lazy, direct] = (['pretessellate', 'lazy', 'direct'] as const).map((strategy: RayStrategy, panel) => {
    const started = performance.now();
    const tracer = createRayTracer(strategy, patches, { tolerance: request.tolerance });
    const hits = createPixelHits(width, height);
    const rows = { start: 0, step: 1 };
    traceProgressively(tracer, camera, hits, rows, panel, performance.now() - started, request.id, post, false);
    return hits;
  }) as [PixelHits, PixelHits, PixelHits];
  const coarse = createRayTracer('pretessellate', patches, {
    tolerance: request.tolerance,
    uniformSegments: request.coarseSegments,
  });
  const coarseHits = createPixelHits(width, height);
  traceImageRows(coarse, camera, coarseHits, 0, height);
  const image = new Uint8Array(width * height * 4);
  const error = gapImage(coarseHits, direct, camera, image);
  error.coarseSegments = request.coarseSegments;
  error.coarseTriangles = coarse.retainedTriangles();
  const jump = SURFACE_JUMP_TOLERANCES * request.tolerance;
  [error.preVsDirect, error.preBehindDirect] = hitDisagreements(pre, direct, jump);
  [error.lazyVsDirect, error.lazyBehindDirect] = hitDisagreements(lazy, direct, jump);
  post(rowsMessage(request.id, 3, 0, height, 1, image, null, null, error, null), [image.buffer]);
}

/** Traces this worker's rows in chunks sized to take about CHUNK_MS each, posting every chunk. */
const CHUNK_MS = 60;

function traceProgressively(
  tracer: RayTracer,
  camera: Camera,
  hits: PixelHits,
  rows: { start: number; step: number },
  panel: number,
  setupMs: number,
  id: number,
  post: Post,
  withSide: boolean,
): void {
  const { width, height } = hits;
  const rowBytes = width * 4;
  let chunk = 1,
    traceMs = 0,
    done = 0;
  for (let row = rows.start; row < height;) {
    // The chunk's rows: row, row + step, … (n of them).
    const n = Math.min(chunk, Math.ceil((height - row) / rows.step));
    const t0 = performance.now();
    for (let k = 0; k < n; k++) traceImageRows(tracer, camera, hits, row + k * rows.step, row + k * rows.step + 1);
    const spent = performance.now() - t0;
    traceMs += spent;
    done += n;
    const image = new Uint8Array(n * rowBytes);
    const side = withSide && tracer.strategy !== 'lazy' ? new Uint8Array(image.length) : null;
    for (let k = 0; k < n; k++) {
      const y = row + k * rows.step;
      shadeRows(hits, camera, y, y + 1, image.subarray(k * rowBytes, (k + 1) * rowBytes));
      if (side) workRows(hits, tracer.strategy, y, y + 1, side.subarray(k * rowBytes, (k + 1) * rowBytes));
    }
    const end = row + (n - 1) * rows.step + 1;
    const frontier = withSide && tracer instanceof LazyTracer ? tracer.frontier().rects : null;
    const stats = statsOf(tracer, setupMs, traceMs, done);
    const transfer: Transferable[] = [image.buffer];
    if (side) transfer.push(side.buffer);
    if (frontier) transfer.push(frontier.buffer);
    post(rowsMessage(id, panel, row, end, rows.step, image, side, stats, null, frontier), transfer);
    // Next chunk: about CHUNK_MS of work.
    const perRow = spent / n;
    chunk = Math.max(1, Math.min(32, Math.round(CHUNK_MS / Math.max(perRow, 0.1))));
    row += n * rows.step;
  }
}

function rowsMessage(
  id: number,
  panel: number,
  rowStart: number,
  rowEnd: number,
  rowStep: number,
  image: Uint8Array,
  side: Uint8Array | null,
  stats: RayStats | null,
  error: ErrorStats | null,
  frontier: Float32Array | null,
): RowsResponse {
  return { kind: 'rows', id, final: false, panel, rowStart, rowEnd, rowStep, image, side, stats, error, frontier };
}

export function statsOf(tracer: RayTracer, setupMs: number, traceMs: number, rowsDone: number): RayStats {
  const c = tracer.counters;
  const lazy = tracer instanceof LazyTracer ? tracer : null;
  return {
    ...c,
    strategy: tracer.strategy,
    retainedNodes: tracer.retainedNodes(),
    retainedTriangles: tracer.retainedTriangles(),
    retainedBytes: tracer.retainedBytes(),
    budgetOverruns: lazy?.budgetOverruns ?? 0,
    peakNodes: lazy?.peakNodes ?? tracer.retainedNodes(),
    setupMs,
    traceMs,
    rowsDone,
    workers: 1,
  };
}

/** Work per ray as a ramp: box tests (log scale) for pre-tessellation, Newton steps for direct; white for a ray that hit nothing and did no work. */
export function workRows(hits: PixelHits, strategy: RayStrategy, row0: number, row1: number, out: Uint8Array): void {
  const { width } = hits;
  for (let py = row0; py < row1; py++) {
    for (let px = 0; px < width; px++) {
      const k = py * width + px;
      const o = ((py - row0) * width + px) * 4;
      const amount =
        strategy === 'direct'
          ? hits.newtonSteps[k]! / NEWTON_RAMP_MAX
          : Math.log2(1 + hits.boxTests[k]!) / Math.log2(1 + BOX_TESTS_RAMP_MAX);
      const none = strategy === 'direct' ? hits.newtonSteps[k] === 0 : hits.boxTests[k]! <= 1;
      if (none) {
        out[o] = out[o + 1] = out[o + 2] = 255;
      } else {
        rampRgb(amount, out, o);
      }
      out[o + 3] = 255;
    }
  }
}

/** viridis (SEQUENTIAL_HEX, sRGB) at amount u in [0, 1] from its yellow end, as colour-ramps.ts spans it. */
export function rampRgb(u: number, out: Uint8Array, offset: number): void {
  const amount = Math.min(1, Math.max(0, Number.isFinite(u) ? u : 1));
  const x = (1 - 0.8 * amount) * (SEQUENTIAL_HEX.length - 1);
  const k = Math.min(SEQUENTIAL_HEX.length - 2, Math.floor(x));
  const f = x - k;
  const a = SEQUENTIAL_HEX[k]!,
    b = SEQUENTIAL_HEX[k + 1]!;
  for (let c = 0; c < 3; c++) {
    const shift = 16 - 8 * c;
    const ca = (a >> shift) & 255,
      cb = (b >> shift) & 255;
    out[offset + c] = Math.round(ca + (cb - ca) * f);
  }
}

/**
 * The coarse image against the direct one: where both hit, the gap between the hits along the ray
 * in pixels at that depth (ramp up to GAP_RAMP_MAX_PX); where only one hits, vermillion.
 */
export function gapImage(coarse: PixelHits, direct: PixelHits, camera: Camera, out: Uint8Array): ErrorStats {
  const { width, height } = direct;
  if (coarse.width !== width || coarse.height !== height) throw new Error('gapImage: images of different sizes');
  let maxGapPx = 0,
    sumGapPx = 0,
    both = 0,
    coverageDifferences = 0;
  const tanHalf = Math.tan((camera.fovYDeg * Math.PI) / 360);
  const focalPx = height / 2 / tanHalf;
  for (let k = 0; k < width * height; k++) {
    const o = k * 4;
    out[o + 3] = 255;
    const a = coarse.distance[k]!,
      b = direct.distance[k]!;
    const hitA = a !== Infinity,
      hitB = b !== Infinity;
    if (!hitA && !hitB) {
      out[o] = out[o + 1] = out[o + 2] = 255;
    } else if (hitA !== hitB) {
      coverageDifferences++;
      out[o] = COVERAGE_RGB[0];
      out[o + 1] = COVERAGE_RGB[1];
      out[o + 2] = COVERAGE_RGB[2];
    } else {
      // Distance along a unit camera ray → depth along the view axis: divide by the ray's slant.
      const px = k % width,
        py = Math.floor(k / width);
      const sx = ((2 * (px + 0.5)) / width - 1) * tanHalf * (width / height);
      const sy = (1 - (2 * (py + 0.5)) / height) * tanHalf;
      const depth = b / Math.hypot(1, sx, sy);
      const gapPx = (Math.abs(a - b) / depth) * focalPx;
      maxGapPx = Math.max(maxGapPx, gapPx);
      sumGapPx += gapPx;
      both++;
      rampRgb(gapPx / GAP_RAMP_MAX_PX, out, o);
    }
  }
  return {
    coarseSegments: 0,
    coarseTriangles: 0,
    maxGapPx,
    meanGapPx: both ? sumGapPx / both : 0,
    coverageDifferences,
    rampMaxPx: GAP_RAMP_MAX_PX,
    preVsDirect: 0,
    lazyVsDirect: 0,
    preBehindDirect: 0,
    lazyBehindDirect: 0,
  };
}

/**
 * Where two images of the same view disagree, per pixel: [hit by one and missed by the other,
 * hit by both at distances more than `jump` apart (one saw another surface)].
 */
export function hitDisagreements(a: PixelHits, b: PixelHits, jump: number): [coverage: number, jumps: number] {
  let coverage = 0,
    jumps = 0;
  for (let k = 0; k < a.distance.length; k++) {
    const da = a.distance[k]!,
      db = b.distance[k]!;
    const hitA = da !== Infinity,
      hitB = db !== Infinity;
    if (hitA !== hitB) coverage++;
    else if (hitA && Math.abs(da - db) > jump) jumps++;
  }
  return [coverage, jumps];
}
