/**
 * Adaptive tessellation of Bezier patches (lecture, "Surface Tessellation"): start from each whole
 * patch and its two triangles, test the midpoints of the 4 edges and the centre against that
 * approximation, and split where a test fails:
 *   an s-edge (t = t0 or t = t1, running along s) fails → split in s;
 *   a t-edge (s = s0 or s = s1, running along t) fails → split in t;
 *   both → split both; only the centre fails → split both; nothing fails → accept.
 * (Option centreOnly: 'larger-edge' departs from the lecture in one case: a centre-only failure
 * splits across the direction whose edge midpoints deviate more. On the teapot at equal measured
 * error: 0.43–0.44 of uniform dicing's triangles, against 0.66–0.72 with the lecture's table.)
 * The approximation of an edge is its chord (corner to corner); of the centre, the midpoint of the
 * diagonal (s0,t0)-(s1,t1) that the two triangles share.
 *
 * Tolerance: the largest allowed distance between the surface and its triangles, in world units or
 * in pixels through a camera (subdivision-rules.ts; a point at or behind the near plane counts
 * Infinity and forces a split, bounded by the depth cap). Rules are OR-combined, as for curves:
 *   midpoint  the 5 tests above;
 *   quarter   the same at the fractions 1/4 and 3/4 of each edge and of the diagonal;
 *   ratio     midpoint distance / chord length (scale-free), against maxRatio;
 *   angle     the angle between the edge's end tangents (centre: between the corner normals on the
 *             diagonal), against maxAngleDeg;
 *   bound     certified (see certifiedDeviationBound): the measured parametric deviation of the
 *             output from the surface is guaranteed ≤ tolerance on every accepted sub-rectangle,
 *             whichever way the mesher triangulates it.
 * The curvature rule is for curves only.
 *
 * Caps: maxDepth splits per direction (reported as depth-cap), maxLeaves accepted rectangles in all
 * (reported as size-cap). Sub-rectangles are visited breadth first over all patches, so a size cap
 * stops the finest levels everywhere rather than starving the last patches.
 *
 * Displacement (option displacement, displaced-tessellation.ts): the tests judge the displaced
 * surface D. Rule 'midpoint' runs the rules above on displaced points; 'subpixel' and 'mipmap'
 * replace them by a projected-size test and by the certified base + mipmap bound ('whole' tests,
 * the mipmap one preceded by a 'mipmap-query' event). The output is the base mesh displaced, with
 * normals recomputed from D. Without the option nothing of this runs.
 *
 * Output: crack-free by stitching (leaf-mesher.ts), or with cracks when stitch is false. A leaf
 * with neighbours' vertices on its edges is cut into ears (fewest triangles) unless a certified
 * bound is in play, whose proof covers only a fan from the leaf's centre.
 * Trace: pass onEvent to receive the events of adaptive-events.ts; without it no event objects are
 * built. Each event kind's literal occurs once in this file, on the line that emits it.
 */
import type { AdaptiveEvent, SplitDecision, SurfaceRule, TestPointName, TestRule } from './adaptive-events.ts';
import {
  type BezierPatch,
  createPatchDerivatives,
  evaluatePatch,
  evaluatePatchDerivatives,
  patchNormal,
  subPatchControlPoints,
} from '../patches/bezier-patch.ts';
import { worldToPixels } from '../core/camera.ts';
import { certifiedDeviationBound, minNetDepth } from '../patches/deviation-bound.ts';
import {
  type DisplacedBoundReport,
  type ResolvedSurfaceDisplacement,
  type SurfaceDisplacement,
  createDisplacedBoundReport,
  displacedMeshOf,
  displacedRectBound,
  resolveSurfaceDisplacement,
} from '../displacement/displaced-tessellation.ts';
import { TessInputError, requireIntegerIn } from '../core/errors.ts';
import { LeafList, meshLeaves, snapParam } from './leaf-mesher.ts';
import type { Mesh } from '../core/mesh.ts';
import { borderOf, borderPoint } from '../patches/patch-borders.ts';
import {
  type ResolvedSubdivision,
  type SubdivisionOptions,
  inToleranceUnits,
  resolveSubdivisionOptions,
  tangentAngleDeg,
} from '../core/subdivision-rules.ts';

