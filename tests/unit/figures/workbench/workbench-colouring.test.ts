import { describe, expect, it } from 'vitest';
import { Group, PerspectiveCamera, Vector3 } from 'three';
import {
  depthsPresent,
  effectiveColouring,
  legendOf,
  paintTriangles,
  type ColouredMesh,
} from '../../../../src/figures/workbench/workbench-colouring.ts';
import {
  cameraSpecOf,
  framedDistance,
  placeCamera,
  standUpright,
  viewAnglesOf,
} from '../../../../src/figures/workbench/workbench-framing.ts';
import { meshDependsOnView, settingsOf, WORKBENCH_SCHEMA } from '../../../../src/figures/workbench/workbench-state.ts';
import { valuesOf } from '../../../../src/figures/params.ts';
import { WORKBENCH_FIGURE_CATALOG } from '../../../../src/figures/workbench/workbench-catalog.ts';
import { getModel } from '../../../../src/tess/patches/models/index.ts';

/** Two triangles of patches 0 and 1, depths 1 and 3. */
function twoTriangles(overrides: Partial<ColouredMesh> = {}): ColouredMesh {
  return {
    mesh: { indices: new Uint32Array([0, 1, 2, 3, 4, 5]), patchIds: new Uint32Array([0, 0, 0, 1, 1, 1]) },
    triangleDepth: new Uint8Array([1, 3]),
    triangleError: null,
    maxError: 0,
    unit: 'world units',
    preview: false,
    drawn: null,
    ...overrides,
  };
}

const PLAIN = [0.1, 0.2, 0.3] as const;

describe('workbench colouring', () => {
  it('paints all three corners of each triangle the same colour', () => {
    const out = new Float32Array(18);
    paintTriangles(out, twoTriangles(), 'patch', PLAIN);
    for (const tri of [0, 1]) {
      const o = tri * 9;
      expect(Array.from(out.slice(o + 3, o + 6))).toEqual(Array.from(out.slice(o, o + 3)));
      expect(Array.from(out.slice(o + 6, o + 9))).toEqual(Array.from(out.slice(o, o + 3)));
    }
    // Different patches, different colours.
    expect(Array.from(out.slice(0, 3))).not.toEqual(Array.from(out.slice(9, 12)));
  });

  it('plain is the given colour; depth spans up to the deepest triangle', () => {
    const out = new Float32Array(18);
    paintTriangles(out, twoTriangles(), 'plain', PLAIN);
    expect(Array.from(out.slice(9, 12)).map((v) => Number(v.toFixed(5)))).toEqual([0.1, 0.2, 0.3]);
    expect(paintTriangles(out, twoTriangles(), 'depth', PLAIN)).toBe(3);
  });

  it('error colouring waits for the measurement, and its legend says so', () => {
    const waiting = twoTriangles();
    expect(effectiveColouring('error', waiting)).toBe('plain');
    expect(legendOf('error', waiting, 2).title).toBe('Colour by error: measuring…');
    const measured = twoTriangles({ triangleError: new Float32Array([0, 0.02]), maxError: 0.02 });
    expect(effectiveColouring('error', measured)).toBe('error');
    const legend = legendOf('error', measured, 2);
    expect(legend.title).toBe('Colour = measured error (world units)');
    expect(legend.swatches).toHaveLength(5);
    const out = new Float32Array(18);
    paintTriangles(out, measured, 'error', PLAIN);
    expect(Array.from(out.slice(0, 3))).not.toEqual(Array.from(out.slice(9, 12)));
  });

  it('the legend names the patches (four swatches, then …) and the depths present', () => {
    const patches = legendOf('patch', twoTriangles(), 32);
    expect(patches.title).toBe('Colour = patch (32 in all)');
    expect(patches.swatches.map((s) => s.text)).toEqual(['0', '1', '2', '3']);
    expect(patches.more).toBe(true);
    expect(legendOf('depth', twoTriangles(), 2).swatches.map((s) => s.text)).toEqual(['1', '3']);
    expect(legendOf('plain', twoTriangles({ preview: true }), 2).title).toMatch(/preview/);
    expect(depthsPresent(new Uint8Array([4, 2, 4, 0]))).toEqual([0, 2, 4]);
  });
});

describe('workbench state', () => {
  const defaults = Object.fromEntries(
    Object.entries(WORKBENCH_FIGURE_CATALOG['surface-workbench']!.params).map(([k, p]) => [k, p.default]),
  );
  it('turns the catalog defaults into worker settings', () => {
    const state = valuesOf(WORKBENCH_SCHEMA, defaults);
    const settings = settingsOf(state);
    expect(settings.mode).toBe('adaptive');
    expect(settings.rules).toEqual(['midpoint']);
    expect(settings.displacement).toBeNull();
    expect(settingsOf({ ...state, displace: 'noise' }).displacement?.source).toEqual({
      kind: 'procedural',
      name: 'noise',
      seed: 1,
    });
  });
  it('knows when the mesh depends on the view', () => {
    const state = valuesOf(WORKBENCH_SCHEMA, defaults);
    expect(meshDependsOnView(state)).toBe(false);
    expect(meshDependsOnView({ ...state, mode: 'mixed' })).toBe(true);
    expect(meshDependsOnView({ ...state, pixels: true })).toBe(true);
    expect(meshDependsOnView({ ...state, displace: 'spike', displaceRule: 'subpixel' })).toBe(true);
  });
});

describe('workbench framing', () => {
  const teapot = getModel('teapot');
  it('stands the teapot upright at the origin within radius 1, and frames it', () => {
    const group = new Group();
    const points = standUpright(group, teapot.patches, teapot.upAxis);
    expect(points.length).toBeGreaterThan(100);
    for (const p of points) expect(p.length()).toBeLessThanOrEqual(1 + 1e-9);
    const camera = new PerspectiveCamera(35, 1.5, 0.02, 50);
    const framed = placeCamera(camera, points, { azimuth: 35, elevation: 22, zoom: 2 });
    expect(camera.position.length()).toBeCloseTo(framed / 2, 9);
    expect(framed).toBeCloseTo(framedDistance(points, (35 * Math.PI) / 180, (22 * Math.PI) / 180, 35, 1.5), 12);
    // Every point is in front of the camera and inside the view at zoom 1.
    placeCamera(camera, points, { azimuth: 35, elevation: 22, zoom: 1 });
    camera.updateMatrixWorld();
    camera.updateProjectionMatrix();
    for (const p of points) {
      const ndc = p.clone().project(camera);
      expect(Math.abs(ndc.x)).toBeLessThanOrEqual(1);
      expect(Math.abs(ndc.y)).toBeLessThanOrEqual(1);
    }
    expect(viewAnglesOf(camera, new Vector3(), points)).toEqual({ azimuth: 35, elevation: 22, zoom: 1 });
    // The core's camera sees the model's own coordinates: its eye is outside the teapot's box.
    const spec = cameraSpecOf(camera, new Vector3(), group, 480);
    expect(spec.heightPx).toBe(480);
    expect(Math.hypot(...spec.eye)).toBeGreaterThan(3);
  });
});
