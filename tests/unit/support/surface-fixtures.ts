/** Patch fixtures for the surface tests. */
import * as fc from 'fast-check';
import { type BezierPatch, createPatch } from '../../../src/tess/patches/bezier-patch.ts';

/**
 * A C0-joined 2×2 sheet of strongly curved bicubic patches from one 7×7 grid of control points
 * (patch (a, b) takes grid points 3a..3a+3 × 3b..3b+3, so neighbours share their border points
 * exactly but not their tangents). Patch 3 is stored with s reversed, so its shared borders run
 * opposite to its neighbours'.
 */
export function curvedSheet(): BezierPatch[] {
  const grid = (i: number, j: number): [number, number, number] => [
    i / 2 + 0.15 * Math.sin(j * 1.7),
    j / 2 + 0.15 * Math.cos(i * 1.3),
    1.2 * Math.sin(i * 1.9 + 0.4) * Math.cos(j * 1.4) + 0.5 * (((i * 7 + j * 3) % 5) - 2) * 0.3,
  ];
  const patches: BezierPatch[] = [];
  for (const [a, b] of [
    [0, 0],
    [1, 0],
    [0, 1],
    [1, 1],
  ] as const) {
    const pts: number[] = [];
    for (let j = 0; j < 4; j++) {
      for (let i = 0; i < 4; i++) {
        const ii = a === 1 && b === 1 ? 3 - i : i;
        pts.push(...grid(3 * a + ii, 3 * b + j));
      }
    }
    patches.push(createPatch(3, 3, pts));
  }
  return patches;
}

/** Random bicubic patches with coordinates in [-1, 1] over a unit square-ish base. */
export const arbBicubic = fc
  .array(fc.double({ min: -1, max: 1, noNaN: true }), { minLength: 48, maxLength: 48 })
  .map((r) => {
    const pts: number[] = [];
    for (let j = 0; j < 4; j++)
      for (let i = 0; i < 4; i++) {
        const k = (j * 4 + i) * 3;
        pts.push(i / 3 + 0.3 * r[k]!, j / 3 + 0.3 * r[k + 1]!, r[k + 2]!);
      }
    return createPatch(3, 3, pts);
  });
