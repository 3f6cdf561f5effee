/**
 * Displacement while tessellating: the option every mode (uniform, adaptive, mixed) takes, and the
 * pieces the splitters share. The design note in displacement.ts says how the three rules plug in;
 * this module is that plug.
 *
 * Output stage (all modes): the base mesh is made as without displacement, then every vertex is
 * moved to D(s, t) of its patch with the recomputed normal N' (displaceMesh). Base border vertices
 * are bit-identical on both sides of a shared border (patch-borders.ts), so displaceMesh can find
 * them and give them one averaged displaced position: the stitched mesh stays crack-free.
 *
 * Subdivision under displacement (`rule`):
 *   midpoint  the configured rules run on D instead of P (test points are displaced points). Cheap
 *             and blind to anything between the test points: the lecture's "far less effective".
 *   subpixel  the rules are replaced by a size test: split until every edge and the diagonal of a
 *             sub-rectangle's displaced corners project to at most `subpixelSize` pixels through the
 *             camera (world units without one). The lecture's brute force.
 *   mipmap    the rules are replaced by a certified test: accept only when
 *                 baseBound(R) + displacementBound(R) ≤ tolerance,
 *             baseBound the certified deviation of the base (adaptive-tessellate.ts), the second term
 *             from the height range over R (min/max mipmap, exact below a few texels) and the base's
 *             normal and tangent spread over R (displaced-patch.ts). In pixels it divides by the net's
 *             nearest depth minus how far the displacement can reach towards the eye.
 *             Inside one bilinear cell of a map the range is replaced by a tighter term: there
 *             h = a + b·u + c·v + d·u·v (u, v in texels), and the mesh interpolates h at points q_i
 *             with weights w_i whose mean (s, t) is p's, so the linear part cancels and
 *                 |h(p) − Σ w_i h(q_i)| = |d|·|Σ w_i (u_i − u)(v_i − v)| ≤ |d|·Δu·Δv,
 *             the cell's twist times the rectangle's area in texels. A sloped flank of a peak then
 *             needs no splitting beyond the kinks of the bilinear map (the lines through texel
 *             centres), where the range still applies.
 */
import type { Camera } from '../core/camera.ts';
import { type BezierPatch } from '../patches/bezier-patch.ts';
import { baseSpreadOfSubPatch, createBaseSpread, displacedPatches } from './displaced-patch.ts';
import {
  type DisplacedSurface,
  type DisplacementOptions,
  type ResolvedDisplacement,
  displacementBound,
  resolveDisplacementOptions,
} from './displaced-surface.ts';
import { displaceMesh } from './displaced-mesh.ts';
import { TessInputError, requirePositive } from '../core/errors.ts';
import type { HeightField } from './height-map.ts';
import type { Mesh } from '../core/mesh.ts';
import { type HeightRangeQuery, type MinMaxMipmap, createHeightRangeQuery, queryHeightRange } from './minmax-mipmap.ts';

export const DISPLACEMENT_RULES = ['midpoint', 'mipmap', 'subpixel'] as const;
export type DisplacementRule = (typeof DISPLACEMENT_RULES)[number];

/** Parses `--displace-rule`; unknown names throw with the list. */
export function parseDisplacementRule(text: string): DisplacementRule {
  const rule = text.trim();
  if (!(DISPLACEMENT_RULES as readonly string[]).includes(rule)) {
    throw new TessInputError(`unknown displacement rule "${text}"; choose one of ${DISPLACEMENT_RULES.join(', ')}`);
  }
  return rule as DisplacementRule;
}

/** The `displacement` option of tessellateUniform, tessellateAdaptive and tessellateMixed. */
export interface SurfaceDisplacement extends DisplacementOptions {
  /** The heights: a map (heightFieldFromMap, with its mipmap) or a formula (createProceduralField). */
  field: HeightField;
  /** How adaptive and mixed subdivision account for the displacement (header); default 'mipmap'. */
  rule?: DisplacementRule;
  /** subpixel: largest projected triangle edge, in pixels with a camera (default 1), else world units (default: the tolerance). */
  subpixelSize?: number;
  /** subpixel: the camera that measures pixels; default the tessellation's own (pixelTolerance's, or mixed's). */
  camera?: Camera;
}

