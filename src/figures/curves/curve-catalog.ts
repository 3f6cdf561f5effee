/**
 * The curve lessons' figures (recursive-curve-tessellation, subdivision-rules, pixel-based-error) and their parameters, spread into FIGURE_CATALOG; the
 * names match curve-registry.ts. Every state a step or a link needs is a parameter: the control
 * points, the tolerance, the rules, the trace event, the preset, the distance.
 */
import type { FigureCatalogEntry } from '../params.ts';
import { DEFAULT_CUBIC } from '../../tess/curves/curve-presets.ts';

/** The curve lessons' default cubic as a flat x0,y0,...,x3,y3 param default. */
const CUBIC_POINTS: readonly number[] = Array.from(DEFAULT_CUBIC.points);

const POINTS = {
  type: 'numbers',
  default: CUBIC_POINTS,
  minLength: 8,
  maxLength: 8,
  min: -3.5,
  max: 3.5,
  label: 'Control points x0,y0,...,x3,y3 (|y| <= 2.5)',
} as const;

// `as const` keeps each enum's names as literal types, so figures get typed values (ValuesOf).
export const CURVE_FIGURE_CATALOG = {
  'curve-subdivision': {
    title: 'Recursive tessellation of a curve, one decision at a time',
    params: {
      points: POINTS,
      tolerance: { type: 'number', default: 0.1, min: 0.02, max: 1, label: 'Tolerance' },
      event: { type: 'int', default: 0, min: 0, max: 9999, label: 'Trace event (0 = first; past the end = last)' },
      speed: { type: 'number', default: 2, min: 0.5, max: 12, label: 'Events per second' },
      zoom: { type: 'bool', default: false, label: 'Close-up of the current span' },
      pseudocode: { type: 'bool', default: false, label: 'Pseudocode beside the source' },
    },
  },
  'curve-rules': {
    title: 'Subdivision rules, alone and combined',
    params: {
      // LESSON_CUBICS names, or custom (then `points` holds the curve).
      preset: {
        type: 'enum',
        default: 'arch',
        values: ['arch', 's-curve', 'loop', 'cusp', 'gentle', 'custom'],
        label: 'Curve',
      },
      points: POINTS,
      tolerance: { type: 'number', default: 0.1, min: 0.02, max: 1, label: 'Tolerance' },
      midpoint: { type: 'bool', default: true, label: 'Rule M: midpoint distance' },
      quarter: { type: 'bool', default: false, label: 'Rule Q: distance at 1/4 and 3/4' },
      angle: { type: 'bool', default: false, label: 'Rule A: angle between end tangents' },
      curvature: { type: 'bool', default: false, label: 'Rule C: curvature at the midpoint' },
      ratio: { type: 'bool', default: false, label: 'Rule R: midpoint distance / chord length' },
      bound: { type: 'bool', default: false, label: 'Rule B: certified second-difference bound' },
    },
  },
  'curve-pixels': {
    title: 'Pixel-based error: a curve in front of a camera',
    params: {
      // Closer than NEAR_END_AT_NEAR_PLANE the curve's near end is behind the near plane: allowed, to show what that costs.
      distance: { type: 'number', default: 14, min: 1, max: 30, label: 'Distance from the camera' },
      pixels: { type: 'number', default: 1, min: 0.25, max: 8, label: 'Tolerance in pixels' },
    },
  },
} as const satisfies Readonly<Record<string, FigureCatalogEntry>>;
