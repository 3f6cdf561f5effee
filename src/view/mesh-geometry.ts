/** A core Mesh into a BufferGeometry without copying: the typed arrays become the attributes. */
import { BufferAttribute, BufferGeometry } from 'three';
import type { Mesh } from '../tess/core/mesh.ts';

export function meshToGeometry(mesh: Mesh): BufferGeometry {
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(mesh.positions, 3));
  geometry.setAttribute('normal', new BufferAttribute(mesh.normals, 3));
  geometry.setAttribute('uv', new BufferAttribute(mesh.params, 2));
  geometry.setIndex(new BufferAttribute(mesh.indices, 1));
  geometry.computeBoundingSphere();
  return geometry;
}

/** Every triangle edge once per triangle, as segment pairs for a thick wireframe. */
export function meshEdgePairs(mesh: Mesh): Float32Array {
  const { positions, indices } = mesh;
  const pairs = new Float32Array(indices.length * 6);
  let o = 0;
  for (let i = 0; i < indices.length; i += 3) {
    for (let e = 0; e < 3; e++) {
      const a = indices[i + e]! * 3;
      const b = indices[i + ((e + 1) % 3)]! * 3;
      pairs[o++] = positions[a]!;
      pairs[o++] = positions[a + 1]!;
      pairs[o++] = positions[a + 2]!;
      pairs[o++] = positions[b]!;
      pairs[o++] = positions[b + 1]!;
      pairs[o++] = positions[b + 2]!;
    }
  }
  return pairs;
}
