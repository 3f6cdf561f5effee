/**
 * Bezier patches as base surfaces for displacement: the adapter between bezier-patch.ts and
 * displacement.ts. The patch code gives point, ∂/∂s, ∂/∂t and the twist; ∂²/∂s² and ∂²/∂t² come
 * from frame differences in displacement.ts (hasSecondDerivatives = false).
 */
import {
  type BezierPatch,
  createPatchDerivatives,
  evaluatePatchDerivatives,
  patchExtent,
  patchNormal,
} from './bezier-patch.ts';
import { type BaseSurface, type DisplacedSurface, type DisplacementOptions, createDisplacedSurface } from './displacement.ts';
import type { HeightField } from './height-map.ts';

/** The patch as a BaseSurface; its normal is the plain cross product, or patchNormal's pole fallback. */
export function baseSurfaceFromPatch(patch: BezierPatch): BaseSurface {
  const extent = patchExtent(patch);
  // Same threshold as patchNormal: |∂s × ∂t| below 1e-10·extent² is a vanished tangent.
  const tiny = 1e-10 * extent * extent;
  const d = createPatchDerivatives();
  return {
    frameAt(s, t, out) {
      evaluatePatchDerivatives(patch, s, t, d);
      out.point.set(d.point);
      out.ds.set(d.ds);
      out.dt.set(d.dt);
      out.dst.set(d.dst);
      out.hasSecondDerivatives = false;
      const a = d.ds, b = d.dt;
      const nx = a[1]! * b[2]! - a[2]! * b[1]!, ny = a[2]! * b[0]! - a[0]! * b[2]!, nz = a[0]! * b[1]! - a[1]! * b[0]!;
      const len = Math.hypot(nx, ny, nz);
      if (len > tiny && Number.isFinite(len)) {
        out.normal[0] = nx / len;
        out.normal[1] = ny / len;
        out.normal[2] = nz / len;
      } else {
        patchNormal(patch, s, t, out.normal, extent);
      }
      return out;
    },
  };
}

/** One displaced surface per patch, in model order (index them by a mesh's patchIds). */
export function displacedPatches(patches: readonly BezierPatch[], field: HeightField, options: DisplacementOptions): DisplacedSurface[] {
  return patches.map((p) => createDisplacedSurface(baseSurfaceFromPatch(p), field, options));
}
