import { describe, expect, it } from 'vitest';
import * as fc from 'fast-check';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import {
  MAX_HEIGHT_MAP_SIDE,
  createHeightMap,
  heightMapFromRgba,
  rasteriseHeights,
  sampleHeight,
  sampleHeightAndGradient,
  texelAt,
} from '../../../../src/tess/displacement/height-map.ts';
import { arbHeightMap } from '../../support/height-map-fixtures.ts';

const SEED = 20261213;

const arbMap = arbHeightMap();

describe('createHeightMap', () => {
  it('rejects bad sizes, wrong lengths and out-of-range or non-finite heights with the rule in the message', () => {
    expect(() => createHeightMap(0, 4)).toThrow(/width must be a whole number from 1 to 4096, got 0/);
    expect(() => createHeightMap(4, MAX_HEIGHT_MAP_SIDE + 1)).toThrow(TessInputError);
    expect(() => createHeightMap(4096, 4096)).toThrow(/more than the 4194304 allowed.*scale the image down/);
    expect(() => createHeightMap(2, 2, new Float32Array(3))).toThrow(/needs 4 values, got 3/);
    expect(() => createHeightMap(2, 2, Float32Array.from([0, 0, NaN, 0]))).toThrow(
      /texel \(0, 1\) is NaN; heights must be finite numbers in \[0, 1\]/,
    );
    expect(() => createHeightMap(2, 1, Float32Array.from([0, 1.5]))).toThrow(/texel \(1, 0\) is 1.5/);
    expect(() => createHeightMap(2, 1, Float32Array.from([-0.1, 0]))).toThrow(TessInputError);
    expect(createHeightMap(3, 2).data).toEqual(new Float32Array(6));
  });
});

describe('sampleHeight (bilinear, clamp-to-edge, texel centres at (i+½)/w)', () => {
  it('returns each texel exactly at its centre', () => {
    fc.assert(
      fc.property(arbMap, fc.nat(), (map, k) => {
        const i = k % map.width;
        const j = Math.floor(k / map.width) % map.height;
        expect(sampleHeight(map, (i + 0.5) / map.width, (j + 0.5) / map.height)).toBeCloseTo(texelAt(map, i, j), 6);
      }),
      { seed: SEED, numRuns: 200 },
    );
  });

  it('is constant in the half-texel border band and outside [0,1]² (clamp to edge)', () => {
    const map = createHeightMap(2, 2, Float32Array.from([0.1, 0.9, 0.3, 0.5]));
    expect(sampleHeight(map, 0, 0)).toBeCloseTo(0.1, 6);
    expect(sampleHeight(map, -3, 0.2)).toBeCloseTo(0.1, 6);
    expect(sampleHeight(map, 1, 0)).toBeCloseTo(0.9, 6);
    expect(sampleHeight(map, 7, 7)).toBeCloseTo(0.5, 6);
    // halfway between the four centres: the average
    expect(sampleHeight(map, 0.5, 0.5)).toBeCloseTo((0.1 + 0.9 + 0.3 + 0.5) / 4, 6);
    // halfway along the bottom row
    expect(sampleHeight(map, 0.5, 0.1)).toBeCloseTo(0.5, 6);
  });

  it('stays within the min and max of the texels (a convex combination)', () => {
    fc.assert(
      fc.property(
        arbMap,
        fc.double({ min: -0.5, max: 1.5, noNaN: true }),
        fc.double({ min: -0.5, max: 1.5, noNaN: true }),
        (map, s, t) => {
          const h = sampleHeight(map, s, t);
          let lo = Infinity,
            hi = -Infinity;
          for (const v of map.data) {
            lo = Math.min(lo, v);
            hi = Math.max(hi, v);
          }
          expect(h).toBeGreaterThanOrEqual(lo - 1e-7);
          expect(h).toBeLessThanOrEqual(hi + 1e-7);
        },
      ),
      { seed: SEED, numRuns: 300 },
    );
  });
});

