/**
 * The workbench worker's jobs, run in Node: the answers it posts (in order, with the arrays it
 * transfers), the subdivision depth it gives each triangle, open edges with and without stitching,
 * the chart's sweeps, and bad input reported as a message.
 */
import { describe, expect, it } from 'vitest';
import { DEPTH_NOT_FOUND, runWorkbenchJob } from '../../../../src/figures/workbench/workbench-jobs.ts';
import { finiteMaximum } from '../../../../src/figures/workbench/workbench-finite.ts';
import { maxErrorText } from '../../../../src/figures/workbench/error-chart.ts';
import { triangleRanges } from '../../../../src/figures/workbench/workbench-measure-pool.ts';
import { displayArrays } from '../../../../src/figures/workbench/workbench-display.ts';
import { decimate } from '../../../../src/view/display-decimation.ts';
import type { CameraSpec } from '../../../../src/tess/core/camera.ts';
import type {
  ChartResponse,
  MeasureResponse,
  MeshResponse,
  MeshStatsResponse,
  TessellationSettings,
  WorkbenchRequest,
  WorkbenchResponse,
} from '../../../../src/figures/workbench/workbench-protocol.ts';

const CAMERA: CameraSpec = { eye: [0, -9, 5], target: [0, 0, 1.5], up: [0, 0, 1], fovYDeg: 35, heightPx: 300 };
const SETTINGS: TessellationSettings = {
  mode: 'adaptive',
  segments: 8,
  pixels: false,
  tolerance: 0.02,
  pixelTolerance: 1,
  rules: ['midpoint'],
  centreOnly: 'both',
  subpatchPixels: 16,
  dice: 4,
  stitch: true,
  displacement: null,
};

function run(request: WorkbenchRequest): { responses: WorkbenchResponse[]; transfers: Transferable[][] } {
  const responses: WorkbenchResponse[] = [];
  const transfers: Transferable[][] = [];
  runWorkbenchJob(request, (message, transfer = []) => {
    responses.push(message);
    transfers.push(transfer);
  });
  return { responses, transfers };
}

function meshJob(
  settings: Partial<TessellationSettings>,
  name: 'teapot' | 'flat' | 'wave' = 'teapot',
): { mesh: MeshResponse; measure: MeasureResponse; transfers: Transferable[][] } {
  const { responses, transfers } = run({
    kind: 'mesh',
    id: 7,
    model: { kind: 'named', name },
    settings: { ...SETTINGS, ...settings },
    camera: CAMERA,
    drawLimit: 1 << 20,
    poolMeasure: false,
  });
  // Under displacement the measure is preceded by its progress (fractions rising to 1).
  const progress = responses.filter((r) => r.kind === 'measure-progress').map((r) => r.fraction);
  expect(progress.every((f, k) => k === 0 || f > progress[k - 1]!)).toBe(true);
  if (settings.displacement) expect(progress.at(-1)).toBe(1);
  else expect(progress).toEqual([]);
  const rest = responses.filter((r) => r.kind !== 'measure-progress');
  // The counts come first, alone, so the page shows them before the mesh is ready to draw.
  expect(rest.map((r) => r.kind)).toEqual(['mesh-stats', 'mesh', 'measure']);
  expect(rest[0]!.kind === 'mesh-stats' && rest[0]!.stats).toEqual((rest[1] as MeshResponse).stats);
  return { mesh: rest[1] as MeshResponse, measure: rest[2] as MeasureResponse, transfers: transfers.slice(1) };
}

