/**
 * Ray tracing strategy 1, pre-tessellation: tessellate every patch before the first ray (the
 * existing tessellateAdaptive with the certified bound, or tessellateUniform), put the triangles in
 * a bounding volume hierarchy, and answer each ray from the triangles alone.
 *
 * The BVH (ray-bvh.ts) is built with a binned surface area heuristic. Traversal visits the nearer
 * child first and skips boxes entered beyond the nearest hit so far. Among hits at exactly the
 * same distance the lowest triangle id wins, so the answer depends on the mesh alone, never on
 * the tree's shape.
 */
import { tessellateAdaptive } from '../surfaces/adaptive-tessellate.ts';
import type { BezierPatch } from '../patches/bezier-patch.ts';
import { TessInputError, requireIntegerIn, requirePositive } from '../core/errors.ts';
import type { Mesh } from '../core/mesh.ts';
import {
  type Ray,
  type RayCounters,
  type RayHit,
  type RayTracer,
  clearRayHit,
  createRayCounters,
  rayBoxEntry,
  rayTriangle,
} from './ray.ts';
import { type Bvh, MAX_BVH_DEPTH, buildBvh } from './ray-bvh.ts';
import { tessellateUniform } from '../surfaces/uniform-tessellate.ts';

/** How the surface is tessellated up front: within a world tolerance (certified), or an N × N grid per patch. */
export type Pretessellation = { kind: 'adaptive'; tolerance: number } | { kind: 'uniform'; segments: number };

/** Size cap on the triangles a pre-tessellation may hand to the BVH. */
export const MAX_PRETESSELLATED_TRIANGLES = 1 << 21;

export function validatePretessellation(tess: Pretessellation): Pretessellation {
  if (tess.kind === 'adaptive') requirePositive('pre-tessellation tolerance', tess.tolerance);
  else if (tess.kind === 'uniform') requireIntegerIn('pre-tessellation segments', tess.segments, 1, 256);
  else throw new TessInputError(`pre-tessellation must be "adaptive" or "uniform"`);
  return tess;
}

/** The mesh a pre-tessellation makes: adaptive with the certified 'bound' rule, so its tolerance is a guarantee. */
export function pretessellate(patches: readonly BezierPatch[], tess: Pretessellation): Mesh {
  validatePretessellation(tess);
  const mesh =
    tess.kind === 'adaptive'
      ? tessellateAdaptive(patches, { tolerance: tess.tolerance, rules: ['bound'] }).mesh
      : tessellateUniform(patches, tess.segments);
  if (mesh.indices.length / 3 > MAX_PRETESSELLATED_TRIANGLES) {
    throw new TessInputError(
      `pre-tessellation made ${mesh.indices.length / 3} triangles, more than the cap ${MAX_PRETESSELLATED_TRIANGLES}; use a larger tolerance`,
    );
  }
  return mesh;
}

const bary = new Float64Array(3);

export class PretessellatedTracer implements RayTracer {
  readonly strategy = 'pretessellate' as const;
  readonly counters: RayCounters = createRayCounters();
  readonly mesh: Mesh;
  readonly bvh: Bvh;
  /** Wall time of building the BVH (the rest of the set-up is tessellating). */
  readonly bvhMs: number;
  private readonly stack = new Int32Array(MAX_BVH_DEPTH * 2 + 4);

  constructor(patches: readonly BezierPatch[], tess: Pretessellation) {
    this.mesh = pretessellate(patches, tess);
    const started = performance.now();
    this.bvh = buildBvh(this.mesh);
    this.bvhMs = performance.now() - started;
    this.counters.nodesBuilt = this.bvh.nodeCount;
    this.counters.trianglesBuilt = this.mesh.indices.length / 3;
    this.counters.depthCapHits = this.bvh.depthCapHits;
  }

