/** Loader of the surface-workbench lesson's figure, spread into FIGURE_LOADERS; names match workbench-catalog.ts. */
import type { FigureModule } from '../figure.ts';

export const WORKBENCH_FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  'surface-workbench': () => import('./surface-workbench.ts'),
};
