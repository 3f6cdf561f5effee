/**
 * Every figure a lesson may name, with the parameters it accepts. Pure data (no three.js, no DOM),
 * so the lesson build and the unit tests check lesson files against it in Node; the browser side
 * (registry.ts) maps the same names to the modules that draw them.
 */
import type { ParamSchema } from '../app/params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { CURVE_FIGURE_CATALOG } from './curve-catalog.ts';

export interface FigureCatalogEntry {
  /** Shown in messages, e.g. when WebGL is missing. */
  title: string;
  params: ParamSchema;
}

export const FIGURE_CATALOG: Readonly<Record<string, FigureCatalogEntry>> = {
  tiling: {
    title: 'Tilings of the plane',
    params: {
      pattern: {
        type: 'enum',
        default: 'triangles',
        values: ['triangles', 'squares', 'hexagons', 'gaps', 'overlaps'],
        label: 'Tiling',
      },
    },
  },
  'parametric-surface': {
    title: 'A parametric surface and its (s, t) square',
    params: {
      surface: { type: 'enum', default: 'wave', values: ['wave', 'dome', 'twist'], label: 'Surface' },
      resolution: { type: 'int', default: 6, min: 1, max: 48, label: 'Grid resolution' },
      s: { type: 'number', default: 0.3, min: 0, max: 1, label: 's' },
      t: { type: 'number', default: 0.6, min: 0, max: 1, label: 't' },
      show: {
        type: 'enum',
        default: 'lines',
        values: ['point', 'lines', 'triangles', 'border'],
        label: 'Show',
      },
    },
  },
  ...CURVE_FIGURE_CATALOG,
  ...SURFACE_FIGURE_CATALOG,
};

export function figureNames(): string[] {
  return Object.keys(FIGURE_CATALOG);
}
