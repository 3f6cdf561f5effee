/** Loaders of the curve lessons' figures (recursive-curve-tessellation, subdivision-rules, pixel-based-error), spread into FIGURE_LOADERS; names match curve-catalog.ts. */
import type { FigureModule } from '../figure.ts';

export const CURVE_FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  'curve-subdivision': () => import('./curve-subdivision.ts'),
  'curve-rules': () => import('./curve-rules.ts'),
  'curve-pixels': () => import('./curve-pixels.ts'),
};
