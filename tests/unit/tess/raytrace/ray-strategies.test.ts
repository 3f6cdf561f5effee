/**
 * The three ray tracing strategies on the Utah teapot: they agree on what is hit (but for rays at
 * silhouettes, counted and bounded), their hit points keep the tessellation tolerance, Newton lands
 * on the surface, lazy evaluation builds only what rays touch and keeps it, eviction keeps the
 * budget, and every cap is reported.
 */
import { describe, expect, it, vi } from 'vitest';
import { createPatch, evaluatePatch } from '../../../../src/tess/patches/bezier-patch.ts';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { bumpPatch, getModel } from '../../../../src/tess/patches/models/index.ts';
import {
  type PixelHits,
  type RayStrategy,
  type RayTracer,
  cameraRay,
  createPixelHits,
  createRay,
  createRayHit,
  setRay,
  traceImageRows,
} from '../../../../src/tess/raytrace/ray.ts';
import { DirectTracer, createNewtonResult, newtonOnPatch } from '../../../../src/tess/raytrace/ray-direct.ts';
import { LazyTracer } from '../../../../src/tess/raytrace/ray-lazy.ts';
import { createRayTracer } from '../../../../src/tess/raytrace/ray-strategies.ts';
import { TEAPOT_RAY_VIEW } from '../../../../src/figures/raytrace/ray-protocol.ts';

vi.setConfig({ testTimeout: 120_000 });

const teapot = getModel('teapot').patches;
const TOLERANCE = 0.01;
const W = 64,
  H = 48;
const camera = makeCamera({ ...TEAPOT_RAY_VIEW, heightPx: H });

function trace(tracer: RayTracer, width = W, height = H): PixelHits {
  const image = createPixelHits(width, height);
  traceImageRows(tracer, makeCamera({ ...TEAPOT_RAY_VIEW, heightPx: height }), image, 0, height);
  return image;
}

const images = new Map<RayStrategy, PixelHits>();
const tracers = new Map<RayStrategy, RayTracer>();
function traced(strategy: RayStrategy): PixelHits {
  let image = images.get(strategy);
  if (!image) {
    const tracer = createRayTracer(strategy, teapot, { tolerance: TOLERANCE });
    tracers.set(strategy, tracer);
    image = trace(tracer);
    images.set(strategy, image);
  }
  return image;
}

/** A pixel at a silhouette: a 4-neighbour differs in hit or miss, or jumps in depth (one part in front of another). */
function atSilhouette(image: PixelHits, k: number): boolean {
  const x = k % image.width,
    y = Math.floor(k / image.width);
  const here = image.distance[k]!;
  for (const [dx, dy] of [
    [1, 0],
    [-1, 0],
    [0, 1],
    [0, -1],
  ] as const) {
    const nx = x + dx,
      ny = y + dy;
    if (nx < 0 || ny < 0 || nx >= image.width || ny >= image.height) continue;
    const there = image.distance[ny * image.width + nx]!;
    if ((here === Infinity) !== (there === Infinity)) return true;
    if (here !== Infinity && Math.abs(here - there) > 0.3) return true;
  }
  return false;
}

describe('the three strategies agree on the teapot', () => {
  for (const strategy of ['pretessellate', 'lazy'] as const) {
    it(`${strategy} and direct hit the same pixels, except a bounded few at silhouettes`, () => {
      const a = traced(strategy),
        d = traced('direct');
      let hits = 0,
        disagree = 0,
        inside = 0;
      for (let k = 0; k < W * H; k++) {
        const hitA = a.distance[k]! !== Infinity,
          hitD = d.distance[k]! !== Infinity;
        if (hitD) hits++;
        // A different hit/miss, or a hit on another part (the ray slipped past an edge or through a crack).
        const differs = hitA !== hitD || (hitA && Math.abs(a.distance[k]! - d.distance[k]!) > 0.3);
        if (!differs) continue;
        disagree++;
        if (!atSilhouette(d, k) && !atSilhouette(a, k)) inside++;
      }
      expect(hits).toBeGreaterThan(0.25 * W * H);
      expect(inside).toBe(0);
      // Measured: 1 (pre-tessellation) and 2 (lazy) of 3072 here.
      expect(disagree).toBeLessThanOrEqual(Math.ceil(0.005 * W * H));
    });

    it(`${strategy}: every hit point is within the tolerance of the surface point at its own (s, t)`, () => {
      const image = traced(strategy);
      const ray = createRay(),
        x = new Float64Array(3);
      let checked = 0,
        worst = 0;
      for (let k = 0; k < W * H; k++) {
        if (image.distance[k] === Infinity) continue;
        cameraRay(camera, W, H, k % W, Math.floor(k / W), ray);
        evaluatePatch(teapot[image.patch[k]!]!, image.s[k]!, image.t[k]!, x);
        const d = image.distance[k]!;
        const gap = Math.hypot(
          x[0]! - (ray.ox + d * ray.dx),
          x[1]! - (ray.oy + d * ray.dy),
          x[2]! - (ray.oz + d * ray.dz),
        );
        worst = Math.max(worst, gap);
        checked++;
      }
      expect(checked).toBeGreaterThan(500);
      // The certified bound, plus float32 storage of the pre-tessellated mesh and its (s, t).
      expect(worst).toBeLessThanOrEqual(TOLERANCE + 2e-5);
    });

    it(`${strategy}: away from silhouettes the hit lies within the tolerance of the direct hit, measured along the normal`, () => {
      const a = traced(strategy),
        d = traced('direct');
      let worst = 0;
      const ray = createRay();
      for (let k = 0; k < W * H; k++) {
        if (a.distance[k] === Infinity || d.distance[k] === Infinity || atSilhouette(d, k)) continue;
        cameraRay(camera, W, H, k % W, Math.floor(k / W), ray);
        const cos = Math.abs(ray.dx * d.normal[k * 3]! + ray.dy * d.normal[k * 3 + 1]! + ray.dz * d.normal[k * 3 + 2]!);
        worst = Math.max(worst, Math.abs(a.distance[k]! - d.distance[k]!) * cos);
      }
      expect(worst).toBeLessThanOrEqual(TOLERANCE);
      expect(worst).toBeGreaterThan(0);
    });
  }
});

