import { BufferAttribute, BufferGeometry } from 'three';
import { describe, expect, it } from 'vitest';
import { wireframeGeometryOf } from '../../../src/view/mesh-geometry.ts';

describe('wireframeGeometryOf', () => {
  it("draws each triangle's three edges as line pairs over the surface's own positions", () => {
    const surface = new BufferGeometry();
    surface.setAttribute('position', new BufferAttribute(new Float32Array(12), 3));
    surface.setIndex(new BufferAttribute(new Uint32Array([0, 1, 2, 2, 1, 3]), 1));
    const wire = wireframeGeometryOf(surface);
    expect(wire.getAttribute('position')).toBe(surface.getAttribute('position'));
    expect([...wire.index!.array]).toEqual([0, 1, 1, 2, 2, 0, 2, 1, 1, 3, 3, 2]);
  });

  it('is empty for a surface that has no mesh yet', () => {
    const wire = wireframeGeometryOf(new BufferGeometry());
    expect(wire.index).toBeNull();
    expect(wire.getAttribute('position')).toBeUndefined();
  });
});
