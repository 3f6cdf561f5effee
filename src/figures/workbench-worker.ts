/**
 * The surface workbench's Web Worker: tessellates, measures and sweeps off the main thread, so the
 * page never stalls however big the job. Stateless (see workbench-protocol.ts): the page cancels a
 * job by terminating the worker.
 *
 * Loaded with `new Worker(new URL('./workbench-worker.ts', import.meta.url), { type: 'module' })`.
 */
import { type BezierPatch } from '../tess/bezier-patch.ts';
import { makeCamera, type Camera } from '../tess/camera.ts';
import { TessInputError } from '../tess/errors.ts';
import { meshTransferables, triangleCount, vertexCount, type Mesh } from '../tess/mesh.ts';
import { getModel } from '../tess/models/index.ts';
import { parsePatchFile } from '../tess/models/patch-formats.ts';
import { measureSurfaceError } from '../tess/surface-error.ts';
import { tessellateUniform } from '../tess/uniform-tessellate.ts';
import { tessellateAdaptive } from '../tess/adaptive-tessellate.ts';
import { tessellateMixed } from '../tess/mixed-tessellate.ts';
import type {
  ChartSeries,
  ErrorUnit,
  ModelSource,
  TessellationSettings,
  WorkbenchRequest,
  WorkbenchResponse,
} from './workbench-protocol.ts';

/** Accepted sub-rectangles at most: keeps one result within what a laptop's GPU draws smoothly. */
const MAX_LEAVES = 1 << 17;
const MAX_MIXED_TRIANGLES = 1 << 19;
/** A sweep for the chart stops once a point has this many triangles (finer points cost seconds). */
const CHART_TRIANGLE_LIMIT = 250_000;

interface Tessellation {
  mesh: Mesh;
  ms: number;
  capNote: string | null;
}

function patchesOf(model: ModelSource): readonly BezierPatch[] {
  return model.kind === 'named' ? getModel(model.name).patches : model.patches;
}

/** The caps are reported, never silent: a line for the stats panel, or null. */
function capNoteOf(report: { sizeCapHits: number; depthCapHits: number }, sizeLimit: string, pieces: string): string | null {
  const notes: string[] = [];
  if (report.sizeCapHits > 0) notes.push(`size cap reached: stopped at ${sizeLimit}`);
  if (report.depthCapHits > 0) notes.push(`depth cap reached on ${report.depthCapHits} ${pieces}`);
  return notes.length > 0 ? notes.join('; ') : null;
}

function tessellate(patches: readonly BezierPatch[], settings: TessellationSettings, camera: Camera): Tessellation {
  const start = performance.now();
  switch (settings.mode) {
    case 'uniform': {
      const mesh = tessellateUniform(patches, settings.segments);
      return { mesh, ms: performance.now() - start, capNote: null };
    }
    case 'adaptive': {
      const tolerance = settings.pixels ? { pixelTolerance: settings.pixelTolerance, camera } : { tolerance: settings.tolerance };
      const { mesh, report } = tessellateAdaptive(patches, { ...tolerance, rules: settings.rules, stitch: settings.stitch, maxLeaves: MAX_LEAVES });
      const ms = performance.now() - start;
      return { mesh, ms, capNote: capNoteOf(report, `${MAX_LEAVES} sub-rectangles`, 'sub-rectangles') };
    }
    case 'mixed': {
      // Mixed sizes its sub-patches on screen, so it always works through the camera.
      const { mesh, report } = tessellateMixed(patches, {
        camera,
        subpatchPixels: settings.subpatchPixels,
        dice: settings.dice,
        stitch: settings.stitch,
        maxTriangles: MAX_MIXED_TRIANGLES,
      });
      const ms = performance.now() - start;
      return { mesh, ms, capNote: capNoteOf(report, `${MAX_MIXED_TRIANGLES} triangles`, 'sub-patches') };
    }
  }
}

/** Dense sampling costs (k+1)(k+2)/2 surface points per triangle: fewer samples for big meshes. */
function samplesPerEdgeFor(triangles: number): number {
  return triangles <= 20_000 ? 4 : triangles <= 100_000 ? 3 : 2;
}

function measure(patches: readonly BezierPatch[], mesh: Mesh, settings: TessellationSettings, camera: Camera) {
  return measureSurfaceError(patches, mesh, {
    samplesPerEdge: samplesPerEdgeFor(triangleCount(mesh)),
    ...(settings.pixels ? { camera } : {}),
  });
}

/**
 * How often the (s, t) square was halved to make each triangle: −log2 of its larger extent in s
 * or t, rounded (exact for two-triangle cells; fan triangles of a stitched cell read about one more).
 */
function triangleDepths(mesh: Mesh): Uint8Array {
  const { params, indices } = mesh;
  const depths = new Uint8Array(indices.length / 3);
  for (let tri = 0; tri < depths.length; tri++) {
    let sMin = Infinity, sMax = -Infinity, tMin = Infinity, tMax = -Infinity;
    for (let c = 0; c < 3; c++) {
      const v = indices[tri * 3 + c]!;
      const s = params[v * 2]!, t = params[v * 2 + 1]!;
      sMin = Math.min(sMin, s);
      sMax = Math.max(sMax, s);
      tMin = Math.min(tMin, t);
      tMax = Math.max(tMax, t);
    }
    const extent = Math.max(sMax - sMin, tMax - tMin, 2 ** -24);
    depths[tri] = Math.min(24, Math.max(0, Math.round(-Math.log2(extent))));
  }
  return depths;
}

