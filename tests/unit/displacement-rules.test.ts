/**
 * The lecture's claims about displacement, end to end on a small reference splitter (test-only: the
 * real integration goes into adaptive-tessellate.ts; see the design note in displacement.ts):
 *   - the midpoint rule misses a narrow spike (the mesh stays flat);
 *   - dicing to sub-pixel size catches it, at a large triangle count;
 *   - the min/max-mipmap rule catches it within the tolerance, with far fewer triangles.
 * The splitter quarters a rectangle (split s and t) until the rule accepts it; each leaf becomes two
 * triangles on its displaced corners. T-junctions do not matter here: the error is measured per
 * triangle against the displaced surface at the same (s, t).
 */
import { describe, expect, it } from 'vitest';
import { type BaseSurface, type DisplacedSurface, createDisplacedSurface, measureDisplacedError } from '../../src/tess/displacement.ts';
import { heightFieldFromMap } from '../../src/tess/minmax-mipmap.ts';
import { createProceduralField, proceduralHeightMap } from '../../src/tess/procedural-maps.ts';
import type { Mesh } from '../../src/tess/mesh.ts';

type Rule = 'midpoint' | 'mipmap' | 'subpixel';

/** The unit square z = 0 (base error 0, so the displacement bound is the whole bound). */
const unitPlane: BaseSurface = {
  frameAt(s, t, out) {
    out.point.set([s, t, 0]);
    out.ds.set([1, 0, 0]);
    out.dt.set([0, 1, 0]);
    out.normal.set([0, 0, 1]);
    out.dss.fill(0);
    out.dst.fill(0);
    out.dtt.fill(0);
    out.hasSecondDerivatives = true;
    return out;
  },
};

const MAX_DEPTH = 16;
const MAX_LEAVES = 100_000;

function splitLeaves(surface: DisplacedSurface, rule: Rule, tolerance: number, pixel: number): number[][] {
  const leaves: number[][] = [];
  const stack: number[][] = [[0, 1, 0, 1, 0]];
  const a = new Float64Array(3), b = new Float64Array(3), m = new Float64Array(3);
  const gap = (s0: number, t0: number, s1: number, t1: number): number => {
    surface.pointAt(s0, t0, a);
    surface.pointAt(s1, t1, b);
    surface.pointAt((s0 + s1) / 2, (t0 + t1) / 2, m);
    return Math.hypot(m[0]! - (a[0]! + b[0]!) / 2, m[1]! - (a[1]! + b[1]!) / 2, m[2]! - (a[2]! + b[2]!) / 2);
  };
  while (stack.length > 0) {
    const [s0, s1, t0, t1, depth] = stack.pop()!;
    let split: boolean;
    if (rule === 'midpoint') {
      split = Math.max(gap(s0!, t0!, s1!, t0!), gap(s0!, t1!, s1!, t1!), gap(s0!, t0!, s0!, t1!), gap(s1!, t0!, s1!, t1!), gap(s0!, t0!, s1!, t1!)) > tolerance;
    } else if (rule === 'mipmap') {
      split = surface.displacementBoundOver(s0!, s1!, t0!, t1!) > tolerance;
    } else {
      split = Math.max(s1! - s0!, t1! - t0!) > pixel;
    }
    if (split && depth! < MAX_DEPTH && leaves.length + stack.length < MAX_LEAVES) {
      const sm = (s0! + s1!) / 2, tm = (t0! + t1!) / 2, d = depth! + 1;
      stack.push([s0!, sm, t0!, tm, d], [sm, s1!, t0!, tm, d], [s0!, sm, tm, t1!, d], [sm, s1!, tm, t1!, d]);
    } else {
      leaves.push([s0!, s1!, t0!, t1!]);
    }
  }
  return leaves;
}

