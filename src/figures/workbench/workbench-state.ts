/**
 * The workbench's state as the link and the controls hold it, and what the worker is asked for.
 * Pure: no DOM, no three.js, so the unit tests check it in Node.
 */
import type { ParamValues } from '../params.ts';
import type { SurfaceRule } from '../../tess/surfaces/adaptive-events.ts';
import type { DisplacementRule } from '../../tess/displacement/displaced-tessellation.ts';
import type { ProceduralHeightName } from '../../tess/displacement/procedural-maps.ts';
import type { Colouring } from './workbench-colouring.ts';
import type { TessellationSettings, WorkbenchMode } from './workbench-protocol.ts';

export type DisplaceChoice = 'none' | ProceduralHeightName;
export type RuleChoice = 'midpoint' | 'quarter' | 'angle' | 'ratio' | 'bound';

/** The rule menu: the lecture's midpoint test alone, with one extra rule, or the certified bound. */
export const RULE_CHOICES: Readonly<Record<RuleChoice, { rules: SurfaceRule[]; text: string }>> = {
  midpoint: { rules: ['midpoint'], text: 'midpoint (the lecture’s 5 tests)' },
  quarter: { rules: ['midpoint', 'quarter'], text: 'midpoint + quarter points' },
  angle: { rules: ['midpoint', 'angle'], text: 'midpoint + tangent angle' },
  ratio: { rules: ['midpoint', 'ratio'], text: 'midpoint + distance/length ratio' },
  bound: { rules: ['bound'], text: 'certified bound (guaranteed)' },
};

/** The procedural maps' seed (only the noise map uses it). */
const DISPLACE_SEED = 1;
/** The model name a user's file goes by (it cannot travel in a link). */
export const FILE_MODEL = 'file';

export interface WorkbenchState {
  model: string;
  mode: WorkbenchMode;
  segments: number;
  pixels: boolean;
  tolerance: number;
  pixelTolerance: number;
  rules: RuleChoice;
  centreOnly: 'both' | 'larger-edge';
  subpatch: number;
  dice: number;
  stitch: boolean;
  displace: DisplaceChoice;
  amplitude: number;
  displaceRule: DisplacementRule;
  colour: Colouring;
  wireframe: boolean;
  azimuth: number;
  elevation: number;
  zoom: number;
}

export function stateFrom(params: ParamValues): WorkbenchState {
  return {
    model: String(params.model),
    mode: params.mode as WorkbenchMode,
    segments: Number(params.segments),
    pixels: Boolean(params.pixels),
    tolerance: Number(params.tolerance),
    pixelTolerance: Number(params.pixelTolerance),
    rules: params.rules as RuleChoice,
    centreOnly: params.centreOnly as WorkbenchState['centreOnly'],
    subpatch: Number(params.subpatch),
    dice: Number(params.dice),
    stitch: Boolean(params.stitch),
    displace: params.displace as DisplaceChoice,
    amplitude: Number(params.amplitude),
    displaceRule: params.displaceRule as DisplacementRule,
    colour: params.colour as Colouring,
    wireframe: Boolean(params.wireframe),
    azimuth: Number(params.azimuth),
    elevation: Number(params.elevation),
    zoom: Number(params.zoom),
  };
}

/** What the worker needs to tessellate in this state. */
export function settingsOf(state: WorkbenchState): TessellationSettings {
  return {
    mode: state.mode,
    segments: state.segments,
    pixels: state.pixels,
    tolerance: state.tolerance,
    pixelTolerance: state.pixelTolerance,
    rules: RULE_CHOICES[state.rules]?.rules ?? ['midpoint'],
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
