/**
 * Mixed uniform/adaptive tessellation (lecture, "Mixed Uniform/Adaptive Tessellation"; REYES):
 *  1. split each patch adaptively until every subpatch's projected size is at most
 *     `subpatchPixels` (through the camera) or `subpatchSize` world units (without one);
 *  2. dice every subpatch uniformly into K × K cells;
 *  3. mesh the cells crack-free (subpatch-dicer.ts): each grid goes straight into the output, and a
 *     subpatch next to smaller ones takes their vertices on the shared edge, inside a patch and
 *     across shared patch borders.
 *
 * Size of a subpatch: the sub-patch's control net contains it (convex hull property), so the net's
 * extent along s (longest control-polygon run of its s-curves) and along t bound its size; in pixels
 * they are divided by the smallest depth of the net (a net reaching the near plane is Infinity, so
 * it splits until the depth cap). A direction longer than the target is split; both → both.
 *
 * Optional `tolerance` (world units): a subpatch also splits until every one of its K × K cells
 * passes the certified bound of adaptive-tessellate.ts, so the measured error is ≤ tolerance.
 * Caps: maxDepth splits per direction, maxTriangles (subpatches × 2K² ≤ it); both are reported.
 *
 * Displacement (option displacement, displaced-tessellation.ts), by its rule:
 *   midpoint  no extra split: the dice samples D at its grid only, and may miss what lies between;
 *   subpixel  a subpatch also splits until its cells are at most subpixelSize (pixels through the
 *             mixed camera, which replaces displacement.camera; else world units; judged by the base
 *             net's extent / K);
 *   mipmap    needs tolerance: every cell must pass base bound + mipmap displacement bound.
 * The diced mesh is then displaced with recomputed normals.
 */
import { type BezierPatch, subPatchControlPoints } from '../patches/bezier-patch.ts';
import { MAX_SURFACE_DEPTH } from './adaptive-tessellate.ts';
import { certifiedDeviationBound, minNetDepth } from '../patches/deviation-bound.ts';
import type { Camera } from '../core/camera.ts';
import {
  type SurfaceDisplacement,
  createDisplacedBoundReport,
  displacedMeshOf,
  displacedRectBound,
  resolveSurfaceDisplacement,
} from '../displacement/displaced-tessellation.ts';
import { TessInputError, requireIntegerIn, requirePositive } from '../core/errors.ts';
import { LeafList, diceParam, snapParam } from './leaf-mesher.ts';
import { diceSubpatches } from './subpatch-dicer.ts';
import type { Mesh } from '../core/mesh.ts';

export const DEFAULT_SUBPATCH_PIXELS = 10;
export const DEFAULT_DICE = 8;
export const MAX_DICE = 64;
export const DEFAULT_MIXED_MAX_TRIANGLES = 1 << 21;

export interface MixedSurfaceOptions {
  /** With subpatchPixels: the size target is in pixels through this camera. */
  camera?: Camera;
  /** Target projected subpatch size in pixels (needs camera); default 10. */
  subpatchPixels?: number;
  /** Target subpatch size in world units, when there is no camera. */
  subpatchSize?: number;
  /** K: each subpatch is diced into K × K cells; default 8. */
  dice?: number;
  /** Optional certified world tolerance on the diced cells. */
  tolerance?: number;
  /** Crack-free stitching; default true. */
  stitch?: boolean;
  /** Splits per direction, default 16, at most MAX_SURFACE_DEPTH. */
  maxDepth?: number;
  /** Output size cap, default 2^21 triangles. */
  maxTriangles?: number;
  /** Displace the surface by a height field (module comment); omit for none. */
  displacement?: SurfaceDisplacement;
  /** Receives each accepted subpatch (for figures that colour subpatch borders). */
  onSubpatch?: (subpatch: {
    patchIndex: number;
    s0: number;
    s1: number;
    t0: number;
    t1: number;
    depth: number;
    size: number;
  }) => void;
}

export interface MixedReport {
  subpatches: number;
  depthCapHits: number;
  sizeCapHits: number;
  deepest: number;
}

export interface MixedResult {
  mesh: Mesh;
  /** The subpatches (before dicing): 5 numbers each, see LeafList. */
  subpatches: LeafList;
  report: MixedReport;
}

const cellNet = new Float64Array(16 * 16 * 3);

