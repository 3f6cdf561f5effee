/**
 * The output stage of displacement in every mode: a finished base mesh with each vertex moved to
 * D(s, t) of its patch and given the recomputed normal, and shared patch borders welded so the
 * crack-free base stays crack-free.
 */
import { TessInputError } from '../core/errors.ts';
import type { Mesh } from '../core/mesh.ts';
import type { DisplacedSurface } from './displaced-surface.ts';

export interface DisplaceMeshOptions {
  /**
   * Make vertices that share a base position on patch borders share their displaced position and
   * normal too (the average over the patches). Default true. Each patch samples the map in its own
   * (s, t), so two patches meeting at a border generally disagree on the height there; without this
   * a crack-free base mesh opens up along every shared border.
   */
  weldBorders?: boolean;
}

/**
 * The mesh with every vertex moved to D(s, t) of its patch and given the recomputed normal N'
 * (params, patchIds and indices are shared with the input, positions and normals are new arrays).
 * The output stage for all three modes: tessellate the base (with a displacement-aware split rule
 * in adaptive and mixed modes), then displace its vertices here.
 */
export function displaceMesh(
  mesh: Mesh,
  surfaces: readonly DisplacedSurface[],
  options: DisplaceMeshOptions = {},
): Mesh {
  const { positions: P0, params: ST, patchIds } = mesh;
  const count = P0.length / 3;
  const positions = new Float32Array(count * 3);
  const normals = new Float32Array(count * 3);
  const p = new Float64Array(3),
    n = new Float64Array(3);
  for (let v = 0; v < count; v++) {
    const surface = surfaces[patchIds[v]!];
    if (!surface)
      throw new TessInputError(
        `mesh vertex ${v} names patch ${patchIds[v]!}, but only ${surfaces.length} surfaces were given`,
      );
    surface.pointAndNormalAt(ST[v * 2]!, ST[v * 2 + 1]!, p, n);
    positions.set(p, v * 3);
    normals.set(n, v * 3);
  }
  if (options.weldBorders ?? true) weldBorderVertices(P0, ST, positions, normals);
  return { positions, normals, params: mesh.params, patchIds: mesh.patchIds, indices: mesh.indices };
}

/** Averages displaced positions and normals over border vertices with bit-identical base positions. */
function weldBorderVertices(
  base: Float32Array,
  st: Float32Array,
  positions: Float32Array,
  normals: Float32Array,
): void {
  const groups = new Map<string, number[]>();
  for (let v = 0; v < base.length / 3; v++) {
    const s = st[v * 2]!,
      t = st[v * 2 + 1]!;
    if (s !== 0 && s !== 1 && t !== 0 && t !== 1) continue;
    const key = `${base[v * 3]!},${base[v * 3 + 1]!},${base[v * 3 + 2]!}`;
    const group = groups.get(key);
    if (group) group.push(v);
    else groups.set(key, [v]);
  }
  for (const group of groups.values()) {
    if (group.length < 2) continue;
    let px = 0,
      py = 0,
      pz = 0,
      nx = 0,
      ny = 0,
      nz = 0;
    for (const v of group) {
      px += positions[v * 3]!;
      py += positions[v * 3 + 1]!;
      pz += positions[v * 3 + 2]!;
      nx += normals[v * 3]!;
      ny += normals[v * 3 + 1]!;
      nz += normals[v * 3 + 2]!;
    }
    const k = 1 / group.length;
    const len = Math.hypot(nx, ny, nz);
    for (const v of group) {
      positions[v * 3] = px * k;
      positions[v * 3 + 1] = py * k;
      positions[v * 3 + 2] = pz * k;
      // Opposite normals (a fold) would cancel: keep each vertex's own normal then.
      if (len > 1e-6) {
        normals[v * 3] = nx / len;
        normals[v * 3 + 1] = ny / len;
        normals[v * 3 + 2] = nz / len;
      }
    }
  }
}