describe('direct intersection', () => {
  it('Newton lands on the surface: |x(s, t) − ray point| < 1e-9 for every hit it answers; the triangle answers a bounded few', () => {
    const direct = new DirectTracer(teapot, { tolerance: TOLERANCE });
    const ray = createRay(),
      hit = createRayHit(),
      x = new Float64Array(3);
    let hits = 0,
      worst = 0,
      fromTriangle = 0;
    for (let py = 0; py < H; py++) {
      for (let px = 0; px < W; px++) {
        cameraRay(camera, W, H, px, py, ray);
        if (!direct.intersect(ray, hit)) continue;
        hits++;
        if (!direct.hitFromNewton) {
          fromTriangle++;
          continue;
        }
        evaluatePatch(teapot[hit.patch]!, hit.s, hit.t, x);
        worst = Math.max(
          worst,
          Math.hypot(
            x[0]! - (ray.ox + hit.distance * ray.dx),
            x[1]! - (ray.oy + hit.distance * ray.dy),
            x[2]! - (ray.oz + hit.distance * ray.dz),
          ),
        );
      }
    }
    expect(hits).toBeGreaterThan(600);
    expect(worst).toBeLessThan(1e-9);
    // Measured: 1 of 3072 rays here (at the border of the rim, Newton heads off the patch).
    expect(fromTriangle).toBeLessThanOrEqual(Math.ceil(0.001 * W * H));
    expect(direct.counters.newtonFallbacks).toBeGreaterThanOrEqual(fromTriangle);
    expect(direct.counters.newtonSteps).toBeGreaterThan(hits);
    expect(direct.retainedNodes()).toBe(0);
  });

  it('Newton from a start outside the patch, or along a ray that misses, reports no convergence', () => {
    const patch = teapot[0]!;
    const ray = setRay(createRay(), 100, 100, 100, 1, 0, 0);
    const result = newtonOnPatch(patch, ray, 0.5, 0.5, 1, 4, createNewtonResult());
    expect(result.converged).toBe(false);
  });
});

