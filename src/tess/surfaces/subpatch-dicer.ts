/**
 * Mixed-mode dicing (mixed-tessellate.ts): every subpatch becomes a K × K grid written straight into
 * preallocated output, and only the border cells that meet finer neighbours are stitched.
 *
 * Why it stays crack-free: subpatches are cells of a k-d split at snapped midpoints, so along any
 * subpatch edge the neighbours are either one subpatch whose edge contains it, or several whose edges
 * partition it, each a dyadic sub-interval. A finer neighbour therefore always has a corner at the
 * edge's midpoint; halving while the midpoint is a corner lists the neighbours' edges, and their
 * dice points contain this edge's own (K equal steps of a dyadic interval refine those of every
 * dyadic interval containing it; snapParam rounds both to the same float). Shared points get one
 * vertex id, through two hash tables: subpatch corners by (patch, s, t), edge segments by
 * (patch, line, from, to), each segment owning its K − 1 inner vertices. Across shared patch borders
 * every corner is also entered in the neighbour patch (u → 1 − u where it runs the other way), so a
 * coarse side finds the fine side's segments there too; its vertices there are its own, with
 * positions from the canonical border curve (patch-borders.ts), bit-identical with the neighbour's.
 *
 * A stitched cell is triangulated as in leaf-mesher.ts (ears, or a centre fan under a certified
 * bound). Grid positions come from each subpatch's own control net, with the uniform dicer's
 * Bernstein tables (uniform-tessellate.ts). Triangles whose corners coincide (poles) are dropped.
 */
import {
  type BezierPatch,
  MAX_PATCH_DEGREE,
  evaluatePatch,
  evaluatePatchPointAndNormal,
  patchExtent,
} from '../patches/bezier-patch.ts';
import type { Mesh } from '../core/mesh.ts';
import {
  type CanonicalBorders,
  type PatchBorder,
  canonicalBorders,
  canonicalCurvePoint,
  findSharedBorders,
} from '../patches/patch-borders.ts';
import { CellRing, LeafList, type StitchStyle, diceParam, snapParam } from './leaf-mesher.ts';
import { MAX_SURFACE_DEPTH } from './adaptive-tessellate.ts';
import { writeGridVertices } from './uniform-tessellate.ts';

const SNAP = 2 ** 44;
const TWO_32 = 2 ** 32;

function mix(h: number, u: number): number {
  const v = u * SNAP;
  h = Math.imul(h ^ (v | 0), 0x85ebca6b);
  h = Math.imul(h ^ ((v / TWO_32) | 0), 0xc2b2ae35);
  return h ^ (h >>> 15);
}

/**
 * Open-addressing hash table from (integer tag, three snapped parameters) to a vertex id. A slot is
 * five numbers side by side (tag, x, y, z, id), so a probe touches one or two cache lines.
 */
class ParamTable {
  private slots = new Float64Array(0);
  private mask = 0;
  private size = 0;

  /** Empties the table for about `expected` keys, keeping its memory when that is enough. */
  reset(expected: number): void {
    let capacity = 64;
    while (capacity < expected * 2) capacity *= 2;
    this.size = 0;
    if (this.slots.length >= capacity * 5) this.slots.fill(-1);
    else this.allocate(capacity);
  }

  bytes(): number {
    return this.slots.byteLength;
  }

  private allocate(capacity: number): void {
    this.slots = new Float64Array(capacity * 5).fill(-1);
    this.mask = capacity - 1;
  }

  /** The offset of the slot holding the key, or of the empty slot where it would go. */
  private slot(tag: number, x: number, y: number, z: number): number {
    // Snapped parameters are integers times 2^-44: hash both 32-bit halves of each.
    const h = mix(mix(mix(Math.imul(tag + 1, 0x9e3779b1), x), y), z);
    const { slots, mask } = this;
    for (let i = h & mask; ; i = (i + 1) & mask) {
      const o = i * 5,
        tg = slots[o]!;
      if (tg === -1) return o;
      if (tg === tag && slots[o + 1] === x && slots[o + 2] === y && slots[o + 3] === z) return o;
    }
  }

  /** The key's id, or −1. */
  get(tag: number, x: number, y: number, z: number): number {
    const o = this.slot(tag, x, y, z);
    return this.slots[o] === -1 ? -1 : this.slots[o + 4]!;
  }

  /** The key's id; when absent, stores `id` for it and returns that. */
  addIfAbsent(tag: number, x: number, y: number, z: number, id: number): number {
    const o = this.slot(tag, x, y, z);
    const slots = this.slots;
    if (slots[o] !== -1) return slots[o + 4]!;
    slots[o] = tag;
    slots[o + 1] = x;
    slots[o + 2] = y;
    slots[o + 3] = z;
    slots[o + 4] = id;
    if (++this.size * 2 > this.mask) this.rehash();
    return id;
  }

