/** Loaders of the curve lessons' figures (lessons 3–5), spread into FIGURE_LOADERS; names match curve-catalog.ts. */
import type { FigureModule } from '../figure.ts';

export const CURVE_FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  'curve-subdivision': () => import('./curve-subdivision.ts'),
  'curve-rules': () => import('./curve-rules.ts'),
  'curve-pixels': () => import('./curve-pixels.ts'),
};
