/** Checks of the first two lessons: a tiling's measured coverage, and a parametric grid's triangles. */
import { makeTiling, measureCoverage } from '../../tess/core/plane-tilings.ts';
import { PARAMETRIC_SURFACES, tessellateParametricGrid } from '../../tess/patches/parametric-surfaces.ts';
import { triangleCount } from '../../tess/core/mesh.ts';
import type { ValuesOf } from '../params.ts';
import { formatMeasure as f, type FigureComputations, figureChecks } from '../check-types.ts';
import { INTRO_FIGURE_CATALOG } from './intro-catalog.ts';

function percent(fraction: number): string {
  return `${f(fraction * 100)} %`;
}

function gridTriangles(params: ValuesOf<(typeof INTRO_FIGURE_CATALOG)['parametric-surface']['params']>): number {
  const surface = PARAMETRIC_SURFACES[params.surface] ?? PARAMETRIC_SURFACES.wave!;
  const n = params.resolution;
  return triangleCount(tessellateParametricGrid(surface.evaluate, n, n));
}

export const INTRO_CHECKS: Readonly<Record<string, FigureComputations>> = {
  tiling: figureChecks(INTRO_FIGURE_CATALOG['tiling'].params, {
    coverage: {
      kind: 'choice',
      summary: 'whether the tiling leaves gaps, overlaps, both or neither (sampled)',
      options: [
        { id: 'neither', label: 'Neither: it covers the plane exactly' },
        { id: 'gaps', label: 'It leaves gaps' },
        { id: 'overlaps', label: 'Tiles overlap' },
        { id: 'both', label: 'Both gaps and overlaps' },
      ],
      compute(params) {
        const coverage = measureCoverage(makeTiling(params.pattern));
        const gaps = coverage.gapFraction > 0;
        const overlaps = coverage.overlapFraction > 0;
        return {
          answer: gaps && overlaps ? 'both' : gaps ? 'gaps' : overlaps ? 'overlaps' : 'neither',
          because: `Of ${coverage.samples} sample points in the square, ${percent(coverage.gapFraction)} lie under no tile and ${percent(coverage.overlapFraction)} under two or more.`,
          reveal: {},
        };
      },
    },
  }),
  'parametric-surface': figureChecks(INTRO_FIGURE_CATALOG['parametric-surface'].params, {
    'grid-triangles': {
      kind: 'number',
      summary: 'how many triangles the n × n grid gives',
      within: 0,
      compute(params) {
        const n = params.resolution;
        const triangles = gridTriangles(params);
        return {
          answer: triangles,
          because: `An ${n} × ${n} grid has ${n * n} small quadrilaterals in the (s, t) square, and each becomes 2 triangles: ${triangles}.`,
          reveal: { show: 'triangles', resolution: n },
        };
      },
    },
    'wave-crest': {
      kind: 'challenge',
      summary: 'the point on the wave surface’s highest place, within 1 % of its height range',
      evaluate(params) {
        if (params.surface !== 'wave') return { met: false, measured: 'switch the surface to the wave' };
        const wave = PARAMETRIC_SURFACES.wave!;
        const p = [0, 0, 0];
        const height = (s: number, t: number): number => (wave.evaluate(s, t, p), p[1]!); // y is up in these figures
        let top = -Infinity,
          bottom = Infinity;
        for (let j = 0; j <= 100; j++)
          for (let i = 0; i <= 100; i++) {
            const y = height(i / 100, j / 100);
            top = Math.max(top, y);
            bottom = Math.min(bottom, y);
          }
        const y = height(params.s, params.t);
        return {
          met: top - y <= 0.01 * (top - bottom),
          measured: `height ${f(y)} at (${f(params.s)}, ${f(params.t)}); the crest is ${f(top)}`,
        };
      },
    },
    'thousand-triangles': {
      kind: 'challenge',
      summary: 'the smallest grid with at least 1,000 triangles',
      evaluate(params) {
        const n = params.resolution;
        const triangles = gridTriangles(params);
        const smaller = n > 1 ? gridTriangles({ ...params, resolution: n - 1 }) : 0;
        return {
          met: triangles >= 1000 && smaller < 1000,
          measured: `${triangles} triangles at n = ${n}, ${smaller} at n = ${n - 1}`,
        };
      },
    },
  }),
};
