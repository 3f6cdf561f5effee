/**
 * The bounding volume hierarchy of pre-tessellation (ray-pretessellated.ts), built top down
 * without sorting.
 *
 * A node of SAH_MIN_TRIANGLES or more bins its triangles' centres (the centres of their boxes)
 * into SAH_BINS slabs across the widest axis of its box, and a sweep prices each plane between
 * slabs by the surface area heuristic: left area × left count + right area × right count, the
 * expected work of a ray that enters the node. Only about SAH_SAMPLES evenly spaced triangles of a
 * large node are binned: the plane's price needs no more. A smaller node is cut at the middle of
 * its box: on the teapot, pricing planes below SAH_MIN_TRIANGLES saved under 1 % of the traced
 * boxes and triangles, and binning had become a quarter of the build. The node's box, not its
 * centres' box, spans the bins: half the comparisons per triangle, for slightly wider bins. One
 * in-place partition splits the node and gives each child its box in the same pass, reading each
 * triangle once, when it takes its side (the partition was half the build, the box pass the other).
 * A plane compares centres against a threshold: a centre on the wrong side of a bin edge by a
 * rounding makes a slightly different tree, never a wrong one, since boxes are taken from what
 * lands on each side.
 * Down to BVH_LEAF_TRIANGLES per leaf, or MAX_BVH_DEPTH levels (a depth cap, reported).
 * Flattened depth first: an inner node's first child is the next node, the second is stored.
 *
 * The hot loops are small functions of their own so that V8 optimises each once, with stable type
 * feedback, instead of re-entering one large function's loops on stack replacement.
 */
import type { Mesh } from '../core/mesh.ts';

export const BVH_LEAF_TRIANGLES = 8;
export const MAX_BVH_DEPTH = 48;
/** Planes tried per node: bins across the widest axis of the node's box. */
export const SAH_BINS = 16;
/** Nodes with fewer triangles are cut at the middle of their box instead. */
export const SAH_MIN_TRIANGLES = 1024;
/** A large node bins every k-th of its triangles, k = ⌊count / SAH_SAMPLES⌋, to price its planes. */
export const SAH_SAMPLES = 64;

export interface Bvh {
  /** 6 numbers per node: x0 y0 z0 x1 y1 z1. */
  boxes: Float64Array;
  /** Leaf: index of its first triangle in `order`; inner node: index of its second child. */
  firstOrSecond: Int32Array;
  /** Triangles in a leaf; 0 marks an inner node. */
  counts: Int32Array;
  /** Triangle ids (into mesh.indices / 3), grouped by leaf. */
  order: Uint32Array;
  nodeCount: number;
  depth: number;
  /** Leaves made larger than BVH_LEAF_TRIANGLES because MAX_BVH_DEPTH was reached. */
  depthCapHits: number;
}

/**
 * Per slot of `order`, kept in step with it so that every pass reads memory in order: the slot's
 * triangle's box as (x0, y0, z0, −x1, −y1, −z1), so that one `<` keeps either end. Float32 holds
 * the corners exactly (the mesh is float32). A triangle's "centre" below is twice its box's centre,
 * x0 + x1 = data[0] − data[3] per axis: the same order, and nothing more to store or move. Boxes
 * elsewhere in the build are kept in the same (min, −max) form.
 */
const SLOT = 6;