  private rehash(): void {
    const old = this.slots;
    this.allocate((this.mask + 1) * 2);
    this.size = 0;
    for (let o = 0; o < old.length; o += 5)
      if (old[o] !== -1) this.addIfAbsent(old[o]!, old[o + 1]!, old[o + 2]!, old[o + 3]!, old[o + 4]!);
  }
}

/** A growable typed array (amortised doubling; the final size is copied out once, if at all). */
class Growable<T extends Float64Array | Uint32Array> {
  length = 0;
  constructor(
    public data: T,
    private readonly make: (n: number) => T,
  ) {}
  reserve(extra: number): void {
    if (this.length + extra <= this.data.length) return;
    const grown = this.make(Math.max(this.data.length * 2, this.length + extra));
    grown.set(this.data);
    this.data = grown;
  }
}

const growF64 = (n: number): Growable<Float64Array> => new Growable(new Float64Array(n), (m) => new Float64Array(m));
const growU32 = (n: number): Growable<Uint32Array> => new Growable(new Uint32Array(n), (m) => new Uint32Array(m));

let partnersFor: readonly BezierPatch[] = [];
let partnersCache: Partner[][] = [];

/**
 * Per patch and edge (ring order), the neighbours' borders it is shared with; kept for the last
 * model (patches are immutable: canonicalBorders caches on them too), which is re-diced often.
 */
function partnersOf(patches: readonly BezierPatch[]): Partner[][] {
  if (patches.length === partnersFor.length && patches.every((patch, p) => patch === partnersFor[p]))
    return partnersCache;
  const slot = (b: PatchBorder): number => (b === 't0' ? 0 : b === 's1' ? 1 : b === 't1' ? 2 : 3);
  const byPatch: (Partner & { own: PatchBorder })[][] = patches.map(() => []);
  for (const sb of findSharedBorders(patches)) {
    byPatch[sb.patchA]!.push({ patch: sb.patchB, border: sb.borderB, opposite: sb.opposite, own: sb.borderA });
    byPatch[sb.patchB]!.push({ patch: sb.patchA, border: sb.borderA, opposite: sb.opposite, own: sb.borderB });
  }
  const partners: Partner[][] = [];
  for (let p = 0; p < patches.length; p++)
    for (let e = 0; e < 4; e++) partners.push(byPatch[p]!.filter((x) => slot(x.own) === e));
  partnersFor = patches.slice();
  partnersCache = partners;
  return partners;
}

/** The dicer's work arrays, kept between calls: a call's own allocations are its output. */
class DicerWork {
  readonly corners = new ParamTable();
  readonly segments = new ParamTable();
  readonly vs = growF64(64);
  readonly vt = growF64(64);
  readonly vp = growU32(128);
  readonly resolvedU = growF64(1024);
  readonly resolvedId = growU32(1024);
  gridIds = new Uint32Array(0);
  cornerIds = new Uint32Array(0);
  stitched = new Int32Array(0);
  written = new Uint8Array(0);

  /** Empties it for S subpatches of G grid points. */
  reset(S: number, G: number, recorded: number): void {
    this.corners.reset(4 * S);
    this.segments.reset(4 * S);
    for (const list of [this.vs, this.vt, this.vp, this.resolvedU, this.resolvedId]) list.length = 0;
    this.vs.reserve(recorded);
    this.vt.reserve(recorded);
    this.vp.reserve(2 * recorded);
    if (this.gridIds.length < G * S) this.gridIds = new Uint32Array(G * S);
    if (this.cornerIds.length < 4 * S) this.cornerIds = new Uint32Array(4 * S);
    if (this.stitched.length < 8 * S) this.stitched = new Int32Array(8 * S);
    this.stitched.fill(-1, 0, 8 * S);
  }

  /** Bytes held, to drop a work set too large to keep. */
  bytes(): number {
    const lists = [this.vs, this.vt, this.vp, this.resolvedU, this.resolvedId];
    let total = this.corners.bytes() + this.segments.bytes() + this.written.byteLength;
    for (const list of lists) total += list.data.byteLength;
    return total + this.gridIds.byteLength + this.cornerIds.byteLength + this.stitched.byteLength;
  }

  /** A cleared mask of n vertices. */
  writtenMask(n: number): Uint8Array {
    if (this.written.length < n) this.written = new Uint8Array(n);
    else this.written.fill(0, 0, n);
    return this.written;
  }
}

/** Taken while a call dices (null then, so a nested call makes its own); dropped when huge. */
let spareWork: DicerWork | null = null;
const MAX_SPARE_BYTES = 16 << 20;

// Subpatch edges in ring order: bottom (t = t0), right (s = s1), top (t = t1), left (s = s0).
// Lines: 0 = an h-line (key t, runs along s), 1 = a v-line (key s, runs along t).
const EDGE_LINE = [0, 1, 0, 1] as const;
// The corners (s0, t0), (s1, t0), (s1, t1), (s0, t1) that each edge runs from and to, along s or t.
const EDGE_FROM = [0, 1, 3, 0] as const;
const EDGE_TO = [1, 2, 2, 3] as const;

