import { describe, expect, it } from 'vitest';
import { MeshWire, polylineForDrawing, THICK_WIRE_MAX_SEGMENTS } from '../../../src/view/thick-lines.ts';

function segments(count: number): Float32Array {
  const pairs = new Float32Array(count * 6);
  for (let k = 0; k < count; k++) pairs.set([k, 0, 0, k, 1, 0], k * 6);
  return pairs;
}

describe('MeshWire', () => {
  it('draws a sparse wire thick and a dense one as plain lines, never both', () => {
    const wire = new MeshWire({ color: 0x000000, width: 1.2 });
    wire.setSegments(segments(THICK_WIRE_MAX_SEGMENTS));
    expect([wire.thick.visible, wire.thin.visible]).toEqual([true, false]);
    expect(wire.thick.geometry.getAttribute('instanceStart').count).toBe(THICK_WIRE_MAX_SEGMENTS);

    const dense = segments(THICK_WIRE_MAX_SEGMENTS + 1);
    wire.setSegments(dense);
    expect([wire.thick.visible, wire.thin.visible]).toEqual([false, true]);
    expect(wire.thin.geometry.getAttribute('position').array).toBe(dense);

    wire.setSegments([]);
    expect([wire.thick.visible, wire.thin.visible]).toEqual([false, false]);
  });
});

describe('polylineForDrawing', () => {
  const helix = (count: number): Float32Array => {
    const points = new Float32Array(count * 3);
    for (let i = 0; i < count; i++) points.set([Math.cos(i / 50), Math.sin(i / 50), i / 1000], i * 3);
    return points;
  };

  it('returns a short polyline as it is', () => {
    const points = helix(THICK_WIRE_MAX_SEGMENTS + 1);
    expect(polylineForDrawing(points)).toBe(points);
  });

  it('keeps both ends and at most about maxSegments segments, each dropped vertex within a step of a kept one', () => {
    const points = helix(25_000);
    const kept = Array.from(polylineForDrawing(points, 500));
    const segments = kept.length / 3 - 1;
    expect(segments).toBeLessThanOrEqual(501);
    expect(segments).toBeGreaterThan(400);
    expect(kept.slice(0, 3)).toEqual(Array.from(points.slice(0, 3)));
    expect(kept.slice(-3)).toEqual(Array.from(points.slice(-3)));
    let length = 0;
    for (let i = 1; i < 25_000; i++)
      length += Math.hypot(...[0, 1, 2].map((c) => points[i * 3 + c]! - points[(i - 1) * 3 + c]!));
    const step = length / 500;
    // Each original vertex lies within one step of the nearest kept vertex.
    for (let i = 0; i < 25_000; i += 97) {
      let nearest = Infinity;
      for (let k = 0; k < kept.length; k += 3)
        nearest = Math.min(
          nearest,
          Math.hypot(kept[k]! - points[i * 3]!, kept[k + 1]! - points[i * 3 + 1]!, kept[k + 2]! - points[i * 3 + 2]!),
        );
      expect(nearest).toBeLessThanOrEqual(step);
    }
  });
});