/** The preset on which all four decisions occur (split s, split t, split both, accept), and its tolerance. */
export { FOUR_OUTCOMES_TOLERANCE, fourOutcomesPatch } from '../patches/models/index.ts';

/** Deepest split per direction for surfaces: 2^-24 of a patch, and parameters stay exact. */
export const MAX_SURFACE_DEPTH = 24;
export const DEFAULT_MAX_LEAVES = 1 << 19;
export const MAX_LEAVES_HARD_CAP = 1 << 22;

export interface AdaptiveSurfaceOptions extends SubdivisionOptions {
  /** Crack-free stitching of neighbours of different sizes; default true. */
  stitch?: boolean;
  /** Output size cap: accepted sub-rectangles in all; default DEFAULT_MAX_LEAVES. */
  maxLeaves?: number;
  /** Receives the trace; omit for the fast path. */
  onEvent?: (event: AdaptiveEvent) => void;
  /**
   * When only the centre fails: 'both' (default, the lecture) splits both ways; 'larger-edge'
   * splits only across the direction whose edge midpoints deviate more (a surface curved both ways
   * fails its centre with the sum of the two edge deviations, and one split may be enough).
   */
  centreOnly?: 'both' | 'larger-edge';
  /** Displace the surface by a height field while tessellating (module comment); omit for none. */
  displacement?: SurfaceDisplacement;
}

export interface AdaptiveReport {
  leaves: number;
  visits: number;
  /** Sub-rectangles that wanted to split but were at maxDepth. */
  depthCapHits: number;
  /** Sub-rectangles accepted because maxLeaves was reached. */
  sizeCapHits: number;
  deepest: number;
}

export interface AdaptiveResult {
  mesh: Mesh;
  /** The accepted rectangles: 5 numbers each (patchIndex, s0, s1, t0, t1), see LeafList. */
  leaves: LeafList;
  report: AdaptiveReport;
}

export const SURFACE_RULES: readonly SurfaceRule[] = ['midpoint', 'quarter', 'angle', 'ratio', 'bound'];

interface Settings {
  sub: ResolvedSubdivision;
  midpoint: boolean;
  quarter: boolean;
  angle: boolean;
  ratio: boolean;
  bound: boolean;
  maxLeaves: number;
  centreOnly: 'both' | 'larger-edge';
}

function resolveSurfaceOptions(options: AdaptiveSurfaceOptions): Settings {
  const sub = resolveSubdivisionOptions(options);
  for (const rule of sub.rules) {
    if (!(SURFACE_RULES as readonly string[]).includes(rule)) {
      throw new TessInputError(`rule "${rule}" is for curves only; surfaces use ${SURFACE_RULES.join(', ')}`);
    }
  }
  if (sub.maxDepth > MAX_SURFACE_DEPTH) {
    throw new TessInputError(`maxDepth for surfaces must be at most ${MAX_SURFACE_DEPTH}, got ${sub.maxDepth}`);
  }
  const maxLeaves = requireIntegerIn('maxLeaves', options.maxLeaves ?? DEFAULT_MAX_LEAVES, 1, MAX_LEAVES_HARD_CAP);
  const centreOnly = options.centreOnly ?? 'both';
  if (centreOnly !== 'both' && centreOnly !== 'larger-edge') {
    throw new TessInputError(`centreOnly must be "both" or "larger-edge", got "${String(centreOnly)}"`);
  }
  const has = (r: SurfaceRule): boolean => sub.rules.includes(r);
  return {
    sub,
    midpoint: has('midpoint'),
    quarter: has('quarter'),
    angle: has('angle'),
    ratio: has('ratio'),
    bound: has('bound'),
    maxLeaves,
    centreOnly,
  };
}