const point = new Float64Array(3);
const normal = new Float64Array(3);
const cellParams = new Float64Array(2);

interface Partner {
  patch: number;
  border: PatchBorder;
  opposite: boolean;
}

/**
 * Dices every subpatch into K × K cells and stitches them crack-free (module comment). Subpatch k's
 * control net is in `nets` from netOffsets[k] on.
 */
export function diceSubpatches(
  patches: readonly BezierPatch[],
  subpatches: LeafList,
  nets: Float64Array,
  netOffsets: Int32Array,
  K: number,
  stitch: boolean,
  stitchStyle: StitchStyle,
): Mesh {
  const work = spareWork ?? new DicerWork();
  spareWork = null;
  const dicer = new SubpatchDicer(patches, subpatches, K, stitch, work);
  for (let k = 0; k < subpatches.count; k++) dicer.addCorners(k);
  if (stitch) dicer.addPartnerCorners();
  for (let k = 0; k < subpatches.count; k++) dicer.numberGrid(k);
  dicer.allocate(stitchStyle);
  for (let k = 0; k < subpatches.count; k++) dicer.evaluateGrid(k, nets, netOffsets[k]!);
  dicer.evaluateTheRest();
  for (let k = 0; k < subpatches.count; k++) dicer.triangulate(k, stitchStyle);
  if (work.bytes() <= MAX_SPARE_BYTES) spareWork = work;
  return dicer.mesh();
}

/**
 * The passes of diceSubpatches, one subpatch per call (small methods, so that each is optimised on
 * its own rather than one long function running in the interpreter).
 */
class SubpatchDicer {
  private readonly S: number;
  private readonly L: Float64Array;
  private readonly G: number;
  private readonly corners: ParamTable;
  private readonly segments: ParamTable;
  /** Corners and edge points as made: s, t, and (patch, id) pairs; read for those no grid writes. */
  private readonly vs: Growable<Float64Array>;
  private readonly vt: Growable<Float64Array>;
  private readonly vp: Growable<Uint32Array>;
  private vertexCount = 0;
  private readonly gridIds: Uint32Array;
  /** Each subpatch's four corner ids, (s0, t0), (s1, t0), (s1, t1), (s0, t1): no hash look-up twice. */
  private readonly cornerIds: Uint32Array;
  /** Per subpatch edge: [from, to) of its point list in resolvedU/resolvedId, or −1 if not stitched. */
  private readonly stitched: Int32Array;
  private readonly resolvedU: Growable<Float64Array>;
  private readonly resolvedId: Growable<Uint32Array>;
  private readonly intervals = growF64(64);
  private readonly sa: Float64Array;
  private readonly tb: Float64Array;
  private readonly edgeIds: Uint32Array;
  private readonly ringCell: Uint8Array;
  private ringCells = 0;
  private extrasTotal = 0;
  private readonly extents: number[];
  private readonly borders: CanonicalBorders[];
  private readonly collapsed: Record<PatchBorder, boolean>[];
  /** Per patch, a scratch net of its degree that each of its subpatches' nets is copied into. */
  private readonly netOfDegree: BezierPatch[];
  // Output, sized once the grid is numbered.
  private capacity = 0;
  private positions = new Float32Array(0);
  private normals = new Float32Array(0);
  private params = new Float32Array(0);
  private patchIds = new Uint32Array(0);
  private written: Uint8Array = new Uint8Array(0);
  private indices = new Uint32Array(0);
  private triangleCount = 0;
  private readonly gridPositions: Float32Array;
  private readonly gridNormals: Float32Array;
  private readonly ring = new CellRing();
  private cellPatch: BezierPatch;
  /** Per stitched edge of the current subpatch: where own dice point i sits in its point list. */
  private readonly at: Int32Array;

  constructor(
    private readonly patches: readonly BezierPatch[],
    subpatches: LeafList,
    private readonly K: number,
    private readonly stitch: boolean,
    private readonly work: DicerWork,
  ) {
    this.S = subpatches.count;
    this.L = subpatches.data;
    this.G = (K + 1) * (K + 1);
    // Corners and edge points: about 2K + 2 per subpatch (each is shared by two or more).
    work.reset(this.S, this.G, (2 * K + 2) * this.S + 64);
    ({ corners: this.corners, segments: this.segments, vs: this.vs, vt: this.vt, vp: this.vp } = work);
    ({ resolvedU: this.resolvedU, resolvedId: this.resolvedId } = work);
    ({ gridIds: this.gridIds, cornerIds: this.cornerIds, stitched: this.stitched } = work);
    this.sa = new Float64Array(K + 1);
    this.tb = new Float64Array(K + 1);
    this.edgeIds = new Uint32Array(K + 1);
    this.ringCell = new Uint8Array(K * K);
    this.extents = patches.map((patch) => patchExtent(patch));
    this.borders = patches.map((patch) => canonicalBorders(patch));
    this.collapsed = this.borders.map((b) => b.collapsed);
    this.gridPositions = new Float32Array(this.G * 3);
    this.gridNormals = new Float32Array(this.G * 3);
    this.cellPatch = patches[0]!;
    const byDegree = new Map<number, BezierPatch>();
    this.netOfDegree = patches.map(({ degreeS, degreeT }) => {
      const key = degreeS * (MAX_PATCH_DEGREE + 1) + degreeT;
      let net = byDegree.get(key);
      if (!net)
        byDegree.set(key, (net = { degreeS, degreeT, points: new Float64Array((degreeS + 1) * (degreeT + 1) * 3) }));
      return net;
    });
    this.at = new Int32Array(4 * (K + 1));
  }

