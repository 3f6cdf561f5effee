/** Figure parameters typed from the catalog: valuesOf checks what the shell hands a figure, rangeOf feeds sliders. */
import { describe, expect, expectTypeOf, it } from 'vitest';
import { defaultParams, rangeOf, valuesOf, type ValuesOf } from '../../../src/figures/params.ts';
import { FIGURE_CATALOG } from '../../../src/figures/catalog.ts';
import { INTRO_FIGURE_CATALOG } from '../../../src/figures/intro/intro-catalog.ts';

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
});
