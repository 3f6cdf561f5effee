/**
 * A coarser stand-in for drawing a mesh too big for the renderer to draw without holding the page
 * (the software renderer of a computer without a graphics driver, as in the browser tests): made of
 * the mesh's own triangles and vertices. Pure typed-array code, no three.js, so a worker can run it.
 * Counts and errors stay those of the whole mesh; a figure that draws a stand-in says so.
 */
import { triangleCount, type Mesh } from '../tess/core/mesh.ts';

/** A decimated mesh for drawing: which mesh triangles are kept, and each corner's stand-in vertex. */
export interface Decimation {
  triangles: Uint32Array;
  /** Per kept triangle, its three corners' representative vertices (3 per triangle). */
  corners: Uint32Array;
}

/**
 * Vertex clustering in each patch's (s, t) square: a G × G grid of cells per patch, every vertex
 * moved to its cell's first vertex, and a triangle kept when its corners fall in three different
 * cells (once per triple of cells). Vertices on a patch's border keep their place (each is its own
 * cell): a neighbouring patch clusters its side of the border differently, and moving them would
 * open gaps along every seam. What remains is a coarse mesh made of the mesh's own triangles and
 * vertices that still covers the surface, with G chosen so it has at most about `limit` triangles
 * (more when the borders alone need more). Null when the mesh is within the limit already.
 */
export function decimate(mesh: Mesh, limit: number): Decimation | null {
  const triangles = triangleCount(mesh);
  if (triangles <= limit) return null;
  const { params, patchIds, indices } = mesh;
  let patches = 0;
  for (let v = 0; v < patchIds.length; v++) patches = Math.max(patches, patchIds[v]! + 1);
  // A G × G grid makes at most 2 G² triangles per patch.
  for (
    let grid = Math.max(1, Math.floor(Math.sqrt(limit / (2 * Math.max(1, patches)))));
    grid >= 1;
    grid = Math.floor(grid * 0.8)
  ) {
    const result = clusterAt(grid, patches, params, patchIds, indices);
    if (result.triangles.length <= limit || grid === 1) return result;
  }
  return clusterAt(1, patches, params, patchIds, indices);
}

/** A vertex this close to s or t = 0 or 1 lies on its patch's border. */
const BORDER_EPSILON = 1e-6;

function clusterAt(
  grid: number,
  patches: number,
  params: Float32Array,
  patchIds: Uint32Array,
  indices: Uint32Array,
): Decimation {
  const vertices = patchIds.length;
  const firstBorderCell = patches * grid * grid;
  const cellOf = new Float64Array(vertices);
  const representative = new Map<number, number>();
  const rep = new Uint32Array(vertices);
  for (let v = 0; v < vertices; v++) {
    const s = params[v * 2]!,
      t = params[v * 2 + 1]!;
    if (s <= BORDER_EPSILON || s >= 1 - BORDER_EPSILON || t <= BORDER_EPSILON || t >= 1 - BORDER_EPSILON) {
      cellOf[v] = firstBorderCell + v;
      rep[v] = v;
      continue;
    }
    const i = Math.min(grid - 1, Math.floor(s * grid));
    const j = Math.min(grid - 1, Math.floor(t * grid));
    const cell = (patchIds[v]! * grid + i) * grid + j;
    cellOf[v] = cell;
    let r = representative.get(cell);
    if (r === undefined) representative.set(cell, (r = v));
    rep[v] = r;
  }
  const seen = new Set<string>();
  const kept: number[] = [];
  const corners: number[] = [];
  for (let tri = 0; tri < indices.length / 3; tri++) {
    const a = indices[tri * 3]!,
      b = indices[tri * 3 + 1]!,
      c = indices[tri * 3 + 2]!;
    const ca = cellOf[a]!,
      cb = cellOf[b]!,
      cc = cellOf[c]!;
    if (ca === cb || cb === cc || ca === cc) continue;
    const low = Math.min(ca, cb, cc),
      high = Math.max(ca, cb, cc);
    const key = `${low},${ca + cb + cc - low - high},${high}`;
    if (seen.has(key)) continue;
    seen.add(key);
    kept.push(tri);
    corners.push(rep[a]!, rep[b]!, rep[c]!);
  }
  return { triangles: Uint32Array.from(kept), corners: Uint32Array.from(corners) };
}

/** What a figure says when it draws a stand-in: how many of how many, and that the numbers are of all. */
export function previewNote(drawn: number, total: number): string {
  const count = (n: number): string => n.toLocaleString('en-US');
  return `Preview: ${count(drawn)} of ${count(total)} triangles drawn; the numbers are of all of them.`;
}
