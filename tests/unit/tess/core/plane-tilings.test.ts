import { describe, expect, it } from 'vitest';
import { makeTiling, measureCoverage } from '../../../../src/tess/core/plane-tilings.ts';

describe('plane tilings', () => {
  for (const kind of ['triangles', 'squares', 'hexagons'] as const) {
    it(`${kind} cover the square with no gaps and no overlaps`, () => {
      const coverage = measureCoverage(makeTiling(kind));
      expect(coverage.gapFraction).toBe(0);
      expect(coverage.overlapFraction).toBe(0);
    });
  }
  it('octagons alone leave gaps of the expected area, without overlaps', () => {
    const coverage = measureCoverage(makeTiling('gaps'), 200);
    // Per period cell (side a(1+√2))²: one square hole of side a. Its share: 1 / (1+√2)² ≈ 0.1716.
    expect(coverage.gapFraction).toBeCloseTo(1 / (1 + Math.SQRT2) ** 2, 2);
    expect(coverage.overlapFraction).toBe(0);
  });
  it('enlarged hexagons overlap and leave no gaps', () => {
    const coverage = measureCoverage(makeTiling('overlaps'));
    expect(coverage.gapFraction).toBe(0);
    expect(coverage.overlapFraction).toBeGreaterThan(0.2);
  });
});