  /** A new vertex at (s, t) of patch p, recorded in case no subpatch grid writes it. */
  private addVertex(p: number, s: number, t: number): number {
    const { vs, vt, vp } = this;
    vs.reserve(1);
    vt.reserve(1);
    vp.reserve(2);
    const r = vs.length++;
    vt.length++;
    vp.length += 2;
    vs.data[r] = s;
    vt.data[r] = t;
    vp.data[r * 2] = p;
    vp.data[r * 2 + 1] = this.vertexCount;
    return this.vertexCount++;
  }

  private corner(p: number, s: number, t: number): number {
    const id = this.corners.addIfAbsent(p, s, t, 0, this.vertexCount);
    if (id === this.vertexCount) this.addVertex(p, s, t);
    return id;
  }

  private dice(k: number): void {
    const o = k * 5;
    for (let a = 0; a <= this.K; a++) {
      this.sa[a] = diceParam(this.L[o + 1]!, this.L[o + 2]!, a, this.K);
      this.tb[a] = diceParam(this.L[o + 3]!, this.L[o + 4]!, a, this.K);
    }
  }

  /** 1. The subpatch's corners get their ids. */
  addCorners(k: number): void {
    const L = this.L,
      o = k * 5;
    const p = L[o]!,
      s0 = L[o + 1]!,
      s1 = L[o + 2]!,
      t0 = L[o + 3]!,
      t1 = L[o + 4]!;
    const ids = this.cornerIds;
    ids[k * 4] = this.corner(p, s0, t0);
    ids[k * 4 + 1] = this.corner(p, s1, t0);
    ids[k * 4 + 2] = this.corner(p, s1, t1);
    ids[k * 4 + 3] = this.corner(p, s0, t1);
  }

  /** 1b. Every corner on a shared patch border is also entered on the neighbour's border. */
  addPartnerCorners(): void {
    const partners = partnersOf(this.patches);
    const mapInto = (x: Partner, u: number): void => {
      const v = x.opposite ? 1 - u : u;
      if (x.border === 't0' || x.border === 't1') this.corner(x.patch, v, x.border === 't0' ? 0 : 1);
      else this.corner(x.patch, x.border === 's0' ? 0 : 1, v);
    };
    const L = this.L;
    for (let k = 0; k < this.S; k++) {
      const o = k * 5;
      const p = L[o]!,
        s0 = L[o + 1]!,
        s1 = L[o + 2]!,
        t0 = L[o + 3]!,
        t1 = L[o + 4]!;
      for (let e = 0; e < 4; e++) {
        if (!(e === 0 ? t0 === 0 : e === 1 ? s1 === 1 : e === 2 ? t1 === 1 : s0 === 0)) continue;
        for (const x of partners[p * 4 + e]!) {
          mapInto(x, e === 0 || e === 2 ? s0 : t0);
          mapInto(x, e === 0 || e === 2 ? s1 : t1);
        }
      }
    }
  }

  /** Splits [lo, hi] on a line while its midpoint is a corner: the neighbours' edges along it. */
  private halve(p: number, line: number, key: number, lo: number, hi: number, depth: number): void {
    if (depth < MAX_SURFACE_DEPTH) {
      const m = snapParam((lo + hi) / 2);
      if ((line === 0 ? this.corners.get(p, m, key, 0) : this.corners.get(p, key, m, 0)) >= 0) {
        this.halve(p, line, key, lo, m, depth + 1);
        this.halve(p, line, key, m, hi, depth + 1);
        return;
      }
    }
    const iv = this.intervals;
    iv.reserve(2);
    iv.data[iv.length++] = lo;
    iv.data[iv.length++] = hi;
  }

  private cornerId(p: number, line: number, key: number, u: number): number {
    const id = line === 0 ? this.corners.get(p, u, key, 0) : this.corners.get(p, key, u, 0);
    if (id < 0) throw new Error(`internal: no vertex at a segment end (patch ${p}, line ${key}, at ${u})`);
    return id;
  }

