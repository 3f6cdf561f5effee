/** Loaders of the first two lessons' figures, spread into FIGURE_LOADERS; names match intro-catalog.ts. */
import type { FigureModule } from '../figure.ts';

export const INTRO_FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  tiling: () => import('./tiling.ts'),
  'parametric-surface': () => import('./parametric-surface.ts'),
};