/** Surface point at (s, t), border-aware so border points match the mesher's exactly. */
function surfacePoint(patch: BezierPatch, s: number, t: number, out: Float64Array, offset: number): void {
  const border = borderOf(s, t);
  if (border === 's0' || border === 's1') borderPoint(patch, border, t, 1 - t, out, offset);
  else if (border) borderPoint(patch, border, s, 1 - s, out, offset);
  else {
    evaluatePatch(patch, s, t, scratchPoint);
    out[offset] = scratchPoint[0]!;
    out[offset + 1] = scratchPoint[1]!;
    out[offset + 2] = scratchPoint[2]!;
  }
}

const scratchPoint = new Float64Array(3);
const testPoint = new Float64Array(3);
const approxPoint = new Float64Array(3);
/** Points of the current sub-rectangle: c00 c10 c01 c11, then the midpoints bottom top left right, then the centre. */
const pts = new Float64Array(27);
const P_BOTTOM = 12,
  P_TOP = 15,
  P_LEFT = 18,
  P_RIGHT = 21,
  P_CENTRE = 24;
const subNet = new Float64Array(16 * 16 * 3);
const boundDirections = new Float64Array(2);
const derivA = createPatchDerivatives();
const derivB = createPatchDerivatives();
const normalA = new Float64Array(3);
const normalB = new Float64Array(3);
const boundReport: DisplacedBoundReport = createDisplacedBoundReport();

/**
 * Queue record of a sub-rectangle, flat in a Float64Array (no object per node):
 * id, parentId (−1: none), patch, depth, depthS, depthT, s0, s1, t0, t1, then its 4 corner points.
 */
const RECORD = 22;

/** Corner pairs of pts whose projected length the subpixel test bounds: 4 edges and the diagonal. */
const SIZE_EDGES: ReadonlyArray<readonly [number, number]> = [
  [0, 3],
  [6, 9],
  [0, 6],
  [3, 9],
  [0, 9],
];

/** Distance between two points of pts (offsets). */
function distanceAt(a: number, b: number): number {
  const dx = pts[a]! - pts[b]!,
    dy = pts[a + 1]! - pts[b + 1]!,
    dz = pts[a + 2]! - pts[b + 2]!;
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}

function distance3(a: Float64Array, b: Float64Array): number {
  const dx = a[0]! - b[0]!,
    dy = a[1]! - b[1]!,
    dz = a[2]! - b[2]!;
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}

/** One run of the algorithm: the queue, the counters and the tests (methods, so no closures per node). */
class AdaptiveSplitter {
  queue = new Float64Array(RECORD * 64);
  queued = 0;
  nextId = 0;
  readonly leaves = new LeafList();
  readonly report: AdaptiveReport = { leaves: 0, visits: 0, depthCapHits: 0, sizeCapHits: 0, deepest: 0 };
  private id = 0;
  private readonly sub: ResolvedSubdivision;
  /** Largest edge-midpoint distance along s and along t of the current sub-rectangle. */
  private edgeS = 0;
  private edgeT = 0;

  constructor(
    private readonly patches: readonly BezierPatch[],
    private readonly settings: Settings,
    private readonly trace: ((event: AdaptiveEvent) => void) | undefined,
    /** null: no displacement, the fast path. */
    private readonly disp: ResolvedSurfaceDisplacement | null,
  ) {
    this.sub = settings.sub;
  }

  private push(
    parentId: number,
    patch: number,
    depth: number,
    depthS: number,
    depthT: number,
    s0: number,
    s1: number,
    t0: number,
    t1: number,
  ): number {
    if ((this.queued + 1) * RECORD > this.queue.length) {
      const grown = new Float64Array(this.queue.length * 2);
      grown.set(this.queue);
      this.queue = grown;
    }
    const q = this.queue;
    const o = this.queued * RECORD;
    q[o] = this.nextId++;
    q[o + 1] = parentId;
    q[o + 2] = patch;
    q[o + 3] = depth;
    q[o + 4] = depthS;
    q[o + 5] = depthT;
    q[o + 6] = s0;
    q[o + 7] = s1;
    q[o + 8] = t0;
    q[o + 9] = t1;
    this.queued++;
    return o + 10;
  }