/** The slots of every triangle, in id order; their box, (min, −max), goes into box[0..5]. */
function triangleSlots(mesh: Mesh, box: Float64Array): Float32Array {
  const { positions, indices } = mesh;
  const triangles = indices.length / 3;
  const data = new Float32Array(triangles * SLOT);
  let x0 = Infinity,
    y0 = Infinity,
    z0 = Infinity,
    x1 = Infinity,
    y1 = Infinity,
    z1 = Infinity;
  for (let f = 0; f < triangles; f++) {
    const a = indices[f * 3]! * 3,
      b = indices[f * 3 + 1]! * 3,
      c = indices[f * 3 + 2]! * 3;
    const ax = positions[a]!,
      ay = positions[a + 1]!,
      az = positions[a + 2]!,
      bx = positions[b]!,
      by = positions[b + 1]!,
      bz = positions[b + 2]!,
      cx = positions[c]!,
      cy = positions[c + 1]!,
      cz = positions[c + 2]!;
    const minX = ax < bx ? (ax < cx ? ax : cx) : bx < cx ? bx : cx,
      minY = ay < by ? (ay < cy ? ay : cy) : by < cy ? by : cy,
      minZ = az < bz ? (az < cz ? az : cz) : bz < cz ? bz : cz,
      maxX = -(ax > bx ? (ax > cx ? ax : cx) : bx > cx ? bx : cx),
      maxY = -(ay > by ? (ay > cy ? ay : cy) : by > cy ? by : cy),
      maxZ = -(az > bz ? (az > cz ? az : cz) : bz > cz ? bz : cz);
    const d = f * SLOT;
    data[d] = minX;
    data[d + 1] = minY;
    data[d + 2] = minZ;
    data[d + 3] = maxX;
    data[d + 4] = maxY;
    data[d + 5] = maxZ;
    if (minX < x0) x0 = minX;
    if (minY < y0) y0 = minY;
    if (minZ < z0) z0 = minZ;
    if (maxX < x1) x1 = maxX;
    if (maxY < y1) y1 = maxY;
    if (maxZ < z1) z1 = maxZ;
  }
  box[0] = x0;
  box[1] = y0;
  box[2] = z0;
  box[3] = x1;
  box[4] = y1;
  box[5] = z1;
  return data;
}

/** The bin of a centre: centres map to [0, binCount] and the largest folds into the last bin. */
function binOf(centre: number, lo: number, scale: number, lastBin: number): number {
  const bin = ((centre - lo) * scale) | 0;
  return bin > lastBin ? lastBin : bin;
}

/** Counts and boxes (min, −max) of the bins of slots [first, end) along `axis`. */
function fillBins(
  data: Float32Array,
  first: number,
  end: number,
  axis: number,
  lo: number,
  scale: number,
  binCount: number,
  binCounts: Int32Array,
  bins: Float64Array,
  stride: number,
): void {
  for (let b = 0; b < binCount; b++) binCounts[b] = 0;
  for (let q = 0; q < binCount * 6; q++) bins[q] = Infinity;
  const lastBin = binCount - 1;
  for (let d = first * SLOT; d < end * SLOT; d += SLOT * stride) {
    const bin = binOf(data[d + axis]! - data[d + 3 + axis]!, lo, scale, lastBin);
    binCounts[bin]!++;
    const q = bin * 6;
    if (data[d]! < bins[q]!) bins[q] = data[d]!;
    if (data[d + 1]! < bins[q + 1]!) bins[q + 1] = data[d + 1]!;
    if (data[d + 2]! < bins[q + 2]!) bins[q + 2] = data[d + 2]!;
    if (data[d + 3]! < bins[q + 3]!) bins[q + 3] = data[d + 3]!;
    if (data[d + 4]! < bins[q + 4]!) bins[q + 4] = data[d + 4]!;
    if (data[d + 5]! < bins[q + 5]!) bins[q + 5] = data[d + 5]!;
  }
}

/** Half the surface area of a box in (min, −max) form (the SAH needs only ratios). */
function halfArea(x0: number, y0: number, z0: number, x1: number, y1: number, z1: number): number {
  const dx = -x1 - x0,
    dy = -y1 - y0,
    dz = -z1 - z0;
  return dx * dy + dy * dz + dz * dx;
}

/**
 * Running boxes over the bins, (min, −max): from the left, out[(b + 1)·6..] = the box of bins
 * [0, b]; from the right, out[b·6..] = the box of bins [b, binCount). Either way out[p·6..] is
 * one side of plane p.
 */
function runningBoxes(bins: Float64Array, binCount: number, fromLeft: boolean, out: Float64Array): void {
  let x0 = Infinity,
    y0 = Infinity,
    z0 = Infinity,
    x1 = Infinity,
    y1 = Infinity,
    z1 = Infinity;
  for (let k = 0; k < binCount; k++) {
    const bin = fromLeft ? k : binCount - 1 - k;
    const q = bin * 6;
    if (bins[q]! < x0) x0 = bins[q]!;
    if (bins[q + 1]! < y0) y0 = bins[q + 1]!;
    if (bins[q + 2]! < z0) z0 = bins[q + 2]!;
    if (bins[q + 3]! < x1) x1 = bins[q + 3]!;
    if (bins[q + 4]! < y1) y1 = bins[q + 4]!;
    if (bins[q + 5]! < z1) z1 = bins[q + 5]!;
    const o = (fromLeft ? bin + 1 : bin) * 6;
    out[o] = x0;
    out[o + 1] = y0;
    out[o + 2] = z0;
    out[o + 3] = x1;
    out[o + 4] = y1;
    out[o + 5] = z1;
  }
}

