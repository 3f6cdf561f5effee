/**
 * Figure name -> module loader. Names match catalog.ts (a unit test checks both lists are equal).
 * Modules load lazily, so each figure's code (and three.js addons it needs) is its own chunk.
 */
import type { FigureModule } from './figure.ts';
import { SURFACE_FIGURE_LOADERS } from './surface-registry.ts';
import { CURVE_FIGURE_LOADERS } from './curve-registry.ts';
import { DISPLACEMENT_FIGURE_LOADERS } from './displacement-registry.ts';
import { RAY_FIGURE_LOADERS } from './ray-registry.ts';

export const FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  tiling: () => import('./tiling.ts'),
  'parametric-surface': () => import('./parametric-surface.ts'),
  ...CURVE_FIGURE_LOADERS,
  ...SURFACE_FIGURE_LOADERS,
  ...DISPLACEMENT_FIGURE_LOADERS,
  ...RAY_FIGURE_LOADERS,
  'surface-workbench': () => import('./surface-workbench.ts'),
};
