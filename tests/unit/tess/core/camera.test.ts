import { describe, expect, it } from 'vitest';
import {
  frustumCorners,
  makeCamera,
  parseCameraSpec,
  pixelsToWorld,
  projectToPixels,
  viewDepth,
  worldToPixels,
} from '../../../../src/tess/core/camera.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';

const base = { eye: [0, 0, 10], target: [0, 0, 0], fovYDeg: 90, heightPx: 800 } as const;

describe('makeCamera', () => {
  it('derives a unit forward and the focal length in pixels', () => {
    const cam = makeCamera(base);
    expect(cam.forward).toEqual([0, 0, -1]);
    // tan(45 deg) = 1, so focal = 800 / 2.
    expect(cam.focalPx).toBeCloseTo(400, 12);
    expect(cam.near).toBeGreaterThan(0);
  });

  it.each([
    [{ ...base, target: [0, 0, 10] }, /eye and target must differ/],
    [{ ...base, up: [0, 0, 1] }, /parallel to the view direction/],
    [{ ...base, up: [0, 0, -3] }, /parallel/],
    [{ ...base, up: [0, 0, 0] }, /zero vector/],
    [{ ...base, fovYDeg: 0 }, /fov must be between 0 and 180/],
    [{ ...base, fovYDeg: 180 }, /fov/],
    [{ ...base, fovYDeg: NaN }, /fov/],
    [{ ...base, heightPx: 0 }, /height must be a whole number/],
    [{ ...base, heightPx: 10.5 }, /height/],
    [{ ...base, heightPx: Infinity }, /height/],
    [{ ...base, eye: [0, NaN, 1] }, /eye must be 3 finite numbers/],
    [{ ...base, target: [0, 0] }, /target must have 3 coordinates/],
    [{ ...base, near: 0 }, /near must be a finite number > 0/],
    [{ ...base, near: -1 }, /near/],
  ])('rejects a bad camera %#', (spec, message) => {
    expect(() => makeCamera(spec)).toThrow(TessInputError);
    expect(() => makeCamera(spec)).toThrow(message);
  });
});

describe('viewDepth and worldToPixels', () => {
  const cam = makeCamera({ ...base, near: 0.5 });

  it('measures depth along the view direction, not the Euclidean distance', () => {
    expect(viewDepth(cam, [0, 0, 0])).toBe(10);
    expect(viewDepth(cam, [100, -50, 0])).toBe(10);
    expect(viewDepth(cam, [0, 0, 4])).toBe(6);
  });

  it('reads a 2D point as z = 0', () => {
    expect(viewDepth(cam, [3, 4])).toBe(10);
  });

  it('divides by depth: distance / depth * (height / 2) / tan(fov / 2)', () => {
    expect(worldToPixels(cam, 1, [0, 0, 0])).toBeCloseTo(40, 12);
    expect(worldToPixels(cam, 1, [0, 0, 5])).toBeCloseTo(80, 12);
    // halving the distance to the eye doubles the pixels
    expect(worldToPixels(cam, 0.25, [1, 1, 8])).toBeCloseTo((0.25 / 2) * 400, 10);
  });

  it('returns Infinity at or behind the near plane (forcing a split)', () => {
    expect(worldToPixels(cam, 1e-9, [0, 0, 9.5])).toBe(Infinity); // exactly on the near plane
    expect(worldToPixels(cam, 1e-9, [0, 0, 10])).toBe(Infinity); // at the eye
    expect(worldToPixels(cam, 1e-9, [0, 0, 20])).toBe(Infinity); // behind
    expect(Number.isFinite(worldToPixels(cam, 1e-9, [0, 0, 9.49]))).toBe(true);
  });

  it('pixelsToWorld inverts worldToPixels in front of the camera', () => {
    const p = [2, -1, 3];
    expect(worldToPixels(cam, pixelsToWorld(cam, 7, p), p)).toBeCloseTo(7, 10);
    expect(pixelsToWorld(cam, 7, [0, 0, 11])).toBe(0);
  });

  it('projects to pixel offsets from the image centre', () => {
    const out: [number, number] = [0, 0];
    expect(projectToPixels(cam, [1, 2, 0], out)).toBe(true);
    expect(out[0]).toBeCloseTo(40, 10);
    expect(out[1]).toBeCloseTo(80, 10);
    expect(projectToPixels(cam, [1, 2, 12], out)).toBe(false);
  });
});

describe('frustumCorners', () => {
  it('spans the field of view at the given depth; each corner projects to the image corner', () => {
    const cam = makeCamera({ eye: [0, 0, 10], target: [0, 0, 0], fovYDeg: 90, heightPx: 400 });
    const corners = frustumCorners(cam, 1.5, 4);
    // tan(45 deg) = 1: half height 4, half width 6, at z = 10 - 4
    expect(corners[0][0]).toBeCloseTo(-6, 12);
    expect(corners[0][1]).toBeCloseTo(-4, 12);
    expect(corners[2][0]).toBeCloseTo(6, 12);
    expect(corners[2][1]).toBeCloseTo(4, 12);
    expect(corners.every((c) => Math.abs(c[2] - 6) < 1e-12)).toBe(true);
    const px: [number, number] = [0, 0];
    projectToPixels(cam, corners[2], px);
    expect(px[0]).toBeCloseTo(300, 9); // half width in pixels = 1.5 * 200
    expect(px[1]).toBeCloseTo(200, 9);
    expect(() => frustumCorners(cam, 0, 1)).toThrow(/aspect must be a finite number > 0/);
  });
});

describe('parseCameraSpec', () => {
  it('parses all keys in any order', () => {
    const cam = parseCameraSpec('  fov=60 target=0,0,0 height=720 eye=0,0,5 up=0,1,0 near=0.1 ');
    expect(cam.eye).toEqual([0, 0, 5]);
    expect(cam.fovYDeg).toBe(60);
    expect(cam.heightPx).toBe(720);
    expect(cam.near).toBe(0.1);
  });

  it.each([
    ['eye=0,0,5 target=0,0,0 fov=60', /missing height=/],
    ['eye=0,0 target=0,0,0 fov=60 height=10', /eye must be x,y,z/],
    ['eye=0,0,5 target=0,0,0 fov=60 height=10 zoom=2', /unknown key "zoom"/],
    ['eye=0,0,5 target=0,0,0 fov=60 height=10 height=20', /given twice/],
    ['eye=0,0,5 target=0,0,0 fov=abc height=10', /fov must be a number/],
    ['eye=0,0,5 target=0,0,0 fov=60 height=10 up=0,0,1', /parallel/],
    ['eye=0,0,5 target 0,0,0 fov=60 height=10', /expected key=value/],
    ['eye=0,0,5 target=0,,0 fov=60 height=10', /target must be x,y,z/],
  ])('rejects "%s"', (text, message) => {
    expect(() => parseCameraSpec(text)).toThrow(TessInputError);
    expect(() => parseCameraSpec(text)).toThrow(message);
  });
});