function leavesToMesh(surface: DisplacedSurface, leaves: number[][]): Mesh {
  const n = leaves.length;
  const positions = new Float32Array(n * 12), params = new Float32Array(n * 8), indices = new Uint32Array(n * 6);
  const q = new Float64Array(3);
  leaves.forEach(([s0, s1, t0, t1], k) => {
    const corners = [[s0!, t0!], [s1!, t0!], [s1!, t1!], [s0!, t1!]];
    corners.forEach(([s, t], c) => {
      surface.pointAt(s!, t!, q);
      positions.set(q, (k * 4 + c) * 3);
      params.set([s!, t!], (k * 4 + c) * 2);
    });
    indices.set([k * 4, k * 4 + 1, k * 4 + 2, k * 4, k * 4 + 2, k * 4 + 3], k * 6);
  });
  return { positions, normals: new Float32Array(n * 12), params, patchIds: new Uint32Array(n * 4), indices };
}

function maxVertexZ(mesh: Mesh): number {
  let z = 0;
  for (let v = 2; v < mesh.positions.length; v += 3) z = Math.max(z, mesh.positions[v]!);
  return z;
}

describe('displacement subdivision rules on the spike map (the lecture’s claim)', () => {
  const A = 0.2;
  const tolerance = 0.01;
  const surface = createDisplacedSurface(unitPlane, heightFieldFromMap(proceduralHeightMap('spike', 256)), { amplitude: A });
  const run = (rule: Rule, pixel = 1 / 128) => {
    const leaves = splitLeaves(surface, rule, tolerance, pixel);
    const mesh = leavesToMesh(surface, leaves);
    // Half-texel sample spacing, so a peak inside a large triangle is measured, not skipped.
    const error = measureDisplacedError([surface], mesh, { maxParamSpacing: 0.5 / 256, samplesPerEdge: 2 });
    const finest = Math.min(...leaves.map(([s0, s1]) => s1! - s0!));
    return { triangles: leaves.length * 2, mesh, error: error.maxError, finest };
  };

  it('midpoint: accepts the flat square at once, and misses the spike by almost its full height', () => {
    const r = run('midpoint');
    expect(r.triangles).toBe(2);
    expect(maxVertexZ(r.mesh)).toBe(0);
    expect(r.error).toBeGreaterThan(0.5 * A);
  });

  it('subpixel dicing: the mesh rises at the spike, at 2·128² triangles (and a 1/128 "pixel" is still too coarse for this tolerance)', () => {
    const r = run('subpixel');
    expect(r.triangles).toBe(2 * 128 * 128);
    expect(maxVertexZ(r.mesh)).toBeGreaterThan(0.1 * A);
    expect(r.error).toBeGreaterThan(tolerance);
  });

  it('mipmap: within the tolerance everywhere, reaching the peak, with a small fraction of the dicing triangles', () => {
    const r = run('mipmap');
    expect(r.error).toBeLessThanOrEqual(tolerance);
    expect(maxVertexZ(r.mesh)).toBeGreaterThan(A - tolerance);
    // Fewer triangles than the coarser dicing above, and a tiny fraction of a uniform dicing at the
    // size its finest leaves needed to reach the tolerance.
    expect(r.triangles).toBeLessThan(2 * 128 * 128);
    expect(r.triangles).toBeLessThan(0.01 * (2 / (r.finest * r.finest)));
  });
});

describe('the mipmap rule keeps its promise on smooth maps at several tolerances', () => {
  for (const [name, field] of [
    ['bumps (formula)', createProceduralField('bumps')],
    ['noise map 32×32', heightFieldFromMap(proceduralHeightMap('noise', 32, 32, { seed: 8 }))],
    ['text map', createProceduralField('text')],
  ] as const) {
    for (const tolerance of [0.04, 0.02, 0.01]) {
      it(`${name}, tolerance ${tolerance}: measured error ≤ tolerance`, () => {
        const surface = createDisplacedSurface(unitPlane, field, { amplitude: 0.1 });
        const leaves = splitLeaves(surface, 'mipmap', tolerance, 0);
        expect(leaves.length).toBeLessThan(MAX_LEAVES);
        const error = measureDisplacedError([surface], leavesToMesh(surface, leaves), { samplesPerEdge: 4 });
        expect(error.maxError).toBeLessThanOrEqual(tolerance);
        expect(error.maxError).toBeGreaterThan(0);
      });
    }
  }
});
