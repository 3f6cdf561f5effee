/** Figure parameters typed from the catalog: valuesOf checks what the shell hands a figure, rangeOf feeds sliders. */
import { describe, expect, expectTypeOf, it } from 'vitest';
import { defaultParams, rangeOf, valuesOf, type ValuesOf } from '../../../src/figures/params.ts';
import { FIGURE_CATALOG } from '../../../src/figures/catalog.ts';
import { INTRO_FIGURE_CATALOG } from '../../../src/figures/intro/intro-catalog.ts';
import { FIGURE_COMPUTATIONS } from '../../../src/figures/checks.ts';
import { figureChecks } from '../../../src/figures/check-types.ts';

describe('typed figure parameters', () => {
  it("every figure's defaults fit its own schema", () => {
    const names = Object.keys(FIGURE_CATALOG);
    expect(names.length).toBeGreaterThan(15);
    for (const name of names) {
      const schema = FIGURE_CATALOG[name]!.params;
      expect(() => valuesOf(schema, defaultParams(schema)), name).not.toThrow();
    }
  });
  it('a value of the wrong kind, an unknown enum name or a non-finite number is refused', () => {
    const schema = FIGURE_CATALOG['parametric-surface']!.params;
    const good = defaultParams(schema);
    expect(() => valuesOf(schema, { ...good, resolution: '6' })).toThrow(/resolution/);
    expect(() => valuesOf(schema, { ...good, surface: 'teapot' })).toThrow(/surface/);
    expect(() => valuesOf(schema, { ...good, s: Number.NaN })).toThrow(/s =/);
  });
  it('enum values keep their literal names in the type', () => {
    const values = valuesOf(INTRO_FIGURE_CATALOG.tiling.params, defaultParams(INTRO_FIGURE_CATALOG.tiling.params));
    expectTypeOf(values.pattern).toEqualTypeOf<'triangles' | 'squares' | 'hexagons' | 'gaps' | 'overlaps'>();
    expectTypeOf<
      ValuesOf<(typeof INTRO_FIGURE_CATALOG)['parametric-surface']['params']>['resolution']
    >().toEqualTypeOf<number>();
    expect(values.pattern).toBe('triangles');
  });
  it("rangeOf gives a slider the catalog's limits", () => {
    const resolution = FIGURE_CATALOG['parametric-surface']!.params['resolution']!;
    expect(rangeOf(resolution)).toEqual({ min: 1, max: 48, step: 1 });
    expect(rangeOf(FIGURE_CATALOG['parametric-surface']!.params['s']!, 0.01)).toEqual({ min: 0, max: 1, step: 0.01 });
    expect(() => rangeOf(FIGURE_CATALOG['tiling']!.params['pattern']!)).toThrow(/number spec/);
  });
  it('a check reads its figure typed: the values it is given, or a clear refusal', () => {
    const schema = { n: { type: 'int', default: 2, min: 1, max: 9, label: 'n' } } as const;
    const checks = figureChecks(schema, {
      double: {
        kind: 'number',
        summary: 'twice n',
        within: 0,
        compute: (values) => ({ answer: 2 * values.n, because: `2 × ${values.n}`, reveal: {} }),
        practice: { draw: () => ({ n: 3 }), margin: (values) => values.n },
      },
      odd: {
        kind: 'challenge',
        summary: 'an odd n',
        evaluate: (values) => ({ met: values.n % 2 === 1, measured: '' }),
      },
    });
    const double = checks['double'];
    const odd = checks['odd'];
    if (double?.kind !== 'number' || odd?.kind !== 'challenge') throw new Error('figureChecks lost a computation');
    expect(double.compute({ n: 3 }).answer).toBe(6);
    expect(double.practice?.margin({ n: 5 })).toBe(5);
    expect(odd.evaluate({ n: 3 }, null)?.met).toBe(true);
    expect(() => double.compute({ n: '3' })).toThrow(/n = 3 does not fit its int schema/);
    expect(() => odd.evaluate({}, null)).toThrow(/n = undefined/);
  });
  it("every figure's checks run on its defaults", () => {
    const figures = Object.keys(FIGURE_COMPUTATIONS);
    expect(figures.length).toBeGreaterThan(10);
    for (const figure of figures) {
      const schema = FIGURE_CATALOG[figure]!.params;
      for (const [name, c] of Object.entries(FIGURE_COMPUTATIONS[figure]!)) {
        if (c.kind !== 'challenge') continue; // the checks run (on each step's state) in checks.test.ts
        expect(() => c.evaluate(defaultParams(schema), null), `${figure}/${name}`).not.toThrow();
      }
    }
  });
});
