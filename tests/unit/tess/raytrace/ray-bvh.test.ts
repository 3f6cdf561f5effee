/**
 * The pre-tessellation BVH (binned SAH build): a well-formed tree over every triangle once, and
 * hits that depend on the mesh alone: bit for bit those of testing every triangle, ties included.
 */
import { describe, expect, it } from 'vitest';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import type { Mesh } from '../../../../src/tess/core/mesh.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';
import { cameraRay, createRay, createRayHit, rayTriangle, setRay } from '../../../../src/tess/raytrace/ray.ts';
import { BVH_LEAF_TRIANGLES, MAX_BVH_DEPTH, buildBvh, type Bvh } from '../../../../src/tess/raytrace/ray-bvh.ts';
import { PretessellatedTracer } from '../../../../src/tess/raytrace/ray-pretessellated.ts';
import { TEAPOT_RAY_VIEW } from '../../../../src/figures/raytrace/ray-protocol.ts';

const teapot = getModel('teapot').patches;

/** Checks the tree below `node`; returns the triangles under it. */
function checkNode(bvh: Bvh, mesh: Mesh, node: number, depth: number, seen: Uint8Array): number {
  expect(depth).toBeLessThanOrEqual(MAX_BVH_DEPTH);
  const box = bvh.boxes.subarray(node * 6, node * 6 + 6);
  const inside = (x: number, y: number, z: number): boolean =>
    x >= box[0]! && y >= box[1]! && z >= box[2]! && x <= box[3]! && y <= box[4]! && z <= box[5]!;
  if (bvh.counts[node]! > 0) {
    const first = bvh.firstOrSecond[node]!,
      count = bvh.counts[node]!;
    for (let k = first; k < first + count; k++) {
      const f = bvh.order[k]!;
      expect(seen[f]).toBe(0);
      seen[f] = 1;
      for (let c = 0; c < 3; c++) {
        const v = mesh.indices[f * 3 + c]! * 3;
        expect(inside(mesh.positions[v]!, mesh.positions[v + 1]!, mesh.positions[v + 2]!)).toBe(true);
      }
    }
    return count;
  }
  // Depth first: the first child is the next node, the second is stored after the first's subtree.
  const left = node + 1,
    right = bvh.firstOrSecond[node]!;
  expect(right).toBeGreaterThan(left);
  for (const child of [left, right]) {
    for (let e = 0; e < 3; e++) {
      expect(bvh.boxes[child * 6 + e]!).toBeGreaterThanOrEqual(box[e]!);
      expect(bvh.boxes[child * 6 + 3 + e]!).toBeLessThanOrEqual(box[3 + e]!);
    }
  }
  const under = checkNode(bvh, mesh, left, depth + 1, seen);
  return under + checkNode(bvh, mesh, right, depth + 1, seen);
}

/** The nearest hit by testing every triangle in id order (a tie keeps the lowest id). */
function bruteForce(
  mesh: Mesh,
  ray: ReturnType<typeof createRay>,
): { triangle: number; d: number; u: number; v: number } {
  const p = mesh.positions,
    out = new Float64Array(3);
  let best = Infinity,
    triangle = -1,
    u = 0,
    v = 0;
  for (let f = 0; f < mesh.indices.length / 3; f++) {
    const a = mesh.indices[f * 3]! * 3,
      b = mesh.indices[f * 3 + 1]! * 3,
      c = mesh.indices[f * 3 + 2]! * 3;
    if (
      rayTriangle(
        ray,
        p[a]!,
        p[a + 1]!,
        p[a + 2]!,
        p[b]!,
        p[b + 1]!,
        p[b + 2]!,
        p[c]!,
        p[c + 1]!,
        p[c + 2]!,
        0,
        best,
        out,
      )
    ) {
      best = out[0]!;
      triangle = f;
      u = out[1]!;
      v = out[2]!;
    }
  }
  return { triangle, d: best, u, v };
}