/** Longest control-polygon run along s and along t of a net (degree m×n, at q[o]) into out[0], out[1]. */
function netExtents(q: Float64Array, o: number, m: number, n: number, out: Float64Array): void {
  const cs = m + 1;
  let alongS = 0,
    alongT = 0;
  for (let j = 0; j <= n; j++) {
    let run = 0;
    for (let i = 0; i < m; i++) {
      const a = o + (j * cs + i) * 3,
        b = a + 3;
      run += Math.sqrt((q[b]! - q[a]!) ** 2 + (q[b + 1]! - q[a + 1]!) ** 2 + (q[b + 2]! - q[a + 2]!) ** 2);
    }
    alongS = Math.max(alongS, run);
  }
  for (let i = 0; i <= m; i++) {
    let run = 0;
    for (let j = 0; j < n; j++) {
      const a = o + (j * cs + i) * 3,
        b = a + cs * 3;
      run += Math.sqrt((q[b]! - q[a]!) ** 2 + (q[b + 1]! - q[a + 1]!) ** 2 + (q[b + 2]! - q[a + 2]!) ** 2);
    }
    alongT = Math.max(alongT, run);
  }
  out[0] = alongS;
  out[1] = alongT;
}

/**
 * Queue entries of the split: (s0, s1, t0, t1), (patch, depthS, depthT) and a control net each, at
 * entry · stride in `nets`. Children are halved straight into their slots, and accepted subpatches
 * are diced from theirs, so no net is copied.
 */
class SplitQueue {
  params = new Float64Array(0);
  ints = new Int32Array(0);
  nets = new Float64Array(0);
  count = 0;
  stride = 0;
  /** Net offsets of the accepted entries, in order. */
  accepted = new Int32Array(0);
  acceptedCount = 0;

  /** Empties the queue for nets of `stride` numbers, keeping its memory. */
  reset(stride: number, capacity: number): void {
    this.count = 0;
    this.acceptedCount = 0;
    this.stride = stride;
    if (this.ints.length < capacity * 3 || this.nets.length < capacity * stride) this.grow(capacity, false);
  }

  private grow(capacity: number, keep: boolean): void {
    const params = new Float64Array(capacity * 4),
      ints = new Int32Array(capacity * 3),
      nets = new Float64Array(capacity * this.stride);
    if (keep) {
      params.set(this.params.subarray(0, this.count * 4));
      ints.set(this.ints.subarray(0, this.count * 3));
      nets.set(this.nets.subarray(0, this.count * this.stride));
    }
    this.params = params;
    this.ints = ints;
    this.nets = nets;
  }

  /** Makes room for `extra` more entries (so offsets into nets stay valid while they are written). */
  reserve(extra: number): void {
    const needed = this.count + extra;
    if (needed * 3 > this.ints.length || needed * this.stride > this.nets.length)
      this.grow(Math.max(needed, this.count * 2), true);
  }

  /** Records an accepted subpatch by its net's offset (the dicer reads the net there). */
  accept(netOffset: number): void {
    if (this.acceptedCount === this.accepted.length) {
      const grown = new Int32Array(Math.max(256, this.acceptedCount * 2));
      grown.set(this.accepted);
      this.accepted = grown;
    }
    this.accepted[this.acceptedCount++] = netOffset;
  }

  /** Appends an entry (room reserved) and returns the offset of its net, which the caller fills. */
  push(p: number, s0: number, s1: number, t0: number, t1: number, dS: number, dT: number): number {
    const k = this.count++;
    this.params[k * 4] = s0;
    this.params[k * 4 + 1] = s1;
    this.params[k * 4 + 2] = t0;
    this.params[k * 4 + 3] = t1;
    this.ints[k * 3] = p;
    this.ints[k * 3 + 1] = dS;
    this.ints[k * 3 + 2] = dT;
    return k * this.stride;
  }
}

/** Reused across calls unless huge (while one is taken it is null, so a nested call makes its own). */
let spareQueue: SplitQueue | null = null;
const MAX_SPARE_NETS = 1 << 19;

const halfA = new Float64Array(16 * 16 * 3);
const halfB = new Float64Array(16 * 16 * 3);
const strip = new Float64Array(16 * 3);

/**
 * The two halves of a net (degree m × n, at q[qo]) split at the middle of s (alongS) or of t, by de
 * Casteljau at 1/2 on every s-curve (or t-curve), into low[lo] and high[ho] on.
 */