  /** Queues a child whose corners are the points a, b, c, d of `pts` (offsets). */
  private pushChild(
    parentId: number,
    patch: number,
    depth: number,
    depthS: number,
    depthT: number,
    s0: number,
    s1: number,
    t0: number,
    t1: number,
    a: number,
    b: number,
    c: number,
    d: number,
  ): void {
    const o = this.push(parentId, patch, depth, depthS, depthT, s0, s1, t0, t1);
    const q = this.queue;
    for (let k = 0; k < 3; k++) {
      q[o + k] = pts[a + k]!;
      q[o + 3 + k] = pts[b + k]!;
      q[o + 6 + k] = pts[c + k]!;
      q[o + 9 + k] = pts[d + k]!;
    }
  }

  /** The tested surface at (s, t) into out at offset: D with displacement, else P (border-aware). */
  private pointAt(p: number, s: number, t: number, out: Float64Array, offset: number): void {
    const disp = this.disp;
    if (!disp) {
      surfacePoint(this.patches[p]!, s, t, out, offset);
      return;
    }
    disp.surfaces[p]!.pointAt(s, t, scratchPoint);
    out[offset] = scratchPoint[0]!;
    out[offset + 1] = scratchPoint[1]!;
    out[offset + 2] = scratchPoint[2]!;
  }

  /**
   * Displacement's subpixel and mipmap tests (module comment) on the current sub-rectangle; sets
   * the split directions through the returned bits (1: s, 2: t), 0 when it passes.
   */
  private displacementTest(
    disp: ResolvedSurfaceDisplacement,
    p: number,
    s0: number,
    s1: number,
    t0: number,
    t1: number,
    sm: number,
    tm: number,
  ): number {
    const patch = this.patches[p]!;
    const camera = disp.rule === 'subpixel' ? disp.camera : this.sub.camera;
    // Displaced corners c00 c10 c01 c11 (pts 0, 3, 6, 9): the longer side in world units decides
    // the direction when the base's own error does not.
    const lenS = Math.max(distanceAt(0, 3), distanceAt(6, 9));
    const lenT = Math.max(distanceAt(0, 6), distanceAt(3, 9));
    const longerSide = (): number => (lenS >= 2 * lenT ? 1 : lenT >= 2 * lenS ? 2 : 3);
    for (let c = 0; c < 3; c++) testPoint[c] = approxPoint[c] = pts[P_CENTRE + c]!;
    if (disp.rule === 'subpixel') {
      // Projected length of each edge and of the diagonal, at the depth of its midpoint.
      let size = 0;
      for (const [a, b] of SIZE_EDGES) {
        const len = distanceAt(a, b);
        if (camera) {
          for (let c = 0; c < 3; c++) scratchPoint[c] = (pts[a + c]! + pts[b + c]!) / 2;
          size = Math.max(size, worldToPixels(camera, len, scratchPoint));
        } else {
          size = Math.max(size, len);
        }
      }
      return this.judge('whole', 'subpixel', sm, tm, size, disp.subpixelSize) ? longerSide() : 0;
    }
    const { degreeS: m, degreeT: n } = patch;
    subPatchControlPoints(patch, s0, s1, t0, t1, subNet);
    const baseBound = certifiedDeviationBound(subNet, m, n, boundDirections);
    const r = displacedRectBound(disp, subNet, m, n, s0, s1, t0, t1, baseBound, camera, boundReport);
    if (this.trace) {
      const q = r.query;
      // One line per event: the line the source panel highlights.
      // prettier-ignore
      this.trace({ kind: 'mipmap-query', id: this.id, s0, s1, t0, t1, level: disp.mipmap ? q.level : -1, i0: q.i0, i1: q.i1, j0: q.j0, j1: q.j1, exact: disp.mipmap ? q.exact : false, minHeight: r.minHeight, maxHeight: r.maxHeight, baseBound: r.baseBound, displacementBound: r.displacementBound, bound: r.bound, tolerance: this.sub.tolerance });
    }
    if (!this.judge('whole', 'mipmap', sm, tm, r.bound, this.sub.tolerance)) return 0;
    if (r.baseBound > r.displacementBound) {
      const es = boundDirections[0]!,
        et = boundDirections[1]!;
      return es >= 2 * et ? 1 : et >= 2 * es ? 2 : 3;
    }
    return longerSide();
  }

