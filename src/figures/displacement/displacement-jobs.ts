/**
 * The job of the displacement lesson's worker (displacement-worker.ts): tessellate the patch with
 * the real tessellateAdaptive under the chosen displacement rule, measure the mesh against the
 * displaced surface, and pack the trace. Stateless apart from a cache of rasterised maps, so the
 * page can cancel a job by terminating the worker. No DOM here: the unit tests run the same code.
 */
import type { AdaptiveEvent } from '../../tess/surfaces/adaptive-events.ts';
import { tessellateAdaptive } from '../../tess/surfaces/adaptive-tessellate.ts';
import { type BezierPatch, patchNormal } from '../../tess/patches/bezier-patch.ts';
import { type CameraSpec, makeCamera } from '../../tess/core/camera.ts';
import { displacedPatches } from '../../tess/displacement/displaced-patch.ts';
import type { SurfaceDisplacement } from '../../tess/displacement/displaced-tessellation.ts';
import { measureDisplacedError } from '../../tess/displacement/displaced-error.ts';
import { TessInputError } from '../../tess/core/errors.ts';
import type { HeightField } from '../../tess/displacement/height-map.ts';
import { heightFieldFromMap } from '../../tess/displacement/minmax-mipmap.ts';
import { type Mesh, meshTransferables } from '../../tess/core/mesh.ts';
import { decimate } from '../../view/display-decimation.ts';
import type { LeafList } from '../../tess/surfaces/leaf-mesher.ts';
import { PROCEDURAL_MAP_SIZE, proceduralHeightField } from '../../tess/displacement/procedural-fields.ts';
import {
  type DisplacementJobRequest,
  type DisplacementJobResponse,
  type HeightSource,
  packTrace,
} from './displacement-protocol.ts';

/**
 * The camera sub-pixel dicing measures pixels through: 80 px high, straight down on the 2 × 2
 * patch, so the triangle count is the same on every screen.
 */
export const DICE_CAMERA: CameraSpec = { eye: [0, 0, 4], target: [0, 0, 0], fovYDeg: 30, heightPx: 80 };
const diceCamera = makeCamera(DICE_CAMERA);
/** Half a texel of the procedural maps: samples this close cannot step over a one-texel peak. */
export const ERROR_SPACING = 0.5 / PROCEDURAL_MAP_SIZE;

export type PostDisplacementResponse = (message: DisplacementJobResponse, transfer?: Transferable[]) => void;

function heightFieldOf(source: HeightSource): HeightField {
  return source.kind === 'procedural'
    ? proceduralHeightField(source.name)
    : heightFieldFromMap(source.map, source.name);
}

/** The base patch's normals at the mesh's (s, t): what a renderer would have without recomputing. */
export function carriedOverNormals(mesh: Mesh, patch: BezierPatch): Float32Array {
  const out = new Float32Array(mesh.normals.length);
  const n = new Float64Array(3);
  for (let v = 0; v < mesh.params.length / 2; v++) {
    patchNormal(patch, mesh.params[v * 2]!, mesh.params[v * 2 + 1]!, n);
    out.set(n, v * 3);
  }
  return out;
}

/** Leaves (patch, s0, s1, t0, t1) as (s0, s1, t0, t1) quadruples, for the map's outlines. */
function leafRectsOf(leaves: LeafList): Float64Array {
  const rects = new Float64Array(leaves.count * 4);
  for (let k = 0; k < leaves.count; k++) rects.set(leaves.data.subarray(k * 5 + 1, k * 5 + 5), k * 4);
  return rects;
}

function messageOf(error: unknown): string {
  if (error instanceof TessInputError) return error.message;
  return `unexpected failure: ${error instanceof Error ? error.message : String(error)}`;
}

/** Runs one request, posting progress, then the result or the failure (final: true). */
export function runDisplacementJob(request: DisplacementJobRequest, post: PostDisplacementResponse): void {
  const { id } = request;
  try {
    const { patch } = request;
    const field = heightFieldOf(request.source);
    post({ kind: 'progress', id, final: false, stage: 'tessellating', fraction: NaN });
    const start = performance.now();
    const events: AdaptiveEvent[] = [];
    const displacement: SurfaceDisplacement = {
      field,
      amplitude: request.amplitude,
      rule: request.rule,
      camera: diceCamera,
    };
    const result = tessellateAdaptive([patch], {
      tolerance: request.tolerance,
      ...(request.displace ? { displacement } : {}),
      ...(request.trace ? { onEvent: (e: AdaptiveEvent) => events.push(e) } : {}),
    });
    const tessellateMs = performance.now() - start;
    post({ kind: 'progress', id, final: false, stage: 'measuring', fraction: 0 });
    const measureStart = performance.now();
    // Displacement off measures against the bare patch: amplitude 0.
    const surfaces = displacedPatches([patch], field, { amplitude: request.displace ? request.amplitude : 0 });
    const measured = measureDisplacedError(surfaces, result.mesh, {
      maxParamSpacing: ERROR_SPACING,
      samplesPerEdge: 2,
      onProgress: (fraction) => post({ kind: 'progress', id, final: false, stage: 'measuring', fraction }),
    });
    const measureMs = performance.now() - measureStart;
    const { mesh } = result;
    const carried = carriedOverNormals(mesh, patch);
    const leafRects = leafRectsOf(result.leaves);
    const trace = packTrace(events);
    const drawnCorners = decimate(mesh, request.drawLimit)?.corners ?? null;
    post(
      {
        kind: 'result',
        id,
        final: true,
        mesh,
        carriedOverNormals: carried,
        drawnCorners,
        error: measured.maxError,
        worstS: measured.worstS,
        worstT: measured.worstT,
        worstPatch: measured.worstPatch,
        leafRects,
        trace,
        tessellateMs,
        measureMs,
      },
      [
        ...meshTransferables(mesh),
        carried.buffer,
        leafRects.buffer,
        trace.buffer,
        ...(drawnCorners ? [drawnCorners.buffer as ArrayBuffer] : []),
      ],
    );
  } catch (error) {
    post({ kind: 'failed', id, final: true, message: messageOf(error) });
  }
}
