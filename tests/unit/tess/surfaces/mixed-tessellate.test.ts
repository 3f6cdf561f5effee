import { describe, expect, it, vi } from 'vitest';
import { makeCamera } from '../../../../src/tess/core/camera.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';
import { tessellateMixed } from '../../../../src/tess/surfaces/mixed-tessellate.ts';
import { meshLeaves } from '../../../../src/tess/surfaces/leaf-mesher.ts';
import { edgeUses } from '../../../../src/tess/patches/mesh-topology.ts';
import { measureSurfaceError } from '../../../../src/tess/surfaces/surface-error.ts';
import { countCracks } from '../../support/crack-check.ts';
import { curvedSheet } from '../../support/surface-fixtures.ts';

// Heavy property and whole-teapot checks; the machine running them may be shared.
vi.setConfig({ testTimeout: 60_000 });

const teapot = getModel('teapot').patches;
const camera = makeCamera({ eye: [6, -6, 4], target: [0, 0, 1.5], up: [0, 0, 1], fovYDeg: 45, heightPx: 720 });

describe('tessellateMixed (REYES: split to a pixel size, then dice K×K)', () => {
  it('makes subpatches no larger than the target and K×K cells each', () => {
    const sizes: number[] = [];
    const r = tessellateMixed(teapot, { camera, subpatchPixels: 30, dice: 4, onSubpatch: (sp) => sizes.push(sp.size) });
    expect(r.report.subpatches).toBe(sizes.length);
    expect(Math.max(...sizes)).toBeLessThanOrEqual(30);
    // Each subpatch gives at least 2·K² triangles (more where it is stitched to smaller neighbours),
    // minus the collapsed ones at the poles.
    expect(r.mesh.indices.length / 3).toBeGreaterThan(1.9 * 16 * r.report.subpatches);
  });

  it('smaller targets and higher dice rates make more triangles', () => {
    const count = (px: number, dice: number): number =>
      tessellateMixed(teapot, { camera, subpatchPixels: px, dice }).mesh.indices.length;
    expect(count(20, 4)).toBeGreaterThan(count(60, 4));
    expect(count(60, 8)).toBeGreaterThan(count(60, 4));
  });

  for (const dice of [4, 5]) {
    it(`is crack-free on the teapot and the curved sheet (dice ${dice}); without stitching it cracks`, () => {
      expect(countCracks(teapot, tessellateMixed(teapot, { camera, subpatchPixels: 40, dice }).mesh).cracks).toBe(0);
      expect(
        countCracks(teapot, tessellateMixed(teapot, { camera, subpatchPixels: 40, dice, stitch: false }).mesh).cracks,
      ).toBeGreaterThan(0);
      const sheet = curvedSheet();
      expect(countCracks(sheet, tessellateMixed(sheet, { subpatchSize: 0.3, dice }).mesh).cracks).toBe(0);
    });
  }

  for (const [px, dice] of [
    [40, 4],
    [40, 5],
    [60, 3],
  ] as const) {
    it(`dices its subpatches as the leaf mesher does (${px} px, dice ${dice}): same vertices shared, same triangles`, () => {
      const r = tessellateMixed(teapot, { camera, subpatchPixels: px, dice });
      const reference = meshLeaves(teapot, r.subpatches, true, dice, 'ears');
      expect(r.mesh.positions.length).toBe(reference.positions.length);
      expect(r.mesh.indices.length).toBe(reference.indices.length);
      expect(edgeUses(r.mesh).reduce((most, e) => Math.max(most, e.uses), 0)).toBeLessThanOrEqual(2);
      // Counter-clockwise in (s, t), like every plain cell.
      const { params: uv, indices } = r.mesh;
      let smallest = Infinity;
      for (let k = 0; k < indices.length; k += 3) {
        const a = indices[k]! * 2,
          b = indices[k + 1]! * 2,
          c = indices[k + 2]! * 2;
        const area = (uv[b]! - uv[a]!) * (uv[c + 1]! - uv[a + 1]!) - (uv[b + 1]! - uv[a + 1]!) * (uv[c]! - uv[a]!);
        smallest = Math.min(smallest, area);
      }
      expect(smallest).toBeGreaterThan(0);
    });
  }

  for (const tolerance of [0.02, 0.004]) {
    it(`with a certified tolerance ${tolerance} the measured error stays within it`, () => {
      const r = tessellateMixed(teapot, { subpatchSize: 1, dice: 4, tolerance });
      expect(measureSurfaceError(teapot, r.mesh, { samplesPerEdge: 4 }).maxError).toBeLessThanOrEqual(tolerance + 1e-6);
    });
  }

  it('a camera inside the teapot terminates at the depth cap; the triangle cap is respected', () => {
    const inside = makeCamera({ eye: [0, 0, 1.5], target: [1, 0, 1.5], up: [0, 0, 1], fovYDeg: 60, heightPx: 100 });
    const r = tessellateMixed(teapot, { camera: inside, subpatchPixels: 10, dice: 2, maxDepth: 4 });
    expect(r.report.depthCapHits).toBeGreaterThan(0);
    const capped = tessellateMixed(teapot, { camera, subpatchPixels: 1, dice: 4, maxTriangles: 20_000 });
    expect(capped.report.sizeCapHits).toBeGreaterThan(0);
    expect(capped.report.subpatches * 32).toBeLessThanOrEqual(20_000);
  });

  it('repeats itself exactly when the memory it keeps between calls was used by another model and dice rate', () => {
    const first = tessellateMixed(teapot, { camera, subpatchPixels: 40, dice: 4 }).mesh;
    const sheet = curvedSheet();
    tessellateMixed(sheet, { subpatchSize: 0.1, dice: 7 });
    tessellateMixed(teapot, { camera, subpatchPixels: 15, dice: 2 });
    const again = tessellateMixed(teapot, { camera, subpatchPixels: 40, dice: 4 }).mesh;
    for (const key of ['positions', 'normals', 'params', 'patchIds', 'indices'] as const)
      expect(Array.from(again[key])).toEqual(Array.from(first[key]));
  });

  it('rejects inconsistent options', () => {
    expect(() => tessellateMixed(teapot, { subpatchPixels: 10 })).toThrow(/needs a camera/);
    expect(() => tessellateMixed(teapot, {})).toThrow(TessInputError);
    expect(() => tessellateMixed(teapot, { camera, subpatchPixels: 0 })).toThrow(/> 0, got 0/);
    expect(() => tessellateMixed(teapot, { camera, dice: 0 })).toThrow(/dice must be a whole number/);
  });
});
