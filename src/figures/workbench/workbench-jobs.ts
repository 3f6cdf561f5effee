/**
 * The jobs of the surface workbench's Web Worker (workbench-worker.ts): tessellate and measure a
 * model, sweep the three modes for the chart, parse a user's patch file. Stateless: every request
 * carries all it needs, so the page can cancel a job by terminating the worker. No DOM here, so
 * the unit tests run the same code in Node.
 */
import { type BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { makeCamera, type Camera } from '../../tess/core/camera.ts';
import { TessInputError } from '../../tess/core/errors.ts';
import { displacedPatches } from '../../tess/displacement/displaced-patch.ts';
import type { SurfaceDisplacement } from '../../tess/displacement/displaced-tessellation.ts';
import { measureDisplacedError } from '../../tess/displacement/displaced-error.ts';
import type { HeightField } from '../../tess/displacement/height-map.ts';
import { openEdges } from '../../tess/patches/mesh-topology.ts';
import { meshTransferables, triangleCount, vertexCount, type Mesh } from '../../tess/core/mesh.ts';
import { getModel } from '../../tess/patches/models/index.ts';
import { parsePatchFile } from '../../tess/patches/models/patch-formats.ts';
import { measureSurfaceError } from '../../tess/surfaces/surface-error.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { MAX_SURFACE_DEPTH, tessellateAdaptive } from '../../tess/surfaces/adaptive-tessellate.ts';
import type { LeafList } from '../../tess/surfaces/leaf-mesher.ts';
import { tessellateMixed } from '../../tess/surfaces/mixed-tessellate.ts';
import type {
  ChartSeries,
  DisplacementSettings,
  ErrorUnit,
  ModelSource,
  TessellationSettings,
  WorkbenchRequest,
  WorkbenchResponse,
} from './workbench-protocol.ts';
import { displayArrays, displayTransferables } from './workbench-display.ts';
import { finiteMaximum } from './workbench-finite.ts';
import { boxDiagonal, controlPointBox } from './workbench-bounds.ts';
import { PROCEDURAL_MAP_SIZE, proceduralHeightField } from '../../tess/displacement/procedural-fields.ts';

/** Accepted sub-rectangles at most: keeps one result within what a laptop's GPU draws smoothly. */
const MAX_LEAVES = 1 << 17;
const MAX_MIXED_TRIANGLES = 1 << 19;
/** The same limit for uniform grids, checked before tessellating (the core's own cap is far higher). */
const MAX_UNIFORM_VERTICES_SHOWN = 1 << 21;
/** Above this many triangles the open-edge check (a hash map over all edges) is skipped. */
const OPEN_EDGE_TRIANGLE_LIMIT = 200_000;
/** A sweep for the chart stops once a point has this many triangles (finer points cost seconds). */
const CHART_TRIANGLE_LIMIT = 100_000;

interface Tessellation {
  mesh: Mesh;
  ms: number;
  capNote: string | null;
  /** The accepted rectangles (adaptive leaves, mixed sub-patches); null for a uniform grid. */
  leaves: LeafList | null;
  /** Uniform: the grid size, for the depth of its cells. */
  segments: number;
}

/** The source's height field (procedural-fields.ts builds each map and its mipmap once per worker). */
function heightFieldOf(source: DisplacementSettings['source']): HeightField {
  return proceduralHeightField(source.name, source.seed);
}

/** The tessellators' displacement option for these settings (undefined: no displacement). */
function surfaceDisplacementOf(settings: TessellationSettings, camera: Camera): SurfaceDisplacement | undefined {
  const d = settings.displacement;
  if (!d) return undefined;
  return { field: heightFieldOf(d.source), amplitude: d.amplitude, rule: d.rule, camera };
}

function patchesOf(model: ModelSource): readonly BezierPatch[] {
  return model.kind === 'named' ? getModel(model.name).patches : model.patches;
}

/** The caps are reported, never silent: a line for the stats panel, or null. */
function capNoteOf(
  report: { sizeCapHits: number; depthCapHits: number },
  sizeLimit: string,
  pieces: string,
): string | null {
  const notes: string[] = [];
  if (report.sizeCapHits > 0) notes.push(`size cap reached: stopped at ${sizeLimit}`);
  if (report.depthCapHits > 0) notes.push(`depth cap reached on ${report.depthCapHits} ${pieces}`);
  return notes.length > 0 ? notes.join('; ') : null;
}

function tessellate(patches: readonly BezierPatch[], settings: TessellationSettings, camera: Camera): Tessellation {
  const start = performance.now();
  const displacement = surfaceDisplacementOf(settings, camera);
  switch (settings.mode) {
    case 'uniform': {
      const vertices = patches.length * (settings.segments + 1) ** 2;
      if (vertices > MAX_UNIFORM_VERTICES_SHOWN) {
        throw new TessInputError(
          `${settings.segments} × ${settings.segments} segments on ${patches.length} patches would make ${vertices.toLocaleString('en-US')} vertices; the workbench draws at most ${MAX_UNIFORM_VERTICES_SHOWN.toLocaleString('en-US')}: use fewer segments`,
        );
      }
      const mesh = tessellateUniform(patches, settings.segments, settings.segments, { displacement });
      return { mesh, ms: performance.now() - start, capNote: null, leaves: null, segments: settings.segments };
    }
    case 'adaptive': {
      const tolerance = settings.pixels
        ? { pixelTolerance: settings.pixelTolerance, camera }
        : { tolerance: settings.tolerance };
      const { mesh, report, leaves } = tessellateAdaptive(patches, {
        ...tolerance,
        rules: settings.rules,
        centreOnly: settings.centreOnly,
        stitch: settings.stitch,
        maxLeaves: MAX_LEAVES,
        ...(displacement ? { displacement } : {}),
      });
      const ms = performance.now() - start;
      return {
        mesh,
        ms,
        capNote: capNoteOf(report, `${MAX_LEAVES} sub-rectangles`, 'sub-rectangles'),
        leaves,
        segments: 0,
      };
    }
    case 'mixed': {
      // Mixed sizes its sub-patches on screen, so it always works through the camera.
      const { mesh, report, subpatches } = tessellateMixed(patches, {
        camera,
        subpatchPixels: settings.subpatchPixels,
        dice: settings.dice,
        stitch: settings.stitch,
        maxTriangles: MAX_MIXED_TRIANGLES,
        // The mipmap rule certifies every diced cell against a world tolerance: the adaptive one.
        ...(displacement
          ? { displacement, ...(displacement.rule === 'mipmap' ? { tolerance: settings.tolerance } : {}) }
          : {}),
      });
      const ms = performance.now() - start;
      return {
        mesh,
        ms,
        capNote: capNoteOf(report, `${MAX_MIXED_TRIANGLES} triangles`, 'sub-patches'),
        leaves: subpatches,
        segments: 0,
      };
    }
  }
}

/**
 * The displaced measurement samples every DISPLACED_SPACING_TEXELS texels (at least the corners),
 * and tightens its certified bound (displaced-error.ts) where it stands above DISPLACED_BOUND_RATIO ×
 * the sampled max: on the teapot with the spike about 20× fewer samples than every half texel,
 * with a bound about 1.75× the sampled max. The dense measurement is not offered here any more:
 * sampled max and bound bracket what it would find.
 */
const DISPLACED_SPACING_TEXELS = 4;
const DISPLACED_BOUND_RATIO = 1.75;

/** Dense sampling costs (k+1)(k+2)/2 surface points per triangle: fewer samples for big meshes. */
function samplesPerEdgeFor(triangles: number): number {
  return triangles <= 20_000 ? 4 : triangles <= 100_000 ? 3 : 2;
}

interface ErrorMeasure {
  maxError: number;
  /** NaN when not measured (under displacement). */
  meanError: number;
  triangleMax: Float32Array;
  /** Under displacement the certified bound over the triangles with a finite error; else NaN. */
  maxErrorBound: number;
}

function measure(
  patches: readonly BezierPatch[],
  mesh: Mesh,
  settings: TessellationSettings,
  camera: Camera,
  onProgress?: (fraction: number) => void,
): ErrorMeasure {
  const d = settings.displacement;
  if (d) {
    // Against the displaced surface: sampled, with a bound that covers what lies between the samples.
    const field = heightFieldOf(d.source);
    const triangleMax = new Float32Array(triangleCount(mesh));
    const report = measureDisplacedError(displacedPatches(patches, field, { amplitude: d.amplitude }), mesh, {
      maxParamSpacing: DISPLACED_SPACING_TEXELS / PROCEDURAL_MAP_SIZE,
      samplesPerEdge: 1,
      boundRatio: DISPLACED_BOUND_RATIO,
      ...(settings.pixels ? { camera } : {}),
      triangleMax,
      ...(onProgress ? { onProgress } : {}),
    });
    return { maxError: report.maxError, meanError: NaN, triangleMax, maxErrorBound: report.maxErrorBound };
  }
  return {
    ...measureSurfaceError(patches, mesh, {
      samplesPerEdge: samplesPerEdgeFor(triangleCount(mesh)),
      ...(settings.pixels ? { camera } : {}),
    }),
    maxErrorBound: NaN,
  };
}

/** Marks a triangle whose rectangle was not found (a bug: every triangle lies in one leaf). */
export const DEPTH_NOT_FOUND = 255;

/** Halvings that make an interval of this length (exact for the dyadic splits of the tessellators). */
function halvings(length: number): number {
  return Math.max(0, Math.round(-Math.log2(length)));
}

/**
 * How often the (s, t) square was halved, in the finer direction, to make the rectangle each
 * triangle lies in: the adaptive leaf or mixed sub-patch that contains the triangle's centroid
 * (so the fan triangles of a stitched leaf read the same as its two plain ones); for a uniform
 * grid, log2 N for every triangle.
 */
function triangleDepths(mesh: Mesh, tessellation: Tessellation): Uint8Array {
  const { params, indices, patchIds } = mesh;
  const depths = new Uint8Array(indices.length / 3);
  const { leaves } = tessellation;
  if (!leaves) return depths.fill(Math.round(Math.log2(Math.max(1, tessellation.segments))));
  // Leaves are dyadic rectangles: keyed by patch and halvings in s and t (a number), then by cell
  // index (a number below 2^(ds+dt)); numbers, not strings, since a mixed mesh has 2^19 triangles.
  const cells = new Map<number, Set<number>>();
  const sizeKey = (patch: number, ds: number, dt: number): number => (patch * 64 + ds) * 64 + dt;
  const L = leaves.data;
  for (let o = 0; o < leaves.count * 5; o += 5) {
    const p = L[o]!,
      s0 = L[o + 1]!,
      s1 = L[o + 2]!,
      t0 = L[o + 3]!,
      t1 = L[o + 4]!;
    const ds = halvings(s1 - s0),
      dt = halvings(t1 - t0);
    const key = sizeKey(p, ds, dt);
    let set = cells.get(key);
    if (!set) cells.set(key, (set = new Set()));
    set.add(Math.round(s0 * 2 ** ds) * 2 ** dt + Math.round(t0 * 2 ** dt));
  }
  for (let tri = 0; tri < depths.length; tri++) {
    let sMin = Infinity,
      sMax = -Infinity,
      tMin = Infinity,
      tMax = -Infinity,
      sSum = 0,
      tSum = 0;
    for (let c = 0; c < 3; c++) {
      const v = indices[tri * 3 + c]!;
      const s = params[v * 2]!,
        t = params[v * 2 + 1]!;
      sMin = Math.min(sMin, s);
      sMax = Math.max(sMax, s);
      tMin = Math.min(tMin, t);
      tMax = Math.max(tMax, t);
      sSum += s;
      tSum += t;
    }
    const patch = patchIds[indices[tri * 3]!]!;
    const sc = sSum / 3,
      tc = tSum / 3;
    // The leaf is at least as large as the triangle: start at the triangle's own size, go coarser.
    const ds0 = Math.min(MAX_SURFACE_DEPTH, Math.ceil(-Math.log2(Math.max(sMax - sMin, 2 ** -MAX_SURFACE_DEPTH))));
    const dt0 = Math.min(MAX_SURFACE_DEPTH, Math.ceil(-Math.log2(Math.max(tMax - tMin, 2 ** -MAX_SURFACE_DEPTH))));
    let found = -1;
    for (let back = 0; back <= ds0 + dt0 && found < 0; back++) {
      for (let a = Math.max(0, back - dt0); a <= Math.min(back, ds0) && found < 0; a++) {
        const ds = ds0 - a,
          dt = dt0 - (back - a);
        if (cells.get(sizeKey(patch, ds, dt))?.has(Math.floor(sc * 2 ** ds) * 2 ** dt + Math.floor(tc * 2 ** dt)))
          found = Math.max(ds, dt);
      }
    }
    depths[tri] = found < 0 ? DEPTH_NOT_FOUND : found;
  }
  return depths;
}

const UNIFORM_SWEEP = [1, 2, 4, 8, 16, 32];
const PIXEL_SWEEP = [8, 4, 2, 1];
/** World tolerances as fractions of the model's bounding-box diagonal. */
const WORLD_SWEEP = [0.03, 0.01, 0.003, 0.001];
const SUBPATCH_SWEEP = [64, 32, 16, 8];

function boundingDiagonal(patches: readonly BezierPatch[]): number {
  return boxDiagonal(controlPointBox(patches));
}

/**
 * Max error against triangle count for the three modes, a few points each, on this model and
 * camera. `onPoint` hears the series so far after each point, with how many of the sweep's values
 * are done (a sweep stops early at the triangle limit, so the count is an upper bound).
 */
function chartSeries(
  patches: readonly BezierPatch[],
  settings: TessellationSettings,
  camera: Camera,
  onPoint?: (series: ChartSeries[], done: number, total: number) => void,
): ChartSeries[] {
  const diagonal = boundingDiagonal(patches);
  const sweeps: {
    mode: TessellationSettings['mode'];
    parameterName: string;
    values: number[];
    apply: (v: number) => Partial<TessellationSettings>;
  }[] = [
    { mode: 'uniform', parameterName: 'segments', values: UNIFORM_SWEEP, apply: (segments) => ({ segments }) },
    settings.pixels
      ? {
          mode: 'adaptive',
          parameterName: 'tolerance (pixels)',
          values: PIXEL_SWEEP,
          apply: (pixelTolerance) => ({ pixelTolerance }),
        }
      : {
          mode: 'adaptive',
          parameterName: 'tolerance (world units)',
          values: WORLD_SWEEP.map((f) => f * diagonal),
          apply: (tolerance) => ({ tolerance }),
        },
    {
      mode: 'mixed',
      parameterName: 'sub-patch pixels',
      values: SUBPATCH_SWEEP,
      apply: (subpatchPixels) => ({ subpatchPixels }),
    },
  ];
  const total = sweeps.reduce((n, sweep) => n + sweep.values.length, 0);
  const all: ChartSeries[] = sweeps.map(({ mode, parameterName }) => ({ mode, parameterName, points: [], note: null }));
  let done = 0;
  sweeps.forEach(({ mode, values, apply }, k) => {
    const series = all[k]!;
    for (const value of values) {
      done++;
      // A uniform grid's size is known in advance: skip points that would only cost time.
      if (mode === 'uniform' && patches.length * 2 * value * value > CHART_TRIANGLE_LIMIT * 2) break;
      try {
        // Without displacement: measuring a displaced mesh samples every half texel (seconds per point).
        const { mesh } = tessellate(patches, { ...settings, ...apply(value), mode, displacement: null }, camera);
        const error = measure(patches, mesh, { ...settings, displacement: null }, camera);
        if (!Number.isFinite(error.maxError)) {
          series.note = 'stops where part of the mesh reaches the camera’s near plane (no size in pixels there)';
          break;
        }
        series.points.push({ parameter: value, triangles: triangleCount(mesh), maxError: error.maxError });
        onPoint?.(all, done, total);
        if (triangleCount(mesh) > CHART_TRIANGLE_LIMIT) break;
      } catch (error) {
        series.note = messageOf(error);
        break;
      }
    }
  });
  return all;
}

/** The edges only one triangle uses (after welding by position), as segment pairs. */
function openEdgePairs(mesh: Mesh): Float32Array {
  const edges = openEdges(mesh);
  const pairs = new Float32Array(edges.length * 6);
  edges.forEach(({ a, b }, k) => {
    for (let c = 0; c < 3; c++) {
      pairs[k * 6 + c] = mesh.positions[a * 3 + c]!;
      pairs[k * 6 + 3 + c] = mesh.positions[b * 3 + c]!;
    }
  });
  return pairs;
}

function messageOf(error: unknown): string {
  if (error instanceof TessInputError) return error.message;
  return `unexpected failure: ${error instanceof Error ? error.message : String(error)}`;
}

export type PostResponse = (message: WorkbenchResponse, transfer?: Transferable[]) => void;

/** Runs one request, posting its answers in order (the last one has final: true). */
export function runWorkbenchJob(request: WorkbenchRequest, post: PostResponse): void {
  const { id } = request;
  try {
    switch (request.kind) {
      case 'parse': {
        const patches = parsePatchFile(request.text);
        post(
          { kind: 'parsed', id, final: true, patches },
          patches.map((p) => p.points.buffer as ArrayBuffer),
        );
        return;
      }
      case 'mesh': {
        const patches = patchesOf(request.model);
        const camera = makeCamera(request.camera);
        const tessellation = tessellate(patches, request.settings, camera);
        const { mesh, ms, capNote } = tessellation;
        const stats = { triangles: triangleCount(mesh), vertices: vertexCount(mesh), ms, capNote };
        // The numbers first: depths and drawing arrays take a while on a big mesh.
        post({ kind: 'mesh-stats', id, final: false, stats });
        const triangleDepth = triangleDepths(mesh, tessellation);
        // The mesh goes to the page at once; measuring takes longer and works on a copy, because
        // transferred arrays are gone from this side.
        const kept: Mesh = {
          normals: new Float32Array(0),
          positions: mesh.positions.slice(),
          params: mesh.params.slice(),
          patchIds: mesh.patchIds.slice(),
          indices: mesh.indices.slice(),
        };
        const display = displayArrays(mesh, request.drawLimit);
        post({ kind: 'mesh', id, final: false, mesh, display, triangleDepth, stats }, [
          ...meshTransferables(mesh),
          ...displayTransferables(display),
          triangleDepth.buffer,
        ]);
        // Under displacement the dense measurement takes seconds: say how far it is, or leave it
        // to the page's pool of workers.
        const pooled = request.poolMeasure && request.settings.displacement !== null;
        const error: ErrorMeasure = pooled
          ? { maxError: 0, meanError: NaN, triangleMax: new Float32Array(0), maxErrorBound: NaN }
          : measure(patches, kept, request.settings, camera, (fraction) =>
              post({ kind: 'measure-progress', id, final: false, fraction }),
            );
        const unit: ErrorUnit = request.settings.pixels ? 'pixels' : 'world units';
        const { maxError, nonFinite } = finiteMaximum(error.triangleMax);
        const open = triangleCount(kept) <= OPEN_EDGE_TRIANGLE_LIMIT ? openEdgePairs(kept) : null;
        const openEdgePairsArray = open ?? new Float32Array(0);
        post(
          {
            kind: 'measure',
            id,
            final: true,
            maxError,
            // A mean over triangles some of which have no size in pixels would not be a number.
            meanError: nonFinite > 0 ? NaN : error.meanError,
            behindNearPlane: nonFinite,
            unit,
            triangleError: error.triangleMax,
            maxErrorBound: error.maxErrorBound,
            errorPending: pooled,
            openEdgeCount: open ? open.length / 6 : null,
            openEdgePairs: openEdgePairsArray,
          },
          [error.triangleMax.buffer as ArrayBuffer, openEdgePairsArray.buffer as ArrayBuffer],
        );
        return;
      }
      case 'measure-part': {
        const patches = patchesOf(request.model);
        const error = measure(patches, request.mesh, request.settings, makeCamera(request.camera), (fraction) =>
          post({ kind: 'measure-progress', id, final: false, fraction }),
        );
        post(
          {
            kind: 'measure-part',
            id,
            final: true,
            triangleError: error.triangleMax,
            maxErrorBound: error.maxErrorBound,
          },
          [error.triangleMax.buffer as ArrayBuffer],
        );
        return;
      }
      case 'chart': {
        const patches = patchesOf(request.model);
        const unit: ErrorUnit = request.settings.pixels ? 'pixels' : 'world units';
        const series = chartSeries(patches, request.settings, makeCamera(request.camera), (partial, done, total) =>
          post({ kind: 'chart-progress', id, final: false, unit, series: structuredClone(partial), done, total }),
        );
        post({ kind: 'chart', id, final: true, unit, series });
        return;
      }
    }
  } catch (error) {
    post({ kind: 'failed', id, final: true, message: messageOf(error) });
  }
}
