/** Catalog entries of the first two lessons' figures (what-is-tessellation, parametric-surfaces). Pure data. */
import type { FigureCatalogEntry } from '../params.ts';

// `as const` keeps each enum's names as literal types, so figures get typed values (ValuesOf).
export const INTRO_FIGURE_CATALOG = {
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
} as const satisfies Readonly<Record<string, FigureCatalogEntry>>;