describe('workbench jobs', () => {
  it('answers a mesh request with the mesh first, then its measured error, and transfers the arrays', () => {
    const { mesh, measure, transfers } = meshJob({});
    expect(mesh.id).toBe(7);
    expect(mesh.final).toBe(false);
    expect(measure.final).toBe(true);
    const triangles = mesh.mesh.indices.length / 3;
    expect(mesh.stats.triangles).toBe(triangles);
    expect(mesh.display.positions.length).toBe(triangles * 9);
    expect(mesh.display.edgePairs.length).toBe(triangles * 18);
    expect(measure.triangleError.length).toBe(triangles);
    expect(measure.maxError).toBeGreaterThan(0);
    expect(measure.meanError).toBeLessThanOrEqual(measure.maxError);
    expect(measure.unit).toBe('world units');
    // Every typed array of the mesh answer travels as a transferable.
    expect(transfers[0]).toContain(mesh.mesh.positions.buffer);
    expect(transfers[0]).toContain(mesh.display.positions.buffer);
    expect(transfers[0]).toContain(mesh.triangleDepth.buffer);
  });

  it('passes the centre-only choice on: one split across the larger edge makes fewer triangles', () => {
    const lecture = meshJob({ centreOnly: 'both' }).mesh.stats.triangles;
    const oneWay = meshJob({ centreOnly: 'larger-edge' }).mesh.stats.triangles;
    expect(oneWay).toBeLessThan(lecture * 0.85);
  });

  it('finds the leaf of every adaptive and mixed triangle, so each has a depth', () => {
    for (const mode of ['adaptive', 'mixed'] as const) {
      for (const stitch of [true, false]) {
        const { mesh } = meshJob({ mode, stitch });
        expect(mesh.triangleDepth.includes(DEPTH_NOT_FOUND), `${mode}, stitch ${stitch}`).toBe(false);
        expect(Math.max(...mesh.triangleDepth)).toBeGreaterThan(0);
      }
    }
  });

  it('gives a uniform N × N grid the depth log2 N, and an exactly flat patch depth 0 in adaptive mode', () => {
    expect(new Set(meshJob({ mode: 'uniform', segments: 8 }).mesh.triangleDepth)).toEqual(new Set([3]));
    const flat = meshJob({ mode: 'adaptive' }, 'flat');
    expect(flat.mesh.stats.triangles).toBe(2);
    expect([...flat.mesh.triangleDepth]).toEqual([0, 0]);
  });

  it('counts more open edges without stitching: the cracks', () => {
    const stitched = meshJob({ mode: 'adaptive', tolerance: 0.01, stitch: true }).measure.openEdgeCount!;
    const cracked = meshJob({ mode: 'adaptive', tolerance: 0.01, stitch: false }).measure.openEdgeCount!;
    expect(stitched).toBeGreaterThan(0); // the teapot's own openings
    expect(cracked).toBeGreaterThan(stitched);
    const pairs = meshJob({ mode: 'adaptive', tolerance: 0.01, stitch: false }).measure.openEdgePairs;
    expect(pairs.length).toBe(cracked * 6);
  });

  it('measures in pixels through the camera when pixel mode is on', () => {
    const { measure } = meshJob({ pixels: true, pixelTolerance: 2 });
    expect(measure.unit).toBe('pixels');
    expect(measure.maxError).toBeGreaterThan(0);
    expect(measure.maxError).toBeLessThan(20);
  });

  it('sweeps all three modes for the chart: more triangles, less error', () => {
    const { responses } = run({
      kind: 'chart',
      id: 3,
      model: { kind: 'named', name: 'teapot' },
      settings: SETTINGS,
      camera: CAMERA,
    });
    const chart = responses.at(-1) as ChartResponse;
    expect(chart.kind).toBe('chart');
    // The chart fills in point by point: every answer before the last is progress, with more points each time.
    const progress = responses.slice(0, -1);
    expect(progress.length).toBeGreaterThan(3);
    const counts = progress.map((r) =>
      r.kind === 'chart-progress' ? r.series.reduce((n, s) => n + s.points.length, 0) : -1,
    );
    expect(counts).toEqual(counts.map((_, k) => k + 1));
    expect(chart.series.map((s) => s.mode)).toEqual(['uniform', 'adaptive', 'mixed']);
    for (const series of chart.series) {
      expect(series.note, series.mode).toBeNull();
      expect(series.points.length, series.mode).toBeGreaterThanOrEqual(3);
      for (let k = 1; k < series.points.length; k++) {
        expect(series.points[k]!.triangles).toBeGreaterThan(series.points[k - 1]!.triangles);
      }
      expect(series.points.at(-1)!.maxError).toBeLessThan(series.points[0]!.maxError);
    }
  });

  it('reports a bad patch file with the parser’s line number, and bad settings with their rule', () => {
    const parsed = run({ kind: 'parse', id: 1, text: '1\n3 3\n0 0 0\n1 2\n' }).responses;
    expect(parsed).toHaveLength(1);
    expect(parsed[0]!.kind).toBe('failed');
    expect((parsed[0] as { message: string }).message).toMatch(/^line 4: /);
    const failed = run({
      kind: 'mesh',
      id: 2,
      model: { kind: 'named', name: 'teapot' },
      settings: { ...SETTINGS, tolerance: 0 },
      camera: CAMERA,
      drawLimit: 1 << 20,
      poolMeasure: false,
    }).responses;
    expect(failed.map((r) => r.kind)).toEqual(['failed']);
    expect((failed[0] as { message: string }).message).toContain('tolerance must be > 0');
  });

  it('parses a good file into patches the next request can carry', () => {
    const parsed = run({ kind: 'parse', id: 1, text: '1\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n' }).responses[0]!;
    expect(parsed.kind).toBe('parsed');
    const patches = parsed.kind === 'parsed' ? parsed.patches : [];
    const { responses } = run({
      kind: 'mesh',
      id: 2,
      model: { kind: 'patches', patches },
      settings: { ...SETTINGS, mode: 'uniform', segments: 3 },
      camera: CAMERA,
      drawLimit: 1 << 20,
      poolMeasure: false,
    });
    expect((responses[0] as MeshStatsResponse).stats.triangles).toBe(18);
  });

  it('decimates a big mesh for drawing into a coarser mesh of its own triangles and vertices', () => {
    const { mesh } = meshJob({ mode: 'uniform', segments: 16 });
    const triangles = mesh.stats.triangles;
    const display = displayArrays(mesh.mesh, 3000);
    const drawn = display.drawn!;
    expect(drawn.length).toBeLessThanOrEqual(3000);
    expect(drawn.length).toBeGreaterThan(1000);
    expect(display.positions.length).toBe(drawn.length * 9);
    expect(drawn.every((tri, k) => tri < triangles && (k === 0 || tri > drawn[k - 1]!))).toBe(true);
    // Every drawn corner is one of the mesh's vertices, and every patch is still drawn.
    const vertices = new Set<string>();
    for (let v = 0; v < mesh.mesh.positions.length / 3; v++)
      vertices.add(Array.from(mesh.mesh.positions.slice(v * 3, v * 3 + 3)).join());
    for (let k = 0; k < display.positions.length / 3; k++)
      expect(vertices.has(Array.from(display.positions.slice(k * 3, k * 3 + 3)).join())).toBe(true);
    const patches = new Set(Array.from(drawn, (tri) => mesh.mesh.patchIds[mesh.mesh.indices[tri * 3]!]));
    expect(patches.size).toBe(32);
    expect(displayArrays(mesh.mesh, triangles).drawn).toBeNull();
    expect(decimate(mesh.mesh, triangles)).toBeNull();
  });

  it('keeps the largest finite error apart from the triangles with no size in pixels', () => {
    expect(finiteMaximum(new Float32Array([0.5, Infinity, 2, NaN]))).toEqual({ maxError: 2, nonFinite: 2 });
    expect(finiteMaximum(new Float32Array([]))).toEqual({ maxError: 0, nonFinite: 0 });
  });
});

