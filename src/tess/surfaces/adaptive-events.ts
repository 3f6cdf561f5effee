/**
 * Trace events of adaptive surface splitting (adaptive-tessellate.ts), for the lessons that
 * animate it. Kept in their own file so that each event kind's literal appears exactly once in the
 * algorithm file, on the line that emits it (a lesson finds that line in the ?raw source).
 *
 * Order of events for one sub-rectangle: one "visit", then its tests, then one "decision"
 * (preceded by "depth-cap" or "size-cap" when a cap changed the decision). Sub-rectangles are
 * visited breadth first over all patches (level by level), so ids grow with depth.
 */

/** The five test points of the lecture: the midpoints of the 4 edges and the centre. */
export type TestPointName = 's-edge-bottom' | 's-edge-top' | 't-edge-left' | 't-edge-right' | 'centre' | 'whole';
/**
 * s-edge-bottom: edge t = t0 (runs along s); s-edge-top: edge t = t1; t-edge-left: edge s = s0
 * (runs along t); t-edge-right: edge s = s1; centre: the middle, against the diagonal (s0,t0)-(s1,t1)
 * shared by the two triangles; whole: the certified bound, which covers the whole sub-rectangle.
 */
export const TEST_POINT_NAMES: readonly TestPointName[] = [
  's-edge-bottom',
  's-edge-top',
  't-edge-left',
  't-edge-right',
  'centre',
  'whole',
];

export type SurfaceRule = 'midpoint' | 'quarter' | 'angle' | 'ratio' | 'bound';
/** What a test event was judged by: a configured rule, or displacement's own tests (displaced-tessellation.ts). */
export type TestRule = SurfaceRule | 'mipmap' | 'subpixel';
export type SplitDecision = 'split-s' | 'split-t' | 'split-both' | 'accept';

export interface VisitEvent {
  kind: 'visit';
  id: number;
  /** null for a whole patch. */
  parentId: number | null;
  patchIndex: number;
  /** Splits from the whole patch to here (a split in both directions counts once). */
  depth: number;
  s0: number;
  s1: number;
  t0: number;
  t1: number;
}

export interface TestEvent {
  kind: 'test';
  /** The visited sub-rectangle. */
  id: number;
  which: TestPointName;
  rule: TestRule;
  /** Where on the patch the test point is (for 'whole': the centre). */
  s: number;
  t: number;
  /** The surface point x(s, t) (for 'whole' and 'angle': the surface at s, t). */
  surface: [number, number, number];
  /** The approximation's point: the chord's or the diagonal's point at the same fraction. */
  approximation: [number, number, number];
  /** In the tolerance's unit (world or pixels); for angle degrees, for ratio a ratio. */
  distance: number;
  tolerance: number;
  pass: boolean;
}

export interface DecisionEvent {
  kind: 'decision';
  id: number;
  decision: SplitDecision;
  /** Which tests failed: an s-edge, a t-edge, the centre (after the caps). */
  sFailed: boolean;
  tFailed: boolean;
  centreFailed: boolean;
  /** rules: the tests decided; min-depth: forced split; depth-cap / size-cap: a cap stopped a split. */
  reason: 'rules' | 'min-depth' | 'depth-cap' | 'size-cap';
}

export interface DepthCapEvent {
  kind: 'depth-cap';
  id: number;
  depth: number;
  /** What the rules asked for. */
  wanted: SplitDecision;
}

export interface SizeCapEvent {
  kind: 'size-cap';
  id: number;
  leaves: number;
  maxLeaves: number;
}

/**
 * Displacement's mipmap rule on one visited sub-rectangle (before its 'whole' test event): which
 * level and texels of the min/max mipmap the height range came from, and the bound they give.
 */
export interface MipmapQueryEvent {
  kind: 'mipmap-query';
  id: number;
  s0: number;
  s1: number;
  t0: number;
  t1: number;
  /** Mipmap level read (0 = the map), and its inclusive texel rectangle; level −1: a formula field (no pyramid). */
  level: number;
  i0: number;
  i1: number;
  j0: number;
  j1: number;
  /** true: the exact range of the bilinear map (level 0); false: texel min/max of the level. */
  exact: boolean;
  minHeight: number;
  maxHeight: number;
  /** World units: the base's certified deviation and the displacement's share. */
  baseBound: number;
  displacementBound: number;
  /** Their sum in the tolerance's unit, against the tolerance. */
  bound: number;
  tolerance: number;
}

export type AdaptiveEvent = VisitEvent | TestEvent | DecisionEvent | DepthCapEvent | SizeCapEvent | MipmapQueryEvent;
