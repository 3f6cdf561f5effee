/**
 * The model registry: the Newell teaset (original coordinates) and single-patch presets.
 * A model is `{ name, patches, upAxis }`; patches are in file order (patch ids are these indices).
 */
import { bicubicPatch, type BezierPatch } from '../bezier-patch.ts';
import { TessInputError } from '../../core/errors.ts';
import { parseTeaset } from './patch-formats.ts';
import { TEAPOT_TEXT } from './teapot-data.ts';
import { TEACUP_TEXT } from './teacup-data.ts';
import { TEASPOON_TEXT } from './teaspoon-data.ts';

export type UpAxis = 'y' | 'z';

export interface PatchModel {
  readonly name: string;
  readonly patches: readonly BezierPatch[];
  /** Which axis points up in the model's own coordinates (teapot: z; teacup, teaspoon: y). */
  readonly upAxis: UpAxis;
}

export const TEASET_MODEL_NAMES = ['teapot', 'teacup', 'teaspoon'] as const;
export const PRESET_MODEL_NAMES = ['saddle', 'wave', 'bump', 'flat', 'collapsed-edge', 'four-outcomes'] as const;
export type ModelName = (typeof TEASET_MODEL_NAMES)[number] | (typeof PRESET_MODEL_NAMES)[number];
export const MODEL_NAMES: readonly ModelName[] = [...TEASET_MODEL_NAMES, ...PRESET_MODEL_NAMES];

/** A bicubic net from P(i, j), i = 0..3 along s, j = 0..3 along t (stored in teaset order). */
function netPatch(point: (i: number, j: number) => [number, number, number]): BezierPatch {
  const pts: [number, number, number][] = [];
  for (let j = 0; j < 4; j++) for (let i = 0; i < 4; i++) pts.push(point(i, j));
  return bicubicPatch(pts);
}

/** A bicubic net over the square [-1, 1]² (x along s, y along t) with heights z(i, j). */
function heightPatch(z: (i: number, j: number) => number): BezierPatch {
  return netPatch((i, j) => [-1 + (2 * i) / 3, -1 + (2 * j) / 3, z(i, j)]);
}

/** Flat square: every tessellation is exact (two triangles suffice). */
export function flatPatch(): BezierPatch {
  return heightPatch(() => 0);
}

/**
 * Saddle z = x·y (a hyperbolic paraboloid; bilinear, so the net is z_ij = x_i·y_j). Its edges are
 * straight, so only the centre test fails at the root: the lecture's "split both" case.
 */
export function saddlePatch(): BezierPatch {
  return heightPatch((i, j) => (-1 + (2 * i) / 3) * (-1 + (2 * j) / 3));
}

/** A wave along s (S-shaped across the s-direction), gently tilted in t: splits mostly in s. */
export function wavePatch(): BezierPatch {
  const wave = [0, 0.9, -0.9, 0];
  return heightPatch((i, j) => wave[i]! + 0.1 * j);
}

/** A bump: the four inner control points raised. */
export function bumpPatch(): BezierPatch {
  return heightPatch((i, j) => ((i === 1 || i === 2) && (j === 1 || j === 2) ? 1.2 : 0));
}

/**
 * A dome quarter whose s = 0 edge is collapsed to the apex (like the teapot lid top): the
 * pole case for normals. P[0][0..3] are four copies of the apex.
 */
export function collapsedEdgePatch(): BezierPatch {
  const k = 0.5522847498; // 4(√2 − 1)/3: the cubic quarter-circle handle length
  const ring: [number, number][] = [
    [1, 0],
    [1, k],
    [k, 1],
    [0, 1],
  ];
  const radii = [0, 0.55, 1, 1];
  const heights = [1, 1, 0.55, 0];
  return netPatch((i, j) => [radii[i]! * ring[j]![0], radii[i]! * ring[j]![1], heights[i]!]);
}

/**
 * A patch on which the midpoint rule at FOUR_OUTCOMES_TOLERANCE makes all four decisions (split s,
 * split t, split both, accept): a strong wave along s plus a weaker bend along t and a twist.
 */
export function fourOutcomesPatch(): BezierPatch {
  const waveS = [0, 1.2, -1.2, 0];
  const bendT = [0, 0.35, 0.35, 0];
  return heightPatch((i, j) => waveS[i]! + bendT[j]! + 0.15 * (i - 1.5) * (j - 1.5));
}
/** World-unit tolerance that goes with fourOutcomesPatch (midpoint rule). */
export const FOUR_OUTCOMES_TOLERANCE = 0.05;

const cache = new Map<ModelName, PatchModel>();

/** The named model (built once, then shared; treat it as read-only). */
export function getModel(name: ModelName): PatchModel {
  const hit = cache.get(name);
  if (hit) return hit;
  const model = buildModel(name);
  cache.set(name, model);
  return model;
}

export function isModelName(name: string): name is ModelName {
  return (MODEL_NAMES as readonly string[]).includes(name);
}

/** Like getModel for a string from a user; throws TessInputError listing the names. */
export function requireModel(name: string): PatchModel {
  if (!isModelName(name)) throw new TessInputError(`unknown model "${name}"; use one of ${MODEL_NAMES.join(', ')}`);
  return getModel(name);
}

function buildModel(name: ModelName): PatchModel {
  switch (name) {
    case 'teapot':
      return { name, patches: parseTeaset(TEAPOT_TEXT), upAxis: 'z' };
    case 'teacup':
      return { name, patches: parseTeaset(TEACUP_TEXT), upAxis: 'y' };
    case 'teaspoon':
      return { name, patches: parseTeaset(TEASPOON_TEXT), upAxis: 'y' };
    case 'saddle':
      return { name, patches: [saddlePatch()], upAxis: 'z' };
    case 'wave':
      return { name, patches: [wavePatch()], upAxis: 'z' };
    case 'bump':
      return { name, patches: [bumpPatch()], upAxis: 'z' };
    case 'flat':
      return { name, patches: [flatPatch()], upAxis: 'z' };
    case 'collapsed-edge':
      return { name, patches: [collapsedEdgePatch()], upAxis: 'z' };
    case 'four-outcomes':
      return { name, patches: [fourOutcomesPatch()], upAxis: 'z' };
  }
}
