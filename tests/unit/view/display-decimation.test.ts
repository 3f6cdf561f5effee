import { describe, expect, it } from 'vitest';
import { decimate } from '../../../src/view/display-decimation.ts';
import { findCracks } from '../../../src/tess/patches/mesh-topology.ts';
import { getModel } from '../../../src/tess/patches/models/index.ts';
import { tessellateAdaptive } from '../../../src/tess/surfaces/adaptive-tessellate.ts';
import { tessellateUniform } from '../../../src/tess/surfaces/uniform-tessellate.ts';

const teapot = getModel('teapot').patches;

describe('decimate (the stand-in drawn without a GPU)', () => {
  it.each([
    [
      'adaptive, stitched (the workbench at 0.005)',
      tessellateAdaptive(teapot, { tolerance: 0.005, stitch: true }).mesh,
    ],
    ['uniform 24 × 24', tessellateUniform(teapot, 24)],
  ])('%s: opens no gap along a seam, and keeps the model’s own openings', (_, mesh) => {
    const whole = findCracks(teapot, mesh);
    for (const limit of [12_000, 3_000]) {
      const standIn = decimate(mesh, limit)!;
      expect(standIn.triangles.length).toBeLessThan(mesh.indices.length / 3);
      const drawn = findCracks(teapot, { ...mesh, indices: standIn.corners });
      expect(drawn.crackEdges.length).toBe(0);
      expect(drawn.openEdges.length).toBe(whole.openEdges.length);
    }
  });
});
