/**
 * Ray tracing strategy 1, pre-tessellation: tessellate every patch before the first ray (the
 * existing tessellateAdaptive with the certified bound, or tessellateUniform), put the triangles in
 * a bounding volume hierarchy, and answer each ray from the triangles alone.
 *
 * The BVH: median split of the triangles' centroids along the widest axis of their centroid box,
 * down to BVH_LEAF_TRIANGLES per leaf or MAX_BVH_DEPTH levels (a depth cap, reported). Flattened in
 * depth-first order: an inner node's first child is the next node, the second is stored.
 * Traversal visits the nearer child first and skips boxes entered beyond the nearest hit so far.
 */
import { tessellateAdaptive } from '../surfaces/adaptive-tessellate.ts';
import type { BezierPatch } from '../patches/bezier-patch.ts';
import { TessInputError, requireIntegerIn, requirePositive } from '../core/errors.ts';
import type { Mesh } from '../core/mesh.ts';
import {
  type Ray, type RayCounters, type RayHit, type RayTracer,
  boxOfPoints, clearRayHit, createRayCounters, rayBoxEntry, rayTriangle,
} from './ray.ts';
import { tessellateUniform } from '../surfaces/uniform-tessellate.ts';

/** How the surface is tessellated up front: within a world tolerance (certified), or an N × N grid per patch. */
export type Pretessellation = { kind: 'adaptive'; tolerance: number } | { kind: 'uniform'; segments: number };

export const BVH_LEAF_TRIANGLES = 4;
export const MAX_BVH_DEPTH = 48;
/** Size cap on the triangles a pre-tessellation may hand to the BVH. */
export const MAX_PRETESSELLATED_TRIANGLES = 1 << 21;

export interface Bvh {
  /** 6 numbers per node: x0 y0 z0 x1 y1 z1. */
  boxes: Float64Array;
  /** Leaf: index of its first triangle in `order`; inner node: index of its second child. */
  firstOrSecond: Int32Array;
  /** Triangles in a leaf; 0 marks an inner node. */
  counts: Int32Array;
  /** Triangle ids (into mesh.indices / 3), grouped by leaf. */
  order: Uint32Array;
  nodeCount: number;
  depth: number;
  /** Leaves made larger than BVH_LEAF_TRIANGLES because MAX_BVH_DEPTH was reached. */
  depthCapHits: number;
}

/** Builds the BVH over a mesh's triangles (see the module comment). */
export function buildBvh(mesh: Mesh): Bvh {
  const { positions, indices } = mesh;
  const triangles = indices.length / 3;
  const centroids = new Float64Array(triangles * 3);
  const triangleBoxes = new Float64Array(triangles * 6);
  const corner = new Float64Array(9);
  for (let f = 0; f < triangles; f++) {
    for (let c = 0; c < 3; c++) {
      const v = indices[f * 3 + c]! * 3;
      corner[c * 3] = positions[v]!;
      corner[c * 3 + 1] = positions[v + 1]!;
      corner[c * 3 + 2] = positions[v + 2]!;
    }
    boxOfPoints(corner, 3, triangleBoxes, f * 6);
    for (let a = 0; a < 3; a++) centroids[f * 3 + a] = (corner[a]! + corner[3 + a]! + corner[6 + a]!) / 3;
  }
  const capacity = Math.max(1, 2 * triangles);
  const boxes = new Float64Array(capacity * 6);
  const firstOrSecond = new Int32Array(capacity);
  const counts = new Int32Array(capacity);
  const order = new Uint32Array(triangles);
  for (let f = 0; f < triangles; f++) order[f] = f;
  let nodeCount = 0, depthReached = 0, depthCapHits = 0;

  const build = (first: number, end: number, depth: number): number => {
    const node = nodeCount++;
    depthReached = Math.max(depthReached, depth);
    // The node's box: union of its triangles' boxes.
    let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
    let cx0 = Infinity, cy0 = Infinity, cz0 = Infinity, cx1 = -Infinity, cy1 = -Infinity, cz1 = -Infinity;
    for (let k = first; k < end; k++) {
      const f = order[k]!;
      const b = f * 6;
      x0 = Math.min(x0, triangleBoxes[b]!); y0 = Math.min(y0, triangleBoxes[b + 1]!); z0 = Math.min(z0, triangleBoxes[b + 2]!);
      x1 = Math.max(x1, triangleBoxes[b + 3]!); y1 = Math.max(y1, triangleBoxes[b + 4]!); z1 = Math.max(z1, triangleBoxes[b + 5]!);
      const c = f * 3;
      cx0 = Math.min(cx0, centroids[c]!); cy0 = Math.min(cy0, centroids[c + 1]!); cz0 = Math.min(cz0, centroids[c + 2]!);
      cx1 = Math.max(cx1, centroids[c]!); cy1 = Math.max(cy1, centroids[c + 1]!); cz1 = Math.max(cz1, centroids[c + 2]!);
    }
    const o = node * 6;
    boxes[o] = x0; boxes[o + 1] = y0; boxes[o + 2] = z0; boxes[o + 3] = x1; boxes[o + 4] = y1; boxes[o + 5] = z1;
    const count = end - first;
    const ex = cx1 - cx0, ey = cy1 - cy0, ez = cz1 - cz0;
    const flat = Math.max(ex, ey, ez) === 0;
    if (count <= BVH_LEAF_TRIANGLES || flat || depth >= MAX_BVH_DEPTH) {
      if (count > BVH_LEAF_TRIANGLES && depth >= MAX_BVH_DEPTH) depthCapHits++;
      firstOrSecond[node] = first;
      counts[node] = count;
      return node;
    }
    const axis = ex >= ey && ex >= ez ? 0 : ey >= ez ? 1 : 2;
    order.subarray(first, end).sort((a, b) => centroids[a * 3 + axis]! - centroids[b * 3 + axis]! || a - b);
    const mid = (first + end) >> 1;
    build(first, mid, depth + 1);
    firstOrSecond[node] = build(mid, end, depth + 1);
    counts[node] = 0;
    return node;
  };
  if (triangles > 0) build(0, triangles, 0);
  return {
    boxes: boxes.slice(0, nodeCount * 6),
    firstOrSecond: firstOrSecond.slice(0, nodeCount),
    counts: counts.slice(0, nodeCount),
    order,
    nodeCount,
    depth: depthReached,
    depthCapHits,
  };
}

