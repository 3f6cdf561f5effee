import { describe, expect, it, vi } from 'vitest';
import { evaluatePatch, patchNormal } from '../../../../src/tess/patches/bezier-patch.ts';
import { TessInputError } from '../../../../src/tess/core/errors.ts';
import { triangleCount, vertexCount } from '../../../../src/tess/core/mesh.ts';
import { edgeUses, findCracks, openEdges, weldByPosition } from '../../../../src/tess/patches/mesh-topology.ts';
import type { Mesh } from '../../../../src/tess/core/mesh.ts';
import { TEASET_MODEL_NAMES, getModel } from '../../../../src/tess/patches/models/index.ts';
import { tessellateUniform } from '../../../../src/tess/surfaces/uniform-tessellate.ts';

// Heavy property and whole-teapot checks; the machine running them may be shared.
vi.setConfig({ testTimeout: 60_000 });

describe('tessellateUniform', () => {
  it('makes (N+1)(M+1) vertices and 2NM triangles per patch, with (s,t) and patch ids', () => {
    const teapot = getModel('teapot').patches;
    const mesh = tessellateUniform(teapot, 5, 3);
    expect(vertexCount(mesh)).toBe(32 * 6 * 4);
    expect(triangleCount(mesh)).toBe(32 * 2 * 5 * 3);
    expect(mesh.patchIds[6 * 4 * 7]).toBe(7);
    // vertex (a, b) of patch p is p·(N+1)(M+1) + b·(N+1) + a, at (a/N, b/M)
    const v = 2 * 24 + 3 * 6 + 4;
    expect(mesh.params[v * 2]).toBeCloseTo(4 / 5, 6);
    expect(mesh.params[v * 2 + 1]).toBeCloseTo(1, 6);
  });

  it('puts every vertex on the surface at its (s,t), with the patch normal', () => {
    const patches = getModel('teacup').patches;
    const mesh = tessellateUniform(patches, 7);
    const p = new Float64Array(3);
    const n = new Float64Array(3);
    for (let v = 0; v < vertexCount(mesh); v++) {
      const patch = patches[mesh.patchIds[v]!]!;
      const s = mesh.params[v * 2]!,
        t = mesh.params[v * 2 + 1]!;
      evaluatePatch(patch, s, t, p);
      patchNormal(patch, s, t, n);
      for (let c = 0; c < 3; c++) {
        expect(Math.abs(mesh.positions[v * 3 + c]! - p[c]!)).toBeLessThan(1e-5);
        expect(Math.abs(mesh.normals[v * 3 + c]! - n[c]!)).toBeLessThan(1e-4);
      }
    }
  });

  it('winds triangles counter-clockwise seen from the normal side', () => {
    const mesh = tessellateUniform(getModel('bump').patches, 6);
    const P = mesh.positions;
    for (let k = 0; k < mesh.indices.length; k += 3) {
      const [a, b, c] = [mesh.indices[k]!, mesh.indices[k + 1]!, mesh.indices[k + 2]!];
      const e1 = [0, 1, 2].map((q) => P[b * 3 + q]! - P[a * 3 + q]!);
      const e2 = [0, 1, 2].map((q) => P[c * 3 + q]! - P[a * 3 + q]!);
      const face = [
        e1[1]! * e2[2]! - e1[2]! * e2[1]!,
        e1[2]! * e2[0]! - e1[0]! * e2[2]!,
        e1[0]! * e2[1]! - e1[1]! * e2[0]!,
      ];
      const vn = [0, 1, 2].map((q) => mesh.normals[a * 3 + q]! + mesh.normals[b * 3 + q]! + mesh.normals[c * 3 + q]!);
      expect(face[0]! * vn[0]! + face[1]! * vn[1]! + face[2]! * vn[2]!).toBeGreaterThan(0);
    }
  });

  for (const name of TEASET_MODEL_NAMES) {
    it(`normals are finite and unit on ${name}, poles included`, () => {
      const mesh = tessellateUniform(getModel(name).patches, 16);
      for (let v = 0; v < vertexCount(mesh); v++) {
        const len = Math.hypot(mesh.normals[v * 3]!, mesh.normals[v * 3 + 1]!, mesh.normals[v * 3 + 2]!);
        expect(Math.abs(len - 1)).toBeLessThan(1e-6);
      }
    });
  }

  it('shared borders weld exactly: the teapot leaves only its natural openings (16 border curves × N edges)', () => {
    const teapot = getModel('teapot').patches;
    for (const n of [7, 8, 10]) {
      const mesh = tessellateUniform(teapot, n);
      expect(openEdges(mesh).length).toBe(16 * n);
      expect(edgeUses(mesh).every((e) => e.uses <= 2)).toBe(true);
    }
    // The measurement quoted in the design guide: 128 at n = 8.
    expect(openEdges(tessellateUniform(teapot, 8)).length).toBe(128);
    expect(weldByPosition(tessellateUniform(teapot, 8)).uniqueCount).toBeLessThan(32 * 81);
  });

  it('findCracks: one resolution everywhere has none; neighbours at 8 and 4 segments crack (T-junctions)', () => {
    const teapot = getModel('teapot').patches;
    expect(findCracks(teapot, tessellateUniform(teapot, 8)).cracks).toBe(0);
    // Each patch on its own at 8 (even patches) or 4 (odd) segments, joined into one mesh.
    const parts = teapot.map((p, k) => tessellateUniform([p], k % 2 === 0 ? 8 : 4));
    const nv = parts.reduce((a, m) => a + m.positions.length / 3, 0);
    const mixed: Mesh = {
      positions: new Float32Array(nv * 3),
      normals: new Float32Array(nv * 3),
      params: new Float32Array(nv * 2),
      patchIds: new Uint32Array(nv),
      indices: new Uint32Array(parts.reduce((a, m) => a + m.indices.length, 0)),
    };
    let v = 0,
      i = 0;
    parts.forEach((m, p) => {
      mixed.positions.set(m.positions, v * 3);
      mixed.params.set(m.params, v * 2);
      mixed.patchIds.fill(p, v, v + m.positions.length / 3);
      for (let k = 0; k < m.indices.length; k++) mixed.indices[i + k] = m.indices[k]! + v;
      v += m.positions.length / 3;
      i += m.indices.length;
    });
    const report = findCracks(teapot, mixed);
    expect(report.cracks).toBe(432);
    expect(report.crackEdges.length).toBe(report.cracks);
    // The open edges it returns are the mesh's open edges, and every crack is one of them.
    expect(report.openEdges.length).toBe(report.open);
    expect(report.open).toBe(openEdges(mixed).length);
    const open = new Set(report.openEdges);
    expect(report.crackEdges.every((e) => open.has(e))).toBe(true);
    expect(report.open).toBeGreaterThan(report.cracks);
  });

  it('rejects bad resolutions and oversized output with a TessInputError', () => {
    const teapot = getModel('teapot').patches;
    expect(() => tessellateUniform(teapot, 0)).toThrow(/segments in s must be a whole number from 1 to 1024, got 0/);
    expect(() => tessellateUniform(teapot, 2.5)).toThrow(TessInputError);
    expect(() => tessellateUniform(teapot, 1024)).toThrow(/cap/);
  });
});
