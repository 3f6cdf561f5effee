/**
 * Catalog entry of the ray tracing lesson's figure, spread into FIGURE_CATALOG.
 * Pure data like catalog.ts: no three.js, no DOM.
 */
import type { FigureCatalogEntry } from '../params.ts';

// `as const` keeps each enum's names as literal types, so the figure gets typed values (ValuesOf).
export const RAY_FIGURE_CATALOG = {
  'ray-tracing': {
    title: 'Ray tracing the teapot: pre-tessellation, lazy evaluation and direct intersection',
    params: {
      // The names of src/tess/raytrace/ray.ts (RAY_STRATEGIES), written out to keep the catalog data-only.
      strategy: { type: 'enum', default: 'lazy', values: ['pretessellate', 'lazy', 'direct'], label: 'Strategy' },
      view: { type: 'enum', default: 'image', values: ['image', 'compare'], label: 'View' },
      width: { type: 'int', default: 96, min: 16, max: 192, label: 'Image width in pixels (the height is 3/4 of it)' },
      tolerance: { type: 'number', default: 0.01, min: 0.001, max: 0.5, label: 'Tessellation tolerance (world units)' },
      budget: {
        type: 'int',
        default: 0,
        min: 0,
        max: 100000,
        label: 'Lazy node budget (0: no limit, else at least 64)',
      },
      coarse: {
        type: 'int',
        default: 3,
        min: 1,
        max: 16,
        label: 'Coarse pre-tessellation, N × N per patch (comparison view)',
      },
      // MAX_RAY_WORKERS of ray-protocol.ts, written out to keep the catalog data-only.
      workers: { type: 'int', default: 0, min: 0, max: 4, label: 'Worker threads (0: one per core, up to 4)' },
    },
  },
} as const satisfies Readonly<Record<string, FigureCatalogEntry>>;
