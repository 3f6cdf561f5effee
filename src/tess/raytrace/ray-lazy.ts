/**
 * Ray tracing strategy 2, lazy evaluation: at first each patch is only its root node, the box of its
 * control net. A ray that enters an unexpanded node's box splits that node's (s, t) rectangle in
 * two (ray-patch-nodes.ts: the children's nets and boxes); a node whose net is flat within the
 * tolerance becomes a leaf of two triangles. Every node is kept, so the next ray that comes by
 * walks the tree built so far: the tree grows only where rays go.
 *
 * Memory limit (option nodeBudget): before a split would take the live nodes over the budget, the
 * least recently entered subtrees are collapsed back into unexpanded nodes (their descendants are
 * freed) until a quarter of the budget is free again. A node the current ray has entered is never
 * evicted, so one ray that needs more than the budget may overrun it (reported as budgetOverruns
 * and peakNodes). Hard size cap: maxNodes slots (default MAX_LAZY_NODES); at the cap a node stops splitting and
 * answers with its two corner triangles (counted in sizeCapHits).
 *
 * Storage, per node slot (struct of typed arrays, grown by doubling): its rectangle, its box, the
 * corners of a leaf, its first child (children come in adjacent pairs) or UNEXPANDED / LEAF, its
 * patch (−1 for a free slot), depth, split direction and the stamp of the last ray that entered it.
 */
import { patchExtent, patchNormal, type BezierPatch } from '../patches/bezier-patch.ts';
import { TessInputError, requireIntegerIn, requirePositive } from '../core/errors.ts';
import {
  type Ray,
  type RayCounters,
  type RayHit,
  type RayTracer,
  MIN_NODE_BUDGET,
  clearRayHit,
  createRayCounters,
  rayBoxEntry,
} from './ray.ts';
import {
  MAX_RAY_SUBDIVISION_DEPTH,
  NET_NUMBERS,
  type NodeShape,
  copyNetCorners,
  measureNode,
  rayLeafTriangles,
  unionOfBoxes,
} from './ray-patch-nodes.ts';

export const MAX_LAZY_NODES = 1 << 21;

const UNEXPANDED = -1;
const LEAF = -2;

/** Bytes one live node takes: rectangle 4 + box 6 + corners 12 doubles, child/patch/stamp int32, depth and split bytes. */
export const LAZY_NODE_BYTES = (4 + 6 + 12) * 8 + 3 * 4 + 2;

export interface LazyOptions {
  /** Flatness tolerance in world units (certified, see ray-patch-nodes.ts). */
  tolerance: number;
  /** Most live nodes to keep; omit for no limit (up to maxNodes). */
  nodeBudget?: number;
  /** Hard size cap on node slots; default MAX_LAZY_NODES. */
  maxNodes?: number;
}

/** What the figure draws of the tree: its frontier (leaves and unexpanded nodes), 6 numbers each. */
export interface LazyFrontier {
  /** patch, s0, s1, t0, t1, kind (1 leaf, 0 unexpanded) per node. */
  rects: Float32Array;
  count: number;
}

export class LazyTracer implements RayTracer {
  readonly strategy = 'lazy' as const;
  readonly counters: RayCounters = createRayCounters();
  readonly tolerance: number;
  readonly nodeBudget: number;
  readonly maxNodes: number;
  /** Rays whose own path needed more nodes than the budget (nothing older was left to evict). */
  budgetOverruns = 0;
  peakNodes = 0;

  private readonly patches: readonly BezierPatch[];
  private readonly extents: Float64Array;
  private readonly modelBox: Float64Array;
  private capacity = 0;
  private used = 0;
  private liveNodes = 0;
  private liveLeaves = 0;
  private rects = new Float64Array(0);
  private boxes = new Float64Array(0);
  private corners = new Float64Array(0);
  private child = new Int32Array(0);
  private patchOf = new Int32Array(0);
  private stamp = new Uint32Array(0);
  private depth = new Uint8Array(0);
  private splitS = new Uint8Array(0);
  private freePairs = new Int32Array(64);
  private freeCount = 0;
  private rayStamp = 0;
  private readonly net = new Float64Array(NET_NUMBERS);
  private readonly shape: NodeShape = { bound: 0, splitS: true };
  private readonly leafHit = new Float64Array(3);
  private readonly stack: Int32Array;
  private readonly stackEntry: Float64Array;
  private readonly freeStack = new Int32Array(MAX_RAY_SUBDIVISION_DEPTH * 2 + 4);
  private candidates = new Int32Array(0);

