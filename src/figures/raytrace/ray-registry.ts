/** Loader of the ray tracing lesson's figure, spread into FIGURE_LOADERS; names match ray-catalog.ts. */
import type { FigureModule } from '../figure.ts';

export const RAY_FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  'ray-tracing': () => import('./ray-tracing.ts'),
};
