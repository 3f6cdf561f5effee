/** Loader of the displacement lesson's figure, spread into FIGURE_LOADERS; names match displacement-catalog.ts. */
import type { FigureModule } from '../figure.ts';

export const DISPLACEMENT_FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  'displacement-mapping': () => import('./displacement-mapping.ts'),
};