  /** The first of the segment's K − 1 inner vertex ids (consecutive), made on first use. */
  private segment(p: number, line: number, key: number, lo: number, hi: number): number {
    const first = this.segments.addIfAbsent(p * 2 + line, key, lo, hi, this.vertexCount);
    if (first === this.vertexCount)
      for (let i = 1; i < this.K; i++) {
        const u = diceParam(lo, hi, i, this.K);
        if (line === 0) this.addVertex(p, u, key);
        else this.addVertex(p, key, u);
      }
    return first;
  }

  /** 2. Vertex ids of the subpatch's grid; the full point lists of its stitched edges. */
  numberGrid(k: number): void {
    const { K, L, gridIds, intervals, edgeIds, ringCell, resolvedU, resolvedId } = this;
    const o = k * 5;
    const p = L[o]!,
      s0 = L[o + 1]!,
      s1 = L[o + 2]!,
      t0 = L[o + 3]!,
      t1 = L[o + 4]!;
    this.dice(k);
    const g = k * this.G;
    let hasRing = false;
    for (let e = 0; e < 4; e++) {
      const line = EDGE_LINE[e]!;
      const key = e === 0 ? t0 : e === 1 ? s1 : e === 2 ? t1 : s0;
      const lo = line === 0 ? s0 : t0,
        hi = line === 0 ? s1 : t1;
      const own = line === 0 ? this.sa : this.tb;
      intervals.length = 0;
      if (this.stitch) this.halve(p, line, key, lo, hi, 0);
      else {
        intervals.data[0] = lo;
        intervals.data[1] = hi;
        intervals.length = 2;
      }
      if (intervals.length === 2) {
        const first = this.segment(p, line, key, lo, hi);
        edgeIds[0] = this.cornerIds[k * 4 + EDGE_FROM[e]!]!;
        for (let i = 1; i < K; i++) edgeIds[i] = first + i - 1;
        edgeIds[K] = this.cornerIds[k * 4 + EDGE_TO[e]!]!;
      } else {
        // Finer neighbours: every point on the edge, in order; own dice points picked out of them.
        const from = resolvedU.length;
        for (let q = 0; q < intervals.length; q += 2) {
          const a = intervals.data[q]!,
            b = intervals.data[q + 1]!;
          const first = this.segment(p, line, key, a, b);
          resolvedU.reserve(K);
          resolvedId.reserve(K);
          resolvedU.data[resolvedU.length++] = a;
          resolvedId.data[resolvedId.length++] =
            q === 0 ? this.cornerIds[k * 4 + EDGE_FROM[e]!]! : this.cornerId(p, line, key, a);
          for (let i = 1; i < K; i++) {
            resolvedU.data[resolvedU.length++] = diceParam(a, b, i, K);
            resolvedId.data[resolvedId.length++] = first + i - 1;
          }
        }
        resolvedU.reserve(1);
        resolvedId.reserve(1);
        resolvedU.data[resolvedU.length++] = hi;
        resolvedId.data[resolvedId.length++] = this.cornerIds[k * 4 + EDGE_TO[e]!]!;
        this.stitched[k * 8 + e * 2] = from;
        this.stitched[k * 8 + e * 2 + 1] = resolvedU.length;
        let c = from;
        for (let a = 0; a <= K; a++) {
          const previous = c;
          while (c < resolvedU.length && resolvedU.data[c]! < own[a]!) c++;
          if (resolvedU.data[c] !== own[a]) throw new Error('internal: a dice point is missing on a finer edge');
          edgeIds[a] = resolvedId.data[c]!;
          if (a > 0 && c - previous > 1) {
            // Cell a − 1 along this edge has c − previous − 1 of the neighbours' points on it.
            this.extrasTotal += c - previous - 1;
            const cell = e === 0 ? a - 1 : e === 1 ? (a - 1) * K + K - 1 : e === 2 ? (K - 1) * K + a - 1 : (a - 1) * K;
            if (!ringCell[cell]) {
              ringCell[cell] = 1;
              this.ringCells++;
              hasRing = true;
            }
          }
        }
      }
      // Into the grid: bottom row b = 0, right column a = K, top row b = K, left column a = 0.
      for (let i = 0; i <= K; i++) {
        const cell = e === 0 ? i : e === 1 ? i * (K + 1) + K : e === 2 ? K * (K + 1) + i : i * (K + 1);
        gridIds[g + cell] = edgeIds[i]!;
      }
    }
    if (hasRing) ringCell.fill(0);
    // Inner grid vertices: private, consecutive, evaluated with the grid.
    const inner = this.vertexCount;
    this.vertexCount += (K - 1) * (K - 1);
    for (let b = 1; b < K; b++)
      for (let a = 1; a < K; a++) gridIds[g + b * (K + 1) + a] = inner + (b - 1) * (K - 1) + (a - 1);
  }

