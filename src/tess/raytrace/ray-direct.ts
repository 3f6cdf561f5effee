/**
 * Ray tracing strategy 3, direct intersection: nothing is tessellated or kept between rays. For each
 * ray the patches are split recursively as in the lazy strategy (ray-patch-nodes.ts), but the nodes
 * live only on this ray's stack. At a flat leaf the two triangles give a first guess of the hit, and
 * Newton's method on (s, t, d) moves it onto the surface itself:
 *
 *     F(s, t, d) = x(s, t) − (origin + d · direction) = 0,   J = [∂x/∂s | ∂x/∂t | −direction],
 *     (s, t, d) ← (s, t, d) − J⁻¹ F   (Cramer's rule on the 3 × 3 system)
 *
 * until |F| ≤ NEWTON_RESIDUAL · (1 + patch size). A converged root with (s, t) in the patch's square
 * and d > 0 is a true intersection, so it is taken even when it lies outside the leaf that started
 * it. When Newton stalls, meets a singular J (a ray grazing the surface) or leaves the square, the
 * leaf's triangle hit answers instead (counted in newtonFallbacks); a leaf whose triangles the ray
 * missed starts Newton from the leaf's centre, which closes the cracks between leaves of different
 * depth that a pure triangle test would let rays slip through.
 */
import {
  type BezierPatch,
  createPatchDerivatives,
  evaluatePatch,
  evaluatePatchDerivatives,
  patchExtent,
  patchNormal,
} from '../patches/bezier-patch.ts';
import { TessInputError, requirePositive } from '../core/errors.ts';
import {
  type Ray,
  type RayCounters,
  type RayHit,
  type RayTracer,
  clearRayHit,
  createRayCounters,
  rayBoxEntry,
} from './ray.ts';
import {
  MAX_RAY_SUBDIVISION_DEPTH,
  NET_NUMBERS,
  type NodeShape,
  measureNode,
  rayLeafTriangles,
  unionOfBoxes,
} from './ray-patch-nodes.ts';

export const MAX_NEWTON_STEPS = 12;
/** Newton stops when |F| is below this times (1 + patch size): far below the 1e-9 a test asks for. */
export const NEWTON_RESIDUAL = 1e-13;
/** How far outside [0, 1]² a converged (s, t) may be and still count (then clamped): rounding only. */
const DOMAIN_SLACK = 1e-9;

export interface DirectOptions {
  /** Flatness at which subdivision stops and Newton takes over, world units. */
  tolerance: number;
}

/** The outcome of one Newton solve (newtonOnPatch). */
export interface NewtonResult {
  converged: boolean;
  s: number;
  t: number;
  distance: number;
  steps: number;
  /** |x(s, t) − ray point| at the end. */
  residual: number;
}

export function createNewtonResult(): NewtonResult {
  return { converged: false, s: 0, t: 0, distance: 0, steps: 0, residual: Infinity };
}

const newtonD = createPatchDerivatives();

/**
 * Newton on F(s, t, d) = x(s, t) − ray(d) from (s, t, d); at most MAX_NEWTON_STEPS. Converged means
 * |F| ≤ NEWTON_RESIDUAL · (1 + extent), (s, t) within [0, 1]² (clamped after DOMAIN_SLACK) and d > 0.
 */