  /** Records one test in the trace and returns whether it failed. */
  private judge(
    which: TestPointName,
    rule: TestRule,
    s: number,
    t: number,
    distance: number,
    tolerance: number,
  ): boolean {
    const pass = distance <= tolerance;
    // One line per event: the line the source panel highlights.
    // prettier-ignore
    if (this.trace) this.trace({ kind: 'test', id: this.id, which, rule, s, t, surface: [testPoint[0]!, testPoint[1]!, testPoint[2]!], approximation: [approxPoint[0]!, approxPoint[1]!, approxPoint[2]!], distance, tolerance, pass });
    return !pass;
  }

  /** The surface at (s, t) against the chord point a + u(b − a) (a, b: offsets in pts). */
  private chordTest(
    which: TestPointName,
    rule: SurfaceRule,
    p: number,
    s: number,
    t: number,
    a: number,
    b: number,
    u: number,
  ): boolean {
    this.pointAt(p, s, t, testPoint, 0);
    for (let c = 0; c < 3; c++) approxPoint[c] = pts[a + c]! + u * (pts[b + c]! - pts[a + c]!);
    return this.judge(
      which,
      rule,
      s,
      t,
      inToleranceUnits(this.sub, distance3(testPoint, approxPoint), testPoint),
      this.sub.tolerance,
    );
  }

  /** The lecture's midpoint test on a point already in pts (offset m) against the chord a–b. */
  private midpointTest(which: TestPointName, s: number, t: number, m: number, a: number, b: number): boolean {
    for (let c = 0; c < 3; c++) {
      testPoint[c] = pts[m + c]!;
      approxPoint[c] = (pts[a + c]! + pts[b + c]!) / 2;
    }
    const d = inToleranceUnits(this.sub, distance3(testPoint, approxPoint), testPoint);
    if (which === 's-edge-bottom' || which === 's-edge-top') this.edgeS = Math.max(this.edgeS, d);
    else if (which === 't-edge-left' || which === 't-edge-right') this.edgeT = Math.max(this.edgeT, d);
    return this.judge(which, 'midpoint', s, t, d, this.sub.tolerance);
  }

  private ratioTest(which: TestPointName, s: number, t: number, m: number, a: number, b: number): boolean {
    for (let c = 0; c < 3; c++) {
      testPoint[c] = pts[m + c]!;
      approxPoint[c] = (pts[a + c]! + pts[b + c]!) / 2;
    }
    const d = distance3(testPoint, approxPoint);
    const chord = Math.sqrt(
      (pts[b]! - pts[a]!) ** 2 + (pts[b + 1]! - pts[a + 1]!) ** 2 + (pts[b + 2]! - pts[a + 2]!) ** 2,
    );
    return this.judge(which, 'ratio', s, t, chord === 0 ? (d === 0 ? 0 : Infinity) : d / chord, this.sub.maxRatio);
  }

  /** Angle between the tangents along an edge at its two ends (the point at offset m is shown). */
  private tangentTest(
    which: TestPointName,
    patch: BezierPatch,
    alongS: boolean,
    sa: number,
    ta: number,
    sb: number,
    tb: number,
    m: number,
  ): boolean {
    evaluatePatchDerivatives(patch, sa, ta, derivA);
    evaluatePatchDerivatives(patch, sb, tb, derivB);
    for (let c = 0; c < 3; c++) testPoint[c] = approxPoint[c] = pts[m + c]!;
    const angle = tangentAngleDeg(alongS ? derivA.ds : derivA.dt, alongS ? derivB.ds : derivB.dt, 3);
    return this.judge(which, 'angle', (sa + sb) / 2, (ta + tb) / 2, angle, this.sub.maxAngleDeg);
  }