  intersect(ray: Ray, hit: RayHit, dMax = Infinity): boolean {
    clearRayHit(hit);
    const c = this.counters;
    c.rays++;
    const { boxes, firstOrSecond, counts, order, nodeCount } = this.bvh;
    if (nodeCount === 0) return false;
    const { positions, indices } = this.mesh;
    const stack = this.stack;
    let best = dMax,
      bestTriangle = -1,
      bestU = 0,
      bestV = 0;
    let top = 0;
    c.boxTests++;
    if (rayBoxEntry(ray, boxes, 0, 0, best) === Infinity) return false;
    stack[top++] = 0;
    while (top > 0) {
      const node = stack[--top]!;
      const count = counts[node]!;
      if (count > 0) {
        const first = firstOrSecond[node]!;
        for (let k = first; k < first + count; k++) {
          const f = order[k]!;
          const a = indices[f * 3]! * 3,
            b = indices[f * 3 + 1]! * 3,
            v = indices[f * 3 + 2]! * 3;
          c.triangleTests++;
          if (
            rayTriangle(
              ray,
              positions[a]!,
              positions[a + 1]!,
              positions[a + 2]!,
              positions[b]!,
              positions[b + 1]!,
              positions[b + 2]!,
              positions[v]!,
              positions[v + 1]!,
              positions[v + 2]!,
              0,
              best,
              bary,
              f < bestTriangle,
            )
          ) {
            best = bary[0]!;
            bestTriangle = f;
            bestU = bary[1]!;
            bestV = bary[2]!;
          }
        }
        continue;
      }
      // Both children's boxes; the nearer goes on top of the stack.
      const left = node + 1,
        right = firstOrSecond[node]!;
      c.boxTests += 2;
      const dl = rayBoxEntry(ray, boxes, left * 6, 0, best);
      const dr = rayBoxEntry(ray, boxes, right * 6, 0, best);
      if (dl <= dr) {
        if (dr !== Infinity) stack[top++] = right;
        if (dl !== Infinity) stack[top++] = left;
      } else {
        if (dl !== Infinity) stack[top++] = left;
        stack[top++] = right;
      }
    }
    if (bestTriangle < 0) return false;
    this.fillHit(hit, bestTriangle, best, bestU, bestV);
    c.hits++;
    return true;
  }

  /** (s, t), patch and normal at barycentric (u, v) of triangle f, interpolated from its vertices. */
  private fillHit(hit: RayHit, f: number, distance: number, u: number, v: number): void {
    const { params, normals, patchIds, indices } = this.mesh;
    const a = indices[f * 3]!,
      b = indices[f * 3 + 1]!,
      c = indices[f * 3 + 2]!;
    const w = 1 - u - v;
    hit.hit = true;
    hit.distance = distance;
    hit.patch = patchIds[a]!;
    hit.s = w * params[a * 2]! + u * params[b * 2]! + v * params[c * 2]!;
    hit.t = w * params[a * 2 + 1]! + u * params[b * 2 + 1]! + v * params[c * 2 + 1]!;
    const nx = w * normals[a * 3]! + u * normals[b * 3]! + v * normals[c * 3]!;
    const ny = w * normals[a * 3 + 1]! + u * normals[b * 3 + 1]! + v * normals[c * 3 + 1]!;
    const nz = w * normals[a * 3 + 2]! + u * normals[b * 3 + 2]! + v * normals[c * 3 + 2]!;
    const len = Math.hypot(nx, ny, nz) || 1;
    hit.normal[0] = nx / len;
    hit.normal[1] = ny / len;
    hit.normal[2] = nz / len;
  }

  retainedBytes(): number {
    const m = this.mesh;
    const b = this.bvh;
    return (
      m.positions.byteLength +
      m.normals.byteLength +
      m.params.byteLength +
      m.patchIds.byteLength +
      m.indices.byteLength +
      b.boxes.byteLength +
      b.firstOrSecond.byteLength +
      b.counts.byteLength +
      b.order.byteLength
    );
  }

  retainedNodes(): number {
    return this.bvh.nodeCount;
  }

  retainedTriangles(): number {
    return this.mesh.indices.length / 3;
  }
}