const UNIFORM_SWEEP = [1, 2, 4, 8, 16, 32];
const PIXEL_SWEEP = [8, 4, 2, 1];
/** World tolerances as fractions of the model's bounding-box diagonal. */
const WORLD_SWEEP = [0.03, 0.01, 0.003, 0.001];
const SUBPATCH_SWEEP = [64, 32, 16, 8];

function boundingDiagonal(patches: readonly BezierPatch[]): number {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const patch of patches) {
    for (let k = 0; k < patch.points.length; k += 3) {
      for (let c = 0; c < 3; c++) {
        lo[c] = Math.min(lo[c]!, patch.points[k + c]!);
        hi[c] = Math.max(hi[c]!, patch.points[k + c]!);
      }
    }
  }
  return Math.hypot(hi[0]! - lo[0]!, hi[1]! - lo[1]!, hi[2]! - lo[2]!) || 1;
}

/** Max error against triangle count for the three modes, a few points each, on this model and camera. */
function chartSeries(patches: readonly BezierPatch[], settings: TessellationSettings, camera: Camera): ChartSeries[] {
  const diagonal = boundingDiagonal(patches);
  const sweeps: { mode: TessellationSettings['mode']; parameterName: string; values: number[]; apply: (v: number) => Partial<TessellationSettings> }[] = [
    { mode: 'uniform', parameterName: 'segments', values: UNIFORM_SWEEP, apply: (segments) => ({ segments }) },
    settings.pixels
      ? { mode: 'adaptive', parameterName: 'tolerance (pixels)', values: PIXEL_SWEEP, apply: (pixelTolerance) => ({ pixelTolerance }) }
      : { mode: 'adaptive', parameterName: 'tolerance (world units)', values: WORLD_SWEEP.map((f) => f * diagonal), apply: (tolerance) => ({ tolerance }) },
    { mode: 'mixed', parameterName: 'sub-patch pixels', values: SUBPATCH_SWEEP, apply: (subpatchPixels) => ({ subpatchPixels }) },
  ];
  return sweeps.map(({ mode, parameterName, values, apply }) => {
    const series: ChartSeries = { mode, parameterName, points: [], note: null };
    for (const value of values) {
      try {
        const { mesh } = tessellate(patches, { ...settings, ...apply(value), mode }, camera);
        const error = measure(patches, mesh, settings, camera);
        series.points.push({ parameter: value, triangles: triangleCount(mesh), maxError: error.maxError });
        if (triangleCount(mesh) > CHART_TRIANGLE_LIMIT) break;
      } catch (error) {
        series.note = messageOf(error);
        break;
      }
    }
    return series;
  });
}

function messageOf(error: unknown): string {
  if (error instanceof TessInputError) return error.message;
  return `unexpected failure: ${error instanceof Error ? error.message : String(error)}`;
}

function post(message: WorkbenchResponse, transfer: Transferable[] = []): void {
  self.postMessage(message, { transfer });
}

function handle(request: WorkbenchRequest): void {
  const { id } = request;
  try {
    switch (request.kind) {
      case 'parse': {
        const patches = parsePatchFile(request.text);
        post({ kind: 'parsed', id, final: true, patches }, patches.map((p) => p.points.buffer as ArrayBuffer));
        return;
      }
      case 'mesh': {
        const patches = patchesOf(request.model);
        const camera = makeCamera(request.camera);
        const { mesh, ms, capNote } = tessellate(patches, request.settings, camera);
        const triangleDepth = triangleDepths(mesh);
        const stats = { triangles: triangleCount(mesh), vertices: vertexCount(mesh), ms, capNote };
        // The mesh goes to the page at once; measuring takes longer and works on a copy, because
        // transferred arrays are gone from this side.
        const kept: Mesh = { normals: new Float32Array(0), positions: mesh.positions.slice(), params: mesh.params.slice(), patchIds: mesh.patchIds.slice(), indices: mesh.indices.slice() };
        post({ kind: 'mesh', id, final: false, mesh, triangleDepth, stats }, [...meshTransferables(mesh), triangleDepth.buffer]);
        const error = measure(patches, kept, request.settings, camera);
        const unit: ErrorUnit = request.settings.pixels ? 'pixels' : 'world units';
        post(
          { kind: 'measure', id, final: true, maxError: error.maxError, meanError: error.meanError, unit, triangleError: error.triangleMax },
          [error.triangleMax.buffer as ArrayBuffer],
        );
        return;
      }
      case 'chart': {
        const patches = patchesOf(request.model);
        const series = chartSeries(patches, request.settings, makeCamera(request.camera));
        post({ kind: 'chart', id, final: true, unit: request.settings.pixels ? 'pixels' : 'world units', series });
        return;
      }
    }
  } catch (error) {
    post({ kind: 'failed', id, final: true, message: messageOf(error) });
  }
}

self.addEventListener('message', (event: MessageEvent<WorkbenchRequest>) => handle(event.data));
