/** Catalog entry of the surface-workbench lesson's figure. Pure data. */
import type { FigureCatalogEntry } from '../params.ts';

// `as const` keeps each enum's names as literal types, so the figure gets typed values (ValuesOf).
export const WORKBENCH_FIGURE_CATALOG = {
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
      rules: {
        type: 'enum',
        default: 'midpoint',
        values: ['midpoint', 'quarter', 'angle', 'ratio', 'bound'],
        label: 'Adaptive rules',
      },
      centreOnly: {
        type: 'enum',
        default: 'both',
        values: ['both', 'larger-edge'],
        label: 'Adaptive split when only the centre fails',
      },
      subpatch: { type: 'number', default: 16, min: 2, max: 64, label: 'Mixed sub-patch size (pixels)' },
      dice: { type: 'int', default: 4, min: 1, max: 16, label: 'Mixed dice K' },
      stitch: { type: 'bool', default: true, label: 'Crack-free stitching' },
      // The procedural maps of src/tess/procedural-maps.ts (PROCEDURAL_HEIGHT_NAMES), or none.
      displace: {
        type: 'enum',
        default: 'none',
        values: ['none', 'spike', 'spikes', 'bumps', 'ridges', 'noise', 'text', 'waves'],
        label: 'Displacement map',
      },
      amplitude: { type: 'number', default: 0.1, min: 0, max: 1, label: 'Displacement amplitude (world units)' },
      displaceRule: {
        type: 'enum',
        default: 'mipmap',
        // DISPLACEMENT_RULES' order, the menu's.
        values: ['midpoint', 'mipmap', 'subpixel'],
        label: 'Displacement rule',
      },
      colour: { type: 'enum', default: 'patch', values: ['plain', 'patch', 'depth', 'error'], label: 'Colour' },
      wireframe: { type: 'bool', default: true, label: 'Wireframe' },
      azimuth: { type: 'number', default: 35, min: -180, max: 180, label: 'View azimuth (degrees)' },
      elevation: { type: 'number', default: 22, min: -85, max: 85, label: 'View elevation (degrees)' },
      zoom: { type: 'number', default: 1, min: 0.25, max: 4, label: 'View zoom' },
    },
  },
} as const satisfies Readonly<Record<string, FigureCatalogEntry>>;
