/** Checks and the challenge of the ray tracing lesson: the tracers' own counters on a whole image. */
import { createRayTracer } from '../../tess/raytrace/ray-strategies.ts';
import { createPixelHits, RAY_STRATEGIES, traceImageRows, type RayStrategy } from '../../tess/raytrace/ray.ts';
import { TEAPOT_RAY_VIEW } from './ray-protocol.ts';
import { makeCamera, type Point3 } from '../../tess/core/camera.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import type { ValuesOf } from '../params.ts';
import { formatMeasure as f, type FigureComputations, figureChecks } from '../check-types.ts';
import { RAY_FIGURE_CATALOG } from './ray-catalog.ts';

const SCHEMA = RAY_FIGURE_CATALOG['ray-tracing'].params;

const STRATEGY_WORDS: Record<RayStrategy, string> = {
  pretessellate: 'pre-tessellation',
  lazy: 'lazy evaluation',
  direct: 'direct intersection',
};

/** The figure's image height for a width (ray-tracing.ts). */
function imageHeight(width: number): number {
  return Math.max(12, Math.round((width * 3) / 4));
}

/** Box tests per ray of each strategy on the whole image the figure would trace. */
function boxTestsPerRay(params: ValuesOf<typeof SCHEMA>): Record<RayStrategy, number> {
  const width = params.width,
    height = imageHeight(width);
  const camera = makeCamera({
    ...TEAPOT_RAY_VIEW,
    eye: TEAPOT_RAY_VIEW.eye as unknown as Point3,
    target: TEAPOT_RAY_VIEW.target as unknown as Point3,
    up: TEAPOT_RAY_VIEW.up as unknown as Point3,
    heightPx: height,
  });
  const patches = getModel('teapot').patches;
  const out = {} as Record<RayStrategy, number>;
  for (const strategy of RAY_STRATEGIES) {
    const tracer = createRayTracer(strategy, patches, { tolerance: params.tolerance });
    traceImageRows(tracer, camera, createPixelHits(width, height), 0, height);
    out[strategy] = tracer.counters.boxTests / Math.max(1, tracer.counters.rays);
  }
  return out;
}

export const RAY_CHECKS: Readonly<Record<string, FigureComputations>> = {
  'ray-tracing': figureChecks(SCHEMA, {
    'fewest-box-tests': {
      kind: 'choice',
      summary: 'which strategy makes the fewest box tests per ray over the whole image',
      options: RAY_STRATEGIES.map((id) => ({
        id,
        label: STRATEGY_WORDS[id][0]!.toUpperCase() + STRATEGY_WORDS[id].slice(1),
      })),
      compute(params) {
        const perRay = boxTestsPerRay(params);
        const best = RAY_STRATEGIES.reduce((a, b) => (perRay[b] < perRay[a] ? b : a));
        return {
          answer: best,
          because: `Per ray over the ${params.width}-pixel-wide image: ${RAY_STRATEGIES.map((s) => `${STRATEGY_WORDS[s]} ${f(perRay[s])}`).join(', ')} box tests.`,
          reveal: { view: 'compare', width: params.width },
        };
      },
    },
    'lean-lazy': {
      kind: 'challenge',
      summary: 'the lazy ray tracer building fewer than 1,000 nodes for a full image',
      evaluate(params, report) {
        if (!report || report.nodesBuilt === undefined || report.complete === undefined) return null;
        return {
          met:
            params.strategy === 'lazy' && params.view === 'image' && report.complete === 1 && report.nodesBuilt < 1000,
          measured: `${params.strategy}, ${params.width} px wide: ${report.nodesBuilt} nodes built${report.complete === 1 ? '' : ' (image not finished)'}`,
        };
      },
    },
  }),
};
