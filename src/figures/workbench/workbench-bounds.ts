/** The box around a model's control points (it holds the surface: convex hull property). Pure. */
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';

export interface Box {
  lo: [number, number, number];
  hi: [number, number, number];
}

export function controlPointBox(patches: readonly BezierPatch[]): Box {
  const lo: [number, number, number] = [Infinity, Infinity, Infinity];
  const hi: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (const patch of patches) {
    for (let k = 0; k < patch.points.length; k += 3) {
      for (let c = 0; c < 3; c++) {
        lo[c] = Math.min(lo[c]!, patch.points[k + c]!);
        hi[c] = Math.max(hi[c]!, patch.points[k + c]!);
      }
    }
  }
  return { lo, hi };
}

/** The box's diagonal, or 1 for an empty or degenerate model. */
export function boxDiagonal({ lo, hi }: Box): number {
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
}
