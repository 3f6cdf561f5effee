/**
 * Tilings of a patch of the plane, for the first lesson: the three regular tilings (which cover
 * the plane with no gaps and no overlaps), and two that fail (octagons leave gaps; enlarged
 * hexagons overlap). Tiles are convex polygons as flat [x0, y0, x1, y1, ...] arrays.
 */
export type TilingKind = 'triangles' | 'squares' | 'hexagons' | 'gaps' | 'overlaps';

export interface Tiling {
  kind: TilingKind;
  tiles: Float64Array[];
  /** The square [-half, half]^2 the tiling is meant to cover. */
  half: number;
}

function regularPolygon(cx: number, cy: number, radius: number, sides: number, rotation: number): Float64Array {
  const out = new Float64Array(sides * 2);
  for (let i = 0; i < sides; i++) {
    const a = rotation + (i * 2 * Math.PI) / sides;
    out[i * 2] = cx + radius * Math.cos(a);
    out[i * 2 + 1] = cy + radius * Math.sin(a);
  }
  return out;
}

/** Tiles overlapping [-half, half]^2 with edge length `edge`. */
export function makeTiling(kind: TilingKind, half = 1, edge = 0.5): Tiling {
  const tiles: Float64Array[] = [];
  const reach = half + 2 * edge;
  if (kind === 'squares') {
    for (let y = -reach; y < reach; y += edge)
      for (let x = -reach; x < reach; x += edge)
        tiles.push(Float64Array.of(x, y, x + edge, y, x + edge, y + edge, x, y + edge));
  } else if (kind === 'triangles') {
    const h = (edge * Math.sqrt(3)) / 2;
    for (let row = Math.floor(-reach / h); row * h < reach; row++) {
      const y = row * h;
      const shift = (row & 1) * (edge / 2);
      for (let x = -reach - shift; x < reach; x += edge) {
        tiles.push(Float64Array.of(x, y, x + edge, y, x + edge / 2, y + h));
        tiles.push(Float64Array.of(x + edge, y, x + 1.5 * edge, y + h, x + edge / 2, y + h));
      }
    }
  } else if (kind === 'hexagons' || kind === 'overlaps') {
    // Pointy-top hexagons; 'overlaps' draws each one 18% too large on the same centres.
    const r = kind === 'overlaps' ? edge * 1.18 : edge;
    const w = Math.sqrt(3) * edge;
    const v = 1.5 * edge;
    for (let row = Math.floor(-reach / v); row * v < reach; row++) {
      for (let x = -reach + (row & 1) * (w / 2); x < reach; x += w)
        tiles.push(regularPolygon(x, row * v, r, 6, Math.PI / 6));
    }
  } else {
    // Regular octagons edge to edge: the square holes between them are gaps. The pitch divides the
    // square exactly (centres on a lattice through 0), so the measured share is the true one.
    const pitch = (2 * half) / Math.max(1, Math.round((2 * half) / (edge * (1 + Math.SQRT2))));
    const octagonEdge = pitch / (1 + Math.SQRT2);
    const r = octagonEdge / (2 * Math.sin(Math.PI / 8));
    const first = -Math.ceil(reach / pitch) * pitch;
    for (let y = first; y < reach; y += pitch)
      for (let x = first; x < reach; x += pitch) tiles.push(regularPolygon(x, y, r, 8, Math.PI / 8));
  }
  return { kind, tiles, half };
}

function insideConvex(poly: Float64Array, x: number, y: number): boolean {
  const n = poly.length / 2;
  let sign = 0;
  for (let i = 0; i < n; i++) {
    const ax = poly[i * 2]!;
    const ay = poly[i * 2 + 1]!;
    const bx = poly[((i + 1) % n) * 2]!;
    const by = poly[((i + 1) % n) * 2 + 1]!;
    const cross = (bx - ax) * (y - ay) - (by - ay) * (x - ax);
    if (Math.abs(cross) < 1e-12) continue; // on an edge: count as inside, edges are shared
    const s = Math.sign(cross);
    if (sign === 0) sign = s;
    else if (s !== sign) return false;
  }
  return true;
}

export interface TilingCoverage {
  /** Fraction of the square covered by no tile. */
  gapFraction: number;
  /** Fraction of the square covered by two or more tiles. */
  overlapFraction: number;
  samples: number;
}

/**
 * Measures gaps and overlaps by sampling an n×n grid of cell centres in the square. Edges are
 * shared by two tiles, so points exactly on an edge are avoided by the half-cell offset.
 */
export function measureCoverage(tiling: Tiling, n = 120): TilingCoverage {
  let gaps = 0;
  let overlaps = 0;
  const { half } = tiling;
  for (let j = 0; j < n; j++) {
    const y = -half + ((j + 0.5) * 2 * half) / n + 1e-7;
    for (let i = 0; i < n; i++) {
      const x = -half + ((i + 0.5) * 2 * half) / n + 1.3e-7;
      let count = 0;
      for (const tile of tiling.tiles) if (insideConvex(tile, x, y) && ++count > 1) break;
      if (count === 0) gaps++;
      else if (count > 1) overlaps++;
    }
  }
  return { gapFraction: gaps / (n * n), overlapFraction: overlaps / (n * n), samples: n * n };
}
