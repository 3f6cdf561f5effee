/**
 * Figure name -> module loader. Names match catalog.ts (a unit test checks both lists are equal).
 * Modules load lazily, so each figure's code (and three.js addons it needs) is its own chunk.
 */
import type { FigureModule } from './figure.ts';
import { INTRO_FIGURE_LOADERS } from './intro/intro-registry.ts';
import { WORKBENCH_FIGURE_LOADERS } from './workbench/workbench-registry.ts';
import { SURFACE_FIGURE_LOADERS } from './surfaces/surface-registry.ts';
import { CURVE_FIGURE_LOADERS } from './curves/curve-registry.ts';
import { DISPLACEMENT_FIGURE_LOADERS } from './displacement/displacement-registry.ts';
import { RAY_FIGURE_LOADERS } from './raytrace/ray-registry.ts';

export const FIGURE_LOADERS: Readonly<Record<string, () => Promise<FigureModule>>> = {
  ...INTRO_FIGURE_LOADERS,
  ...CURVE_FIGURE_LOADERS,
  ...SURFACE_FIGURE_LOADERS,
  ...DISPLACEMENT_FIGURE_LOADERS,
  ...RAY_FIGURE_LOADERS,
  ...WORKBENCH_FIGURE_LOADERS,
};