export function newtonOnPatch(
  patch: BezierPatch,
  ray: Ray,
  s: number,
  t: number,
  d: number,
  extent: number,
  out: NewtonResult,
): NewtonResult {
  out.converged = false;
  out.steps = 0;
  const limit = NEWTON_RESIDUAL * (1 + extent);
  for (let step = 0; ; step++) {
    const { point: x, ds: a, dt: b } = evaluatePatchDerivatives(patch, s, t, newtonD);
    const fx = x[0]! - (ray.ox + d * ray.dx);
    const fy = x[1]! - (ray.oy + d * ray.dy);
    const fz = x[2]! - (ray.oz + d * ray.dz);
    out.residual = Math.hypot(fx, fy, fz);
    out.s = s;
    out.t = t;
    out.distance = d;
    if (out.residual <= limit) {
      out.converged = d > 0;
      return out;
    }
    if (step === MAX_NEWTON_STEPS || !Number.isFinite(out.residual)) return out;
    // J = [a | b | −D]; δ = J⁻¹(−F) by Cramer: det = a · (b × −D), etc.
    const cx = -ray.dx,
      cy = -ray.dy,
      cz = -ray.dz;
    const bcx = b[1]! * cz - b[2]! * cy,
      bcy = b[2]! * cx - b[0]! * cz,
      bcz = b[0]! * cy - b[1]! * cx;
    const det = a[0]! * bcx + a[1]! * bcy + a[2]! * bcz;
    if (!(Math.abs(det) > 1e-300)) return out;
    const gx = -fx,
      gy = -fy,
      gz = -fz;
    // δs = g · (b × c) / det; δt = a · (g × c) / det; δd = a · (b × g) / det
    const dS = (gx * bcx + gy * bcy + gz * bcz) / det;
    const gcx = gy * cz - gz * cy,
      gcy = gz * cx - gx * cz,
      gcz = gx * cy - gy * cx;
    const dT = (a[0]! * gcx + a[1]! * gcy + a[2]! * gcz) / det;
    const bgx = b[1]! * gz - b[2]! * gy,
      bgy = b[2]! * gx - b[0]! * gz,
      bgz = b[0]! * gy - b[1]! * gx;
    const dD = (a[0]! * bgx + a[1]! * bgy + a[2]! * bgz) / det;
    s += dS;
    t += dT;
    d += dD;
    out.steps = step + 1;
    if (s < -DOMAIN_SLACK || s > 1 + DOMAIN_SLACK || t < -DOMAIN_SLACK || t > 1 + DOMAIN_SLACK) {
      // Left the patch: no root of this patch here.
      out.s = s;
      out.t = t;
      out.distance = d;
      return out;
    }
    s = Math.min(1, Math.max(0, s));
    t = Math.min(1, Math.max(0, t));
  }
}

/** One stack entry: rectangle (4), then depth, entry distance, flat flag and split direction. */
const ENTRY = 8;
/** Push order of the two halves so that the nearer (0 or 1) ends on top. */
const HALVES_FAR_THEN_NEAR_0 = [1, 0] as const;
const HALVES_FAR_THEN_NEAR_1 = [0, 1] as const;

export class DirectTracer implements RayTracer {
  readonly strategy = 'direct' as const;
  readonly counters: RayCounters = createRayCounters();
  readonly tolerance: number;
  /** Whether the last hit returned came from a converged Newton solve (false: a leaf's triangle answered). */
  hitFromNewton = false;
  private readonly patches: readonly BezierPatch[];
  private readonly extents: Float64Array;
  /** The roots' boxes and shapes: part of the model (its control nets), not a tessellation. */
  private readonly rootBoxes: Float64Array;
  private readonly modelBox: Float64Array;
  private readonly rootFlat: Uint8Array;
  private readonly rootSplitS: Uint8Array;
  private readonly stack: Float64Array;
  private readonly rootOrder: Int32Array;
  private readonly rootEntries: Float64Array;
  private readonly net = new Float64Array(NET_NUMBERS);
  private readonly childBoxes = new Float64Array(12);
  private readonly shape: NodeShape = { bound: 0, splitS: true };
  private readonly corners = new Float64Array(12);
  private readonly leafHit = new Float64Array(3);
  private readonly newton = createNewtonResult();
  private readonly centre = new Float64Array(3);
  /** Two rectangles (8), then per half: entry, flat, split (6). */
  private readonly halves = new Float64Array(14);
  private readonly cornerPoint = new Float64Array(3);

