/** Checks and the challenge of the workbench lesson: the model's adaptive triangle counts, and live measurements. */
import { getModel } from '../../tess/patches/models/index.ts';
import { tessellateAdaptive } from '../../tess/surfaces/adaptive-tessellate.ts';
import { triangleCount } from '../../tess/core/mesh.ts';
import type { ValuesOf } from '../params.ts';
import {
  formatMeasure as f,
  GROWTH_OPTIONS,
  halvingGrowth,
  type FigureComputations,
  figureChecks,
} from '../check-types.ts';
import { WORKBENCH_FIGURE_CATALOG } from './workbench-catalog.ts';

const SCHEMA = WORKBENCH_FIGURE_CATALOG['surface-workbench'].params;

function adaptiveTriangles(params: ValuesOf<typeof SCHEMA>, tolerance: number): number {
  const { rules, centreOnly } = params;
  return triangleCount(
    tessellateAdaptive(getModel(params.model).patches, { tolerance, rules: [rules], centreOnly }).mesh,
  );
}

export const WORKBENCH_CHECKS: Readonly<Record<string, FigureComputations>> = {
  'surface-workbench': figureChecks(SCHEMA, {
    'halve-tolerance': {
      kind: 'choice',
      summary: 'how the adaptive triangle count grows when the world tolerance is halved',
      options: GROWTH_OPTIONS,
      compute(params) {
        const tolerance = params.tolerance;
        const { before, after, ratio, answer } = halvingGrowth((t) => adaptiveTriangles(params, t), tolerance);
        return {
          answer,
          because: `At tolerance ${f(tolerance)} adaptive makes ${before} triangles and at ${f(tolerance / 2)} ${after}, × ${f(ratio)}: a triangle's error shrinks with the square of its size, in two directions at once.`,
          reveal: { mode: 'adaptive', pixels: false, tolerance: tolerance / 2, colour: 'error' },
        };
      },
    },
    'teapot-budget': {
      kind: 'challenge',
      summary: 'the teapot at a measured maximum error of 0.01 or less with fewer than 7,000 triangles',
      evaluate(params, report) {
        if (!report || report.triangles === undefined || report.maxError === undefined) return null;
        const world = params.pixels !== true;
        return {
          met:
            params.model === 'teapot' &&
            world &&
            params.displace === 'none' &&
            report.maxError <= 0.01 &&
            report.triangles < 7000,
          measured: `${params.model}, ${params.mode}: ${report.triangles} triangles, measured max error ${f(report.maxError)}${world ? '' : ' px (switch to world units)'}`,
        };
      },
    },
  }),
};
