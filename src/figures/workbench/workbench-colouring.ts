/**
 * The workbench's colours and legend: one colour per triangle (plain, by patch, by subdivision
 * depth, by measured error) written into a per-corner color array, and the legend that names
 * them. Pure typed-array code and plain data, no DOM, so the unit tests check it in Node.
 */
import { previewNote } from '../../view/display-decimation.ts';
import type { Mesh } from '../../tess/core/mesh.ts';
import { CATEGORY_HEX, categoryColour, levelAmount, sequentialColour, sequentialCss } from '../../view/colour-ramps.ts';
import { cssColor } from '../../view/palette.ts';
import { formatError } from './error-chart.ts';
import type { ErrorUnit } from './workbench-protocol.ts';

export type Colouring = 'plain' | 'patch' | 'depth' | 'error';

/** What is coloured: a mesh's triangles with their depth and (once measured) their error. */
export interface ColouredMesh {
  mesh: Pick<Mesh, 'indices' | 'patchIds'>;
  triangleDepth: Uint8Array;
  /** Null until the worker has measured it. */
  triangleError: Float32Array | null;
  maxError: number;
  unit: ErrorUnit;
  /** The coarse grid drawn while the worker starts. */
  preview: boolean;
  /** When decimated for drawing: the mesh triangle of each drawn triangle (workbench-display.ts). */
  drawn: Uint32Array | null;
}

const depthsSeen = new WeakMap<Uint8Array, number[]>();

/** The depths present, in increasing order (a Set, never a spread of a huge array); once per array. */
export function depthsPresent(depths: Uint8Array): number[] {
  const known = depthsSeen.get(depths);
  if (known) return known;
  const seen = new Set<number>();
  for (let k = 0; k < depths.length; k++) seen.add(depths[k]!);
  const sorted = [...seen].toSorted((a, b) => a - b);
  depthsSeen.set(depths, sorted);
  return sorted;
}

/** Error colouring waits for the measurement: until then the surface is plain. */
export function effectiveColouring(requested: Colouring, shown: ColouredMesh): Colouring {
  return requested === 'error' && !shown.triangleError ? 'plain' : requested;
}

/**
 * Writes each triangle's colour into its three corners (9 floats per triangle, linear RGB).
 * `plain` is the plain surface's colour. Returns the deepest depth the depth ramp spans.
 */
export function paintTriangles(
  out: Float32Array,
  shown: ColouredMesh,
  colouring: Colouring,
  plain: readonly [number, number, number],
): number {
  const { mesh, triangleDepth, triangleError, maxError, drawn } = shown;
  const count = drawn ? drawn.length : mesh.indices.length / 3;
  const depths = depthsPresent(triangleDepth);
  const deepest = Math.max(1, ...depths);
  const shallowest = Math.min(deepest, ...depths);
  for (let k = 0; k < count; k++) {
    const tri = drawn ? drawn[k]! : k;
    const o = k * 9;
    switch (colouring) {
      case 'plain':
        out[o] = plain[0];
        out[o + 1] = plain[1];
        out[o + 2] = plain[2];
        break;
      case 'patch':
        categoryColour(mesh.patchIds[mesh.indices[tri * 3]!]!, out, o);
        break;
      case 'depth':
        sequentialColour(levelAmount(triangleDepth[tri]!, shallowest, deepest), out, o);
        break;
      case 'error':
        sequentialColour(maxError > 0 && triangleError ? triangleError[tri]! / maxError : 0, out, o);
        break;
    }
    out.copyWithin(o + 3, o, o + 3);
    out.copyWithin(o + 6, o, o + 3);
  }
  return deepest;
}

export interface LegendSwatch {
  css: string;
  text: string;
}

export interface Legend {
  title: string;
  swatches: LegendSwatch[];
  /** More categories than swatches (patches beyond the first four). */
  more: boolean;
  /** Said when only part of the mesh is drawn, or null. */
  decimation: string | null;
}

/** What the figure says when it draws a coarser stand-in for a big mesh (workbench-display.ts). */
export function decimationNote(shown: ColouredMesh): string | null {
  if (!shown.drawn) return null;
  return previewNote(shown.drawn.length, shown.mesh.indices.length / 3);
}

/** How many patch colours the legend shows before "…". */
const LEGEND_PATCHES = 4;
const LEGEND_DEPTHS = 10;

/** The legend for a colouring the student asked for, of what is shown. */
export function legendOf(requested: Colouring, shown: ColouredMesh, patchCount: number): Legend {
  const colouring = effectiveColouring(requested, shown);
  const swatches: LegendSwatch[] = [];
  let title = '';
  let more = false;
  switch (colouring) {
    case 'plain':
      title = shown.preview ? 'Coarse preview while the worker starts' : 'Plain surface';
      break;
    case 'patch':
      title = `Colour = patch (${patchCount} in all)`;
      CATEGORY_HEX.slice(0, Math.min(patchCount, LEGEND_PATCHES)).forEach((hex, k) =>
        swatches.push({ css: cssColor(hex), text: String(k) }),
      );
      more = patchCount > LEGEND_PATCHES;
      break;
    case 'depth': {
      title = 'Colour = subdivision depth';
      const present = depthsPresent(shown.triangleDepth);
      const deepest = Math.max(1, ...present);
      for (const d of present.slice(0, LEGEND_DEPTHS))
        swatches.push({ css: sequentialCss(levelAmount(d, present[0]!, deepest)), text: String(d) });
      break;
    }
    case 'error':
      title = `Colour = measured error (${shown.unit})`;
      for (const u of [0, 0.25, 0.5, 0.75, 1])
        swatches.push({ css: sequentialCss(u), text: formatError(u * shown.maxError) });
      break;
  }
  if (requested === 'error' && !shown.triangleError) title = 'Colour by error: measuring…';
  return { title, swatches, more, decimation: decimationNote(shown) };
}
