/** Loaders of the surface lessons' figures (bezier-control-mesh through cracks), spread into FIGURE_LOADERS; names match surface-catalog.ts. */
import type { FigureModule } from '../figure.ts';

export const SURFACE_FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  'surface-control-mesh': () => import('./surface-control-mesh.ts'),
  'surface-evaluation': () => import('./surface-evaluation.ts'),
  'surface-normals': () => import('./surface-normals.ts'),
  'surface-hull': () => import('./surface-hull.ts'),
  'surface-uniform': () => import('./surface-uniform.ts'),
  'surface-adaptive': () => import('./surface-adaptive.ts'),
  'surface-cracks': () => import('./surface-cracks.ts'),
  'surface-mixed': () => import('./surface-mixed.ts'),
};
