/**
 * A Mesh as the workbench draws it: one vertex per triangle corner (so each triangle can have its
 * own colour: patch, depth or error), plus the wireframe's segment pairs. Built in the worker for
 * big meshes, so the page only uploads buffers; pure typed-array code, no three.js.
 *
 * A mesh bigger than the page can upload and draw without stalling (the software renderer of the
 * browser tests is the floor) is decimated for drawing by vertex clustering (decimate, below),
 * and the figure says so. Counts and errors are always of the whole mesh.
 */
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { meshEdgePairs } from '../../view/mesh-geometry.ts';

export interface DisplayArrays {
  /** 9 floats per drawn triangle: its three corners. */
  positions: Float32Array;
  normals: Float32Array;
  /** Every drawn triangle's edges as segment pairs, for the wireframe. */
  edgePairs: Float32Array;
  /** The mesh triangle each drawn triangle stands for, when decimated; null when every triangle is drawn. */
  drawn: Uint32Array | null;
}

/** A decimated mesh for drawing: which mesh triangles are kept, and each corner's stand-in vertex. */
export interface Decimation {
  triangles: Uint32Array;
  /** Per kept triangle, its three corners' representative vertices (3 per triangle). */
  corners: Uint32Array;
}

/**
 * Vertex clustering in each patch's (s, t) square: a G × G grid of cells per patch, every vertex
 * moved to its cell's first vertex, and a triangle kept when its corners fall in three different
 * cells (once per triple of cells). What remains is a coarse mesh made of the mesh's own
 * triangles and vertices that still covers the surface, with G chosen so it has at most about
 * `limit` triangles. Null when the mesh is within the limit already.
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
    const result = clusterAt(grid, params, patchIds, indices);
    if (result.triangles.length <= limit || grid === 1) return result;
  }
  return clusterAt(1, params, patchIds, indices);
}

function clusterAt(grid: number, params: Float32Array, patchIds: Uint32Array, indices: Uint32Array): Decimation {
  const cellOf = new Float64Array(patchIds.length);
  const representative = new Map<number, number>();
  const rep = new Uint32Array(patchIds.length);
  for (let v = 0; v < patchIds.length; v++) {
    const i = Math.min(grid - 1, Math.floor(params[v * 2]! * grid));
    const j = Math.min(grid - 1, Math.floor(params[v * 2 + 1]! * grid));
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
    const key = [ca, cb, cc].toSorted((x, y) => x - y).join(',');
    if (seen.has(key)) continue;
    seen.add(key);
    kept.push(tri);
    corners.push(rep[a]!, rep[b]!, rep[c]!);
  }
  return { triangles: Uint32Array.from(kept), corners: Uint32Array.from(corners) };
}

export function displayArrays(mesh: Mesh, limit = Infinity): DisplayArrays {
  const decimation = decimate(mesh, limit);
  const indices = decimation ? decimation.corners : mesh.indices;
  const corners = indices.length;
  const positions = new Float32Array(corners * 3);
  const normals = new Float32Array(corners * 3);
  for (let k = 0; k < corners; k++) {
    const v = indices[k]! * 3;
    for (let c = 0; c < 3; c++) {
      positions[k * 3 + c] = mesh.positions[v + c]!;
      normals[k * 3 + c] = mesh.normals[v + c]!;
    }
  }
  return { positions, normals, edgePairs: meshEdgePairs({ ...mesh, indices }), drawn: decimation?.triangles ?? null };
}

export function displayTransferables(display: DisplayArrays): ArrayBuffer[] {
  const arrays = [display.positions, display.normals, display.edgePairs, ...(display.drawn ? [display.drawn] : [])];
  return arrays.map((a) => a.buffer as ArrayBuffer);
}
