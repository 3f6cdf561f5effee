/**
 * A Mesh as the workbench draws it: one vertex per triangle corner (so each triangle can have its
 * own colour: patch, depth or error), plus the wireframe's segment pairs. Built in the worker for
 * big meshes, so the page only uploads buffers; pure typed-array code, no three.js.
 */
import { triangleCount, type Mesh } from '../../tess/core/mesh.ts';
import { meshEdgePairs } from '../../view/mesh-geometry.ts';

export interface DisplayArrays {
  /** 9 floats per triangle: its three corners. */
  positions: Float32Array;
  normals: Float32Array;
  /** Every triangle edge as a segment pair, for a thick wireframe. */
  edgePairs: Float32Array;
}

export function displayArrays(mesh: Mesh): DisplayArrays {
  const corners = triangleCount(mesh) * 3;
  const positions = new Float32Array(corners * 3);
  const normals = new Float32Array(corners * 3);
  for (let k = 0; k < corners; k++) {
    const v = mesh.indices[k]! * 3;
    for (let c = 0; c < 3; c++) {
      positions[k * 3 + c] = mesh.positions[v + c]!;
      normals[k * 3 + c] = mesh.normals[v + c]!;
    }
  }
  return { positions, normals, edgePairs: meshEdgePairs(mesh) };
}

export function displayTransferables(display: DisplayArrays): ArrayBuffer[] {
  return [display.positions, display.normals, display.edgePairs].map((a) => a.buffer as ArrayBuffer);
}
