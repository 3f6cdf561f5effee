/** Checks and the challenge of the workbench lesson: the model's adaptive triangle counts, and live measurements. */
import { getModel, isModelName } from '../../tess/patches/models/index.ts';
import { tessellateAdaptive } from '../../tess/surfaces/adaptive-tessellate.ts';
import { triangleCount } from '../../tess/core/mesh.ts';
import type { SurfaceRule } from '../../tess/surfaces/adaptive-events.ts';
import type { ParamValues } from '../params.ts';
import { formatMeasure as f, GROWTH_OPTIONS, growthAnswer, type FigureComputations } from '../check-types.ts';

function adaptiveTriangles(params: ParamValues, tolerance: number): number {
  const model = getModel(isModelName(String(params.model)) ? (String(params.model) as never) : 'teapot');
  const centreOnly = params.centreOnly === 'larger-edge' ? 'larger-edge' : 'both';
  return triangleCount(
    tessellateAdaptive(model.patches, { tolerance, rules: [String(params.rules) as SurfaceRule], centreOnly }).mesh,
  );
}

export const WORKBENCH_CHECKS: Readonly<Record<string, FigureComputations>> = {
  'surface-workbench': {
    'halve-tolerance': {
      kind: 'choice',
      summary: 'how the adaptive triangle count grows when the world tolerance is halved',
      options: GROWTH_OPTIONS,
      compute(params) {
        const tolerance = Number(params.tolerance);
        const before = adaptiveTriangles(params, tolerance);
        const after = adaptiveTriangles(params, tolerance / 2);
        const ratio = after / before;
        return {
          answer: growthAnswer(ratio),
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
  },
};