describe('the BVH build', () => {
  it('covers every triangle exactly once, each box holds what is under it, leaves stay small', () => {
    const tracer = new PretessellatedTracer(teapot, { kind: 'adaptive', tolerance: 0.01 });
    const { mesh, bvh } = tracer;
    const triangles = mesh.indices.length / 3;
    const seen = new Uint8Array(triangles);
    expect(checkNode(bvh, mesh, 0, 0, seen)).toBe(triangles);
    expect(seen.every((s) => s === 1)).toBe(true);
    let leaves = 0;
    for (let n = 0; n < bvh.nodeCount; n++) {
      if (bvh.counts[n]! > 0) {
        leaves++;
        expect(bvh.counts[n]!).toBeLessThanOrEqual(BVH_LEAF_TRIANGLES);
      }
    }
    expect(bvh.nodeCount).toBe(2 * leaves - 1);
    expect(bvh.depthCapHits).toBe(0);
    // Far shallower than one triangle a level: the splits balance.
    expect(bvh.depth).toBeLessThan(4 * Math.log2(triangles));
  });

  it('keeps triangles that cannot be told apart in one leaf, and an empty mesh has no node', () => {
    // Twelve copies of one triangle: every centre is the same, so no plane separates them.
    const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]);
    const indices = new Uint32Array(36).map((_, k) => k % 3);
    const mesh: Mesh = {
      positions,
      normals: new Float32Array(9),
      params: new Float32Array(6),
      patchIds: new Uint32Array(3),
      indices,
    };
    const bvh = buildBvh(mesh);
    expect(bvh.nodeCount).toBe(1);
    expect(bvh.counts[0]).toBe(12);
    expect(buildBvh({ ...mesh, indices: new Uint32Array(0) }).nodeCount).toBe(0);
  });
});

describe('pre-tessellation hits depend on the mesh alone', () => {
  it('every ray of a 48 × 36 image finds, bit for bit, the hit of testing all triangles', () => {
    const tracer = new PretessellatedTracer(teapot, { kind: 'adaptive', tolerance: 0.02 });
    const camera = makeCamera({ ...TEAPOT_RAY_VIEW, heightPx: 36 });
    const ray = createRay(),
      hit = createRayHit();
    let hits = 0;
    for (let k = 0; k < 48 * 36; k++) {
      cameraRay(camera, 48, 36, k % 48, Math.floor(k / 48), ray);
      const expected = bruteForce(tracer.mesh, ray);
      expect(tracer.intersect(ray, hit)).toBe(expected.triangle >= 0);
      if (expected.triangle < 0) continue;
      hits++;
      expect(hit.distance).toBe(expected.d);
      expect(hit.patch).toBe(tracer.mesh.patchIds[tracer.mesh.indices[expected.triangle * 3]!]);
    }
    expect(hits).toBeGreaterThan(400);
  });

  it('of two triangles at exactly the same distance, the one with the lower id answers, whatever the tree', () => {
    // Two copies of a patch's mesh: every hit is a tie between a triangle and its copy.
    const single = new PretessellatedTracer([teapot[0]!], { kind: 'uniform', segments: 6 }).mesh;
    const vertexCount = single.positions.length / 3;
    const twice = (a: Float32Array | Uint32Array, shift = 0) => {
      const out = new (a.constructor as Float32ArrayConstructor)(a.length * 2);
      out.set(a);
      for (let k = 0; k < a.length; k++) out[a.length + k] = a[k]! + shift;
      return out;
    };
    const doubled: Mesh = {
      positions: twice(single.positions),
      normals: twice(single.normals),
      params: twice(single.params),
      // The copy's vertices are patch 1, so the answer names which copy was hit.
      patchIds: Uint32Array.from({ length: vertexCount * 2 }, (_, k) => (k < vertexCount ? 0 : 1)),
      indices: Uint32Array.from(twice(single.indices, vertexCount)),
    };
    const tracer = new PretessellatedTracer([teapot[0]!], { kind: 'uniform', segments: 6 });
    Object.assign(tracer, { mesh: doubled, bvh: buildBvh(doubled) });
    const ray = createRay(),
      hit = createRayHit();
    let ties = 0;
    const p = single.positions;
    for (let f = 0; f < single.indices.length / 3; f++) {
      // A ray from a fixed eye to the centre of each triangle of the original.
      const centre = [0, 1, 2].map(
        (axis) => [0, 1, 2].reduce((sum, c) => sum + p[single.indices[f * 3 + c]! * 3 + axis]!, 0) / 3,
      );
      const eye = [4, -5, 6];
      const d = centre.map((x, axis) => x - eye[axis]!);
      const len = Math.hypot(d[0]!, d[1]!, d[2]!);
      setRay(ray, eye[0]!, eye[1]!, eye[2]!, d[0]! / len, d[1]! / len, d[2]! / len);
      if (!tracer.intersect(ray, hit)) continue;
      ties++;
      expect(hit.patch).toBe(0);
    }
    expect(ties).toBeGreaterThan((0.9 * single.indices.length) / 3);
  });
});
