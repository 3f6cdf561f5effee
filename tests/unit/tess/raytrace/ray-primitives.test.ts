/** Ray–box (slab) and ray–triangle (Möller–Trumbore): hand-computed cases and properties. */
import { describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import { cameraRay, createRay, rayBoxEntry, rayTriangle, setRay } from '../../../../src/tess/raytrace/ray.ts';

const SEED = 2026;
/** Evenly spread values (fc.double leans towards extremes and tiny numbers). */
const spread = (min: number, max: number): fc.Arbitrary<number> =>
  fc.integer({ min: Math.round(min * 1000), max: Math.round(max * 1000) }).map((k) => k / 1000);
const out = new Float64Array(3);
const unitBox = new Float64Array([0, 0, 0, 1, 1, 1]);

describe('ray–box slab test', () => {
  it('enters the unit box at the distance worked out by hand', () => {
    // From (−1, 0.5, 0.5) along +x: the x slab is entered at d = 1, left at 2.
    expect(rayBoxEntry(setRay(createRay(), -1, 0.5, 0.5, 1, 0, 0), unitBox, 0, 0, Infinity)).toBe(1);
    // Along (1, 1, 0)/… from (−1, −0.5, 0.5): x enters at 1, y at 0.5, so entry is 1 (direction unnormalised).
    expect(rayBoxEntry(setRay(createRay(), -1, -0.5, 0.5, 1, 1, 0), unitBox, 0, 0, Infinity)).toBe(1);
    // Same ray pointing away: miss.
    expect(rayBoxEntry(setRay(createRay(), -1, 0.5, 0.5, -1, 0, 0), unitBox, 0, 0, Infinity)).toBe(Infinity);
    // Passing beside the box: x would be entered at 1 but y is never inside.
    expect(rayBoxEntry(setRay(createRay(), -1, 1.5, 0.5, 1, 0, 0), unitBox, 0, 0, Infinity)).toBe(Infinity);
  });

  it('starts inside at dMin, respects dMax, and reads a box at an offset', () => {
    expect(rayBoxEntry(setRay(createRay(), 0.5, 0.5, 0.5, 0, 0, 1), unitBox, 0, 0, Infinity)).toBe(0);
    expect(rayBoxEntry(setRay(createRay(), -1, 0.5, 0.5, 1, 0, 0), unitBox, 0, 0, 0.9)).toBe(Infinity);
    const two = new Float64Array([9, 9, 9, 9, 9, 9, 2, 0, 0, 3, 1, 1]);
    expect(rayBoxEntry(setRay(createRay(), 0, 0.5, 0.5, 1, 0, 0), two, 6, 0, Infinity)).toBe(2);
  });

  it('hits a box of zero thickness (a flat patch) face on', () => {
    const flat = new Float64Array([0, 0, 1, 1, 1, 1]);
    expect(rayBoxEntry(setRay(createRay(), 0.3, 0.3, 3, 0, 0, -1), flat, 0, 0, Infinity)).toBe(2);
  });

  it('property: a ray aimed at a point inside the box enters it no later than it reaches the point', () => {
    fc.assert(
      fc.property(
        fc.tuple(spread(-5, 5), spread(-5, 5), spread(-5, 5)),
        fc.tuple(spread(0, 1), spread(0, 1), spread(0, 1)),
        ([ox, oy, oz], [px, py, pz]) => {
          const dx = px - ox,
            dy = py - oy,
            dz = pz - oz;
          fc.pre(Math.hypot(dx, dy, dz) > 1e-6);
          const entry = rayBoxEntry(setRay(createRay(), ox, oy, oz, dx, dy, dz), unitBox, 0, 0, Infinity);
          // The point is reached at d = 1.
          expect(entry).toBeLessThanOrEqual(1 + 1e-12);
        },
      ),
      { seed: SEED, numRuns: 500 },
    );
  });

  it('property: a ray whose line stays beyond a face plane misses', () => {
    fc.assert(
      fc.property(spread(1.001, 5), fc.tuple(spread(-1, 1), spread(-1, 1)), (x, [dy, dz]) => {
        // x > 1 and no motion in x: the ray never enters the x slab.
        expect(rayBoxEntry(setRay(createRay(), x, 0.5, 0.5, 0, dy, dz), unitBox, 0, 0, Infinity)).toBe(Infinity);
      }),
      { seed: SEED, numRuns: 200 },
    );
  });
});

describe('ray–triangle (Möller–Trumbore)', () => {
  // Triangle a = (0,0,0), b = (2,0,0), c = (0,2,0) in the plane z = 0.
  const tri = [0, 0, 0, 2, 0, 0, 0, 2, 0] as const;
  const test = (ox: number, oy: number, oz: number, dx: number, dy: number, dz: number, dMax = Infinity): boolean =>
    rayTriangle(setRay(createRay(), ox, oy, oz, dx, dy, dz), ...tri, 0, dMax, out);

  it('hits at the hand-computed distance and barycentrics, from either side', () => {
    expect(test(0.5, 0.25, 3, 0, 0, -1)).toBe(true);
    // x = a + u(b − a) + v(c − a) = (2u, 2v, 0) = (0.5, 0.25, 0): u = 0.25, v = 0.125; d = 3.
    expect([...out]).toEqual([3, 0.25, 0.125]);
    expect(test(0.5, 0.25, -2, 0, 0, 2)).toBe(true);
    expect(out[0]).toBe(1); // direction length 2: distance in its units
  });

  it('misses outside the triangle, behind the origin, beyond dMax and edge-on', () => {
    expect(test(1.5, 1.5, 3, 0, 0, -1)).toBe(false); // u + v = 1.5
    expect(test(-0.1, 0.5, 3, 0, 0, -1)).toBe(false); // u < 0
    expect(test(0.5, 0.25, 3, 0, 0, 1)).toBe(false); // pointing away
    expect(test(0.5, 0.25, 3, 0, 0, -1, 2.5)).toBe(false);
    expect(test(-1, 0.5, 0, 1, 0, 0)).toBe(false); // in the triangle's plane
  });

  it('property: a ray aimed at a random point of a random triangle hits it there', () => {
    const coord = spread(-3, 3);
    const point = fc.tuple(coord, coord, coord);
    fc.assert(
      fc.property(point, point, point, point, spread(0.01, 0.98), spread(0.01, 0.98), (a, b, c, o, u0, v0) => {
        const u = u0,
          v = v0 * (1 - u0);
        const target = [0, 1, 2].map((k) => a[k]! + u * (b[k]! - a[k]!) + v * (c[k]! - a[k]!));
        const e1 = [0, 1, 2].map((k) => b[k]! - a[k]!),
          e2 = [0, 1, 2].map((k) => c[k]! - a[k]!);
        const n = [
          e1[1]! * e2[2]! - e1[2]! * e2[1]!,
          e1[2]! * e2[0]! - e1[0]! * e2[2]!,
          e1[0]! * e2[1]! - e1[1]! * e2[0]!,
        ];
        const dir = [0, 1, 2].map((k) => target[k]! - o[k]!);
        const area = Math.hypot(n[0]!, n[1]!, n[2]!);
        const len = Math.hypot(dir[0]!, dir[1]!, dir[2]!);
        // Well-posed cases only: a real triangle, not seen edge-on.
        fc.pre(
          area > 1e-2 &&
            len > 1e-2 &&
            Math.abs(n[0]! * dir[0]! + n[1]! * dir[1]! + n[2]! * dir[2]!) > 0.05 * area * len,
        );
        const ok = rayTriangle(
          setRay(createRay(), o[0], o[1], o[2], dir[0]!, dir[1]!, dir[2]!),
          ...a,
          ...b,
          ...c,
          0,
          Infinity,
          out,
        );
        expect(ok).toBe(true);
        expect(out[0]).toBeCloseTo(1, 6);
        expect(out[1]).toBeCloseTo(u, 6);
        expect(out[2]).toBeCloseTo(v, 6);
      }),
      { seed: SEED, numRuns: 500 },
    );
  });
});

describe('camera rays', () => {
  it('the centre pixel of an odd image looks straight ahead, with a unit direction', () => {
    const camera = makeCamera({ eye: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0], fovYDeg: 60, heightPx: 9 });
    const ray = cameraRay(camera, 9, 9, 4, 4, createRay());
    expect([ray.dx, ray.dy, ray.dz].map((v) => Math.round(v * 1e12) / 1e12)).toEqual([0, 0, -1]);
    // Top-left pixel: up and to the left.
    const corner = cameraRay(camera, 9, 9, 0, 0, createRay());
    expect(corner.dx).toBeLessThan(0);
    expect(corner.dy).toBeGreaterThan(0);
    expect(Math.hypot(corner.dx, corner.dy, corner.dz)).toBeCloseTo(1, 12);
  });
});