describe('sampleHeightAndGradient', () => {
  it('gives the same height as sampleHeight, and a gradient equal to central differences away from texel lines', () => {
    const out = new Float64Array(3);
    fc.assert(
      fc.property(
        arbMap,
        fc.double({ min: 0, max: 1, noNaN: true }),
        fc.double({ min: 0, max: 1, noNaN: true }),
        (map, s, t) => {
          sampleHeightAndGradient(map, s, t, out);
          expect(out[0]).toBeCloseTo(sampleHeight(map, s, t), 9);
          // Along s at fixed t the interpolant is linear between texel centres: compare off the kinks
          // (u integer) and off the clamped band, where the one-sided rule picks a side.
          const d = 1e-6;
          const u = s * map.width - 0.5,
            v = t * map.height - 0.5;
          const smoothU = Math.abs(u - Math.round(u)) > 1e-4 && u > 0 && u < map.width - 1;
          const smoothV = Math.abs(v - Math.round(v)) > 1e-4 && v > 0 && v < map.height - 1;
          const fdS = (sampleHeight(map, s + d, t) - sampleHeight(map, s - d, t)) / (2 * d);
          const fdT = (sampleHeight(map, s, t + d) - sampleHeight(map, s, t - d)) / (2 * d);
          if (smoothU) expect(out[1]).toBeCloseTo(fdS, 3);
          if (smoothV) expect(out[2]).toBeCloseTo(fdT, 3);
          if (!(u >= 0 && u < map.width - 1)) expect(out[1]).toBe(0);
          if (!(v >= 0 && v < map.height - 1)) expect(out[2]).toBe(0);
        },
      ),
      { seed: SEED, numRuns: 400 },
    );
  });

  it('is exact on a linear ramp: ∂h/∂s = (h(last) − h(first)) / ((w−1)/w)', () => {
    const w = 5;
    const data = Float32Array.from({ length: w * 2 }, (_, k) => (k % w) / (w - 1));
    const map = createHeightMap(w, 2, data);
    const out = sampleHeightAndGradient(map, 0.37, 0.5, new Float64Array(3));
    expect(out[1]).toBeCloseTo(w / (w - 1), 5);
    expect(out[2]).toBeCloseTo(0, 9);
    expect(out[0]).toBeCloseTo((0.37 * w - 0.5) / (w - 1), 6);
  });
});

describe('rasteriseHeights', () => {
  it('samples at texel centres, clamps to [0,1] and names the texel of a non-finite value', () => {
    const map = rasteriseHeights(4, 2, (s, t) => s * t);
    expect(map.data[4 + 1]).toBeCloseTo(0.375 * 0.75, 7); // texel (1, 1) at ((1+½)/4, (1+½)/2)
    expect(rasteriseHeights(1, 1, () => 7).data[0]).toBe(1);
    expect(rasteriseHeights(4, 1, (s) => s).data).toEqual(Float32Array.from([0.125, 0.375, 0.625, 0.875]));
    expect(rasteriseHeights(2, 1, (s) => s - 1).data).toEqual(new Float32Array(2));
    expect(() => rasteriseHeights(3, 3, (s, t) => (s > 0.5 && t > 0.5 ? NaN : 0))).toThrow(/texel \(2, 2\).*finite/);
  });
});

describe("heightMapFromRgba (the browser's ImageData and the CLI's PNGs)", () => {
  it('takes luminance × alpha, flips rows so the top row is t = 1, and checks sizes and sample ranges', () => {
    // 2×2, top row first: white, half-transparent white / black, pure green
    const rgba = Uint8ClampedArray.from([255, 255, 255, 255, 255, 255, 255, 128, 0, 0, 0, 255, 0, 255, 0, 255]);
    const map = heightMapFromRgba(rgba, 2, 2);
    expect(map.data[2]).toBe(1); // image top-left → texel (0, 1)
    expect(map.data[3]).toBeCloseTo(128 / 255, 6);
    expect(map.data[0]).toBe(0);
    expect(map.data[1]).toBeCloseTo(0.7152, 6);
    expect(heightMapFromRgba([65535, 65535, 65535, 65535], 1, 1, 65535).data[0]).toBe(1);
    expect(() => heightMapFromRgba(rgba, 3, 2)).toThrow(/has 24 samples, got 16/);
    expect(() => heightMapFromRgba([300, 300, 300, 255], 1, 1)).toThrow(/texel \(0, 0\).*in \[0, 1\]/);
    expect(() => heightMapFromRgba([], 0, 1)).toThrow(/width must be a whole number/);
  });
});