/** The cheapest plane p (between bins p − 1 and p, 1 ≤ p < binCount, both sides non-empty). */
function cheapestPlane(
  binCount: number,
  binCounts: Int32Array,
  bins: Float64Array,
  left: Float64Array,
  right: Float64Array,
): number {
  runningBoxes(bins, binCount, true, left);
  runningBoxes(bins, binCount, false, right);
  let count = 0;
  for (let b = 0; b < binCount; b++) count += binCounts[b]!;
  let plane = 0,
    bestCost = Infinity,
    onLeft = 0;
  for (let p = 1; p < binCount; p++) {
    onLeft += binCounts[p - 1]!;
    const onRight = count - onLeft;
    if (onRight === 0 || onLeft === 0) continue;
    const o = p * 6;
    const cost =
      halfArea(left[o]!, left[o + 1]!, left[o + 2]!, left[o + 3]!, left[o + 4]!, left[o + 5]!) * onLeft +
      halfArea(right[o]!, right[o + 1]!, right[o + 2]!, right[o + 3]!, right[o + 4]!, right[o + 5]!) * onRight;
    if (cost < bestCost) {
      bestCost = cost;
      plane = p;
    }
  }
  return plane;
}

/**
 * Partitions slots [first, end) in place, centres below `threshold` first, moving `order` with
 * them (Hoare's scheme: only misplaced pairs swap), and writes each side's box, (min, −max), into
 * out[leftAt..] and out[rightAt..]: every slot is read once, when it takes its final side.
 * Returns the first slot of the right side.
 */
function partitionSlots(
  data: Float32Array,
  order: Uint32Array,
  first: number,
  end: number,
  axis: number,
  threshold: number,
  out: Float64Array,
  leftAt: number,
  rightAt: number,
): number {
  let lx0 = Infinity,
    ly0 = Infinity,
    lz0 = Infinity,
    lx1 = Infinity,
    ly1 = Infinity,
    lz1 = Infinity;
  let rx0 = Infinity,
    ry0 = Infinity,
    rz0 = Infinity,
    rx1 = Infinity,
    ry1 = Infinity,
    rz1 = Infinity;
  let i = first,
    j = end - 1;
  for (;;) {
    for (; i <= j; i++) {
      const d = i * SLOT;
      if (data[d + axis]! - data[d + 3 + axis]! >= threshold) break;
      const ax = data[d]!,
        ay = data[d + 1]!,
        az = data[d + 2]!,
        bx = data[d + 3]!,
        by = data[d + 4]!,
        bz = data[d + 5]!;
      if (ax < lx0) lx0 = ax;
      if (ay < ly0) ly0 = ay;
      if (az < lz0) lz0 = az;
      if (bx < lx1) lx1 = bx;
      if (by < ly1) ly1 = by;
      if (bz < lz1) lz1 = bz;
    }
    for (; i <= j; j--) {
      const d = j * SLOT;
      if (data[d + axis]! - data[d + 3 + axis]! < threshold) break;
      const ax = data[d]!,
        ay = data[d + 1]!,
        az = data[d + 2]!,
        bx = data[d + 3]!,
        by = data[d + 4]!,
        bz = data[d + 5]!;
      if (ax < rx0) rx0 = ax;
      if (ay < ry0) ry0 = ay;
      if (az < rz0) rz0 = az;
      if (bx < rx1) rx1 = bx;
      if (by < ry1) ry1 = by;
      if (bz < rz1) rz1 = bz;
    }
    // Either every slot has its side (i = j + 1), or slot i belongs right and slot j left: swap them.
    if (i > j) break;
    const f = order[i]!;
    order[i] = order[j]!;
    order[j] = f;
    const d = i * SLOT,
      e = j * SLOT;
    const ax = data[e]!,
      ay = data[e + 1]!,
      az = data[e + 2]!,
      bx = data[e + 3]!,
      by = data[e + 4]!,
      bz = data[e + 5]!;
    const cx = data[d]!,
      cy = data[d + 1]!,
      cz = data[d + 2]!,
      ex = data[d + 3]!,
      ey = data[d + 4]!,
      ez = data[d + 5]!;
    data[d] = ax;
    data[d + 1] = ay;
    data[d + 2] = az;
    data[d + 3] = bx;
    data[d + 4] = by;
    data[d + 5] = bz;
    data[e] = cx;
    data[e + 1] = cy;
    data[e + 2] = cz;
    data[e + 3] = ex;
    data[e + 4] = ey;
    data[e + 5] = ez;
    if (ax < lx0) lx0 = ax;
    if (ay < ly0) ly0 = ay;
    if (az < lz0) lz0 = az;
    if (bx < lx1) lx1 = bx;
    if (by < ly1) ly1 = by;
    if (bz < lz1) lz1 = bz;
    if (cx < rx0) rx0 = cx;
    if (cy < ry0) ry0 = cy;
    if (cz < rz0) rz0 = cz;
    if (ex < rx1) rx1 = ex;
    if (ey < ry1) ry1 = ey;
    if (ez < rz1) rz1 = ez;
    i++;
    j--;
  }
  out[leftAt] = lx0;
  out[leftAt + 1] = ly0;
  out[leftAt + 2] = lz0;
  out[leftAt + 3] = lx1;
  out[leftAt + 4] = ly1;
  out[leftAt + 5] = lz1;
  out[rightAt] = rx0;
  out[rightAt + 1] = ry0;
  out[rightAt + 2] = rz0;
  out[rightAt + 3] = rx1;
  out[rightAt + 4] = ry1;
  out[rightAt + 5] = rz1;
  return i;
}

