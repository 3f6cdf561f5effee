/** Checks and the challenge of the displacement lesson: does a rule catch the spike, measured against the displaced surface. */
import { tessellateAdaptive } from '../../tess/surfaces/adaptive-tessellate.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import { triangleCount } from '../../tess/core/mesh.ts';
import { displacedPatches } from '../../tess/displacement/displaced-patch.ts';
import { measureDisplacedError } from '../../tess/displacement/displaced-error.ts';
import type { DisplacementRule } from '../../tess/displacement/displaced-tessellation.ts';
import { proceduralHeightField } from '../../tess/displacement/procedural-fields.ts';
import { makeCamera } from '../../tess/core/camera.ts';
import type { ValuesOf } from '../params.ts';
import { DICE_CAMERA, ERROR_SPACING } from './displacement-jobs.ts';
import { formatMeasure as f, YES_NO, type FigureComputations, figureChecks } from '../check-types.ts';
import { DISPLACEMENT_FIGURE_CATALOG } from './displacement-catalog.ts';

const SCHEMA = DISPLACEMENT_FIGURE_CATALOG['displacement-mapping'].params;

/** The figure's job (displacement-jobs.ts) for one rule: the same tessellation and the same error measurement. */
function measureRule(params: ValuesOf<typeof SCHEMA>, rule: DisplacementRule): { triangles: number; error: number } {
  const patch = getModel(params.patch).patches[0]!;
  const field = proceduralHeightField(params.map);
  const amplitude = params.amplitude;
  const result = tessellateAdaptive([patch], {
    tolerance: params.tolerance,
    displacement: { field, amplitude, rule, camera: makeCamera(DICE_CAMERA) },
  });
  const surfaces = displacedPatches([patch], field, { amplitude });
  const error = measureDisplacedError(surfaces, result.mesh, {
    maxParamSpacing: ERROR_SPACING,
    samplesPerEdge: 2,
  }).maxError;
  return { triangles: triangleCount(result.mesh), error };
}

export const DISPLACEMENT_CHECKS: Readonly<Record<string, FigureComputations>> = {
  'displacement-mapping': figureChecks(SCHEMA, {
    'midpoint-catches': {
      kind: 'choice',
      summary: 'whether the midpoint rule meets the tolerance on the displaced surface',
      options: YES_NO,
      compute(params) {
        const tolerance = params.tolerance;
        const { triangles, error } = measureRule(params, 'midpoint');
        return {
          answer: error <= tolerance ? 'yes' : 'no',
          because: `With the midpoint rule the mesh has ${triangles} triangles and its measured error is ${f(error)}, ${error <= tolerance ? 'within' : `${f(error / tolerance)} × over`} the tolerance ${f(tolerance)}: its test points ${error <= tolerance ? 'landed on' : 'all missed'} the map's peaks.`,
          reveal: { rule: 'midpoint', view: 'mesh', displace: true },
        };
      },
    },
    'catch-it-cheaply': {
      kind: 'challenge',
      summary: 'the spike map within a measured tolerance of 0.01 or less, with fewer than 1,000 triangles',
      evaluate(params, report) {
        if (!report || report.triangles === undefined || report.error === undefined || report.tolerance === undefined)
          return null;
        const tolerance = report.tolerance; // the tolerance of the job that was measured
        return {
          met:
            params.map === 'spike' &&
            params.displace === true &&
            tolerance <= 0.01 &&
            report.error <= tolerance &&
            report.triangles < 1000,
          measured: `${params.rule}: ${report.triangles} triangles, measured error ${f(report.error)} at tolerance ${f(tolerance)}`,
        };
      },
    },
  }),
};
