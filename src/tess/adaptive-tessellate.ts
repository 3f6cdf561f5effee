/**
 * Adaptive tessellation of Bezier patches (lecture, "Surface Tessellation"): start from each whole
 * patch and its two triangles, test the midpoints of the 4 edges and the centre against that
 * approximation, and split where a test fails:
 *   an s-edge (t = t0 or t = t1, running along s) fails → split in s;
 *   a t-edge (s = s0 or s = s1, running along t) fails → split in t;
 *   both → split both; only the centre fails → split both; nothing fails → accept.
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
 * Output: crack-free by stitching (leaf-mesher.ts), or with cracks when stitch is false.
 * Trace: pass onEvent to receive the events of adaptive-events.ts; without it no event objects are
 * built. Each event kind's literal occurs once in this file, on the line that emits it.
 */
import type { AdaptiveEvent, SplitDecision, SurfaceRule, TestPointName } from './adaptive-events.ts';
import { type BezierPatch, createPatchDerivatives, evaluatePatch, evaluatePatchDerivatives, patchNormal, subPatchControlPoints } from './bezier-patch.ts';
import { viewDepth } from './camera.ts';
import { TessInputError, requireIntegerIn } from './errors.ts';
import { LeafList, meshLeaves, snapParam } from './leaf-mesher.ts';
import type { Mesh } from './mesh.ts';
import { borderOf, borderPoint } from './patch-borders.ts';
import {
  type ResolvedSubdivision,
  type SubdivisionOptions,
  inToleranceUnits,
  resolveSubdivisionOptions,
  tangentAngleDeg,
} from './subdivision-rules.ts';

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

const SURFACE_RULES: readonly SurfaceRule[] = ['midpoint', 'quarter', 'angle', 'ratio', 'bound'];

/**
 * Upper bound on |x(s,t) − T(s,t)| over a sub-patch with control points Q (degree m×n), for T
 * either of the triangulations the mesher makes (two triangles on the diagonal, or a fan from the
 * centre to surface points on the boundary). Derivation:
 *   B = the bilinear patch through the 4 corners; its degree-elevated net is L_ij = B(i/m, j/n), so
 *   x − B = Σ (Q_ij − L_ij) B_i B_j and |x − B| ≤ ε = max |Q_ij − L_ij| (convex combination).
 *   B − (its linear interpolant) = w·(uv − I(uv)), w = c00 − c10 − c01 + c11 (the twist term);
 *   |uv − I(uv)| ≤ 1/4 on the two triangles, ≤ 1/16 on the centre fan.
 *   Two triangles interpolate x at the corners, where x = B: error ≤ ε + |w|/4.
 *   The fan interpolates x at boundary and centre points, where |x − B| ≤ ε: error ≤ 2ε + |w|/16.
 * Returns max of the two. `directions` receives [ε_s, ε_t], the net's deviation from being linear
 * along s and along t (to choose the split direction).
 */
export function certifiedDeviationBound(q: Float64Array, m: number, n: number, directions?: Float64Array): number {
  const cs = m + 1;
  const at = (i: number, j: number, c: number): number => q[(j * cs + i) * 3 + c]!;
  let eps = 0, epsS = 0, epsT = 0, w2 = 0;
  for (let c = 0; c < 3; c++) {
    const w = at(0, 0, c) - at(m, 0, c) - at(0, n, c) + at(m, n, c);
    w2 += w * w;
  }
  for (let j = 0; j <= n; j++) {
    const v = j / n;
    for (let i = 0; i <= m; i++) {
      const u = i / m;
      let d2 = 0, ds2 = 0, dt2 = 0;
      for (let c = 0; c < 3; c++) {
        const bil = (1 - u) * (1 - v) * at(0, 0, c) + u * (1 - v) * at(m, 0, c) + (1 - u) * v * at(0, n, c) + u * v * at(m, n, c);
        const d = at(i, j, c) - bil;
        d2 += d * d;
        const alongS = at(i, j, c) - ((1 - u) * at(0, j, c) + u * at(m, j, c));
        const alongT = at(i, j, c) - ((1 - v) * at(i, 0, c) + v * at(i, n, c));
        ds2 += alongS * alongS;
        dt2 += alongT * alongT;
      }
      eps = Math.max(eps, d2);
      epsS = Math.max(epsS, ds2);
      epsT = Math.max(epsT, dt2);
    }
  }
  eps = Math.sqrt(eps);
  const w = Math.sqrt(w2);
  if (directions) {
    directions[0] = Math.sqrt(epsS);
    directions[1] = Math.sqrt(epsT);
  }
  return Math.max(eps + w / 4, 2 * eps + w / 16);
}