function halveNet(
  q: Float64Array,
  qo: number,
  m: number,
  n: number,
  alongS: boolean,
  low: Float64Array,
  lo: number,
  high: Float64Array,
  ho: number,
): void {
  const cs = m + 1;
  const d = alongS ? m : n;
  const curves = alongS ? n + 1 : m + 1;
  const step = alongS ? 3 : cs * 3;
  for (let c = 0; c < curves; c++) {
    const first = alongS ? c * cs * 3 : c * 3;
    for (let k = 0; k <= d; k++) {
      const o = qo + first + k * step;
      strip[k * 3] = q[o]!;
      strip[k * 3 + 1] = q[o + 1]!;
      strip[k * 3 + 2] = q[o + 2]!;
    }
    for (let x = 0; x < 3; x++) {
      low[lo + first + x] = strip[x]!;
      high[ho + first + d * step + x] = strip[d * 3 + x]!;
    }
    for (let r = 1; r <= d; r++) {
      for (let k = 0; k <= d - r; k++) {
        strip[k * 3] = (strip[k * 3]! + strip[k * 3 + 3]!) * 0.5;
        strip[k * 3 + 1] = (strip[k * 3 + 1]! + strip[k * 3 + 4]!) * 0.5;
        strip[k * 3 + 2] = (strip[k * 3 + 2]! + strip[k * 3 + 5]!) * 0.5;
      }
      const l = lo + first + r * step,
        h = ho + first + (d - r) * step,
        last = (d - r) * 3;
      for (let x = 0; x < 3; x++) {
        low[l + x] = strip[x]!;
        high[h + x] = strip[last + x]!;
      }
    }
  }
}

const extents = new Float64Array(2);
const cellBound = createDisplacedBoundReport();