  /** Output arrays: exact for the vertices so far plus one centre per stitched cell for fans. */
  allocate(stitchStyle: StitchStyle): void {
    const fans = stitchStyle === 'centre-fan' ? this.ringCells : 0;
    this.capacity = this.vertexCount + fans;
    this.positions = new Float32Array(this.capacity * 3);
    this.normals = new Float32Array(this.capacity * 3);
    this.params = new Float32Array(this.capacity * 2);
    this.patchIds = new Uint32Array(this.capacity);
    this.written = this.work.writtenMask(this.vertexCount);
    // A stitched cell with x extra points makes at most x + 4 triangles instead of 2.
    this.indices = new Uint32Array(this.S * this.K * this.K * 6 + 3 * (this.extrasTotal + 2 * this.ringCells));
  }

  /** 3. Positions and normals of the subpatch's grid, from its own control net. */
  evaluateGrid(k: number, nets: Float64Array, netOffset: number): void {
    const { K, L, gridIds, written, positions, normals, params, patchIds, gridPositions, gridNormals, sa, tb } = this;
    const o = k * 5;
    const p = L[o]!,
      s0 = L[o + 1]!,
      s1 = L[o + 2]!,
      t0 = L[o + 3]!,
      t1 = L[o + 4]!;
    this.dice(k);
    const g = k * this.G;
    // A border row or column every point of which a neighbour's grid already wrote is not evaluated.
    let bottomDone = true,
      topDone = true,
      leftDone = true,
      rightDone = true;
    for (let i = 0; i <= K; i++) {
      bottomDone &&= written[gridIds[g + i]!] === 1;
      topDone &&= written[gridIds[g + K * (K + 1) + i]!] === 1;
      leftDone &&= written[gridIds[g + i * (K + 1)]!] === 1;
      rightDone &&= written[gridIds[g + i * (K + 1) + K]!] === 1;
    }
    const rowFrom = bottomDone ? 1 : 0,
      rowTo = topDone ? K - 1 : K;
    // A copy into a reused net of the patch's degree: cheaper than a view per subpatch.
    const net = this.netOfDegree[p]!;
    const points = net.points;
    for (let q = 0; q < points.length; q++) points[q] = nets[netOffset + q]!;
    writeGridVertices(
      net,
      K,
      K,
      gridPositions,
      gridNormals,
      0,
      rowFrom,
      rowTo,
      leftDone ? 1 : 0,
      rightDone ? K - 1 : K,
    );
    // Inner vertices are this subpatch's own, numbered row by row (numberGrid): copied without checks.
    let id = gridIds[g + K + 2]!;
    patchIds.fill(p, id, id + (K - 1) * (K - 1));
    for (let b = 1; b < K; b++) {
      const t = tb[b]!;
      for (let a = 1; a < K; a++, id++) {
        const go = (b * (K + 1) + a) * 3,
          vo = id * 3;
        positions[vo] = gridPositions[go]!;
        positions[vo + 1] = gridPositions[go + 1]!;
        positions[vo + 2] = gridPositions[go + 2]!;
        normals[vo] = gridNormals[go]!;
        normals[vo + 1] = gridNormals[go + 1]!;
        normals[vo + 2] = gridNormals[go + 2]!;
        params[id * 2] = sa[a]!;
        params[id * 2 + 1] = t;
      }
    }
    // The border: shared with neighbours, so written by whichever grid comes first.
    const onPatchBorder = s0 === 0 || s1 === 1 || t0 === 0 || t1 === 1;
    const borders = this.borders[p]!;
    for (let b = rowFrom; b <= rowTo; b++) {
      const step = b === 0 || b === K ? 1 : K;
      for (let a = 0; a <= K; a += step) {
        const id = gridIds[g + b * (K + 1) + a]!;
        if (written[id]) continue;
        written[id] = 1;
        const go = (b * (K + 1) + a) * 3,
          vo = id * 3;
        positions[vo] = gridPositions[go]!;
        positions[vo + 1] = gridPositions[go + 1]!;
        positions[vo + 2] = gridPositions[go + 2]!;
        normals[vo] = gridNormals[go]!;
        normals[vo + 1] = gridNormals[go + 1]!;
        normals[vo + 2] = gridNormals[go + 2]!;
        if (onPatchBorder) writeBorderPosition(borders, sa[a]!, tb[b]!, positions, vo);
        params[id * 2] = sa[a]!;
        params[id * 2 + 1] = tb[b]!;
        patchIds[id] = p;
      }
    }
  }

  /** 3b. The vertices no grid made (a neighbour patch's points on a shared border), one by one. */
  evaluateTheRest(): void {
    const { vs, vt, vp, written } = this;
    for (let r = 0; r < vs.length; r++) {
      const id = vp.data[r * 2 + 1]!;
      if (!written[id]) this.writeVertex(id, vp.data[r * 2]!, vs.data[r]!, vt.data[r]!);
    }
  }