  run(): void {
    const { patches, settings, sub, trace, report } = this;
    for (let p = 0; p < patches.length; p++) {
      const o = this.push(-1, p, 0, 0, 0, 0, 1, 0, 1);
      this.pointAt(p, 0, 0, this.queue, o);
      this.pointAt(p, 1, 0, this.queue, o + 3);
      this.pointAt(p, 0, 1, this.queue, o + 6);
      this.pointAt(p, 1, 1, this.queue, o + 9);
    }
    // Breadth first: a moving head over the queue (bounded by the leaf cap).
    for (let head = 0; head < this.queued; head++) {
      const q = this.queue;
      const o = head * RECORD;
      const id = q[o]!,
        parent = q[o + 1]!,
        p = q[o + 2]!,
        depth = q[o + 3]!,
        depthS = q[o + 4]!,
        depthT = q[o + 5]!;
      const s0 = q[o + 6]!,
        s1 = q[o + 7]!,
        t0 = q[o + 8]!,
        t1 = q[o + 9]!;
      for (let k = 0; k < 12; k++) pts[k] = q[o + 10 + k]!;
      this.id = id;
      this.edgeS = this.edgeT = 0;
      report.visits++;
      const patch = patches[p]!;
      const sm = snapParam((s0 + s1) / 2);
      const tm = snapParam((t0 + t1) / 2);
      report.deepest = Math.max(report.deepest, depth);
      if (trace)
        trace({ kind: 'visit', id, parentId: parent < 0 ? null : parent, patchIndex: p, depth, s0, s1, t0, t1 });

      // The 4 edge midpoints and the centre: needed for the children whatever the rules.
      // Corners in pts: c00 = 0, c10 = 3, c01 = 6, c11 = 9.
      this.pointAt(p, sm, t0, pts, P_BOTTOM);
      this.pointAt(p, sm, t1, pts, P_TOP);
      this.pointAt(p, s0, tm, pts, P_LEFT);
      this.pointAt(p, s1, tm, pts, P_RIGHT);
      this.pointAt(p, sm, tm, pts, P_CENTRE);
      let sFail = false,
        tFail = false,
        centreFail = false;
      // subpixel and mipmap replace the configured rules (displaced-tessellation.ts).
      const replaced = this.disp !== null && this.disp.rule !== 'midpoint';
      if (replaced) {
        const split = this.displacementTest(this.disp!, p, s0, s1, t0, t1, sm, tm);
        sFail = (split & 1) !== 0;
        tFail = (split & 2) !== 0;
      }
      if (settings.midpoint && !replaced) {
        // The lecture's five tests: edge midpoints against chord midpoints, the centre against the diagonal's.
        sFail = this.midpointTest('s-edge-bottom', sm, t0, P_BOTTOM, 0, 3) || sFail;
        sFail = this.midpointTest('s-edge-top', sm, t1, P_TOP, 6, 9) || sFail;
        tFail = this.midpointTest('t-edge-left', s0, tm, P_LEFT, 0, 6) || tFail;
        tFail = this.midpointTest('t-edge-right', s1, tm, P_RIGHT, 3, 9) || tFail;
        centreFail = this.midpointTest('centre', sm, tm, P_CENTRE, 0, 9) || centreFail;
      }
      if (settings.quarter && !replaced) {
        for (let k = 1; k <= 3; k += 2) {
          const u = k / 4;
          const s = snapParam(s0 + (s1 - s0) * u);
          const t = snapParam(t0 + (t1 - t0) * u);
          sFail = this.chordTest('s-edge-bottom', 'quarter', p, s, t0, 0, 3, u) || sFail;
          sFail = this.chordTest('s-edge-top', 'quarter', p, s, t1, 6, 9, u) || sFail;
          tFail = this.chordTest('t-edge-left', 'quarter', p, s0, t, 0, 6, u) || tFail;
          tFail = this.chordTest('t-edge-right', 'quarter', p, s1, t, 3, 9, u) || tFail;
          centreFail = this.chordTest('centre', 'quarter', p, s, t, 0, 9, u) || centreFail;
        }
      }
      if (settings.ratio && !replaced) {
        sFail = this.ratioTest('s-edge-bottom', sm, t0, P_BOTTOM, 0, 3) || sFail;
        sFail = this.ratioTest('s-edge-top', sm, t1, P_TOP, 6, 9) || sFail;
        tFail = this.ratioTest('t-edge-left', s0, tm, P_LEFT, 0, 6) || tFail;
        tFail = this.ratioTest('t-edge-right', s1, tm, P_RIGHT, 3, 9) || tFail;
        centreFail = this.ratioTest('centre', sm, tm, P_CENTRE, 0, 9) || centreFail;
      }
      if (settings.angle && !replaced) {
        // Edge tangents along the edge at both ends; the centre: the normals at the diagonal's ends.
        sFail = this.tangentTest('s-edge-bottom', patch, true, s0, t0, s1, t0, P_BOTTOM) || sFail;
        sFail = this.tangentTest('s-edge-top', patch, true, s0, t1, s1, t1, P_TOP) || sFail;
        tFail = this.tangentTest('t-edge-left', patch, false, s0, t0, s0, t1, P_LEFT) || tFail;
        tFail = this.tangentTest('t-edge-right', patch, false, s1, t0, s1, t1, P_RIGHT) || tFail;
        patchNormal(patch, s0, t0, normalA);
        patchNormal(patch, s1, t1, normalB);
        for (let c = 0; c < 3; c++) testPoint[c] = approxPoint[c] = pts[P_CENTRE + c]!;
        centreFail =
          this.judge('centre', 'angle', sm, tm, tangentAngleDeg(normalA, normalB, 3), sub.maxAngleDeg) || centreFail;
      }
      if (settings.bound && !replaced) {
        const { degreeS: m, degreeT: n } = patch;
        subPatchControlPoints(patch, s0, s1, t0, t1, subNet);
        let bound = certifiedDeviationBound(subNet, m, n, boundDirections);
        if (sub.camera) {
          // Pixels: divide by the smallest depth of the sub-patch's control net (its hull contains
          // the sub-patch); a net reaching the near plane counts Infinity.
          const minDepth = minNetDepth(sub.camera, subNet, (m + 1) * (n + 1));
          bound = minDepth > sub.camera.near ? (bound / minDepth) * sub.camera.focalPx : Infinity;
        }
        for (let c = 0; c < 3; c++) testPoint[c] = approxPoint[c] = pts[P_CENTRE + c]!;
        if (this.judge('whole', 'bound', sm, tm, bound, sub.tolerance)) {
          const es = boundDirections[0]!,
            et = boundDirections[1]!;
          if (es >= 2 * et) sFail = true;
          else if (et >= 2 * es) tFail = true;
          else sFail = tFail = true;
        }
      }

      // Decision (the lecture's table), then the caps.
      let wanted: SplitDecision =
        sFail && tFail ? 'split-both' : sFail ? 'split-s' : tFail ? 'split-t' : centreFail ? 'split-both' : 'accept';
      if (
        wanted === 'split-both' &&
        !sFail &&
        !tFail &&
        settings.centreOnly === 'larger-edge' &&
        this.edgeS !== this.edgeT
      ) {
        wanted = this.edgeS > this.edgeT ? 'split-s' : 'split-t';
      }
      let reason: 'rules' | 'min-depth' | 'depth-cap' | 'size-cap' = 'rules';
      if (depth < sub.minDepth) {
        wanted = 'split-both';
        reason = 'min-depth';
      }
      let decision = wanted;
      const canS = depthS < sub.maxDepth;
      const canT = depthT < sub.maxDepth;
      if (decision === 'split-both' && !(canS && canT)) decision = canS ? 'split-s' : canT ? 'split-t' : 'accept';
      if ((decision === 'split-s' && !canS) || (decision === 'split-t' && !canT)) decision = 'accept';
      if (decision !== wanted) {
        report.depthCapHits++;
        reason = 'depth-cap';
        if (trace) trace({ kind: 'depth-cap', id, depth, wanted });
      }
      if (decision !== 'accept') {
        const extra = decision === 'split-both' ? 3 : 1;
        const pending = this.queued - head - 1;
        // Accepting here keeps leaves + pending + this one within maxLeaves.
        if (report.leaves + pending + 1 + extra > settings.maxLeaves) {
          decision = 'accept';
          reason = 'size-cap';
          report.sizeCapHits++;
          if (trace) trace({ kind: 'size-cap', id, leaves: report.leaves, maxLeaves: settings.maxLeaves });
        }
      }
      if (trace)
        trace({ kind: 'decision', id, decision, sFailed: sFail, tFailed: tFail, centreFailed: centreFail, reason });

      if (decision === 'accept') {
        this.leaves.push(p, s0, s1, t0, t1);
        report.leaves++;
        continue;
      }
      // Children reuse the corners, edge midpoints and centre computed above.
      const d1 = depth + 1;
      if (decision === 'split-s') {
        this.pushChild(id, p, d1, depthS + 1, depthT, s0, sm, t0, t1, 0, P_BOTTOM, 6, P_TOP);
        this.pushChild(id, p, d1, depthS + 1, depthT, sm, s1, t0, t1, P_BOTTOM, 3, P_TOP, 9);
      } else if (decision === 'split-t') {
        this.pushChild(id, p, d1, depthS, depthT + 1, s0, s1, t0, tm, 0, 3, P_LEFT, P_RIGHT);
        this.pushChild(id, p, d1, depthS, depthT + 1, s0, s1, tm, t1, P_LEFT, P_RIGHT, 6, 9);
      } else {
        this.pushChild(id, p, d1, depthS + 1, depthT + 1, s0, sm, t0, tm, 0, P_BOTTOM, P_LEFT, P_CENTRE);
        this.pushChild(id, p, d1, depthS + 1, depthT + 1, sm, s1, t0, tm, P_BOTTOM, 3, P_CENTRE, P_RIGHT);
        this.pushChild(id, p, d1, depthS + 1, depthT + 1, s0, sm, tm, t1, P_LEFT, P_CENTRE, 6, P_TOP);
        this.pushChild(id, p, d1, depthS + 1, depthT + 1, sm, s1, tm, t1, P_CENTRE, P_RIGHT, P_TOP, 9);
      }
    }
  }
}

/** Tessellates the patches adaptively; see the module comment for the rules, caps and output. */
export function tessellateAdaptive(patches: readonly BezierPatch[], options: AdaptiveSurfaceOptions): AdaptiveResult {
  const settings = resolveSurfaceOptions(options);
  const disp = options.displacement
    ? resolveSurfaceDisplacement(
        patches,
        options.displacement,
        settings.sub.camera ?? null,
        settings.sub.camera ? null : settings.sub.tolerance,
      )
    : null;
  const splitter = new AdaptiveSplitter(patches, settings, options.onEvent, disp);
  splitter.run();
  // The certified bound covers two triangles or a centre fan per leaf, not the clipped ears.
  const certified = settings.bound || (disp !== null && disp.rule === 'mipmap');
  const base = meshLeaves(patches, splitter.leaves, options.stitch ?? true, 1, certified ? 'centre-fan' : 'ears');
  const mesh = disp ? displacedMeshOf(base, disp) : base;
  return { mesh, leaves: splitter.leaves, report: splitter.report };
}