  constructor(patches: readonly BezierPatch[], options: LazyOptions) {
    this.tolerance = requirePositive('lazy tolerance', options.tolerance);
    this.maxNodes = requireIntegerIn(
      'lazy maxNodes',
      options.maxNodes ?? MAX_LAZY_NODES,
      patches.length + 2,
      MAX_LAZY_NODES,
    );
    this.nodeBudget =
      options.nodeBudget === undefined
        ? this.maxNodes
        : requireIntegerIn(
            'node budget',
            options.nodeBudget,
            Math.max(MIN_NODE_BUDGET, patches.length * 2),
            this.maxNodes,
          );
    if (patches.length === 0) throw new TessInputError('lazy ray tracing needs at least one patch');
    this.patches = patches;
    this.extents = Float64Array.from(patches, patchExtent);
    this.grow(Math.min(this.maxNodes, Math.max(1024, patches.length * 4)));
    // The roots: slots 0 .. P−1, never freed.
    for (let p = 0; p < patches.length; p++) this.makeNode(this.used++, p, 0, 1, 0, 1, 0);
    this.stack = new Int32Array(patches.length + MAX_RAY_SUBDIVISION_DEPTH * 2 + 4);
    this.stackEntry = new Float64Array(this.stack.length);
    this.peakNodes = this.liveNodes;
    this.modelBox = unionOfBoxes(this.boxes, patches.length);
  }

  intersect(ray: Ray, hit: RayHit, dMax = Infinity): boolean {
    clearRayHit(hit);
    const c = this.counters;
    c.rays++;
    const stampNow = ++this.rayStamp;
    const { stack, stackEntry } = this;
    let best = dMax,
      bestNode = -1,
      bestFs = 0,
      bestFt = 0;
    let top = 0;
    // One test against the whole model's box spares the per-patch tests for rays that miss it all.
    c.boxTests++;
    if (rayBoxEntry(ray, this.modelBox, 0, 0, best) === Infinity) return false;
    for (let p = 0; p < this.patches.length; p++) {
      c.boxTests++;
      const d = rayBoxEntry(ray, this.boxes, p * 6, 0, best);
      if (d === Infinity) continue;
      // Insertion by entry distance, nearest on top: a patch hidden behind a nearer hit is then
      // skipped instead of split.
      let k = top++;
      while (k > 0 && stackEntry[k - 1]! < d) {
        stack[k] = stack[k - 1]!;
        stackEntry[k] = stackEntry[k - 1]!;
        k--;
      }
      stack[k] = p;
      stackEntry[k] = d;
    }
    while (top > 0) {
      top--;
      const node = stack[top]!;
      if (stackEntry[top]! >= best) continue;
      this.stamp[node] = stampNow;
      if (this.child[node] === UNEXPANDED) this.expand(node);
      const first = this.child[node]!;
      if (first === LEAF) {
        c.triangleTests += rayLeafTriangles(ray, this.corners, node * 12, 0, best, this.leafHit);
        if (this.leafHit[0]! < best) {
          best = this.leafHit[0]!;
          bestNode = node;
          bestFs = this.leafHit[1]!;
          bestFt = this.leafHit[2]!;
        }
        continue;
      }
      c.boxTests += 2;
      const da = rayBoxEntry(ray, this.boxes, first * 6, 0, best);
      const db = rayBoxEntry(ray, this.boxes, (first + 1) * 6, 0, best);
      // The nearer child on top.
      if (da <= db) {
        if (db !== Infinity) {
          stack[top] = first + 1;
          stackEntry[top++] = db;
        }
        if (da !== Infinity) {
          stack[top] = first;
          stackEntry[top++] = da;
        }
      } else {
        if (da !== Infinity) {
          stack[top] = first;
          stackEntry[top++] = da;
        }
        stack[top] = first + 1;
        stackEntry[top++] = db;
      }
    }
    this.peakNodes = Math.max(this.peakNodes, this.liveNodes);
    if (bestNode < 0) return false;
    const r = bestNode * 4;
    const patch = this.patchOf[bestNode]!;
    hit.hit = true;
    hit.distance = best;
    hit.patch = patch;
    hit.s = this.rects[r]! + bestFs * (this.rects[r + 1]! - this.rects[r]!);
    hit.t = this.rects[r + 2]! + bestFt * (this.rects[r + 3]! - this.rects[r + 2]!);
    patchNormal(this.patches[patch]!, hit.s, hit.t, hit.normal, this.extents[patch]!);
    c.hits++;
    return true;
  }