export interface ResolvedSurfaceDisplacement {
  readonly field: HeightField;
  readonly rule: DisplacementRule;
  readonly displacement: ResolvedDisplacement;
  /** One displaced surface per patch, in model order (index by patchIds). */
  readonly surfaces: readonly DisplacedSurface[];
  /** The map's min/max mipmap when the field is a map (for the trace), else null. */
  readonly mipmap: MinMaxMipmap | null;
  /** subpixel's size target (pixels with a camera, else world units); NaN for the other rules. */
  readonly subpixelSize: number;
  /** subpixel's camera (null: sizes in world units). */
  readonly camera: Camera | null;
}

/**
 * Checks the option and builds the patches' displaced surfaces. `sizeFallback` is the world size
 * subpixel uses without a camera and without subpixelSize (the tolerance; null when there is none).
 */
export function resolveSurfaceDisplacement(
  patches: readonly BezierPatch[],
  option: SurfaceDisplacement,
  camera: Camera | null,
  sizeFallback: number | null,
): ResolvedSurfaceDisplacement {
  const field = option.field as HeightField | undefined;
  if (!field || typeof field.heightAt !== 'function') {
    throw new TessInputError(
      'displacement needs a height field (heightFieldFromMap(map) or createProceduralField(name))',
    );
  }
  const rule = option.rule ?? 'mipmap';
  if (!(DISPLACEMENT_RULES as readonly string[]).includes(rule)) {
    throw new TessInputError(
      `unknown displacement rule "${String(rule)}"; choose one of ${DISPLACEMENT_RULES.join(', ')}`,
    );
  }
  const displacement = resolveDisplacementOptions(option);
  camera = option.camera ?? camera;
  let subpixelSize = NaN;
  if (rule === 'subpixel') {
    if (option.subpixelSize !== undefined) subpixelSize = requirePositive('subpixelSize', option.subpixelSize);
    else if (camera) subpixelSize = 1;
    else if (sizeFallback !== null) subpixelSize = sizeFallback;
    else
      throw new TessInputError('the subpixel rule needs a camera (pixels) or a tolerance / subpixelSize (world units)');
  }
  const withMipmap = field as HeightField & { mipmap?: MinMaxMipmap };
  return {
    field,
    rule,
    displacement,
    surfaces: displacedPatches(patches, field, option),
    mipmap: withMipmap.mipmap ?? null,
    subpixelSize,
    camera,
  };
}

/** The base mesh moved onto the displaced surfaces, normals recomputed, shared borders welded. */
export function displacedMeshOf(mesh: Mesh, resolved: ResolvedSurfaceDisplacement): Mesh {
  return displaceMesh(mesh, resolved.surfaces);
}

/** What the mipmap rule found on one sub-rectangle (reused; read it before the next call). */
export interface DisplacedBoundReport {
  /** The base surface's certified deviation (world units). */
  baseBound: number;
  /** The displacement's share (world units). */
  displacementBound: number;
  /** The sum, in the tolerance's unit (pixels through the camera, else world units). */
  bound: number;
  minHeight: number;
  maxHeight: number;
  /** The mipmap query that gave the range (level and texel rectangle); level −1 for a formula field. */
  query: HeightRangeQuery;
}

export function createDisplacedBoundReport(): DisplacedBoundReport {
  const query = createHeightRangeQuery();
  query.level = -1;
  return { baseBound: 0, displacementBound: 0, bound: 0, minHeight: 0, maxHeight: 0, query };
}

const spread = createBaseSpread();

/**
 * |d|·Δu·Δv (header) when [s0, s1] × [t0, t1] lies inside one cell between texel centres of the map
 * (not in the clamped border band), else Infinity: a bound on how far the map's bilinear heights
 * can be from any interpolation of them at points of the rectangle with the same (s, t).
 */