describe('workbench jobs with displacement', () => {
  const displaced = (
    name: 'spike' | 'bumps' | 'noise',
    rule: 'mipmap' | 'midpoint' | 'subpixel' = 'mipmap',
    amplitude = 0.1,
  ): TessellationSettings['displacement'] => ({
    source: { kind: 'procedural', name, seed: 1 },
    amplitude,
    rule,
  });

  it(
    "measured in parts (the page's pool), joined in order: each side's sampled max within the other's certified bound",
    { tags: ['slow'] },
    () => {
      const settings = { ...SETTINGS, mode: 'adaptive' as const, displacement: displaced('spike') };
      const { mesh, measure } = meshJob(settings, 'wave');
      const ranges = triangleRanges(mesh.stats.triangles, 3);
      expect(ranges.length).toBeGreaterThanOrEqual(1);
      expect(ranges[0]![0]).toBe(0);
      expect(ranges.at(-1)![1]).toBe(mesh.stats.triangles);
      const joined = new Float32Array(mesh.stats.triangles);
      let partBound = 0;
      for (const [first, end] of ranges) {
        const part = { ...mesh.mesh, indices: mesh.mesh.indices.slice(first * 3, end * 3) };
        const answer = run({
          kind: 'measure-part',
          id: 9,
          model: { kind: 'named', name: 'wave' },
          settings,
          camera: CAMERA,
          mesh: part,
        }).responses.at(-1)!;
        expect(answer.kind).toBe('measure-part');
        if (answer.kind === 'measure-part') {
          joined.set(answer.triangleError, first);
          partBound = Math.max(partBound, answer.maxErrorBound);
        }
      }
      // Each part tightens its bound against its own sampled max, so the samples may differ from a
      // single worker's; the truth lies within both brackets.
      expect(joined.every((e) => e > 0)).toBe(true);
      expect(finiteMaximum(joined).maxError).toBeLessThanOrEqual(measure.maxErrorBound);
      expect(measure.maxError).toBeLessThanOrEqual(partBound);
      expect(Number.isFinite(partBound)).toBe(true);
      // With the pool, the mesh worker leaves the error to it and says so.
      const pooled = run({
        kind: 'mesh',
        id: 8,
        model: { kind: 'named', name: 'wave' },
        settings,
        camera: CAMERA,
        drawLimit: 1 << 20,
        poolMeasure: true,
      }).responses.at(-1)!;
      expect(pooled.kind === 'measure' && pooled.errorPending).toBe(true);
      expect(pooled.kind === 'measure' && pooled.triangleError.length).toBe(0);
    },
  );

  it('splits a mesh into at most one range per worker, none tiny', () => {
    expect(triangleRanges(100, 8)).toEqual([[0, 100]]);
    expect(triangleRanges(10_000, 4)).toEqual([
      [0, 2500],
      [2500, 5000],
      [5000, 7500],
      [7500, 10_000],
    ]);
    expect(triangleRanges(5000, 8)).toHaveLength(2);
  });

  it(
    'refines more where the map has detail: adaptive with the mipmap rule, spike and bumps',
    { tags: ['slow'] },
    () => {
      for (const name of ['spike', 'bumps'] as const) {
        const bare = meshJob({ mode: 'adaptive' }, 'wave');
        const { mesh, measure } = meshJob({ mode: 'adaptive', displacement: displaced(name) }, 'wave');
        expect(mesh.stats.triangles, name).toBeGreaterThan(bare.mesh.stats.triangles);
        expect(mesh.stats.capNote, name).toBeNull();
        // Measured against the displaced surface: the certified rule keeps it within the tolerance.
        expect(measure.maxError, name).toBeGreaterThan(0);
        expect(measure.maxError, name).toBeLessThanOrEqual(SETTINGS.tolerance * 1.01);
        expect(Number.isNaN(measure.meanError), name).toBe(true);
        // The sampled max and the certified bound on the error between the samples.
        expect(measure.maxErrorBound, name).toBeGreaterThanOrEqual(measure.maxError);
        expect(measure.maxErrorBound, name).toBeLessThan(2 * measure.maxError);
        expect(measure.triangleError.length, name).toBe(mesh.stats.triangles);
      }
    },
  );

  it('is accepted by every mode with every rule, and moves the surface', { tags: ['slow'] }, () => {
    const bare = meshJob({ mode: 'uniform' }, 'wave').mesh;
    for (const mode of ['uniform', 'adaptive', 'mixed'] as const) {
      for (const rule of ['mipmap', 'midpoint', 'subpixel'] as const) {
        const { mesh, measure } = meshJob({ mode, displacement: displaced('bumps', rule) }, 'wave');
        expect(mesh.stats.triangles, `${mode} ${rule}`).toBeGreaterThan(0);
        expect(Number.isFinite(measure.maxError), `${mode} ${rule}`).toBe(true);
        if (mode === 'uniform') {
          // The same grid, moved onto the displaced surface.
          expect(mesh.stats.triangles).toBe(bare.stats.triangles);
          expect(mesh.mesh.positions).not.toEqual(bare.mesh.positions);
        }
      }
    }
  });

  it('keeps the output cap: a one-pixel subpixel job on the teapot stops at it and says so', { tags: ['slow'] }, () => {
    const { mesh } = meshJob({ mode: 'adaptive', pixels: true, displacement: displaced('noise', 'subpixel') });
    expect(mesh.stats.capNote).toMatch(/size cap reached/);
  });

  it('leaves the chart without displacement (a sweep of dense measurements would take too long)', () => {
    const settings = { ...SETTINGS, displacement: displaced('bumps') };
    const chart = run({
      kind: 'chart',
      id: 4,
      model: { kind: 'named', name: 'wave' },
      settings,
      camera: CAMERA,
    }).responses.at(-1) as ChartResponse;
    const bare = run({
      kind: 'chart',
      id: 5,
      model: { kind: 'named', name: 'wave' },
      settings: SETTINGS,
      camera: CAMERA,
    }).responses.at(-1) as ChartResponse;
    expect(chart.series).toEqual(bare.series);
  });
});

describe('the max error as the stats show it', () => {
  it('shows the sampled max and its certified bound under displacement, the number alone otherwise', () => {
    expect(maxErrorText(0.00781, 0.0121)).toBe('7.81e-3 ≤ 0.0121 (certified)');
    expect(maxErrorText(0.5, NaN)).toBe('0.500');
    expect(maxErrorText(2, Infinity)).toBe('2.00 (no finite bound this near the camera)');
  });
});