  retainedBytes(): number {
    return this.liveNodes * LAZY_NODE_BYTES;
  }

  retainedNodes(): number {
    return this.liveNodes;
  }

  retainedTriangles(): number {
    return this.liveLeaves * 2;
  }

  /** The tree's frontier: every leaf and unexpanded node, which together tile each patch's (s, t) square. */
  frontier(): LazyFrontier {
    let count = 0;
    for (let n = 0; n < this.used; n++) if (this.patchOf[n]! >= 0 && this.child[n]! < 0) count++;
    const rects = new Float32Array(count * 6);
    let k = 0;
    for (let n = 0; n < this.used; n++) {
      if (!(this.patchOf[n]! >= 0 && this.child[n]! < 0)) continue;
      rects[k++] = this.patchOf[n]!;
      for (let a = 0; a < 4; a++) rects[k++] = this.rects[n * 4 + a]!;
      rects[k++] = this.child[n] === LEAF ? 1 : 0;
    }
    return { rects, count };
  }

  /** Splits an unexpanded node in two (evicting old subtrees first when over the budget). */
  private expand(node: number): void {
    if (this.liveNodes + 2 > this.nodeBudget) this.evict(node);
    const first = this.allocatePair();
    const p = this.patchOf[node]!;
    const r = node * 4;
    const s0 = this.rects[r]!,
      s1 = this.rects[r + 1]!,
      t0 = this.rects[r + 2]!,
      t1 = this.rects[r + 3]!;
    const d = this.depth[node]! + 1;
    if (first < 0) {
      // Size cap: this node answers with its own two triangles from now on.
      this.counters.sizeCapHits++;
      this.makeLeaf(node, false);
      return;
    }
    if (this.splitS[node]) {
      const sm = 0.5 * (s0 + s1);
      this.makeNode(first, p, s0, sm, t0, t1, d);
      this.makeNode(first + 1, p, sm, s1, t0, t1, d);
    } else {
      const tm = 0.5 * (t0 + t1);
      this.makeNode(first, p, s0, s1, t0, tm, d);
      this.makeNode(first + 1, p, s0, s1, tm, t1, d);
    }
    this.child[node] = first;
  }

  /** A new node: its net, box and flatness; a leaf (two triangles) when flat or at the depth cap. */
  private makeNode(n: number, p: number, s0: number, s1: number, t0: number, t1: number, depth: number): void {
    const patch = this.patches[p]!;
    measureNode(patch, s0, s1, t0, t1, this.net, this.boxes, n * 6, this.shape);
    const r = n * 4;
    this.rects[r] = s0;
    this.rects[r + 1] = s1;
    this.rects[r + 2] = t0;
    this.rects[r + 3] = t1;
    this.patchOf[n] = p;
    this.depth[n] = depth;
    this.splitS[n] = this.shape.splitS ? 1 : 0;
    this.stamp[n] = this.rayStamp;
    this.child[n] = UNEXPANDED;
    this.liveNodes++;
    this.counters.nodesBuilt++;
    const atCap = depth >= MAX_RAY_SUBDIVISION_DEPTH;
    if (this.shape.bound <= this.tolerance || atCap) {
      if (atCap && this.shape.bound > this.tolerance) this.counters.depthCapHits++;
      this.makeLeaf(n, true);
    }
  }