describe('lazy evaluation', () => {
  it('builds fewer nodes for fewer rays (4 × 4 against 64 × 64), and keeps them for later rays', () => {
    const few = new LazyTracer(teapot, { tolerance: TOLERANCE });
    trace(few, 4, 4);
    const many = new LazyTracer(teapot, { tolerance: TOLERANCE });
    trace(many, 64, 64);
    expect(few.counters.nodesBuilt).toBeLessThan(many.counters.nodesBuilt / 5);
    // The same rays again: everything they need is already there.
    const built = many.counters.nodesBuilt;
    const again = trace(many, 64, 64);
    expect(many.counters.nodesBuilt).toBe(built);
    expect(many.retainedNodes()).toBe(built);
    expect(again.distance.some((d) => d !== Infinity)).toBe(true);
  });

  it('with a node budget, eviction keeps the live nodes within it and gives the same hits', () => {
    const budget = 1500;
    const free = new LazyTracer(teapot, { tolerance: TOLERANCE });
    const bounded = new LazyTracer(teapot, { tolerance: TOLERANCE, nodeBudget: budget });
    const ray = createRay(),
      a = createRayHit(),
      b = createRayHit();
    let peak = 0;
    // Twice over the image: the second pass has to rebuild what the first evicted.
    for (let pass = 0; pass < 2; pass++) {
      for (let py = 0; py < H; py++) {
        for (let px = 0; px < W; px++) {
          cameraRay(camera, W, H, px, py, ray);
          free.intersect(ray, a);
          bounded.intersect(ray, b);
          expect(b.hit).toBe(a.hit);
          if (a.hit) expect(b.distance).toBe(a.distance);
          peak = Math.max(peak, bounded.retainedNodes());
        }
      }
    }
    expect(bounded.budgetOverruns).toBe(0);
    expect(peak).toBeLessThanOrEqual(budget);
    expect(bounded.peakNodes).toBeLessThanOrEqual(budget);
    expect(bounded.counters.nodesEvicted).toBeGreaterThan(0);
    expect(bounded.counters.nodesBuilt).toBeGreaterThan(free.counters.nodesBuilt);
    expect(free.retainedNodes()).toBeGreaterThan(budget);
  });

  it('its frontier tiles every patch square: the areas add up to one per patch', () => {
    const lazy = new LazyTracer(teapot, { tolerance: TOLERANCE });
    trace(lazy, 16, 12);
    const { rects, count } = lazy.frontier();
    const area = new Float64Array(teapot.length);
    for (let k = 0; k < count; k++)
      area[rects[k * 6]!]! += (rects[k * 6 + 2]! - rects[k * 6 + 1]!) * (rects[k * 6 + 4]! - rects[k * 6 + 3]!);
    for (const a of area) expect(a).toBeCloseTo(1, 6);
  });
});

describe('nearest patch first', () => {
  // A bump, and the same bump 5 units further down the ray: the far one is hidden behind the near one.
  const near = bumpPatch();
  const far = createPatch(
    3,
    3,
    near.points.map((v, k) => (k % 3 === 2 ? v - 5 : v)),
  );
  const down = (): ReturnType<typeof createRay> => setRay(createRay(), 0.1, 0.05, 10, 0, 0, -1);

  it('lazy never splits a patch whose box is entered only behind a nearer hit', () => {
    // The far patch last: pushed last, an unsorted stack would pop and split it first.
    const lazy = new LazyTracer([near, far], { tolerance: 0.001 });
    expect(lazy.intersect(down(), createRayHit())).toBe(true);
    const { rects, count } = lazy.frontier();
    const farNodes = [...Array(count).keys()].filter((k) => rects[k * 6] === 1);
    expect(farNodes.map((k) => rects[k * 6 + 5])).toEqual([0]); // still the one unexpanded root
    expect(lazy.retainedNodes()).toBeGreaterThan(10);
  });

  it('direct does the same work with or without the hidden patch behind', () => {
    const alone = new DirectTracer([near], { tolerance: 0.001 });
    // The far patch first: a loop in list order would subdivide it first.
    const both = new DirectTracer([far, near], { tolerance: 0.001 });
    const a = createRayHit(),
      b = createRayHit();
    alone.intersect(down(), a);
    both.intersect(down(), b);
    expect(b.distance).toBe(a.distance);
    expect(both.counters.nodesBuilt).toBe(alone.counters.nodesBuilt);
  });
});

describe('caps and bad input are reported', () => {
  const ray = cameraRay(camera, W, H, W / 2, H / 2, createRay());

  it('lazy at its size cap answers with coarse triangles and counts it', () => {
    const lazy = new LazyTracer(teapot, { tolerance: TOLERANCE, maxNodes: 40 });
    trace(lazy, 8, 6);
    expect(lazy.counters.sizeCapHits).toBeGreaterThan(0);
    expect(lazy.retainedNodes()).toBeLessThanOrEqual(40);
  });

  it('a tolerance nothing can reach stops at the depth cap, counted, in lazy and direct', () => {
    for (const tracer of [
      new LazyTracer(teapot, { tolerance: 1e-300 }),
      new DirectTracer(teapot, { tolerance: 1e-300 }),
    ]) {
      tracer.intersect(ray, createRayHit());
      expect(tracer.counters.depthCapHits).toBeGreaterThan(0);
    }
  });

  it('bad options throw a message that states the rule', () => {
    expect(() => createRayTracer('lazy', teapot, { tolerance: 0 })).toThrow(TessInputError);
    expect(() => createRayTracer('lazy', teapot, { tolerance: 0 })).toThrow(
      /tolerance must be a finite number > 0, got 0/,
    );
    expect(() => createRayTracer('lazy', teapot, { tolerance: 0.01, nodeBudget: 3 })).toThrow(
      /node budget must be a whole number from 64/,
    );
    expect(() => createRayTracer('pretessellate', teapot, { tolerance: 0.01, uniformSegments: 0 })).toThrow(/segments/);
    expect(() => createRayTracer('sideways' as RayStrategy, teapot, { tolerance: 0.01 })).toThrow(
      /one of pretessellate, lazy, direct/,
    );
    expect(() => createPixelHits(0, 10)).toThrow(/image size/);
  });
});