export function validatePretessellation(tess: Pretessellation): Pretessellation {
  if (tess.kind === 'adaptive') requirePositive('pre-tessellation tolerance', tess.tolerance);
  else if (tess.kind === 'uniform') requireIntegerIn('pre-tessellation segments', tess.segments, 1, 256);
  else throw new TessInputError(`pre-tessellation must be "adaptive" or "uniform"`);
  return tess;
}

/** The mesh a pre-tessellation makes: adaptive with the certified 'bound' rule, so its tolerance is a guarantee. */
export function pretessellate(patches: readonly BezierPatch[], tess: Pretessellation): Mesh {
  validatePretessellation(tess);
  const mesh = tess.kind === 'adaptive'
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
  private readonly stack = new Int32Array(MAX_BVH_DEPTH * 2 + 4);

  constructor(patches: readonly BezierPatch[], tess: Pretessellation) {
    this.mesh = pretessellate(patches, tess);
    this.bvh = buildBvh(this.mesh);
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
    let best = dMax, bestTriangle = -1, bestU = 0, bestV = 0;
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
          const a = indices[f * 3]! * 3, b = indices[f * 3 + 1]! * 3, v = indices[f * 3 + 2]! * 3;
          c.triangleTests++;
          if (rayTriangle(ray,
            positions[a]!, positions[a + 1]!, positions[a + 2]!,
            positions[b]!, positions[b + 1]!, positions[b + 2]!,
            positions[v]!, positions[v + 1]!, positions[v + 2]!, 0, best, bary)) {
            best = bary[0]!;
            bestTriangle = f;
            bestU = bary[1]!;
            bestV = bary[2]!;
          }
        }
        continue;
      }
      // Both children's boxes; the nearer goes on top of the stack.
      const left = node + 1, right = firstOrSecond[node]!;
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
    const a = indices[f * 3]!, b = indices[f * 3 + 1]!, c = indices[f * 3 + 2]!;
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
    return m.positions.byteLength + m.normals.byteLength + m.params.byteLength + m.patchIds.byteLength + m.indices.byteLength
      + b.boxes.byteLength + b.firstOrSecond.byteLength + b.counts.byteLength + b.order.byteLength;
  }

  retainedNodes(): number {
    return this.bvh.nodeCount;
  }

  retainedTriangles(): number {
    return this.mesh.indices.length / 3;
  }
}
