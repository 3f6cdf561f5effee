import { describe, expect, it } from 'vitest';
import { runCheckJob } from '../../../src/app/check-jobs.ts';
import { FIGURE_COMPUTATIONS } from '../../../src/figures/checks.ts';
import { FIGURE_CATALOG } from '../../../src/figures/catalog.ts';
import type { FigureComputations } from '../../../src/figures/check-types.ts';
import { defaultParams, type ParamValues } from '../../../src/figures/params.ts';

const defaults = (figure: string): ParamValues => defaultParams(FIGURE_CATALOG[figure]!.params);

describe('the check worker job', () => {
  it('answers as the computation does on the main thread, in plain data that crosses to the page', () => {
    for (const tolerance of [0.1, 0.3]) {
      const params = { ...defaults('curve-subdivision'), tolerance };
      const direct = FIGURE_COMPUTATIONS['curve-subdivision']!['segment-count']!;
      if (direct.kind === 'challenge') throw new Error('segment-count is a check');
      const response = runCheckJob(
        { kind: 'check', id: 7, figure: 'curve-subdivision', computation: 'segment-count', params },
        FIGURE_COMPUTATIONS,
      );
      expect(response).toEqual({ id: 7, final: true, outcome: direct.compute(params) });
      expect(structuredClone(response)).toEqual(response);
    }
  });

  it('measures a challenge as its evaluate does, the figure report passed along', () => {
    for (const resolution of [22, 23]) {
      const params = { ...defaults('parametric-surface'), resolution };
      const direct = FIGURE_COMPUTATIONS['parametric-surface']!['thousand-triangles']!;
      if (direct.kind !== 'challenge') throw new Error('thousand-triangles is a challenge');
      const response = runCheckJob(
        {
          kind: 'challenge',
          id: 5,
          figure: 'parametric-surface',
          computation: 'thousand-triangles',
          params,
          report: null,
        },
        FIGURE_COMPUTATIONS,
      );
      expect(response).toEqual({ id: 5, final: true, status: direct.evaluate(params, null) });
      expect(response).toMatchObject({ status: { met: resolution === 23 } });
    }
    // A report-driven challenge sees the report it was sent.
    const lean = { ...defaults('ray-tracing'), strategy: 'lazy', view: 'image' };
    const request = {
      kind: 'challenge',
      id: 6,
      figure: 'ray-tracing',
      computation: 'lean-lazy',
      params: lean,
    } as const;
    expect(runCheckJob({ ...request, report: null }, FIGURE_COMPUTATIONS)).toEqual({
      id: 6,
      final: true,
      status: null,
    });
    expect(runCheckJob({ ...request, report: { nodesBuilt: 900, complete: 1 } }, FIGURE_COMPUTATIONS)).toMatchObject({
      status: { met: true },
    });
  });

  it('turns a throw into the message the panel shows, and names a computation that does not exist', () => {
    const table: Record<string, FigureComputations> = {
      fake: {
        broken: {
          kind: 'number',
          summary: 'throws',
          within: 0,
          compute: () => {
            throw new RangeError('tolerance must be positive');
          },
        },
        open: { kind: 'challenge', summary: 'a challenge', evaluate: () => null },
      },
    };
    expect(runCheckJob({ kind: 'check', id: 1, figure: 'fake', computation: 'broken', params: {} }, table)).toEqual({
      id: 1,
      final: true,
      error: 'tolerance must be positive',
    });
    expect(runCheckJob({ kind: 'check', id: 2, figure: 'fake', computation: 'missing', params: {} }, table)).toEqual({
      id: 2,
      final: true,
      error: 'figure fake has no computation missing',
    });
    expect(runCheckJob({ kind: 'check', id: 3, figure: 'fake', computation: 'open', params: {} }, table)).toMatchObject(
      {
        error: 'open is a challenge, not a check',
      },
    );
    expect(
      runCheckJob({ kind: 'challenge', id: 4, figure: 'fake', computation: 'broken', params: {}, report: null }, table),
    ).toMatchObject({ error: 'broken is a check, not a challenge' });
  });
});
