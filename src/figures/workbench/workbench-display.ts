/**
 * A Mesh as the workbench draws it: one vertex per triangle corner (so each triangle can have its
 * own colour: patch, depth or error), plus the wireframe's segment pairs. Built in the worker for
 * big meshes, so the page only uploads buffers; pure typed-array code, no three.js.
 *
 * A mesh bigger than the page can upload and draw without stalling (the software renderer of the
 * browser tests is the floor) is decimated for drawing: whole runs of consecutive triangles (a
 * leaf's or sub-patch's triangles are written together, so a run is a piece of surface) are kept
 * at a regular stride, and the figure says so. Counts and errors are always of the whole mesh.
 */
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { meshEdgePairs } from '../../view/mesh-geometry.ts';

/** Consecutive triangles kept or skipped together when decimating. */
const DECIMATION_RUN = 64;

export interface DisplayArrays {
  /** 9 floats per drawn triangle: its three corners. */
  positions: Float32Array;
  normals: Float32Array;
  /** Every drawn triangle's edges as segment pairs, for the wireframe. */
  edgePairs: Float32Array;
  /** The mesh triangle each drawn triangle is, when decimated; null when every triangle is drawn. */
  drawn: Uint32Array | null;
}

/** The mesh triangles to draw, at most `limit` of them, in runs; null for all of them. */
export function decimatedTriangles(triangles: number, limit: number): Uint32Array | null {
  if (triangles <= limit) return null;
  const runs = Math.ceil(triangles / DECIMATION_RUN);
  const keptRuns = Math.max(1, Math.floor(limit / DECIMATION_RUN));
  const stride = Math.ceil(runs / keptRuns);
  const kept: number[] = [];
  for (let run = 0; run < runs; run += stride) {
    for (let tri = run * DECIMATION_RUN; tri < Math.min(triangles, (run + 1) * DECIMATION_RUN); tri++) kept.push(tri);
  }
  return Uint32Array.from(kept);
}

export function displayArrays(mesh: Mesh, limit = Infinity): DisplayArrays {
  const drawn = decimatedTriangles(triangleCount(mesh), limit);
  const indices = drawn ? new Uint32Array(drawn.length * 3) : mesh.indices;
  if (drawn) drawn.forEach((tri, k) => indices.set(mesh.indices.subarray(tri * 3, tri * 3 + 3), k * 3));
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
  return { positions, normals, edgePairs: meshEdgePairs({ ...mesh, indices }), drawn };
}

export function displayTransferables(display: DisplayArrays): ArrayBuffer[] {
  const arrays = [display.positions, display.normals, display.edgePairs, ...(display.drawn ? [display.drawn] : [])];
  return arrays.map((a) => a.buffer as ArrayBuffer);
}
