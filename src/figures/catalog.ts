/**
 * Every figure a lesson may name, with the parameters it accepts. Pure data (no three.js, no DOM),
 * so the lesson build and the unit tests check lesson files against it in Node; the browser side
 * (registry.ts) maps the same names to the modules that draw them.
 */
import type { ParamSchema } from '../app/params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { CURVE_FIGURE_CATALOG } from './curve-catalog.ts';
import { DISPLACEMENT_FIGURE_CATALOG } from './displacement-catalog.ts';
import { RAY_FIGURE_CATALOG } from './ray-catalog.ts';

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
  ...DISPLACEMENT_FIGURE_CATALOG,
  ...RAY_FIGURE_CATALOG,
  'surface-workbench': {
    title: 'Surface workbench: uniform, adaptive and mixed tessellation compared',
    params: {
      // The names of src/tess/models (MODEL_NAMES), written out so the catalog stays free of the teaset data.
      model: {
        type: 'enum',
        default: 'teapot',
        values: ['teapot', 'teacup', 'teaspoon', 'saddle', 'wave', 'bump', 'flat', 'collapsed-edge', 'four-outcomes'],
        label: 'Model',
      },
      mode: { type: 'enum', default: 'adaptive', values: ['uniform', 'adaptive', 'mixed'], label: 'Mode' },
      segments: { type: 'int', default: 8, min: 1, max: 64, label: 'Uniform segments N per patch side' },
      pixels: { type: 'bool', default: false, label: 'Tolerance and error in pixels' },
      tolerance: { type: 'number', default: 0.01, min: 0.0001, max: 1, label: 'Adaptive tolerance (world units)' },
      pixelTolerance: { type: 'number', default: 1, min: 0.1, max: 20, label: 'Adaptive tolerance (pixels)' },
      rules: { type: 'enum', default: 'midpoint', values: ['midpoint', 'quarter', 'angle', 'ratio', 'bound'], label: 'Adaptive rules' },
      centreOnly: { type: 'enum', default: 'both', values: ['both', 'larger-edge'], label: 'Adaptive split when only the centre fails' },
      subpatch: { type: 'number', default: 16, min: 2, max: 64, label: 'Mixed sub-patch size (pixels)' },
      dice: { type: 'int', default: 4, min: 1, max: 16, label: 'Mixed dice K' },
      stitch: { type: 'bool', default: true, label: 'Crack-free stitching' },
      // The procedural maps of src/tess/procedural-maps.ts (PROCEDURAL_HEIGHT_NAMES), or none.
      displace: { type: 'enum', default: 'none', values: ['none', 'spike', 'spikes', 'bumps', 'ridges', 'noise', 'text', 'waves'], label: 'Displacement map' },
      amplitude: { type: 'number', default: 0.1, min: 0, max: 1, label: 'Displacement amplitude (world units)' },
      displaceRule: { type: 'enum', default: 'mipmap', values: ['mipmap', 'midpoint', 'subpixel'], label: 'Displacement rule' },
      colour: { type: 'enum', default: 'patch', values: ['plain', 'patch', 'depth', 'error'], label: 'Colour' },
      wireframe: { type: 'bool', default: true, label: 'Wireframe' },
      azimuth: { type: 'number', default: 35, min: -180, max: 180, label: 'View azimuth (degrees)' },
      elevation: { type: 'number', default: 22, min: -85, max: 85, label: 'View elevation (degrees)' },
      zoom: { type: 'number', default: 1, min: 0.25, max: 4, label: 'View zoom' },
    },
  },
};

export function figureNames(): string[] {
  return Object.keys(FIGURE_CATALOG);
}