  /** Turns node n into a leaf of two triangles on its net's corners; `measured`: this.net is n's net already. */
  private makeLeaf(n: number, measured: boolean): void {
    const r = n * 4;
    const patch = this.patches[this.patchOf[n]!]!;
    if (!measured) {
      measureNode(
        patch,
        this.rects[r]!,
        this.rects[r + 1]!,
        this.rects[r + 2]!,
        this.rects[r + 3]!,
        this.net,
        this.boxes,
        n * 6,
        this.shape,
      );
    }
    copyNetCorners(this.net, patch.degreeS, patch.degreeT, this.corners, n * 12);
    this.child[n] = LEAF;
    this.liveLeaves++;
    this.counters.trianglesBuilt += 2;
  }

  /** Two adjacent free slots (reused or new), or −1 at the size cap. */
  private allocatePair(): number {
    if (this.freeCount > 0) return this.freePairs[--this.freeCount]!;
    if (this.used + 2 > this.capacity) {
      if (this.capacity >= this.maxNodes) return -1;
      this.grow(Math.min(this.maxNodes, this.capacity * 2));
      if (this.used + 2 > this.capacity) return -1;
    }
    const first = this.used;
    this.used += 2;
    return first;
  }

  /**
   * Collapses the least recently entered expanded nodes (never one the current ray entered, so
   * never an ancestor of `keep`) until a quarter of the budget is free.
   */
  private evict(keep: number): void {
    const target = Math.floor(this.nodeBudget * 0.75);
    const now = this.rayStamp;
    if (this.candidates.length < this.used) this.candidates = new Int32Array(this.capacity);
    let count = 0;
    for (let n = 0; n < this.used; n++) {
      if (this.patchOf[n]! >= 0 && this.child[n]! >= 0 && this.stamp[n]! < now && n !== keep)
        this.candidates[count++] = n;
    }
    const { stamp, depth } = this;
    // Oldest first; among equals the shallower, which frees a whole subtree at once.
    const order = this.candidates;
    order.subarray(0, count).sort((a, b) => stamp[a]! - stamp[b]! || depth[a]! - depth[b]! || a - b);
    for (let k = 0; k < count && this.liveNodes > target; k++) {
      const n = order[k]!;
      if (this.patchOf[n]! >= 0 && this.child[n]! >= 0) this.collapse(n);
    }
    if (this.liveNodes + 2 > this.nodeBudget) this.budgetOverruns++;
  }

  /** Frees every descendant of n; n becomes unexpanded again (its box stays). */
  private collapse(n: number): void {
    const stack = this.freeStack;
    let top = 0;
    stack[top++] = this.child[n]!;
    this.child[n] = UNEXPANDED;
    while (top > 0) {
      const first = stack[--top]!;
      for (let k = first; k < first + 2; k++) {
        const c = this.child[k]!;
        if (c >= 0) stack[top++] = c;
        else if (c === LEAF) this.liveLeaves--;
        this.patchOf[k] = -1;
        this.child[k] = UNEXPANDED;
      }
      this.liveNodes -= 2;
      this.counters.nodesEvicted += 2;
      if (this.freeCount === this.freePairs.length) {
        const bigger = new Int32Array(this.freePairs.length * 2);
        bigger.set(this.freePairs);
        this.freePairs = bigger;
      }
      this.freePairs[this.freeCount++] = first;
    }
  }

  private grow(capacity: number): void {
    const copy = <T extends Float64Array | Int32Array | Uint32Array | Uint8Array>(
      old: T,
      make: (n: number) => T,
      per: number,
    ): T => {
      const next = make(capacity * per);
      next.set(old);
      return next;
    };
    this.rects = copy(this.rects, (n) => new Float64Array(n), 4);
    this.boxes = copy(this.boxes, (n) => new Float64Array(n), 6);
    this.corners = copy(this.corners, (n) => new Float64Array(n), 12);
    this.child = copy(this.child, (n) => new Int32Array(n), 1);
    this.patchOf = copy(this.patchOf, (n) => new Int32Array(n), 1);
    this.stamp = copy(this.stamp, (n) => new Uint32Array(n), 1);
    this.depth = copy(this.depth, (n) => new Uint8Array(n), 1);
    this.splitS = copy(this.splitS, (n) => new Uint8Array(n), 1);
    this.capacity = capacity;
  }
}
