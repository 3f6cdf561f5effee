/**
 * Catalog entry of the displacement lesson's figure, spread into FIGURE_CATALOG.
 * Pure data like catalog.ts: no three.js, no DOM.
 */
import type { FigureCatalogEntry } from '../params.ts';

// `as const` keeps each enum's names as literal types, so the figure gets typed values (ValuesOf).
export const DISPLACEMENT_FIGURE_CATALOG = {
  'displacement-mapping': {
    title: 'Displacement mapping: a height map on a patch, three ways to subdivide for it, and its normals',
    params: {
      // The names of src/tess/procedural-maps (PROCEDURAL_HEIGHT_NAMES), written out to keep the catalog data-only.
      map: {
        type: 'enum',
        default: 'spike',
        values: ['spike', 'spikes', 'bumps', 'ridges', 'noise', 'text', 'waves'],
        label: 'Height map',
      },
      patch: { type: 'enum', default: 'flat', values: ['flat', 'bump', 'wave', 'saddle'], label: 'Patch' },
      amplitude: {
        type: 'number',
        default: 0.2,
        min: 0,
        max: 0.5,
        label: 'Amplitude (world units per unit of height)',
      },
      displace: { type: 'bool', default: true, label: 'Displacement on' },
      rule: {
        type: 'enum',
        default: 'midpoint',
        values: ['midpoint', 'subpixel', 'mipmap'],
        label: 'Subdivision rule',
      },
      tolerance: { type: 'number', default: 0.01, min: 0.002, max: 0.1, label: 'Tolerance (world units)' },
      view: { type: 'enum', default: 'mesh', values: ['mesh', 'trace', 'normals'], label: 'View' },
      event: { type: 'int', default: 0, min: 0, max: 99999, label: 'Trace frame (visited rectangle)' },
      speed: { type: 'number', default: 6, min: 0.5, max: 12, label: 'Rectangles per second' },
    },
  },
} as const satisfies Readonly<Record<string, FigureCatalogEntry>>;
