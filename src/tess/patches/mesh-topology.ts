/**
 * Mesh topology helpers: weld vertices by exact position, and find the edges used by only one
 * triangle. A crack (T-junction gap) shows up as such an edge inside the surface; the natural
 * openings of a model (the teapot's lid gap, the spout's mouth) are the others.
 */
import type { BezierPatch } from './bezier-patch.ts';
import type { Mesh } from '../core/mesh.ts';
import { type PatchBorder, findSharedBorders } from './patch-borders.ts';

export interface Welding {
  /** For each mesh vertex, the id of its welded vertex (0..uniqueCount-1). */
  weldedId: Uint32Array;
  uniqueCount: number;
  /** For each welded id, one mesh vertex at that position. */
  representative: Uint32Array;
}

/** Welds vertices whose Float32 positions are bit-identical (−0 and +0 count as equal). */
export function weldByPosition(mesh: Mesh): Welding {
  const count = mesh.positions.length / 3;
  const weldedId = new Uint32Array(count);
  const ids = new Map<string, number>();
  const reps: number[] = [];
  const p = mesh.positions;
  for (let v = 0; v < count; v++) {
    // +0 turns −0 into 0 so both weld.
    const key = `${p[v * 3]! + 0},${p[v * 3 + 1]! + 0},${p[v * 3 + 2]! + 0}`;
    let id = ids.get(key);
    if (id === undefined) {
      id = reps.length;
      ids.set(key, id);
      reps.push(v);
    }
    weldedId[v] = id;
  }
  return { weldedId, uniqueCount: reps.length, representative: Uint32Array.from(reps) };
}

export interface EdgeUse {
  /** Mesh vertex indices of the edge's ends (from the first triangle that used it). */
  a: number;
  b: number;
  /** How many non-degenerate triangles use the edge after welding. */
  uses: number;
}

/**
 * Every edge of the welded mesh with its use count. Triangles that collapse after welding (two
 * corners at one position, as at a pole) are skipped: they cover no area.
 */
export function edgeUses(mesh: Mesh, welding: Welding = weldByPosition(mesh)): EdgeUse[] {
  const { weldedId } = welding;
  const edges = new Map<number, EdgeUse>();
  const idx = mesh.indices;
  const n = welding.uniqueCount;
  for (let k = 0; k < idx.length; k += 3) {
    const v0 = idx[k]!,
      v1 = idx[k + 1]!,
      v2 = idx[k + 2]!;
    const w0 = weldedId[v0]!,
      w1 = weldedId[v1]!,
      w2 = weldedId[v2]!;
    if (w0 === w1 || w1 === w2 || w2 === w0) continue;
    for (const [va, vb, wa, wb] of [
      [v0, v1, w0, w1],
      [v1, v2, w1, w2],
      [v2, v0, w2, w0],
    ] as const) {
      const key = Math.min(wa, wb) * n + Math.max(wa, wb);
      const e = edges.get(key);
      if (e) e.uses++;
      else edges.set(key, { a: va, b: vb, uses: 1 });
    }
  }
  return [...edges.values()];
}

/** Edges used by exactly one triangle after welding by position (openings and cracks). */
export function openEdges(mesh: Mesh, welding?: Welding): EdgeUse[] {
  return edgeUses(mesh, welding).filter((e) => e.uses === 1);
}

function bordersAt(s: number, t: number): PatchBorder[] {
  const out: PatchBorder[] = [];
  if (s === 0) out.push('s0');
  if (s === 1) out.push('s1');
  if (t === 0) out.push('t0');
  if (t === 1) out.push('t1');
  return out;
}

export interface CrackReport {
  /** Edges used once after welding by position. */
  open: number;
  /** Of those, the cracks: not along a patch border that no other patch shares. */
  cracks: number;
  /** Every open edge (mesh vertex indices): the natural openings and the cracks. */
  openEdges: EdgeUse[];
  /** The crack edges (mesh vertex indices), e.g. to draw them magnified; a subset of openEdges. */
  crackEdges: EdgeUse[];
}

/**
 * Cracks of a surface mesh made from `patches` (mesh.patchIds and mesh.params (s, t) say where each
 * vertex is): after welding by position, an edge used by one triangle is a natural opening when both
 * its ends lie on the same border of one patch and no other patch shares that border (the teapot's
 * lid gap, the spout's mouth); every other such edge is a crack.
 */
export function findCracks(patches: readonly BezierPatch[], mesh: Mesh): CrackReport {
  const shared = new Set<string>();
  for (const sb of findSharedBorders(patches)) {
    shared.add(`${sb.patchA}:${sb.borderA}`);
    shared.add(`${sb.patchB}:${sb.borderB}`);
  }
  const open = openEdges(mesh);
  const crackEdges: EdgeUse[] = [];
  for (const e of open) {
    const pa = mesh.patchIds[e.a]!,
      pb = mesh.patchIds[e.b]!;
    const ba = bordersAt(mesh.params[e.a * 2]!, mesh.params[e.a * 2 + 1]!);
    const bb = bordersAt(mesh.params[e.b * 2]!, mesh.params[e.b * 2 + 1]!);
    const common = pa === pb ? ba.filter((b) => bb.includes(b)) : [];
    if (!common.some((b) => !shared.has(`${pa}:${b}`))) crackEdges.push(e);
  }
  return { open: open.length, cracks: crackEdges.length, openEdges: open, crackEdges };
}