/** The box of the centres of slots [first, end) into out[0..5], (min, −max). */
function centresBox(data: Float32Array, first: number, end: number, out: Float64Array): void {
  for (let e = 0; e < 6; e++) out[e] = Infinity;
  for (let d = first * SLOT; d < end * SLOT; d += SLOT) {
    for (let axis = 0; axis < 3; axis++) {
      const c = data[d + axis]! - data[d + 3 + axis]!;
      if (c < out[axis]!) out[axis] = c;
      if (-c < out[3 + axis]!) out[3 + axis] = -c;
    }
  }
}

/** Builds the BVH over a mesh's triangles (see the module comment). */
export function buildBvh(mesh: Mesh): Bvh {
  const triangles = mesh.indices.length / 3;
  // Pending nodes, depth first (at most one per level and one more): range, depth, the parent whose
  // second child this is (−1 for a first child or the root); and the node's box.
  const stackSize = MAX_BVH_DEPTH + 2;
  const pending = new Int32Array(stackSize * 4);
  const pendingBoxes = new Float64Array(stackSize * 6);
  const data = triangleSlots(mesh, pendingBoxes);
  // Nodes: at most 2 · triangles − 1, usually near 2 · triangles / (leaf size); grown on demand.
  let capacity = Math.max(16, Math.ceil(triangles / 2));
  let boxes = new Float64Array(capacity * 6);
  let firstOrSecond = new Int32Array(capacity);
  let counts = new Int32Array(capacity);
  const order = new Uint32Array(triangles);
  for (let f = 0; f < triangles; f++) order[f] = f;
  const centres = new Float64Array(6);
  const binCounts = new Int32Array(SAH_BINS);
  const bins = new Float64Array(SAH_BINS * 6);
  const leftBoxes = new Float64Array((SAH_BINS + 1) * 6),
    rightBoxes = new Float64Array((SAH_BINS + 1) * 6);
  let nodeCount = 0,
    depthReached = 0,
    depthCapHits = 0,
    top = 0;
  if (triangles > 0) {
    pending[0] = 0;
    pending[1] = triangles;
    pending[2] = 0;
    pending[3] = -1;
    top = 1;
  }
  while (top > 0) {
    top--;
    const first = pending[top * 4]!,
      end = pending[top * 4 + 1]!,
      depth = pending[top * 4 + 2]!,
      parent = pending[top * 4 + 3]!;
    const pb = top * 6;
    const node = nodeCount++;
    if (node === capacity) {
      capacity *= 2;
      const grownBoxes = new Float64Array(capacity * 6),
        grownLinks = new Int32Array(capacity),
        grownCounts = new Int32Array(capacity);
      grownBoxes.set(boxes);
      grownLinks.set(firstOrSecond);
      grownCounts.set(counts);
      boxes = grownBoxes;
      firstOrSecond = grownLinks;
      counts = grownCounts;
    }
    if (parent >= 0) firstOrSecond[parent] = node;
    if (depth > depthReached) depthReached = depth;
    for (let e = 0; e < 3; e++) {
      boxes[node * 6 + e] = pendingBoxes[pb + e]!;
      boxes[node * 6 + 3 + e] = -pendingBoxes[pb + 3 + e]!;
    }
    const count = end - first;
    // Centres are twice the boxes' centres (see SLOT), so the node's box spans them from 2·min to 2·max.
    const ex = 2 * (-pendingBoxes[pb + 3]! - pendingBoxes[pb]!);
    const ey = 2 * (-pendingBoxes[pb + 4]! - pendingBoxes[pb + 1]!);
    const ez = 2 * (-pendingBoxes[pb + 5]! - pendingBoxes[pb + 2]!);
    const axis = ex >= ey && ex >= ez ? 0 : ey >= ez ? 1 : 2;
    const extent = axis === 0 ? ex : axis === 1 ? ey : ez;
    if (count <= BVH_LEAF_TRIANGLES || !(extent > 0) || depth >= MAX_BVH_DEPTH) {
      if (count > BVH_LEAF_TRIANGLES && depth >= MAX_BVH_DEPTH) depthCapHits++;
      firstOrSecond[node] = first;
      counts[node] = count;
      continue;
    }
    counts[node] = 0;
    // A large node takes the cheapest of SAH_BINS planes; a small one is cut at its box's middle,
    // where binning would cost more than the better plane saves.
    const lo = 2 * pendingBoxes[pb + axis]!;
    let binCount = 2,
      plane = 1;
    if (count >= SAH_MIN_TRIANGLES) {
      binCount = SAH_BINS;
      fillBins(
        data,
        first,
        end,
        axis,
        lo,
        binCount / extent,
        binCount,
        binCounts,
        bins,
        Math.max(1, (count / SAH_SAMPLES) | 0),
      );
      plane = cheapestPlane(binCount, binCounts, bins, leftBoxes, rightBoxes);
    }
    // The right child's box goes below the left's on the stack, so the left is built next (node + 1).
    const leftAt = (top + 1) * 6,
      rightAt = top * 6;
    let split = partitionSlots(
      data,
      order,
      first,
      end,
      axis,
      lo + (plane * extent) / binCount,
      pendingBoxes,
      leftAt,
      rightAt,
    );
    if (split === first || split === end) {
      // Every centre on one side of the box's middle (a long triangle widens the box): cut at the
      // middle of the centres instead; centres that cannot be told apart make one leaf.
      centresBox(data, first, end, centres);
      const cx = -centres[3]! - centres[0]!,
        cy = -centres[4]! - centres[1]!,
        cz = -centres[5]! - centres[2]!;
      const centreAxis = cx >= cy && cx >= cz ? 0 : cy >= cz ? 1 : 2;
      const centreExtent = centreAxis === 0 ? cx : centreAxis === 1 ? cy : cz;
      const middle = centres[centreAxis]! + centreExtent / 2;
      split =
        centreExtent > 0
          ? partitionSlots(data, order, first, end, centreAxis, middle, pendingBoxes, leftAt, rightAt)
          : first;
      if (split === first || split === end) {
        firstOrSecond[node] = first;
        counts[node] = count;
        continue;
      }
    }
    pending[top * 4] = split;
    pending[top * 4 + 1] = end;
    pending[top * 4 + 2] = depth + 1;
    pending[top * 4 + 3] = node;
    pending[top * 4 + 4] = first;
    pending[top * 4 + 5] = split;
    pending[top * 4 + 6] = depth + 1;
    pending[top * 4 + 7] = -1;
    top += 2;
  }
  return {
    boxes: boxes.slice(0, nodeCount * 6),
    firstOrSecond: firstOrSecond.slice(0, nodeCount),
    counts: counts.slice(0, nodeCount),
    order,
    nodeCount,
    depth: depthReached,
    depthCapHits,
  };
}
