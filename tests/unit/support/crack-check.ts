/** Crack detection for surface meshes, shared by the adaptive, mixed and CLI tests. */
import type { BezierPatch } from '../../../src/tess/bezier-patch.ts';
import type { Mesh } from '../../../src/tess/mesh.ts';
import { openEdges } from '../../../src/tess/mesh-topology.ts';
import { type PatchBorder, findSharedBorders } from '../../../src/tess/patch-borders.ts';

function bordersOf(s: number, t: number): PatchBorder[] {
  const out: PatchBorder[] = [];
  if (s === 0) out.push('s0');
  if (s === 1) out.push('s1');
  if (t === 0) out.push('t0');
  if (t === 1) out.push('t1');
  return out;
}

/**
 * Open edges (used by one triangle after welding by position) that are cracks: not lying along a
 * patch border that no other patch shares. Returns { open, cracks }.
 */
export function countCracks(patches: readonly BezierPatch[], mesh: Mesh): { open: number; cracks: number } {
  const shared = new Set<string>();
  for (const sb of findSharedBorders(patches)) {
    shared.add(`${sb.patchA}:${sb.borderA}`);
    shared.add(`${sb.patchB}:${sb.borderB}`);
  }
  const open = openEdges(mesh);
  let cracks = 0;
  for (const e of open) {
    const pa = mesh.patchIds[e.a]!, pb = mesh.patchIds[e.b]!;
    const ba = bordersOf(mesh.params[e.a * 2]!, mesh.params[e.a * 2 + 1]!);
    const bb = bordersOf(mesh.params[e.b * 2]!, mesh.params[e.b * 2 + 1]!);
    const common = pa === pb ? ba.filter((b) => bb.includes(b)) : [];
    const natural = common.some((b) => !shared.has(`${pa}:${b}`));
    if (!natural) cracks++;
  }
  return { open: open.length, cracks };
}
