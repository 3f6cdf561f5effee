/**
 * A triangle mesh as plain typed arrays, so it goes zero-copy into a three.js BufferGeometry and can
 * be transferred to or from a Web Worker.
 *
 * - positions, normals: 3 floats per vertex
 * - params: the (s, t) of each vertex on its own patch, 2 floats per vertex
 * - patchIds: which patch (0-based, in model order) each vertex belongs to
 * - indices: 3 vertex indices per triangle, counter-clockwise seen from the normal side
 */
export interface Mesh {
  positions: Float32Array;
  normals: Float32Array;
  params: Float32Array;
  patchIds: Uint32Array;
  indices: Uint32Array;
}

export function vertexCount(mesh: Mesh): number {
  return mesh.positions.length / 3;
}

export function triangleCount(mesh: Mesh): number {
  return mesh.indices.length / 3;
}

/** The buffers of a mesh, for the transfer list of postMessage. */
export function meshTransferables(mesh: Mesh): ArrayBuffer[] {
  return [mesh.positions, mesh.normals, mesh.params, mesh.patchIds, mesh.indices].map((a) => a.buffer as ArrayBuffer);
}
