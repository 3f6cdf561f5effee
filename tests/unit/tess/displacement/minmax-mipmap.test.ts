import { describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { createHeightMap, sampleHeight, texelAt } from '../../../../src/tess/displacement/height-map.ts';
import {
  MAX_QUERY_TEXELS,
  buildMinMaxMipmap,
  createHeightRangeQuery,
  heightFieldFromMap,
  heightRangeOver,
  level0TexelsOf,
  queryHeightRange,
} from '../../../../src/tess/displacement/minmax-mipmap.ts';
import { arbHeightMap } from '../../support/height-map-fixtures.ts';

const SEED = 424242;

/** A rectangle in [−0.1, 1.1]², sometimes far below one texel in size. */
const arbRect = fc
  .record({
    s: fc.double({ min: -0.1, max: 1.1, noNaN: true }),
    t: fc.double({ min: -0.1, max: 1.1, noNaN: true }),
    ds: fc.oneof(fc.double({ min: 0, max: 1e-3, noNaN: true }), fc.double({ min: 0, max: 1.2, noNaN: true })),
    dt: fc.oneof(fc.double({ min: 0, max: 1e-3, noNaN: true }), fc.double({ min: 0, max: 1.2, noNaN: true })),
  })
  .map(({ s, t, ds, dt }) => ({ s0: s, s1: s + ds, t0: t, t1: t + dt }));

describe('buildMinMaxMipmap', () => {
  it('halves each side rounding up down to 1×1, and each texel holds the min/max of the level-0 texels it covers', () => {
    fc.assert(
      fc.property(arbHeightMap(40), (map) => {
        const mip = buildMinMaxMipmap(map);
        const last = mip.levels[mip.levels.length - 1]!;
        expect([last.width, last.height]).toEqual([1, 1]);
        for (let k = 1; k < mip.levels.length; k++) {
          const lv = mip.levels[k]!;
          const prev = mip.levels[k - 1]!;
          expect(lv.width).toBe(Math.ceil(prev.width / 2));
          expect(lv.height).toBe(Math.ceil(prev.height / 2));
          for (let j = 0; j < lv.height; j++) {
            for (let i = 0; i < lv.width; i++) {
              // brute force over [i·2^k, min((i+1)·2^k, w) − 1] of level 0
              let lo = Infinity,
                hi = -Infinity;
              for (let y = j << k; y < Math.min((j + 1) << k, map.height); y++) {
                for (let x = i << k; x < Math.min((i + 1) << k, map.width); x++) {
                  lo = Math.min(lo, texelAt(map, x, y));
                  hi = Math.max(hi, texelAt(map, x, y));
                }
              }
              expect(lv.min[j * lv.width + i]).toBe(lo);
              expect(lv.max[j * lv.width + i]).toBe(hi);
            }
          }
        }
      }),
      { seed: SEED, numRuns: 60 },
    );
  });
});

describe('queryHeightRange', () => {
  it('contains every bilinear sample in the rectangle (dense grid incl. its corners), for random maps and rectangles', () => {
    const q = createHeightRangeQuery();
    fc.assert(
      fc.property(arbHeightMap(37), arbRect, (map, r) => {
        const mip = buildMinMaxMipmap(map);
        queryHeightRange(mip, r.s0, r.s1, r.t0, r.t1, q);
        const n = 24;
        let lo = Infinity,
          hi = -Infinity;
        for (let b = 0; b <= n; b++) {
          for (let a = 0; a <= n; a++) {
            const h = sampleHeight(map, r.s0 + ((r.s1 - r.s0) * a) / n, r.t0 + ((r.t1 - r.t0) * b) / n);
            lo = Math.min(lo, h);
            hi = Math.max(hi, h);
          }
        }
        // Bilinear arithmetic in doubles on float32 texels: a few ulps of slack, no more.
        expect(lo).toBeGreaterThanOrEqual(q.min - 1e-6);
        expect(hi).toBeLessThanOrEqual(q.max + 1e-6);
      }),
      { seed: SEED, numRuns: 300 },
    );
  });

  it('is exact on small rectangles (≤ 16 texels of footprint) and tends to a point value as the rectangle shrinks', () => {
    const q = createHeightRangeQuery();
    fc.assert(
      fc.property(arbHeightMap(37), arbRect, (map, r) => {
        const mip = buildMinMaxMipmap(map);
        queryHeightRange(mip, r.s0, r.s1, r.t0, r.t1, q);
        if (!q.exact) return;
        // Very dense sampling gets within a Lipschitz step of the exact range: |∇h| ≤ (w + h)·1 per unit.
        const n = 160;
        let lo = Infinity,
          hi = -Infinity;
        for (let b = 0; b <= n; b++) {
          for (let a = 0; a <= n; a++) {
            const h = sampleHeight(map, r.s0 + ((r.s1 - r.s0) * a) / n, r.t0 + ((r.t1 - r.t0) * b) / n);
            lo = Math.min(lo, h);
            hi = Math.max(hi, h);
          }
        }
        const slack = (map.width * (r.s1 - r.s0) + map.height * (r.t1 - r.t0)) / n + 1e-6;
        expect(q.max - hi).toBeLessThanOrEqual(slack);
        expect(lo - q.min).toBeLessThanOrEqual(slack);
      }),
      { seed: SEED, numRuns: 150 },
    );
    // Shrinking squares around a point: the range width falls with the size (Lipschitz), not stuck at texel range.
    const map = createHeightMap(
      8,
      8,
      Float32Array.from({ length: 64 }, (_, k) => ((k * 37) % 11) / 10),
    );
    const mip = buildMinMaxMipmap(map);
    for (let k = 4; k <= 20; k++) {
      const half = 2 ** -k;
      queryHeightRange(mip, 0.37 - half, 0.37 + half, 0.61 - half, 0.61 + half, q);
      expect(q.exact).toBe(true);
      expect(q.max - q.min).toBeLessThanOrEqual(2 * 2 * half * 8 * 2);
      expect(q.min).toBeLessThanOrEqual(sampleHeight(map, 0.37, 0.61));
      expect(q.max).toBeGreaterThanOrEqual(sampleHeight(map, 0.37, 0.61));
    }
  });

  it('equals brute force over the level-0 texels its texels cover, which include every texel the filter reaches', () => {
    const q = createHeightRangeQuery();
    fc.assert(
      fc.property(arbHeightMap(37), arbRect, (map, r) => {
        const mip = buildMinMaxMipmap(map);
        queryHeightRange(mip, r.s0, r.s1, r.t0, r.t1, q);
        const cover = level0TexelsOf(mip, q);
        let lo = Infinity,
          hi = -Infinity;
        for (let y = cover.j0; y <= cover.j1; y++) {
          for (let x = cover.i0; x <= cover.i1; x++) {
            lo = Math.min(lo, texelAt(map, x, y));
            hi = Math.max(hi, texelAt(map, x, y));
          }
        }
        if (q.exact) {
          // the exact range lies inside the texel range
          expect(q.min).toBeGreaterThanOrEqual(lo - 1e-7);
          expect(q.max).toBeLessThanOrEqual(hi + 1e-7);
        } else {
          expect(q.min).toBe(lo);
          expect(q.max).toBe(hi);
        }
        // Reads a few texels per axis, and the cover contains the filter footprint [⌊u0⌋, ⌊u1⌋+1].
        expect((q.i1 - q.i0 + 1) * (q.j1 - q.j0 + 1)).toBeLessThanOrEqual(MAX_QUERY_TEXELS);
        const clampI = (k: number) => Math.max(0, Math.min(map.width - 1, k));
        const clampJ = (k: number) => Math.max(0, Math.min(map.height - 1, k));
        expect(cover.i0).toBeLessThanOrEqual(clampI(Math.floor(r.s0 * map.width - 0.5)));
        expect(cover.i1).toBeGreaterThanOrEqual(clampI(Math.floor(r.s1 * map.width - 0.5) + 1));
        expect(cover.j0).toBeLessThanOrEqual(clampJ(Math.floor(r.t0 * map.height - 0.5)));
        expect(cover.j1).toBeGreaterThanOrEqual(clampJ(Math.floor(r.t1 * map.height - 0.5) + 1));
      }),
      { seed: SEED, numRuns: 300 },
    );
  });

  it('stays on fine levels for long thin rectangles (the splitter makes them splitting s or t alone)', () => {
    const map = createHeightMap(
      256,
      256,
      Float32Array.from({ length: 256 * 256 }, (_, k) => ((k * 7919) % 1000) / 1000),
    );
    const q = queryHeightRange(buildMinMaxMipmap(map), 0.1, 0.15, 0.5, 0.5 + 1 / 1024, createHeightRangeQuery());
    // footprint 14 × 2 texels at level 0 exceeds 16; level 1 covers it with 8 × 1 or 8 × 2
    expect(q.level).toBe(1);
    expect(q.j1 - q.j0).toBeLessThanOrEqual(1);
  });

  it('is tight for small rectangles: inside one bilinear cell the range is that of the 4 corner values', () => {
    const map = createHeightMap(4, 4, Float32Array.from([0, 0, 0, 0, 0, 0.2, 0.9, 0, 0, 0.4, 0.1, 0, 0, 0, 0, 0]));
    const q = queryHeightRange(buildMinMaxMipmap(map), 0.45, 0.46, 0.45, 0.46, createHeightRangeQuery());
    // u, v ∈ [1.3, 1.34]: the cell between texel centres 1 and 2 on both axes
    const corners = [
      [0.45, 0.45],
      [0.46, 0.45],
      [0.45, 0.46],
      [0.46, 0.46],
    ].map(([s, t]) => sampleHeight(map, s!, t!));
    expect(q).toMatchObject({ exact: true, level: 0, i0: 1, i1: 2, j0: 1, j1: 2 });
    expect(q.min).toBe(Math.min(...corners));
    expect(q.max).toBe(Math.max(...corners));
    expect(q.max - q.min).toBeLessThan(0.05);
  });

  it('bounds a one-texel spike inside a rectangle much smaller than one texel', () => {
    const w = 64;
    const data = new Float32Array(w * w);
    data[20 * w + 37] = 1; // texel (37, 20), centre at (37.5/64, 20.5/64)
    const mip = buildMinMaxMipmap(createHeightMap(w, w, data));
    const out = new Float64Array(2);
    // a rectangle of 1/100 texel, a third of a texel from the centre: bilinear height there ≈ 0.67·0.67
    const s = (37.5 + 0.33) / w,
      t = (20.5 + 0.33) / w;
    heightRangeOver(mip, s, s + 0.01 / w, t, t + 0.01 / w, out);
    expect(out[1]).toBeCloseTo(0.67 * 0.67, 6);
    expect(out[0]).toBeCloseTo(0.66 * 0.66, 6);
    // a rectangle with the peak inside it (not on a corner): the peak is found
    heightRangeOver(mip, 37.2 / w, 37.9 / w, 20.1 / w, 20.7 / w, out);
    expect(out[1]).toBe(1);
    // the whole map: the top level
    const q = queryHeightRange(mip, 0, 1, 0, 1, createHeightRangeQuery());
    expect(q.max).toBe(1);
    expect(q.level).toBeGreaterThan(0);
    // far from the spike: exactly zero
    heightRangeOver(mip, 0, 0.3, 0.6, 1, out);
    expect([...out]).toEqual([0, 0]);
  });

  it('rejects inverted or non-finite rectangles', () => {
    const mip = buildMinMaxMipmap(createHeightMap(2, 2));
    const q = createHeightRangeQuery();
    expect(() => queryHeightRange(mip, 0.5, 0.4, 0, 1, q)).toThrow(TessInputError);
    expect(() => queryHeightRange(mip, 0, 1, 0, NaN, q)).toThrow(/finite s0 ≤ s1 and t0 ≤ t1/);
  });
});

describe('heightFieldFromMap', () => {
  it('serves bilinear heights, gradients and mipmap ranges of the same map', () => {
    const map = createHeightMap(3, 2, Float32Array.from([0, 0.5, 1, 0.25, 0.75, 0.5]));
    const field = heightFieldFromMap(map, 'tiny');
    expect(field.name).toBe('tiny');
    expect(field.heightAt(0.5, 0.5)).toBeCloseTo(sampleHeight(map, 0.5, 0.5), 12);
    const g = field.heightAndGradientAt(0.4, 0.5, new Float64Array(3));
    expect(g[0]).toBeCloseTo(sampleHeight(map, 0.4, 0.5), 12);
    expect(g[1]).toBeCloseTo(3 * 0.5 * (0.5 - 0 + (0.75 - 0.25)), 6);
    expect([...field.heightRangeOver(0, 1, 0, 1, new Float64Array(2))]).toEqual([0, 1]);
  });
});
