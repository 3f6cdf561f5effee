import { describe, expect, it } from 'vitest';
import { MeshWire, THICK_WIRE_MAX_SEGMENTS } from '../../../src/view/thick-lines.ts';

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
