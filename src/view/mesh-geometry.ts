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

/**
 * The wireframe of a surface geometry for LineSegments: its position attribute shared, an index
 * of each triangle's three edges. A typed loop, where a material's `wireframe: true` makes three.js
 * build the same index in a plain array on the first draw (seconds on a large displaced mesh).
 * Disposing it frees the shared positions too: dispose it with the surface's geometry.
 */
export function wireframeGeometryOf(surface: BufferGeometry): BufferGeometry {
  const wire = new BufferGeometry();
  const triangles = surface.index?.array;
  const position = surface.getAttribute('position');
  if (!triangles || !position) return wire;
  wire.setAttribute('position', position);
  const edges = new Uint32Array(triangles.length * 2);
  for (let i = 0, o = 0; i < triangles.length; i += 3) {
    const a = triangles[i]!,
      b = triangles[i + 1]!,
      c = triangles[i + 2]!;
    edges[o++] = a;
    edges[o++] = b;
    edges[o++] = b;
    edges[o++] = c;
    edges[o++] = c;
    edges[o++] = a;
  }
  wire.setIndex(new BufferAttribute(edges, 1));
  wire.boundingSphere = surface.boundingSphere;
  return wire;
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