  constructor(patches: readonly BezierPatch[], options: DirectOptions) {
    this.tolerance = requirePositive('direct tolerance', options.tolerance);
    if (patches.length === 0) throw new TessInputError('direct ray tracing needs at least one patch');
    this.patches = patches;
    this.extents = Float64Array.from(patches, patchExtent);
    this.rootBoxes = new Float64Array(patches.length * 6);
    this.rootFlat = new Uint8Array(patches.length);
    this.rootSplitS = new Uint8Array(patches.length);
    patches.forEach((patch, p) => {
      measureNode(patch, 0, 1, 0, 1, this.net, this.rootBoxes, p * 6, this.shape);
      this.rootFlat[p] = this.shape.bound <= this.tolerance ? 1 : 0;
      this.rootSplitS[p] = this.shape.splitS ? 1 : 0;
    });
    this.modelBox = unionOfBoxes(this.rootBoxes, patches.length);
    this.rootOrder = new Int32Array(patches.length);
    this.rootEntries = new Float64Array(patches.length);
    this.stack = new Float64Array((MAX_RAY_SUBDIVISION_DEPTH + 4) * ENTRY);
  }

  intersect(ray: Ray, hit: RayHit, dMax = Infinity): boolean {
    clearRayHit(hit);
    this.hitFromNewton = false;
    const c = this.counters;
    c.rays++;
    let best = dMax;
    c.boxTests++;
    if (rayBoxEntry(ray, this.modelBox, 0, 0, best) === Infinity) return false;
    // The patches whose boxes the ray enters, nearest first (a hidden patch is then skipped).
    let count = 0;
    const order = this.rootOrder,
      entries = this.rootEntries;
    for (let p = 0; p < this.patches.length; p++) {
      c.boxTests++;
      const entry = rayBoxEntry(ray, this.rootBoxes, p * 6, 0, best);
      if (entry === Infinity) continue;
      let k = count++;
      while (k > 0 && entries[k - 1]! > entry) {
        order[k] = order[k - 1]!;
        entries[k] = entries[k - 1]!;
        k--;
      }
      order[k] = p;
      entries[k] = entry;
    }
    for (let k = 0; k < count; k++) {
      if (entries[k]! >= best) break;
      const found = this.intersectPatch(order[k]!, ray, entries[k]!, best, hit);
      if (found < best) best = found;
    }
    if (!hit.hit) return false;
    patchNormal(this.patches[hit.patch]!, hit.s, hit.t, hit.normal, this.extents[hit.patch]!);
    c.hits++;
    return true;
  }

  retainedBytes(): number {
    return this.rootBoxes.byteLength + this.rootFlat.byteLength + this.rootSplitS.byteLength;
  }

  retainedNodes(): number {
    return 0;
  }

  retainedTriangles(): number {
    return 0;
  }

  /** Depth-first over one patch's rectangles; returns the nearest distance found (or `best`). */
  private intersectPatch(p: number, ray: Ray, rootEntry: number, best: number, hit: RayHit): number {
    const c = this.counters;
    const patch = this.patches[p]!;
    const st = this.stack;
    let top = 0;
    st[0] = 0;
    st[1] = 1;
    st[2] = 0;
    st[3] = 1;
    st[4] = 0;
    st[5] = rootEntry;
    st[6] = this.rootFlat[p]!;
    st[7] = this.rootSplitS[p]!;
    top = 1;
    while (top > 0) {
      top--;
      const o = top * ENTRY;
      const s0 = st[o]!,
        s1 = st[o + 1]!,
        t0 = st[o + 2]!,
        t1 = st[o + 3]!;
      const depth = st[o + 4]!;
      if (st[o + 5]! >= best) continue;
      const flat = st[o + 6] === 1;
      if (flat || depth >= MAX_RAY_SUBDIVISION_DEPTH) {
        if (!flat) c.depthCapHits++;
        const found = this.solveLeaf(p, patch, ray, s0, s1, t0, t1, best, hit);
        if (found < best) best = found;
        continue;
      }
      // Split; measure both halves, push the nearer last (on top).
      const h = this.halves;
      if (st[o + 7] === 1) {
        const sm = 0.5 * (s0 + s1);
        h[0] = s0;
        h[1] = sm;
        h[2] = t0;
        h[3] = t1;
        h[4] = sm;
        h[5] = s1;
        h[6] = t0;
        h[7] = t1;
      } else {
        const tm = 0.5 * (t0 + t1);
        h[0] = s0;
        h[1] = s1;
        h[2] = t0;
        h[3] = tm;
        h[4] = s0;
        h[5] = s1;
        h[6] = tm;
        h[7] = t1;
      }
      for (let half = 0; half < 2; half++) {
        const r = half * 4;
        measureNode(patch, h[r]!, h[r + 1]!, h[r + 2]!, h[r + 3]!, this.net, this.childBoxes, half * 6, this.shape);
        c.nodesBuilt++;
        c.boxTests++;
        h[8 + half * 3] = rayBoxEntry(ray, this.childBoxes, half * 6, 0, best);
        h[9 + half * 3] = this.shape.bound <= this.tolerance ? 1 : 0;
        h[10 + half * 3] = this.shape.splitS ? 1 : 0;
      }
      const nearFirst = h[8]! <= h[11]! ? 0 : 1;
      for (const half of nearFirst === 0 ? HALVES_FAR_THEN_NEAR_0 : HALVES_FAR_THEN_NEAR_1) {
        const entry = h[8 + half * 3]!;
        if (entry === Infinity) continue;
        const q = top * ENTRY,
          r = half * 4;
        st[q] = h[r]!;
        st[q + 1] = h[r + 1]!;
        st[q + 2] = h[r + 2]!;
        st[q + 3] = h[r + 3]!;
        st[q + 4] = depth + 1;
        st[q + 5] = entry;
        st[q + 6] = h[9 + half * 3]!;
        st[q + 7] = h[10 + half * 3]!;
        top++;
      }
    }
    return best;
  }

