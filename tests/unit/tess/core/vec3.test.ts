import { describe, expect, it } from 'vitest';
import {
  add,
  copy,
  cross,
  distance,
  dot,
  length,
  lerp,
  normalize,
  scale,
  scaleAndAdd,
  set,
  subtract,
  vec3,
} from '../../../../src/tess/core/vec3.ts';

describe('vec3', () => {
  it('computes the usual operations into out and returns out', () => {
    const out = vec3();
    expect(add(out, [1, 2, 3], [4, 5, 6])).toBe(out);
    expect(out).toEqual([5, 7, 9]);
    expect(subtract(out, [1, 2, 3], [4, 5, 6])).toEqual([-3, -3, -3]);
    expect(scale(out, [1, 2, 3], 2)).toEqual([2, 4, 6]);
    expect(scaleAndAdd(out, [1, 1, 1], [1, 2, 3], 10)).toEqual([11, 21, 31]);
    expect(lerp(out, [0, 0, 0], [2, 4, 8], 0.25)).toEqual([0.5, 1, 2]);
    expect(cross(out, [1, 0, 0], [0, 1, 0])).toEqual([0, 0, 1]);
    expect(dot([1, 2, 3], [4, 5, 6])).toBe(32);
    expect(length([3, 4, 12])).toBe(13);
    expect(distance([1, 1, 1], [4, 5, 1])).toBe(5);
    expect(copy(out, [7, 8, 9])).toEqual([7, 8, 9]);
    expect(set(new Float64Array(3), 1, 2, 3)).toEqual(new Float64Array([1, 2, 3]));
  });

  it('is safe when out is also an input', () => {
    const a = vec3(1, 2, 3);
    cross(a, a, [0, 0, 1]);
    expect(a).toEqual([2, -1, 0]);
    const b = vec3(0, 0, 0);
    lerp(b, b, [4, 4, 4], 0.5);
    expect(b).toEqual([2, 2, 2]);
    const c = vec3(1, 2, 3);
    subtract(c, [10, 10, 10], c);
    expect(c).toEqual([9, 8, 7]);
  });

  it('normalize returns null (not NaN) for a zero vector; regression: it divides, so (0, 3, 4) gives exactly 0.6 (not 3 * (1 / 5))', () => {
    const out = vec3(9, 9, 9);
    expect(normalize(out, [0, 0, 0])).toBeNull();
    expect(out).toEqual([0, 0, 0]);
    expect(normalize(out, [0, 3, 4])).toEqual([0, 0.6, 0.8]);
  });

  it('reads a 2D point as z = 0', () => {
    expect(length([3, 4])).toBe(5);
    expect(cross(vec3(), [1, 0], [0, 1])).toEqual([0, 0, 1]);
  });
});
