/**
 * A Mesh as the workbench draws it: one vertex per triangle corner (so each triangle can have its
 * own colour: patch, depth or error), plus the wireframe's segment pairs. Built in the worker for
 * big meshes, so the page only uploads buffers; pure typed-array code, no three.js.
 *
 * A mesh bigger than the page can upload and draw without stalling (the software renderer of the
 * browser tests is the floor) is decimated for drawing by vertex clustering (view/display-decimation.ts),
 * and the figure says so. Counts and errors are always of the whole mesh.
 */
import type { Mesh } from '../../tess/core/mesh.ts';
import { decimate } from '../../view/display-decimation.ts';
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