  private cornerInto(patch: BezierPatch, s: number, t: number, offset: number): void {
    const x = evaluatePatch(patch, s, t, this.cornerPoint);
    this.corners[offset] = x[0]!;
    this.corners[offset + 1] = x[1]!;
    this.corners[offset + 2] = x[2]!;
  }

  /** The leaf's triangles for a first guess, then Newton; writes a nearer hit into `hit` and returns its distance. */
  private solveLeaf(
    p: number,
    patch: BezierPatch,
    ray: Ray,
    s0: number,
    s1: number,
    t0: number,
    t1: number,
    best: number,
    hit: RayHit,
  ): number {
    const c = this.counters;
    const k = this.corners;
    this.cornerInto(patch, s0, t0, 0);
    this.cornerInto(patch, s1, t0, 3);
    this.cornerInto(patch, s0, t1, 6);
    this.cornerInto(patch, s1, t1, 9);
    c.triangleTests += rayLeafTriangles(ray, k, 0, 0, Infinity, this.leafHit);
    const triangleHit = this.leafHit[0]! !== Infinity;
    let s: number, t: number, d: number;
    if (triangleHit) {
      s = s0 + this.leafHit[1]! * (s1 - s0);
      t = t0 + this.leafHit[2]! * (t1 - t0);
      d = this.leafHit[0]!;
    } else {
      s = 0.5 * (s0 + s1);
      t = 0.5 * (t0 + t1);
      const x = evaluatePatch(patch, s, t, this.centre);
      const dd = ray.dx * ray.dx + ray.dy * ray.dy + ray.dz * ray.dz;
      d = ((x[0]! - ray.ox) * ray.dx + (x[1]! - ray.oy) * ray.dy + (x[2]! - ray.oz) * ray.dz) / dd;
    }
    const n = newtonOnPatch(patch, ray, s, t, d, this.extents[p]!, this.newton);
    c.newtonSteps += n.steps;
    if (n.converged) {
      if (n.distance >= best) return best;
      this.hitFromNewton = true;
      setHit(hit, p, n.distance, Math.min(1, Math.max(0, n.s)), Math.min(1, Math.max(0, n.t)));
      return n.distance;
    }
    if (!triangleHit || d >= best) return best;
    c.newtonFallbacks++;
    this.hitFromNewton = false;
    setHit(hit, p, d, s, t);
    return d;
  }
}

function setHit(hit: RayHit, patch: number, distance: number, s: number, t: number): void {
  hit.hit = true;
  hit.patch = patch;
  hit.distance = distance;
  hit.s = s;
  hit.t = t;
}
