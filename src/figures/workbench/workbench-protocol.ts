/**
 * The messages between the surface workbench (surface-workbench.ts) and its tessellation worker
 * (workbench-worker.ts). Plain data only: everything here survives structured cloning, and the big
 * typed arrays travel as transferables (moved, not copied).
 *
 * A request carries everything the worker needs (the model or its patches, the mode and its
 * parameters, the camera in the model's own coordinates), so the worker keeps no state and can be
 * terminated at any moment: that is how a newer request cancels an older one.
 */
import type { SurfaceRule } from '../../tess/surfaces/adaptive-events.ts';
import type { BezierPatch } from '../../tess/patches/bezier-patch.ts';
import type { CameraSpec } from '../../tess/core/camera.ts';
import type { DisplacementRule } from '../../tess/displacement/displaced-tessellation.ts';
import type { Mesh } from '../../tess/core/mesh.ts';
import type { ModelName } from '../../tess/patches/models/index.ts';
import type { ProceduralHeightName } from '../../tess/displacement/procedural-maps.ts';
import type { DisplayArrays } from './workbench-display.ts';

export type WorkbenchMode = 'uniform' | 'adaptive' | 'mixed';
export const WORKBENCH_MODES: readonly WorkbenchMode[] = ['uniform', 'adaptive', 'mixed'];

/** A model by name (the worker has the data), or a user's patches (parsed from their file). */
export type ModelSource = { kind: 'named'; name: ModelName } | { kind: 'patches'; patches: readonly BezierPatch[] };

/** Where the heights come from: here one of the procedural maps (rasterised 256 × 256 in the worker). */
export type DisplacementSource = { kind: 'procedural'; name: ProceduralHeightName; seed: number };

/** Displace the surface along its normal by amplitude × height; the rule is how adaptive and mixed split for it. */
export interface DisplacementSettings {
  source: DisplacementSource;
  /** World units per unit height (the maps' heights are in [0, 1]). */
  amplitude: number;
  rule: DisplacementRule;
}

export interface TessellationSettings {
  mode: WorkbenchMode;
  /** Uniform: an N×N grid per patch. */
  segments: number;
  /** Adaptive: measure the tolerance (and every reported error) in pixels through the camera. */
  pixels: boolean;
  /** Adaptive tolerance in world units (when pixels is off). */
  tolerance: number;
  /** Adaptive tolerance in pixels (when pixels is on). */
  pixelTolerance: number;
  rules: readonly SurfaceRule[];
  /** Adaptive, when only the centre test fails: split both ways (the lecture) or once, across the larger edge deviation. */
  centreOnly: 'both' | 'larger-edge';
  /** Mixed: target sub-patch size in pixels, then a K×K dice of each. */
  subpatchPixels: number;
  dice: number;
  /** Adaptive and mixed: stitch T-junctions (crack-free) or not (shows the cracks). */
  stitch: boolean;
  /** All modes: a height map that displaces the surface, or null for the bare surface. */
  displacement: DisplacementSettings | null;
}

export interface MeshRequest {
  kind: 'mesh';
  id: number;
  model: ModelSource;
  settings: TessellationSettings;
  camera: CameraSpec;
  /** Draw at most this many triangles (a bigger mesh is decimated for drawing, never for the numbers). */
  drawLimit: number;
  /**
   * Under displacement, leave the dense measurement to the page's pool of workers (measure-part
   * requests, one range of triangles each): the measure answer then has errorPending.
   */
  poolMeasure: boolean;
}

/** One range of a mesh's triangles to measure against the displaced surface (the page splits the mesh across a pool). */
export interface MeasurePartRequest {
  kind: 'measure-part';
  id: number;
  model: ModelSource;
  settings: TessellationSettings;
  camera: CameraSpec;
  /** The whole mesh's vertices, with only this range's triangles in indices. */
  mesh: Mesh;
}

export interface MeasurePartResponse {
  kind: 'measure-part';
  id: number;
  final: true;
  /** Per triangle of the range: its largest sampled deviation. */
  triangleError: Float32Array;
  /** The range's certified bound (see MeasureResponse.maxErrorBound). */
  maxErrorBound: number;
}

export interface ChartRequest {
  kind: 'chart';
  id: number;
  model: ModelSource;
  settings: TessellationSettings;
  camera: CameraSpec;
}

