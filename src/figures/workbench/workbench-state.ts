/**
 * The workbench's state as the link and the controls hold it, and what the worker is asked for.
 * Pure: no DOM, no three.js, so the unit tests check it in Node.
 */
import type { ValuesOf } from '../params.ts';
import type { SurfaceRule } from '../../tess/surfaces/adaptive-events.ts';
import type { TessellationSettings } from './workbench-protocol.ts';
import { WORKBENCH_FIGURE_CATALOG } from './workbench-catalog.ts';

export const WORKBENCH_SCHEMA = WORKBENCH_FIGURE_CATALOG['surface-workbench'].params;
type WorkbenchValues = ValuesOf<typeof WORKBENCH_SCHEMA>;

/** The model name a user's file goes by (it cannot travel in a link). */
export const FILE_MODEL = 'file';

/** The link's values (valuesOf), except that the model may also be the user's file. */
export type WorkbenchState = Omit<WorkbenchValues, 'model'> & {
  readonly model: WorkbenchValues['model'] | typeof FILE_MODEL;
};

/** The rule menu: the lecture's midpoint test alone, with one extra rule, or the certified bound. */
export const RULE_CHOICES: Readonly<Record<WorkbenchState['rules'], { rules: SurfaceRule[]; text: string }>> = {
  midpoint: { rules: ['midpoint'], text: 'midpoint (the lecture’s 5 tests)' },
  quarter: { rules: ['midpoint', 'quarter'], text: 'midpoint + quarter points' },
  angle: { rules: ['midpoint', 'angle'], text: 'midpoint + tangent angle' },
  ratio: { rules: ['midpoint', 'ratio'], text: 'midpoint + distance/length ratio' },
  bound: { rules: ['bound'], text: 'certified bound (guaranteed)' },
};

/** The procedural maps' seed (only the noise map uses it). */
const DISPLACE_SEED = 1;

/** What the worker needs to tessellate in this state. */
export function settingsOf(state: WorkbenchState): TessellationSettings {
  return {
    mode: state.mode,
    segments: state.segments,
    pixels: state.pixels,
    tolerance: state.tolerance,
    pixelTolerance: state.pixelTolerance,
    rules: RULE_CHOICES[state.rules].rules,
    centreOnly: state.centreOnly,
    subpatchPixels: state.subpatch,
    dice: state.dice,
    stitch: state.stitch,
    displacement:
      state.displace === 'none'
        ? null
        : {
            source: { kind: 'procedural', name: state.displace, seed: DISPLACE_SEED },
            amplitude: state.amplitude,
            rule: state.displaceRule,
          },
  };
}

/** Whether the mesh changes when only the camera moves (pixel tolerances, mixed sizing, pixel error). */
export function meshDependsOnView(state: WorkbenchState): boolean {
  // The subpixel displacement rule sizes adaptive triangles in pixels through the camera too.
  return (
    state.pixels ||
    state.mode === 'mixed' ||
    (state.displace !== 'none' && state.mode === 'adaptive' && state.displaceRule === 'subpixel')
  );
}