/** Tessellates the patches in the mixed (REYES) way; see the module comment. */
export function tessellateMixed(patches: readonly BezierPatch[], options: MixedSurfaceOptions): MixedResult {
  const camera = options.camera ?? null;
  let target: number;
  if (camera) {
    if (options.subpatchSize !== undefined)
      throw new TessInputError('give subpatchPixels with a camera, or subpatchSize without one, not both');
    target = requirePositive('subpatch size in pixels', options.subpatchPixels ?? DEFAULT_SUBPATCH_PIXELS);
  } else {
    if (options.subpatchPixels !== undefined)
      throw new TessInputError('subpatchPixels needs a camera (eye, target, fov, height) to convert pixels');
    if (options.subpatchSize === undefined)
      throw new TessInputError('give subpatchPixels with a camera, or subpatchSize in world units');
    target = requirePositive('subpatch size', options.subpatchSize);
  }
  const K = requireIntegerIn('dice', options.dice ?? DEFAULT_DICE, 1, MAX_DICE);
  const tolerance = options.tolerance === undefined ? null : requirePositive('tolerance', options.tolerance);
  const maxDepth = requireIntegerIn('maxDepth', options.maxDepth ?? 16, 0, MAX_SURFACE_DEPTH);
  const maxTriangles = requireIntegerIn(
    'maxTriangles',
    options.maxTriangles ?? DEFAULT_MIXED_MAX_TRIANGLES,
    2 * K * K,
    1 << 24,
  );
  const maxSubpatches = Math.floor(maxTriangles / (2 * K * K));
  // Sub-pixel cells are measured through mixed's own camera, whatever displacement.camera says.
  const disp = options.displacement
    ? resolveSurfaceDisplacement(patches, { ...options.displacement, camera: camera ?? undefined }, camera, tolerance)
    : null;
  if (disp?.rule === 'mipmap' && tolerance === null) {
    throw new TessInputError(
      'the mipmap displacement rule in mixed mode needs a tolerance (world units) for its certified cells',
    );
  }
  // subpixel: a subpatch of K cells per side is small enough once its size is K cell targets.
  const cellTarget = disp?.rule === 'subpixel' ? disp.subpixelSize * K : Infinity;

  const report: MixedReport = { subpatches: 0, depthCapHits: 0, sizeCapHits: 0, deepest: 0 };
  const subpatches = new LeafList();
  // Breadth first, as in adaptive. Each queue entry carries its control net, so a child's net is
  // one halving of its parent's rather than a restriction of the whole patch.
  const netStride = Math.max(...patches.map((patch) => (patch.degreeS + 1) * (patch.degreeT + 1) * 3));
  const queue = spareQueue ?? new SplitQueue();
  spareQueue = null;
  queue.reset(netStride, patches.length * 64);
  patches.forEach((patch, p) => {
    queue.reserve(1);
    queue.nets.set(patch.points, queue.push(p, 0, 1, 0, 1, 0, 0));
  });

  for (let head = 0; head < queue.count; head++) {
    const q = head * 4;
    const p = queue.ints[head * 3]!,
      dS = queue.ints[head * 3 + 1]!,
      dT = queue.ints[head * 3 + 2]!;
    const s0 = queue.params[q]!,
      s1 = queue.params[q + 1]!,
      t0 = queue.params[q + 2]!,
      t1 = queue.params[q + 3]!;
    const patch = patches[p]!;
    const { degreeS: m, degreeT: n } = patch;
    queue.reserve(4);
    const net = queue.nets,
      at = head * netStride;
    netExtents(net, at, m, n, extents);
    let scale = 1;
    if (camera) {
      const minDepth = minNetDepth(camera, net, (m + 1) * (n + 1), at);
      scale = minDepth > camera.near ? camera.focalPx / minDepth : Infinity;
    }
    const sizeS = extents[0]! * scale,
      sizeT = extents[1]! * scale;
    let splitS = sizeS > target || sizeS > cellTarget;
    let splitT = sizeT > target || sizeT > cellTarget;
    if (!splitS && !splitT && tolerance !== null) {
      // Certified: every diced cell must pass; a failing cell splits the subpatch both ways.
      const withMipmap = disp?.rule === 'mipmap';
      let worst = 0;
      for (let b = 0; b < K && worst <= tolerance; b++) {
        for (let a = 0; a < K && worst <= tolerance; a++) {
          const cs0 = diceParam(s0, s1, a, K),
            cs1 = diceParam(s0, s1, a + 1, K);
          const ct0 = diceParam(t0, t1, b, K),
            ct1 = diceParam(t0, t1, b + 1, K);
          subPatchControlPoints(patch, cs0, cs1, ct0, ct1, cellNet);
          const baseBound = certifiedDeviationBound(cellNet, m, n);
          const cell = withMipmap
            ? displacedRectBound(disp!, cellNet, m, n, cs0, cs1, ct0, ct1, baseBound, null, cellBound).bound
            : baseBound;
          worst = Math.max(worst, cell);
        }
      }
      if (worst > tolerance) splitS = splitT = true;
    }
    const wanted = splitS || splitT;
    if (splitS && dS >= maxDepth) splitS = false;
    if (splitT && dT >= maxDepth) splitT = false;
    if (wanted && !splitS && !splitT) report.depthCapHits++;
    if (splitS || splitT) {
      const pending = queue.count - head - 1;
      const extra = splitS && splitT ? 3 : 1;
      if (report.subpatches + pending + 1 + extra > maxSubpatches) {
        splitS = splitT = false;
        report.sizeCapHits++;
      }
    }
    const depth = dS + dT;
    if (!splitS && !splitT) {
      subpatches.push(p, s0, s1, t0, t1);
      queue.accept(at);
      report.subpatches++;
      report.deepest = Math.max(report.deepest, Math.max(dS, dT));
      options.onSubpatch?.({ patchIndex: p, s0, s1, t0, t1, depth, size: Math.max(sizeS, sizeT) });
      continue;
    }
    const sm = splitS ? snapParam((s0 + s1) / 2) : s1,
      tm = splitT ? snapParam((t0 + t1) / 2) : t1;
    const cS = dS + (splitS ? 1 : 0),
      cT = dT + (splitT ? 1 : 0);
    // Children in the order (s low, t low), (s high, t low), (s low, t high), (s high, t high).
    if (splitS && splitT) {
      halveNet(net, at, m, n, true, halfA, 0, halfB, 0);
      const c0 = queue.push(p, s0, sm, t0, tm, cS, cT),
        c1 = queue.push(p, sm, s1, t0, tm, cS, cT),
        c2 = queue.push(p, s0, sm, tm, t1, cS, cT),
        c3 = queue.push(p, sm, s1, tm, t1, cS, cT);
      halveNet(halfA, 0, m, n, false, net, c0, net, c2);
      halveNet(halfB, 0, m, n, false, net, c1, net, c3);
    } else {
      const c0 = queue.push(p, s0, splitS ? sm : s1, t0, splitS ? t1 : tm, cS, cT),
        c1 = queue.push(p, splitS ? sm : s0, s1, splitS ? t0 : tm, t1, cS, cT);
      halveNet(net, at, m, n, splitS, net, c0, net, c1);
    }
  }

  // Dice: K × K cells per subpatch, meshed crack-free (border cells stitched to finer neighbours).
  // A certified tolerance's proof covers a centre fan in stitched cells, not the clipped ears.
  const style = tolerance === null ? 'ears' : 'centre-fan';
  const base = diceSubpatches(patches, subpatches, queue.nets, queue.accepted, K, options.stitch ?? true, style);
  if (queue.nets.length <= MAX_SPARE_NETS) spareQueue = queue;
  const mesh = disp ? displacedMeshOf(base, disp) : base;
  return { mesh, subpatches, report };
}
