/**
 * Every figure a lesson may name, with the parameters it accepts. Pure data (no three.js, no DOM),
 * so the lesson build and the unit tests check lesson files against it in Node; the browser side
 * (registry.ts) maps the same names to the modules that draw them.
 */
import type { FigureCatalogEntry } from './params.ts';
import { INTRO_FIGURE_CATALOG } from './intro/intro-catalog.ts';
import { WORKBENCH_FIGURE_CATALOG } from './workbench/workbench-catalog.ts';
import { SURFACE_FIGURE_CATALOG } from './surfaces/surface-catalog.ts';
import { CURVE_FIGURE_CATALOG } from './curves/curve-catalog.ts';
import { DISPLACEMENT_FIGURE_CATALOG } from './displacement/displacement-catalog.ts';
import { RAY_FIGURE_CATALOG } from './raytrace/ray-catalog.ts';

export const FIGURE_CATALOG: Readonly<Record<string, FigureCatalogEntry>> = {
  ...INTRO_FIGURE_CATALOG,
  ...CURVE_FIGURE_CATALOG,
  ...SURFACE_FIGURE_CATALOG,
  ...DISPLACEMENT_FIGURE_CATALOG,
  ...RAY_FIGURE_CATALOG,
  ...WORKBENCH_FIGURE_CATALOG,
};

export function figureNames(): string[] {
  return Object.keys(FIGURE_CATALOG);
}
