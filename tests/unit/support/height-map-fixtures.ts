import * as fc from 'fast-check';
import { createHeightMap, type HeightMap } from '../../../src/tess/displacement/height-map.ts';

/** A random map of the given maximum size with heights in [0, 1] (small, so edges and odd sizes are common). */
export function arbHeightMap(maxSide = 9): fc.Arbitrary<HeightMap> {
  return fc
    .record({ w: fc.integer({ min: 1, max: maxSide }), h: fc.integer({ min: 1, max: maxSide }) })
    .chain(({ w, h }) =>
      fc
        .array(fc.float({ min: 0, max: 1, noNaN: true }), { minLength: w * h, maxLength: w * h })
        .map((v) => createHeightMap(w, h, Float32Array.from(v))),
    );
}