  /** Position, normal, (s, t) and patch of vertex `id`, evaluated on its own (borders canonical). */
  private writeVertex(id: number, p: number, s: number, t: number): void {
    const patch = this.patches[p]!;
    evaluatePatchPointAndNormal(patch, s, t, point, normal, this.extents[p]!);
    const o = id * 3;
    this.positions[o] = point[0]!;
    this.positions[o + 1] = point[1]!;
    this.positions[o + 2] = point[2]!;
    this.normals[o] = normal[0]!;
    this.normals[o + 1] = normal[1]!;
    this.normals[o + 2] = normal[2]!;
    writeBorderPosition(this.borders[p]!, s, t, this.positions, o);
    this.params[id * 2] = s;
    this.params[id * 2 + 1] = t;
    this.patchIds[id] = p;
  }

  private samePosition(a: number, b: number): boolean {
    const P = this.positions;
    return P[a * 3] === P[b * 3] && P[a * 3 + 1] === P[b * 3 + 1] && P[a * 3 + 2] === P[b * 3 + 2];
  }

  /** A triangle, unless two of its corners coincide (at a pole). */
  private readonly triangle = (a: number, b: number, c: number): void => {
    if (this.samePosition(a, b) || this.samePosition(b, c) || this.samePosition(c, a)) return;
    this.indices[this.triangleCount++] = a;
    this.indices[this.triangleCount++] = b;
    this.indices[this.triangleCount++] = c;
  };

  /** Ears are chosen by how far the surface lies from each candidate diagonal's midpoint. */
  private readonly diagonalDeviation = (a: number, b: number): number => {
    const ring = this.ring;
    ring.paramsAt((ring.s[a]! + ring.s[b]!) / 2, (ring.t[a]! + ring.t[b]!) / 2, cellParams);
    evaluatePatch(this.cellPatch, cellParams[0]!, cellParams[1]!, point);
    const ia = ring.ids[a]! * 3,
      ib = ring.ids[b]! * 3;
    let d2 = 0;
    for (let c = 0; c < 3; c++) d2 += (point[c]! - (this.positions[ia + c]! + this.positions[ib + c]!) / 2) ** 2;
    return d2;
  };

  private addCentre(p: number, s: number, t: number): number {
    if (this.vertexCount === this.capacity) {
      // Only ears that found no clippable vertex get here: rare, so growth is rare.
      this.capacity = Math.max(16, this.capacity * 2);
      const grow = <T extends Float32Array | Uint32Array>(a: T, b: T): T => (b.set(a), b);
      this.positions = grow(this.positions, new Float32Array(this.capacity * 3));
      this.normals = grow(this.normals, new Float32Array(this.capacity * 3));
      this.params = grow(this.params, new Float32Array(this.capacity * 2));
      this.patchIds = grow(this.patchIds, new Uint32Array(this.capacity));
    }
    this.writeVertex(this.vertexCount, p, s, t);
    return this.vertexCount++;
  }

  /** 4. The subpatch's triangles: two per plain cell, written in place; stitched cells by ring. */
  triangulate(k: number, stitchStyle: StitchStyle): void {
    const { K, L, gridIds, stitched, collapsed } = this;
    const o = k * 5;
    const p = L[o]!,
      s0 = L[o + 1]!,
      s1 = L[o + 2]!,
      t0 = L[o + 3]!,
      t1 = L[o + 4]!;
    const g = k * this.G;
    const c = collapsed[p]!;
    const nearPole = (t0 === 0 && c.t0) || (t1 === 1 && c.t1) || (s0 === 0 && c.s0) || (s1 === 1 && c.s1);
    const anyStitched =
      stitched[k * 8]! >= 0 || stitched[k * 8 + 2]! >= 0 || stitched[k * 8 + 4]! >= 0 || stitched[k * 8 + 6]! >= 0;
    if (!anyStitched && !nearPole) {
      const indices = this.indices;
      let n = this.triangleCount;
      for (let b = 0; b < K; b++) {
        let v00 = g + b * (K + 1);
        for (let a = 0; a < K; a++, v00++) {
          const i00 = gridIds[v00]!,
            i10 = gridIds[v00 + 1]!,
            i01 = gridIds[v00 + K + 1]!,
            i11 = gridIds[v00 + K + 2]!;
          indices[n++] = i00;
          indices[n++] = i10;
          indices[n++] = i11;
          indices[n++] = i00;
          indices[n++] = i11;
          indices[n++] = i01;
        }
      }
      this.triangleCount = n;
      return;
    }
    this.triangulateStitched(k, p, stitchStyle, nearPole);
  }