export function withinCellDeviation(mipmap: MinMaxMipmap, s0: number, s1: number, t0: number, t1: number): number {
  const { width: w, height: h, data } = mipmap.map;
  const u0 = s0 * w - 0.5,
    u1 = s1 * w - 0.5,
    v0 = t0 * h - 0.5,
    v1 = t1 * h - 0.5;
  const i = Math.floor(u0),
    j = Math.floor(v0);
  if (!(i >= 0 && j >= 0 && u1 <= i + 1 && v1 <= j + 1 && i + 1 < w && j + 1 < h)) return Infinity;
  const r0 = j * w,
    r1 = r0 + w;
  const twist = data[r0 + i]! - data[r0 + i + 1]! - data[r1 + i]! + data[r1 + i + 1]!;
  return Math.abs(twist) * (u1 - u0) * (v1 - v0);
}
const range = new Float64Array(2);

/**
 * The mipmap rule's bound over [s0, s1] × [t0, t1] of one patch, whose sub-patch control net
 * (degree m × n, from subPatchControlPoints) and certified base bound the caller has. With a camera
 * the sum is converted to pixels at the nearest depth the displaced sub-patch can reach: the net's
 * nearest depth minus the largest displacement length max|h − c|·max|W| (a net or displacement
 * reaching the near plane counts Infinity). Allocates nothing.
 */
export function displacedRectBound(
  d: ResolvedSurfaceDisplacement,
  net: Float64Array,
  m: number,
  n: number,
  s0: number,
  s1: number,
  t0: number,
  t1: number,
  baseBound: number,
  camera: Camera | null,
  out: DisplacedBoundReport,
): DisplacedBoundReport {
  baseSpreadOfSubPatch(net, m, n, s1 - s0, t1 - t0, spread);
  if (d.mipmap) {
    queryHeightRange(d.mipmap, s0, s1, t0, t1, out.query);
    out.minHeight = out.query.min;
    out.maxHeight = out.query.max;
  } else {
    d.field.heightRangeOver(s0, s1, t0, t1, range);
    out.minHeight = range[0]!;
    out.maxHeight = range[1]!;
  }
  const disp = d.displacement;
  out.baseBound = baseBound;
  out.displacementBound = displacementBound(out.minHeight, out.maxHeight, disp, spread);
  if (d.mipmap) {
    // Within one cell the height's share (range·max|W| in displacementBound) shrinks to twist·area·max|W|.
    const within = withinCellDeviation(d.mipmap, s0, s1, t0, t1);
    const range = out.maxHeight - out.minHeight;
    if (within < range) {
      const wMax =
        Math.abs(disp.amplitude) +
        Math.abs(disp.tangentS) * spread.maxTangentS +
        Math.abs(disp.tangentT) * spread.maxTangentT;
      out.displacementBound -= (range - within) * wMax;
    }
  }
  let bound = baseBound + out.displacementBound;
  if (camera) {
    const reach =
      Math.max(Math.abs(out.minHeight - disp.offset), Math.abs(out.maxHeight - disp.offset)) *
      (Math.abs(disp.amplitude) +
        Math.abs(disp.tangentS) * spread.maxTangentS +
        Math.abs(disp.tangentT) * spread.maxTangentT);
    const [ex, ey, ez] = camera.eye;
    const [fx, fy, fz] = camera.forward;
    let minDepth = Infinity;
    const count = (m + 1) * (n + 1) * 3;
    for (let k = 0; k < count; k += 3)
      minDepth = Math.min(minDepth, (net[k]! - ex) * fx + (net[k + 1]! - ey) * fy + (net[k + 2]! - ez) * fz);
    minDepth -= reach;
    bound = minDepth > camera.near ? (bound / minDepth) * camera.focalPx : Infinity;
  }
  out.bound = bound;
  return out;
}