interface Settings {
  sub: ResolvedSubdivision;
  midpoint: boolean;
  quarter: boolean;
  angle: boolean;
  ratio: boolean;
  bound: boolean;
  maxLeaves: number;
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
  const has = (r: SurfaceRule): boolean => sub.rules.includes(r);
  return { sub, midpoint: has('midpoint'), quarter: has('quarter'), angle: has('angle'), ratio: has('ratio'), bound: has('bound'), maxLeaves };
}

/** A queued sub-rectangle with its corner points (so children reuse them). */
interface Node {
  id: number;
  parentId: number | null;
  patch: number;
  depth: number;
  depthS: number;
  depthT: number;
  s0: number;
  s1: number;
  t0: number;
  t1: number;
  /** c00, c10, c01, c11: x, y, z each */
  corners: Float64Array;
}

/** Surface point at (s, t), border-aware so border points match the mesher's exactly. */
function surfacePoint(patch: BezierPatch, s: number, t: number, out: Float64Array, offset = 0): void {
  const border = borderOf(s, t);
  if (border === 's0' || border === 's1') borderPoint(patch, border, t, 1 - t, out, offset);
  else if (border) borderPoint(patch, border, s, 1 - s, out, offset);
  else if (offset === 0) evaluatePatch(patch, s, t, out);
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
const mids = new Float64Array(15); // bottom, top, left, right, centre surface points
const subNet = new Float64Array(16 * 16 * 3);
const boundDirections = new Float64Array(2);
const derivA = createPatchDerivatives();
const derivB = createPatchDerivatives();
const normalA = new Float64Array(3);
const normalB = new Float64Array(3);

/** Tessellates the patches adaptively; see the module comment for the rules, caps and output. */
export function tessellateAdaptive(patches: readonly BezierPatch[], options: AdaptiveSurfaceOptions): AdaptiveResult {
  const settings = resolveSurfaceOptions(options);
  const { sub } = settings;
  const trace = options.onEvent;
  const leaves = new LeafList();
  const report: AdaptiveReport = { leaves: 0, visits: 0, depthCapHits: 0, sizeCapHits: 0, deepest: 0 };

  const queue: Node[] = [];
  let nextId = 0;
  patches.forEach((patch, p) => {
    const corners = new Float64Array(12);
    surfacePoint(patch, 0, 0, corners, 0);
    surfacePoint(patch, 1, 0, corners, 3);
    surfacePoint(patch, 0, 1, corners, 6);
    surfacePoint(patch, 1, 1, corners, 9);
    queue.push({ id: nextId++, parentId: null, patch: p, depth: 0, depthS: 0, depthT: 0, s0: 0, s1: 1, t0: 0, t1: 1, corners });
  });

  // One test: record it in the trace and return whether it failed.
  let current: Node;
  const judge = (which: TestPointName, rule: SurfaceRule, s: number, t: number, distance: number, tolerance: number): boolean => {
    const pass = distance <= tolerance;
    if (trace) trace({ kind: 'test', id: current.id, which, rule, s, t, surface: [testPoint[0]!, testPoint[1]!, testPoint[2]!], approximation: [approxPoint[0]!, approxPoint[1]!, approxPoint[2]!], distance, tolerance, pass });
    return !pass;
  };

  /** Distance test of the surface at (s, t) against the point a + u(b − a) of a chord. */
  const chordTest = (which: TestPointName, rule: 'midpoint' | 'quarter', patch: BezierPatch, s: number, t: number, a: Float64Array, ao: number, b: Float64Array, bo: number, u: number, surfaceOut?: number): boolean => {
    surfacePoint(patch, s, t, testPoint);
    if (surfaceOut !== undefined) {
      mids[surfaceOut] = testPoint[0]!;
      mids[surfaceOut + 1] = testPoint[1]!;
      mids[surfaceOut + 2] = testPoint[2]!;
      // The midpoints are needed for the children even when the midpoint rule is off.
      if (!settings.midpoint) return false;
    }
    for (let c = 0; c < 3; c++) approxPoint[c] = a[ao + c]! + u * (b[bo + c]! - a[ao + c]!);
    const d = Math.hypot(testPoint[0]! - approxPoint[0]!, testPoint[1]! - approxPoint[1]!, testPoint[2]! - approxPoint[2]!);
    return judge(which, rule, s, t, inToleranceUnits(sub, d, testPoint), sub.tolerance);
  };

  // Breadth first: a moving head instead of shifting the array (bounded by the leaf cap).
  for (let head = 0; head < queue.length; head++) {
    const node = queue[head]!;
    report.visits++;
    current = node;
    const patch = patches[node.patch]!;
    const { s0, s1, t0, t1, corners: C } = node;
    const sm = snapParam((s0 + s1) / 2);
    const tm = snapParam((t0 + t1) / 2);
    report.deepest = Math.max(report.deepest, node.depth);
    if (trace) trace({ kind: 'visit', id: node.id, parentId: node.parentId, patchIndex: node.patch, depth: node.depth, s0, s1, t0, t1 });

    // The lecture's five tests (their surface points are needed for the children in any case).
    // Corner offsets in C: c00 = 0, c10 = 3, c01 = 6, c11 = 9.
    const bottomFail = chordTest('s-edge-bottom', 'midpoint', patch, sm, t0, C, 0, C, 3, 0.5, 0);
    const topFail = chordTest('s-edge-top', 'midpoint', patch, sm, t1, C, 6, C, 9, 0.5, 3);
    const leftFail = chordTest('t-edge-left', 'midpoint', patch, s0, tm, C, 0, C, 6, 0.5, 6);
    const rightFail = chordTest('t-edge-right', 'midpoint', patch, s1, tm, C, 3, C, 9, 0.5, 9);
    let centreFail = chordTest('centre', 'midpoint', patch, sm, tm, C, 0, C, 9, 0.5, 12);
    let sFail = bottomFail || topFail;
    let tFail = leftFail || rightFail;
    if (settings.quarter) {
      for (const u of [0.25, 0.75]) {
        const s = snapParam(s0 + (s1 - s0) * u);
        const t = snapParam(t0 + (t1 - t0) * u);
        sFail = chordTest('s-edge-bottom', 'quarter', patch, s, t0, C, 0, C, 3, u) || sFail;
        sFail = chordTest('s-edge-top', 'quarter', patch, s, t1, C, 6, C, 9, u) || sFail;
        tFail = chordTest('t-edge-left', 'quarter', patch, s0, t, C, 0, C, 6, u) || tFail;
        tFail = chordTest('t-edge-right', 'quarter', patch, s1, t, C, 3, C, 9, u) || tFail;
        centreFail = chordTest('centre', 'quarter', patch, s, t, C, 0, C, 9, u) || centreFail;
      }
    }
    if (settings.ratio) {
      const ratioTest = (which: TestPointName, s: number, t: number, mo: number, ao: number, bo: number): boolean => {
        for (let c = 0; c < 3; c++) {
          testPoint[c] = mids[mo + c]!;
          approxPoint[c] = (C[ao + c]! + C[bo + c]!) / 2;
        }
        const d = Math.hypot(testPoint[0]! - approxPoint[0]!, testPoint[1]! - approxPoint[1]!, testPoint[2]! - approxPoint[2]!);
        const chord = Math.hypot(C[bo]! - C[ao]!, C[bo + 1]! - C[ao + 1]!, C[bo + 2]! - C[ao + 2]!);
        const ratio = chord === 0 ? (d === 0 ? 0 : Infinity) : d / chord;
        return judge(which, 'ratio', s, t, ratio, sub.maxRatio);
      };
      sFail = ratioTest('s-edge-bottom', sm, t0, 0, 0, 3) || sFail;
      sFail = ratioTest('s-edge-top', sm, t1, 3, 6, 9) || sFail;
      tFail = ratioTest('t-edge-left', s0, tm, 6, 0, 6) || tFail;
      tFail = ratioTest('t-edge-right', s1, tm, 9, 3, 9) || tFail;
      centreFail = ratioTest('centre', sm, tm, 12, 0, 9) || centreFail;
    }
    if (settings.angle) {
      // Edge tangents along the edge direction at both ends; centre: normals at the diagonal's ends.
      const tangentTest = (which: TestPointName, alongS: boolean, sa: number, ta: number, sb: number, tb: number, mo: number): boolean => {
        evaluatePatchDerivatives(patch, sa, ta, derivA);
        evaluatePatchDerivatives(patch, sb, tb, derivB);
        const a = alongS ? derivA.ds : derivA.dt;
        const b = alongS ? derivB.ds : derivB.dt;
        for (let c = 0; c < 3; c++) testPoint[c] = approxPoint[c] = mids[mo + c]!;
        return judge(which, 'angle', (sa + sb) / 2, (ta + tb) / 2, tangentAngleDeg(a, b, 3), sub.maxAngleDeg);
      };
      sFail = tangentTest('s-edge-bottom', true, s0, t0, s1, t0, 0) || sFail;
      sFail = tangentTest('s-edge-top', true, s0, t1, s1, t1, 3) || sFail;
      tFail = tangentTest('t-edge-left', false, s0, t0, s0, t1, 6) || tFail;
      tFail = tangentTest('t-edge-right', false, s1, t0, s1, t1, 9) || tFail;
      patchNormal(patch, s0, t0, normalA);
      patchNormal(patch, s1, t1, normalB);
      for (let c = 0; c < 3; c++) testPoint[c] = approxPoint[c] = mids[12 + c]!;
      centreFail = judge('centre', 'angle', sm, tm, tangentAngleDeg(normalA, normalB, 3), sub.maxAngleDeg) || centreFail;
    }
    if (settings.bound) {
      const { degreeS: m, degreeT: n } = patch;
      subPatchControlPoints(patch, s0, s1, t0, t1, subNet);
      let bound = certifiedDeviationBound(subNet, m, n, boundDirections);
      if (sub.camera) {
        // Pixels: divide by the smallest depth of the sub-patch's control net (its hull contains the
        // sub-patch); a net reaching the near plane counts Infinity.
        let minDepth = Infinity;
        for (let k = 0; k < (m + 1) * (n + 1); k++) minDepth = Math.min(minDepth, viewDepth(sub.camera, subNet.subarray(k * 3, k * 3 + 3)));
        bound = minDepth > sub.camera.near ? (bound / minDepth) * sub.camera.focalPx : Infinity;
      }
      for (let c = 0; c < 3; c++) testPoint[c] = approxPoint[c] = mids[12 + c]!;
      if (judge('whole', 'bound', sm, tm, bound, sub.tolerance)) {
        const [es, et] = [boundDirections[0]!, boundDirections[1]!];
        if (es >= 2 * et) sFail = true;
        else if (et >= 2 * es) tFail = true;
        else sFail = tFail = true;
      }
    }

    // Decision (the lecture's table), then the caps.
    let wanted: SplitDecision = sFail && tFail ? 'split-both' : sFail ? 'split-s' : tFail ? 'split-t' : centreFail ? 'split-both' : 'accept';
    let reason: 'rules' | 'min-depth' | 'depth-cap' | 'size-cap' = 'rules';
    if (node.depth < sub.minDepth) {
      wanted = 'split-both';
      reason = 'min-depth';
    }
    let decision = wanted;
    const canS = node.depthS < sub.maxDepth;
    const canT = node.depthT < sub.maxDepth;
    if (decision === 'split-both' && !(canS && canT)) decision = canS ? 'split-s' : canT ? 'split-t' : 'accept';
    if ((decision === 'split-s' && !canS) || (decision === 'split-t' && !canT)) decision = 'accept';
    if (decision !== wanted) {
      report.depthCapHits++;
      reason = 'depth-cap';
      if (trace) trace({ kind: 'depth-cap', id: node.id, depth: node.depth, wanted });
    }
    if (decision !== 'accept') {
      const extra = decision === 'split-both' ? 3 : 1;
      const pending = queue.length - head - 1;
      if (report.leaves + pending + 1 + extra > settings.maxLeaves) {
        // Accepting here keeps leaves + pending + this one within maxLeaves.
        decision = 'accept';
        reason = 'size-cap';
        report.sizeCapHits++;
        if (trace) trace({ kind: 'size-cap', id: node.id, leaves: report.leaves, maxLeaves: settings.maxLeaves });
      }
    }
    if (trace) trace({ kind: 'decision', id: node.id, decision, sFailed: sFail, tFailed: tFail, centreFailed: centreFail, reason });

    if (decision === 'accept') {
      leaves.push(node.patch, s0, s1, t0, t1);
      report.leaves++;
      continue;
    }
    // Children reuse the corner, edge-midpoint and centre points computed above.
    // Point table: corners c00 c10 c01 c11, mids bottom top left right centre.
    const child = (cs0: number, cs1: number, ct0: number, ct1: number, dS: number, dT: number, pts: readonly number[]): void => {
      const corners = new Float64Array(12);
      for (let k = 0; k < 4; k++) {
        const src = pts[k]!;
        const from = src < 4 ? C : mids;
        const o = src < 4 ? src * 3 : (src - 4) * 3;
        corners[k * 3] = from[o]!;
        corners[k * 3 + 1] = from[o + 1]!;
        corners[k * 3 + 2] = from[o + 2]!;
      }
      queue.push({ id: nextId++, parentId: node.id, patch: node.patch, depth: node.depth + 1, depthS: node.depthS + dS, depthT: node.depthT + dT, s0: cs0, s1: cs1, t0: ct0, t1: ct1, corners });
    };
    // Indices: 0 c00, 1 c10, 2 c01, 3 c11, 4 bottom, 5 top, 6 left, 7 right, 8 centre.
    if (decision === 'split-s') {
      child(s0, sm, t0, t1, 1, 0, [0, 4, 2, 5]);
      child(sm, s1, t0, t1, 1, 0, [4, 1, 5, 3]);
    } else if (decision === 'split-t') {
      child(s0, s1, t0, tm, 0, 1, [0, 1, 6, 7]);
      child(s0, s1, tm, t1, 0, 1, [6, 7, 2, 3]);
    } else {
      child(s0, sm, t0, tm, 1, 1, [0, 4, 6, 8]);
      child(sm, s1, t0, tm, 1, 1, [4, 1, 8, 7]);
      child(s0, sm, tm, t1, 1, 1, [6, 8, 2, 5]);
      child(sm, s1, tm, t1, 1, 1, [8, 7, 5, 3]);
    }
  }

  const mesh = meshLeaves(patches, leaves, options.stitch ?? true);
  return { mesh, leaves, report };
}