  /** Cells with the neighbours' points on their edges go by ring; away from a pole, plain cells are written in place. */
  private triangulateStitched(k: number, p: number, stitchStyle: StitchStyle, nearPole: boolean): void {
    const { K, gridIds, stitched, at, sa, tb, ring, triangle } = this;
    const U = this.resolvedU.data,
      ID = this.resolvedId.data;
    const g = k * this.G;
    this.dice(k);
    for (let e = 0; e < 4; e++) {
      const from = stitched[k * 8 + e * 2]!;
      if (from < 0) continue;
      const own = EDGE_LINE[e] === 0 ? sa : tb;
      let c = from;
      for (let i = 0; i <= K; i++) {
        while (U[c]! < own[i]!) c++;
        at[e * (K + 1) + i] = c;
      }
    }
    /** How many of the neighbours' points lie on edge e inside the cell at position i along it. */
    const extrasOn = (e: number, i: number): number =>
      stitched[k * 8 + e * 2]! < 0 ? 0 : at[e * (K + 1) + i + 1]! - at[e * (K + 1) + i]! - 1;
    for (let b = 0; b < K; b++) {
      for (let a = 0; a < K; a++) {
        const v00 = gridIds[g + b * (K + 1) + a]!,
          v10 = gridIds[g + b * (K + 1) + a + 1]!;
        const v01 = gridIds[g + (b + 1) * (K + 1) + a]!,
          v11 = gridIds[g + (b + 1) * (K + 1) + a + 1]!;
        const bottom = b === 0 ? extrasOn(0, a) : 0,
          right = a === K - 1 ? extrasOn(1, b) : 0,
          top = b === K - 1 ? extrasOn(2, a) : 0,
          left = a === 0 ? extrasOn(3, b) : 0;
        if (bottom + right + top + left === 0 && !nearPole) {
          const n = this.triangleCount;
          const indices = this.indices;
          indices[n] = v00;
          indices[n + 1] = v10;
          indices[n + 2] = v11;
          indices[n + 3] = v00;
          indices[n + 4] = v11;
          indices[n + 5] = v01;
          this.triangleCount = n + 6;
          continue;
        }
        if (bottom + right + top + left === 0) {
          triangle(v00, v10, v11);
          triangle(v00, v11, v01);
          continue;
        }
        const cs0 = sa[a]!,
          cs1 = sa[a + 1]!,
          ct0 = tb[b]!,
          ct1 = tb[b + 1]!;
        // Boundary polygon, counter-clockwise in (s, t): bottom →, right ↑, top ←, left ↓.
        ring.start(cs0, cs1, ct0, ct1);
        ring.add(v00, cs0, ct0);
        for (let q = at[a]! + 1; q <= at[a]! + bottom; q++) ring.add(ID[q]!, U[q]!, ct0);
        ring.add(v10, cs1, ct0);
        for (let r = at[K + 1 + b]! + 1, q = r; q < r + right; q++) ring.add(ID[q]!, cs1, U[q]!);
        ring.add(v11, cs1, ct1);
        for (let r = at[2 * (K + 1) + a + 1]! - 1, q = r; q > r - top; q--) ring.add(ID[q]!, U[q]!, ct1);
        ring.add(v01, cs0, ct1);
        for (let r = at[3 * (K + 1) + b + 1]! - 1, q = r; q > r - left; q--) ring.add(ID[q]!, cs0, U[q]!);
        if (stitchStyle === 'ears') {
          this.cellPatch = this.patches[p]!;
          ring.clipEars(triangle, this.diagonalDeviation);
          if (ring.n === 0) continue;
        }
        const centre = this.addCentre(p, snapParam((cs0 + cs1) / 2), snapParam((ct0 + ct1) / 2));
        const { ids, n: count } = ring;
        for (let q = 0; q < count; q++) triangle(centre, ids[q]!, ids[(q + 1) % count]!);
      }
    }
  }

  mesh(): Mesh {
    // The arrays are sized from counts, so little is unused: a view unless over an eighth is, not a copy.
    const exact = <T extends Float32Array | Uint32Array>(a: T, length: number): T =>
      a.length === length
        ? a
        : a.length - length <= length / 8
          ? (a.subarray(0, length) as T)
          : (a.slice(0, length) as T);
    const v = this.vertexCount;
    return {
      positions: exact(this.positions, v * 3),
      normals: exact(this.normals, v * 3),
      params: exact(this.params, v * 2),
      patchIds: exact(this.patchIds, v),
      indices: exact(this.indices, this.triangleCount),
    };
  }
}

/** On a patch border, the canonical border curve's point (as borderPoint in patch-borders.ts) at offset o. */
function writeBorderPosition(cb: CanonicalBorders, s: number, t: number, out: Float32Array, o: number): void {
  const border: PatchBorder | null = s === 0 ? 's0' : s === 1 ? 's1' : t === 0 ? 't0' : t === 1 ? 't1' : null;
  if (border === null) return;
  const u = border === 's0' || border === 's1' ? t : s;
  canonicalCurvePoint(cb.points[border], cb.reversed[border] ? 1 - u : u, out, o);
}
