/**
 * Which single patch a surface step names: a preset, or its own 16 control points (48 numbers in
 * a link). Pure, so the figures and their checks (surface-checks.ts) read params the same way.
 */
import { createPatch, type BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { getModel, PRESET_MODEL_NAMES } from '../../tess/patches/models/index.ts';

export type PatchPreset = (typeof PRESET_MODEL_NAMES)[number];

/** The `points` value that means "use the preset" (see surface-catalog.ts). */
export const PRESET_POINTS: readonly number[] = [0];

/** The patch a step shows: its own 16 points if it gives all 48 numbers, else the preset. */
export function patchFromParams(preset: string, points: readonly number[]): BezierPatch {
  if (points.length === 48) return createPatch(3, 3, points);
  const name: PatchPreset = PRESET_MODEL_NAMES.find((n) => n === preset) ?? 'bump';
  return getModel(name).patches[0]!;
}
