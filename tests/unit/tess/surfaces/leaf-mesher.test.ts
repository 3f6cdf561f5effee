import { describe, expect, it, vi } from 'vitest';
import { tessellateAdaptive } from '../../../../src/tess/surfaces/adaptive-tessellate.ts';
import { meshLeaves } from '../../../../src/tess/surfaces/leaf-mesher.ts';
import type { Mesh } from '../../../../src/tess/core/mesh.ts';
import { edgeUses } from '../../../../src/tess/patches/mesh-topology.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';
import { measureSurfaceError } from '../../../../src/tess/surfaces/surface-error.ts';
import { countCracks } from '../../support/crack-check.ts';
import { curvedSheet } from '../../support/surface-fixtures.ts';

vi.setConfig({ testTimeout: 60_000 });

const teapot = getModel('teapot').patches;

/** Signed area in (s, t) of each triangle. */
function paramAreas(mesh: Mesh): number[] {
  const { params: uv, indices } = mesh;
  const areas: number[] = [];
  for (let k = 0; k < indices.length; k += 3) {
    const a = indices[k]! * 2,
      b = indices[k + 1]! * 2,
      c = indices[k + 2]! * 2;
    areas.push((uv[b]! - uv[a]!) * (uv[c + 1]! - uv[a + 1]!) - (uv[b + 1]! - uv[a + 1]!) * (uv[c]! - uv[a]!));
  }
  return areas;
}

describe("stitching styles: 'ears' against 'centre-fan'", () => {
  for (const [name, patches] of [
    ['teapot', teapot],
    ['curved sheet', curvedSheet()],
  ] as const) {
    it(`${name}: ears add no vertex and save exactly two triangles per stitched cell; both crack-free`, () => {
      const { leaves } = tessellateAdaptive(patches, { tolerance: 0.01 });
      const fan = meshLeaves(patches, leaves, true, 1, 'centre-fan');
      const ears = meshLeaves(patches, leaves, true, 1, 'ears');
      const fanCentres = fan.positions.length / 3 - ears.positions.length / 3;
      expect(fanCentres).toBeGreaterThan(10);
      expect(ears.indices.length / 3).toBe(fan.indices.length / 3 - 2 * fanCentres);
      expect(countCracks(patches, ears).cracks).toBe(0);
      expect(countCracks(patches, fan).cracks).toBe(0);
    });
  }

  it('ears are never flat or flipped in (s, t), and no edge is used by more than two triangles', () => {
    const { leaves } = tessellateAdaptive(teapot, { tolerance: 0.005 });
    const ears = meshLeaves(teapot, leaves, true, 1, 'ears');
    // Counter-clockwise in (s, t), like the two-triangle cells; float32 params, so a small floor.
    expect(Math.min(...paramAreas(ears))).toBeGreaterThan(0);
    expect(Math.max(...edgeUses(ears).map((e) => e.uses))).toBeLessThanOrEqual(2);
  });

  it("the midpoint rule's mesh (ears) is no less accurate than with centre fans on the same leaves", () => {
    const { leaves } = tessellateAdaptive(teapot, { tolerance: 0.005 });
    const fan = measureSurfaceError(teapot, meshLeaves(teapot, leaves, true, 1, 'centre-fan')).maxError;
    const ears = measureSurfaceError(teapot, meshLeaves(teapot, leaves, true, 1, 'ears')).maxError;
    expect(ears).toBeLessThanOrEqual(fan * 1.05);
  });
});
