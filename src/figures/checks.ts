/**
 * Every figure's check and challenge computations, by figure name, spread from the per-topic
 * modules like catalog.ts. Pure (no three.js, no DOM): the lesson build validates and runs each
 * check against it, the app runs it in the browser.
 */
import type { FigureComputations } from './check-types.ts';
import { INTRO_CHECKS } from './intro/intro-checks.ts';
import { CURVE_CHECKS } from './curves/curve-checks.ts';
import { SURFACE_CHECKS } from './surfaces/surface-checks.ts';
import { WORKBENCH_CHECKS } from './workbench/workbench-checks.ts';
import { DISPLACEMENT_CHECKS } from './displacement/displacement-checks.ts';
import { RAY_CHECKS } from './raytrace/ray-checks.ts';

export const FIGURE_COMPUTATIONS: Readonly<Record<string, FigureComputations>> = {
  ...INTRO_CHECKS,
  ...CURVE_CHECKS,
  ...SURFACE_CHECKS,
  ...WORKBENCH_CHECKS,
  ...DISPLACEMENT_CHECKS,
  ...RAY_CHECKS,
};
