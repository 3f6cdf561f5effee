/** Crack detection for surface meshes, shared by the adaptive, mixed and CLI tests. */
import type { BezierPatch } from '../../../src/tess/patches/bezier-patch.ts';
import type { Mesh } from '../../../src/tess/core/mesh.ts';
import { findCracks } from '../../../src/tess/patches/mesh-topology.ts';

/**
 * Open edges (used by one triangle after welding by position) and, of those, the cracks: not lying
 * along a patch border that no other patch shares.
 */
export function countCracks(patches: readonly BezierPatch[], mesh: Mesh): { open: number; cracks: number } {
  const { open, cracks } = findCracks(patches, mesh);
  return { open, cracks };
}
