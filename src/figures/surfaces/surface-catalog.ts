/**
 * Catalog entries of the surface lessons' figures (bezier-control-mesh through cracks), spread into FIGURE_CATALOG.
 * Pure data like catalog.ts: no three.js, no DOM. Kept in its own file so the surface lessons add
 * figures without touching the shared list each time.
 */
import type { FigureCatalogEntry, ParamSchema } from '../params.ts';

/**
 * The single-patch presets of src/tess/models (PRESET_MODEL_NAMES), written out so the catalog
 * does not pull the teaset data into the main bundle; the figures check each name against the core.
 */
const PRESET_NAMES = ['saddle', 'wave', 'bump', 'flat', 'collapsed-edge', 'four-outcomes'] as const;

/** Which single patch a figure shows: a preset, or 16 control points (48 numbers) from a link. */
function patchParams<P extends (typeof PRESET_NAMES)[number]>(defaultPreset: P) {
  return {
    preset: { type: 'enum', default: defaultPreset, values: PRESET_NAMES, label: 'Patch' },
    points: {
      type: 'numbers',
      // A single 0 (not an empty list, which a link cannot spell) means "the preset's points".
      default: [0],
      minLength: 1,
      maxLength: 48,
      min: -10,
      max: 10,
      label: 'Control points x,y,z of P00, P10, …, P33 (all 48, or 0 for the preset’s)',
    },
  } as const satisfies ParamSchema;
}

/** How the hull figure cuts the patch: not at all, at s = ½, at t = ½, or both (into four). */
export const HULL_SPLITS = ['none', 's', 't', 'both'] as const;

const selected = {
  type: 'int',
  default: 5,
  min: 0,
  max: 15,
  label: 'Selected control point (0–15, teaset order)',
} as const;

// `as const` keeps each enum's names as literal types, so figures get typed values (ValuesOf).
export const SURFACE_FIGURE_CATALOG = {
  'surface-control-mesh': {
    title: 'A Bézier patch and its 4 × 4 control mesh',
    params: {
      ...patchParams('bump'),
      surface: { type: 'bool', default: true, label: 'Show the surface' },
      selected,
    },
  },
  'surface-evaluation': {
    title: 'Evaluating a Bézier patch: four curves, then one',
    params: {
      ...patchParams('bump'),
      s: { type: 'number', default: 0.35, min: 0, max: 1, label: 's' },
      t: { type: 'number', default: 0.6, min: 0, max: 1, label: 't' },
      order: { type: 'enum', default: 's-first', values: ['s-first', 't-first', 'both'], label: 'Order' },
      frame: { type: 'int', default: 0, min: 0, max: 12, label: 'Construction step (0 = the mesh)' },
    },
  },
  'surface-normals': {
    title: 'Tangents and the normal of a Bézier patch, poles included',
    params: {
      model: { type: 'enum', default: 'patch', values: ['patch', 'teapot'], label: 'Surface' },
      ...patchParams('bump'),
      patch: { type: 'int', default: 20, min: 0, max: 31, label: 'Teapot patch (0–31)' },
      s: { type: 'number', default: 0.3, min: 0, max: 1, label: 's' },
      t: { type: 'number', default: 0.4, min: 0, max: 1, label: 't' },
    },
  },
  'surface-hull': {
    title: 'The convex hull of a patch’s control points',
    params: {
      ...patchParams('bump'),
      hull: { type: 'bool', default: true, label: 'Show the hull' },
      split: { type: 'enum', default: 'none', values: HULL_SPLITS, label: 'Split the patch' },
      selected,
    },
  },
  'surface-uniform': {
    title: 'Uniform tessellation of a patch, coloured by measured error',
    params: {
      ...patchParams('bump'),
      n: { type: 'int', default: 6, min: 1, max: 48, label: 'Grid n' },
      tolerance: { type: 'number', default: 0.02, min: 0.002, max: 0.2, label: 'Tolerance' },
      colour: { type: 'bool', default: true, label: 'Colour by error' },
    },
  },
  'surface-adaptive': {
    title: 'Adaptive tessellation of a patch, one test and one decision at a time',
    params: {
      ...patchParams('four-outcomes'),
      tolerance: { type: 'number', default: 0.05, min: 0.005, max: 0.5, label: 'Tolerance' },
      event: { type: 'int', default: 0, min: 0, max: 99999, label: 'Trace event (0 = first; past the end = last)' },
      speed: { type: 'number', default: 3, min: 0.5, max: 12, label: 'Events per second' },
      follow: { type: 'bool', default: true, label: 'Follow the current rectangle' },
    },
  },
  'surface-cracks': {
    title: 'Cracks between neighbours of different sizes, and stitching them closed',
    params: {
      model: { type: 'enum', default: 'bump', values: ['bump', 'teapot'], label: 'Model' },
      tolerance: { type: 'number', default: 0.05, min: 0.01, max: 0.3, label: 'Tolerance' },
      stitch: { type: 'bool', default: false, label: 'Stitch T-junctions' },
      zoom: { type: 'int', default: 8, min: 2, max: 40, label: 'Magnification of the close-up view' },
    },
  },
  'surface-mixed': {
    title: 'Mixed tessellation: subpatches of a size on screen, each diced uniformly',
    params: {
      model: { type: 'enum', default: 'bump', values: ['bump', 'teapot'], label: 'Model' },
      pixels: { type: 'number', default: 60, min: 10, max: 200, label: 'Subpatch size in pixels' },
      dice: { type: 'int', default: 4, min: 1, max: 16, label: 'Dice rate K (K × K per subpatch)' },
      view: {
        type: 'enum',
        default: 'front',
        values: ['front', 'spout'],
        label: 'Camera: from the front, or close to the spout',
      },
    },
  },
} as const satisfies Readonly<Record<string, FigureCatalogEntry>>;
