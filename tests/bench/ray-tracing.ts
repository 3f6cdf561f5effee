/**
 * Ray tracing benchmark (printed, never asserted): the teapot traced through TEAPOT_RAY_VIEW at a
 * small and a larger image by the three strategies at tolerance 0.01, each from a fresh tracer:
 * set-up (pre-tessellation: tessellating and building the BVH), tracing, rays per second with and
 * without the set-up, nodes built and bytes kept, as ratios against pre-tessellation measured in the
 * same run. Times are medians of CPU time; lazy gets a fresh tracer per run, so it always starts empty
 * (nodes built and bytes kept: one image traced by a fresh tracer).
 */
import { makeCamera } from '../../src/tess/core/camera.ts';
import { getModel } from '../../src/tess/patches/models/index.ts';
import { RAY_STRATEGIES, type RayTracer, createPixelHits, traceImageRows } from '../../src/tess/raytrace/ray.ts';
import { createRayTracer } from '../../src/tess/raytrace/ray-strategies.ts';
import { TEAPOT_RAY_VIEW } from '../../src/figures/raytrace/ray-protocol.ts';
import { availableParallelism } from 'node:os';
import { RenderPool } from '../../src/cli/render-command.ts';
import { timeMedian } from './surfaces.ts';

const TOLERANCE = 0.01;
const SIZES: ReadonlyArray<readonly [number, number]> = [
  [32, 24],
  [128, 96],
];

interface Row {
  name: string;
  setupMs: number;
  traceMs: number;
  rays: number;
  nodesBuilt: number;
  bytes: number;
}

/**
 * Rays per second of a 128 × 96 pre-tessellated render on 1, 2 and 4 worker threads: a warm pool
 * (two untimed renders first), wall time, median of 3; each worker builds its own tracer.
 */
async function acrossWorkers(): Promise<void> {
  const patches = getModel('teapot').patches;
  const [width, height] = [128, 96];
  const job = {
    strategy: 'pretessellate' as const,
    patches,
    tolerance: TOLERANCE,
    camera: { ...TEAPOT_RAY_VIEW, heightPx: height },
    width,
  };
  console.log(
    `\nRay tracing across worker threads (${width}×${height}, pre-tessellation; warm pool, wall time, median of 3; ${availableParallelism()} cores here)`,
  );
  let single = 0;
  for (const workers of [1, 2, 4]) {
    const pool = new RenderPool(workers);
    const traces: number[] = [];
    for (let k = 0; k < 5; k++) {
      const run = await pool.render(job);
      if (k >= 2) traces.push(Math.max(...run.shares.map((s) => s.traceMs)));
    }
    await pool.close();
    const traceMs = traces.toSorted((a, b) => a - b)[1]!;
    if (workers === 1) single = traceMs;
    console.log(
      `  ${workers} worker${workers > 1 ? 's' : ' '}: tracing ${traceMs.toFixed(1)} ms = ${((width * height) / traceMs / 1000).toFixed(2)} M rays/s, ${(single / traceMs).toFixed(2)}× one worker`,
    );
  }
}

export default async function benchRayTracing(): Promise<void> {
  await acrossWorkers();
  const patches = getModel('teapot').patches;
  console.log(
    `\nRay tracing the teapot (${patches.length} patches), tolerance ${TOLERANCE}; ratios against pre-tessellation in the same run`,
  );
  const head = [
    'image',
    'strategy',
    'set-up ms',
    'trace ms',
    'rays/s',
    'rays/s incl. set-up',
    'nodes built',
    'KB kept',
    '×pre rays/s',
    '×pre incl. set-up',
    '×pre KB',
  ];
  console.log(head.map((h, k) => h.padStart(k === 1 ? 14 : Math.max(9, h.length))).join(' '));
  for (const [width, height] of SIZES) {
    const camera = makeCamera({ ...TEAPOT_RAY_VIEW, heightPx: height });
    const big = width * height > 4000;
    const rows: Row[] = RAY_STRATEGIES.map((strategy) => {
      let tracer: RayTracer = createRayTracer(strategy, patches, { tolerance: TOLERANCE });
      const setupMs = timeMedian(
        () => void (tracer = createRayTracer(strategy, patches, { tolerance: TOLERANCE })),
        3,
        0,
        1,
      );
      // Lazy must start empty every run, so its (tiny) set-up is inside; the others keep nothing per ray.
      let last = tracer;
      const traceMs = timeMedian(
        () => {
          last = strategy === 'lazy' ? createRayTracer(strategy, patches, { tolerance: TOLERANCE }) : tracer;
          traceImageRows(last, camera, createPixelHits(width, height), 0, height);
        },
        big ? 3 : 7,
        0,
        1,
      );
      // The counts of one image from a fresh tracer (the timed ones may have run several).
      last = createRayTracer(strategy, patches, { tolerance: TOLERANCE });
      traceImageRows(last, camera, createPixelHits(width, height), 0, height);
      return {
        name: strategy,
        setupMs,
        traceMs,
        rays: width * height,
        nodesBuilt: last.counters.nodesBuilt,
        bytes: last.retainedBytes(),
      };
    });
    const pre = rows[0]!;
    const perSecond = (r: Row, withSetup: boolean): number =>
      r.rays / ((r.traceMs + (withSetup ? r.setupMs : 0)) / 1000);
    for (const r of rows) {
      const cells = [
        `${width}×${height}`,
        r.name,
        r.setupMs.toFixed(1),
        r.traceMs.toFixed(1),
        Math.round(perSecond(r, false)),
        Math.round(perSecond(r, true)),
        r.nodesBuilt,
        (r.bytes / 1024).toFixed(1),
        (perSecond(r, false) / perSecond(pre, false)).toFixed(2),
        (perSecond(r, true) / perSecond(pre, true)).toFixed(2),
        (r.bytes / pre.bytes).toFixed(3),
      ];
      console.log(cells.map((c, k) => String(c).padStart(k === 1 ? 14 : Math.max(9, head[k]!.length))).join(' '));
    }
  }
}
