/**
 * The catalog writes some of the core's name lists out by hand, so that it stays pure data and the
 * page's first chunk stays free of the teaset and the procedural maps. These tests tie each copy
 * to the core's own list, so a name added to the core cannot be missing from the menus.
 */
import { describe, expect, it } from 'vitest';
import { FIGURE_CATALOG } from '../../../src/figures/catalog.ts';
import { SURFACE_FIGURE_CATALOG } from '../../../src/figures/surfaces/surface-catalog.ts';
import type { FigureCatalogEntry, ParamSpec } from '../../../src/figures/params.ts';
import { MODEL_NAMES, PRESET_MODEL_NAMES } from '../../../src/tess/patches/models/index.ts';
import { PROCEDURAL_HEIGHT_NAMES } from '../../../src/tess/displacement/procedural-maps.ts';
import { DISPLACEMENT_RULES } from '../../../src/tess/displacement/displaced-tessellation.ts';
import { RAY_STRATEGIES } from '../../../src/tess/raytrace/ray.ts';
import { SURFACE_RULES } from '../../../src/tess/surfaces/adaptive-tessellate.ts';
import { LESSON_CUBICS } from '../../../src/tess/curves/curve-presets.ts';

function enumValues(figure: string, param: string): readonly string[] {
  const spec: ParamSpec | undefined = FIGURE_CATALOG[figure]?.params[param];
  if (spec?.type !== 'enum') throw new Error(`${figure}.${param} is not an enum parameter`);
  return spec.values;
}

const sorted = (names: readonly string[]): string[] => names.toSorted();

describe('catalog name lists match the core', () => {
  it('workbench models are MODEL_NAMES', () => {
    expect(sorted(enumValues('surface-workbench', 'model'))).toEqual(sorted(MODEL_NAMES));
  });
  it('single-patch presets are PRESET_MODEL_NAMES', () => {
    const surfaceCatalog: Readonly<Record<string, FigureCatalogEntry>> = SURFACE_FIGURE_CATALOG;
    const withPresets = Object.keys(surfaceCatalog).filter((f) => surfaceCatalog[f]?.params['preset']);
    expect(withPresets.length).toBeGreaterThan(3);
    for (const figure of withPresets) expect(sorted(enumValues(figure, 'preset'))).toEqual(sorted(PRESET_MODEL_NAMES));
  });
  it('height maps are PROCEDURAL_HEIGHT_NAMES (the workbench adds none)', () => {
    expect(sorted(enumValues('displacement-mapping', 'map'))).toEqual(sorted(PROCEDURAL_HEIGHT_NAMES));
    expect(sorted(enumValues('surface-workbench', 'displace'))).toEqual(sorted(['none', ...PROCEDURAL_HEIGHT_NAMES]));
  });
  it('displacement rules are DISPLACEMENT_RULES', () => {
    expect(sorted(enumValues('displacement-mapping', 'rule'))).toEqual(sorted(DISPLACEMENT_RULES));
    expect(sorted(enumValues('surface-workbench', 'displaceRule'))).toEqual(sorted(DISPLACEMENT_RULES));
  });
  it('ray strategies are RAY_STRATEGIES', () => {
    expect(sorted(enumValues('ray-tracing', 'strategy'))).toEqual(sorted(RAY_STRATEGIES));
  });
  it('workbench rules are the surface rules', () => {
    expect(sorted(enumValues('surface-workbench', 'rules'))).toEqual(sorted(SURFACE_RULES));
  });
  it('curve presets are LESSON_CUBICS and custom', () => {
    expect(sorted(enumValues('curve-rules', 'preset'))).toEqual(sorted([...Object.keys(LESSON_CUBICS), 'custom']));
  });
});