export interface ParseRequest {
  kind: 'parse';
  id: number;
  text: string;
}

export type WorkbenchRequest = MeshRequest | MeasurePartRequest | ChartRequest | ParseRequest;

export interface MeshStats {
  triangles: number;
  vertices: number;
  /** Time of the tessellation alone. */
  ms: number;
  /** A cap that stopped the refinement ("size cap reached ..."), or null. */
  capNote: string | null;
}

/** First answer to a MeshRequest: its counts, as soon as the tessellation is done. */
export interface MeshStatsResponse {
  kind: 'mesh-stats';
  id: number;
  final: false;
  stats: MeshStats;
}

/** Second answer: the mesh, ready to draw. */
export interface MeshResponse {
  kind: 'mesh';
  id: number;
  final: false;
  mesh: Mesh;
  /** The same triangles ready to draw (expanded per corner, wireframe pairs). */
  display: DisplayArrays;
  /** Per triangle: how often the (s, t) square was halved to make it (from its size in s and t). */
  triangleDepth: Uint8Array;
  stats: MeshStats;
}

export type ErrorUnit = 'world units' | 'pixels';

/** Second answer: the measured error of that mesh (sampled densely, so it comes later). */
export interface MeasureResponse {
  kind: 'measure';
  id: number;
  final: true;
  /** The largest finite error (triangles that reach the camera's near plane are counted apart). */
  maxError: number;
  /** NaN when not measured (under displacement, or with triangles at the near plane). */
  meanError: number;
  unit: ErrorUnit;
  /** In pixels: triangles that reach the camera's near plane, so have no size on screen (their error is Infinity). */
  behindNearPlane: number;
  /** Per triangle: its largest sampled deviation. */
  triangleError: Float32Array;
  /**
   * Under displacement, a certified upper bound on the error anywhere on the triangles measured
   * (maxError is the largest sampled one, so the truth lies between them); NaN without displacement.
   */
  maxErrorBound: number;
  /** The displaced error is being measured by the page's pool (the error fields are empty until it is done). */
  errorPending: boolean;
  /**
   * Edges used by one triangle only after welding by position: cracks, and the model's own
   * openings. Null when the mesh is too big to check quickly.
   */
  openEdgeCount: number | null;
  /** Those edges as segment pairs (x0,y0,z0, x1,y1,z1, ...), for drawing. */
  openEdgePairs: Float32Array;
}

export interface ChartPoint {
  /** The parameter value that made this point (segments, tolerance, sub-patch pixels). */
  parameter: number;
  triangles: number;
  maxError: number;
}

export interface ChartSeries {
  mode: WorkbenchMode;
  /** What was swept, e.g. "segments". */
  parameterName: string;
  points: ChartPoint[];
  /** Why a series has no points (e.g. the mode is not in this build). */
  note: string | null;
}

export interface ChartResponse {
  kind: 'chart';
  id: number;
  final: true;
  unit: ErrorUnit;
  series: ChartSeries[];
}

/** The chart's points so far, after each one (the sweep takes a few seconds in all). */
export interface ChartProgressResponse {
  kind: 'chart-progress';
  id: number;
  final: false;
  unit: ErrorUnit;
  series: ChartSeries[];
  /** Sweep values done, of at most `total` (a sweep stops early at its triangle limit). */
  done: number;
  total: number;
}

export interface ParsedResponse {
  kind: 'parsed';
  id: number;
  final: true;
  patches: BezierPatch[];
}

/** Between the mesh and its measure: how much of a slow measurement (under displacement) is done. */
export interface MeasureProgressResponse {
  kind: 'measure-progress';
  id: number;
  final: false;
  /** Fraction of the triangles measured, in (0, 1]. */
  fraction: number;
}

/** Bad input (a TessInputError's message, shown as is) or an unexpected failure. */
export interface FailedResponse {
  kind: 'failed';
  id: number;
  final: true;
  message: string;
}

export type WorkbenchResponse =
  | MeshStatsResponse
  | MeshResponse
  | MeasureProgressResponse
  | MeasureResponse
  | ChartProgressResponse
  | ChartResponse
  | MeasurePartResponse
  | ParsedResponse
  | FailedResponse;
