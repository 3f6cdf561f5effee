/**
 * Lesson "Evaluating a surface", animated: one surface point x(s, t) built the lecture's way.
 * Each row of the control mesh is an s-curve; de Casteljau at s gives one point Q_j per row; the
 * four Q_j are the control points of a t-curve, and de Casteljau at t on it lands on the surface.
 * The other order (columns at t first, then one s-curve) is played after it and lands on the same
 * point; the distance between the two results is computed live by the core's two evaluators.
 *
 * The de Casteljau levels drawn are a picture of the construction; every point the figure calls a
 * result (Q_j, R_i, x) comes from the core (evaluateCurve, evaluatePatch, evaluatePatchTThenS).
 */
import type { Mesh as CoreMesh } from '../../tess/core/mesh.ts';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { evaluatePatch, evaluatePatchTThenS, type BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { evaluateCurve, makeBezierCurve } from '../../tess/curves/bezier-curve.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
import { exportedPatchGrid, createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { createControlNet, patchFromParams } from './patch-editor.ts';
import { createTracePlayer } from '../shared/trace-player.ts';
import { createFrameGlide } from '../shared/glide.ts';
import { addChoice, addRange, addStat } from '../shared/controls.ts';
import { createThickSegments, polylineToPairs, setThickSegments } from '../../view/thick-lines.ts';
import { createDot } from '../../view/surface-markers.ts';
import { createIndexedLabel, createLabel, setLabelText } from '../../view/labels.ts';
import { colourName, PALETTE, ROLE } from '../../view/palette.ts';
import type { Object3D } from 'three';

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-evaluation'].params;
type Order = ValuesOf<typeof SCHEMA>['order'];
const ORDER_TEXT: Readonly<Record<Order, string>> = {
  's-first': 'rows (s-curves) first',
  't-first': 'columns (t-curves) first',
  both: 'both, one after the other',
};
type Direction = 's' | 't';
type Stage =
  | { kind: 'net' }
  | { kind: 'curve'; dir: Direction; index: number }
  | { kind: 'gather'; dir: Direction }
  | { kind: 'point'; dir: Direction };

const CURVE_SAMPLES = 48;
const SUBSCRIPTS = ['₀', '₁', '₂', '₃'];

function stagesFor(order: Order): Stage[] {
  const one = (dir: Direction): Stage[] => [
    ...[0, 1, 2, 3].map((index) => ({ kind: 'curve', dir, index }) as Stage),
    { kind: 'gather', dir },
    { kind: 'point', dir },
  ];
  if (order === 's-first') return [{ kind: 'net' }, ...one('s')];
  if (order === 't-first') return [{ kind: 'net' }, ...one('t')];
  return [{ kind: 'net' }, ...one('s'), ...one('t')];
}

/** The 4 control points of row j (an s-curve) or column i (a t-curve), flat x, y, z. */
function strip(patch: BezierPatch, dir: Direction, index: number): number[] {
  const out: number[] = [];
  for (let k = 0; k < 4; k++) {
    const q = dir === 's' ? index * 4 + k : k * 4 + index;
    out.push(patch.points[q * 3]!, patch.points[q * 3 + 1]!, patch.points[q * 3 + 2]!);
  }
  return out;
}

/** The lerp segments of de Casteljau's levels 1 and 2 at u (a drawing of the construction). */
function casteljauLevelPairs(points: readonly number[], u: number): number[] {
  const pairs: number[] = [];
  let level = points.slice();
  while (level.length > 6) {
    const next: number[] = [];
    for (let k = 0; k + 3 < level.length; k += 3) {
      for (let c = 0; c < 3; c++) next.push(level[k + c]! + u * (level[k + 3 + c]! - level[k + c]!));
    }
    for (let k = 0; k + 3 < next.length; k += 3) pairs.push(...next.slice(k, k + 6));
    level = next;
  }
  return pairs;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);
  let patch = patchFromParams(state.preset, state.points);
  let stages = stagesFor(state.order);

  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh({ opacity: 0.45 });
  /** The grid drawn as the surface: what Export mesh saves. */
  let shownGrid: CoreMesh | null = null;
  const net = createControlNet();
  const colour = { s: ROLE.isoS, t: ROLE.isoT } as const;
  // Per direction: the active strip's polygon, its curve, the de Casteljau levels, the gathered
  // polygon and the curve through it (which lies on the surface).
  const layers = (['s', 't'] as const).map((dir) => {
    const dashed = dir === 't';
    return {
      dir,
      polygon: createThickSegments([], { color: colour[dir], width: 4, dashed }),
      curve: createThickSegments([], { color: colour[dir], width: 3.5 }),
      levels: createThickSegments([], { color: PALETTE.black, width: 2.5 }), // the construction must read on a projector
      gathered: createThickSegments([], { color: PALETTE.purple, width: 3, dashed: true }),
      onSurface: createThickSegments([], { color: PALETTE.purple, width: 4.5 }),
      dots: [0, 1, 2, 3].map(() => createDot(colour[dir], 1)),
      dotLabels: [0, 1, 2, 3].map((k) => createIndexedLabel(`${dir === 's' ? 'Q' : 'R'}${SUBSCRIPTS[k]}`)),
      result: createDot(dir === 's' ? PALETTE.vermillion : PALETTE.green, 1),
      resultLabel: createLabel(dir === 's' ? 'x (rows first)' : 'x (columns first)'),
    };
  });
  stage.scene.add(surface, net.group);
  for (const layer of layers) {
    stage.scene.add(
      layer.polygon,
      layer.curve,
      layer.levels,
      layer.gathered,
      layer.onSurface,
      layer.result,
      layer.resultLabel,
    );
    stage.scene.add(...layer.dots, ...layer.dotLabels);
  }

  // ---- controls ---------------------------------------------------------------------------
  const caption = document.createElement('p');
  caption.className = 'surface-caption';
  caption.dataset.stat = 'stage';
  caption.setAttribute('aria-live', 'polite');
  ctx.controls.append(caption);
  // Each construction frame shows for a moment, and a step still settles within a second of arriving.
  const glide = createFrameGlide(900, 4);
  const player = createTracePlayer(ctx, {
    count: stages.length,
    index: state.frame,
    speed: 1,
    onIndex(index) {
      glide.stop();
      state = { ...state, frame: index };
      ctx.setParams({ frame: index });
      draw();
    },
    onSpeed() {},
  });
  const orderSelect = addChoice(
    ctx.controls,
    'Order',
    SCHEMA.order,
    (order) => ORDER_TEXT[order],
    state.order,
    (value) => {
      state = { ...state, order: value };
      stages = stagesFor(state.order);
      player.setCount(stages.length);
      state = { ...state, frame: Math.min(state.frame, stages.length - 1) };
      ctx.setParams({ order: value });
      draw();
    },
    ctx.signal,
  );
  const sRange = addRange(
    ctx.controls,
    's',
    rangeOf(SCHEMA.s, 0.01),
    state.s,
    (value) => {
      state = { ...state, s: value };
      ctx.setParams({ s: value });
      draw();
    },
    ctx.signal,
  );
  const tRange = addRange(
    ctx.controls,
    't',
    rangeOf(SCHEMA.t, 0.01),
    state.t,
    (value) => {
      state = { ...state, t: value };
      ctx.setParams({ t: value });
      draw();
    },
    ctx.signal,
  );
  const setRowsFirst = addStat(ctx.controls, 'Rows first', 'x-rows-first');
  const setColumnsFirst = addStat(ctx.controls, 'Columns first', 'x-columns-first');
  const setDistance = addStat(ctx.controls, 'Distance between them', 'distance');

  // ---- drawing ----------------------------------------------------------------------------
  const point = new Float64Array(3);
  const other = new Float64Array(3);
  let dotRadius = 0.04;

  function place(object: Object3D, xyz: ArrayLike<number>, lift = 0): void {
    object.position.set(xyz[0]!, xyz[1]!, xyz[2]! + lift);
  }

  function rebuildSurface(): void {
    shownGrid = tessellateUniform([patch], 32);
    setSurfaceGeometry(surface, shownGrid);
    net.update(patch, null);
    let size = 0;
    for (const v of patch.points) size = Math.max(size, Math.abs(v));
    dotRadius = 0.045 * Math.max(1, size);
  }

  function curvePairs(control: readonly number[]): Float32Array {
    const curve = makeBezierCurve(3, control);
    const samples: number[] = [];
    for (let k = 0; k <= CURVE_SAMPLES; k++) samples.push(...evaluateCurve(curve, k / CURVE_SAMPLES, point));
    return polylineToPairs(samples);
  }

  function draw(): void {
    const frame = Math.min(state.frame, stages.length - 1);
    const current = stages[frame]!;
    const u = { s: state.s, t: state.t };
    const words: string[] = [];
    for (const layer of layers) {
      const dir = layer.dir;
      const across: Direction = dir === 's' ? 't' : 's';
      // Stages of this direction reached so far.
      const reached = stages.slice(0, frame + 1).filter((st) => st.kind !== 'net' && st.dir === dir);
      const curvesDone = reached.filter((st) => st.kind === 'curve').length;
      const gathered = reached.some((st) => st.kind === 'gather');
      const finished = reached.some((st) => st.kind === 'point');
      const active = current.kind !== 'net' && current.dir === dir ? current : null;

      // The landing points of the curves solved so far (from the core).
      const landing: number[] = [];
      for (let k = 0; k < 4; k++) {
        const control = strip(patch, dir, k);
        evaluateCurve(makeBezierCurve(3, control), u[dir], point);
        landing.push(point[0]!, point[1]!, point[2]!);
        const dot = layer.dots[k]!;
        dot.visible = layer.dotLabels[k]!.visible = k < curvesDone;
        place(dot, point);
        dot.scale.setScalar(dotRadius);
        place(layer.dotLabels[k]!, point, dotRadius * 4);
      }
      if (active?.kind === 'curve') {
        const control = strip(patch, dir, active.index);
        setThickSegments(layer.polygon, polylineToPairs(control));
        setThickSegments(layer.curve, curvePairs(control));
        setThickSegments(layer.levels, casteljauLevelPairs(control, u[dir]));
        const name = dir === 's' ? `Row ${active.index}` : `Column ${active.index}`;
        const letter = dir === 's' ? 'Q' : 'R';
        words.push(
          `${name} of the mesh is the control polygon of a cubic in ${dir}. de Casteljau at ${dir} = ${u[dir].toFixed(2)} ` +
            `(thin ${colourName(PALETTE.black)} lines) gives ${letter}${SUBSCRIPTS[active.index]}.`,
        );
      } else {
        setThickSegments(layer.polygon, []);
        setThickSegments(layer.curve, []);
        setThickSegments(layer.levels, active?.kind === 'point' ? casteljauLevelPairs(landing, u[across]) : []);
      }
      setThickSegments(layer.gathered, gathered ? polylineToPairs(landing) : []);
      setThickSegments(layer.onSurface, gathered ? curvePairs(landing) : []);
      if (active?.kind === 'gather') {
        const letter = dir === 's' ? 'Q' : 'R';
        words.push(
          `The four points ${letter}₀…${letter}₃ are the control points of a new cubic, in ${across} (dashed ${colourName(PALETTE.purple)} polygon). ` +
            `It lies on the surface: it is the line of constant ${dir} = ${u[dir].toFixed(2)}.`,
        );
      }
      if (active?.kind === 'point') {
        words.push(
          `de Casteljau at ${across} = ${u[across].toFixed(2)} on that curve lands on the surface point x(s, t).`,
        );
      }
      const result =
        dir === 's'
          ? evaluatePatch(patch, state.s, state.t, point)
          : evaluatePatchTThenS(patch, state.s, state.t, point);
      layer.result.visible = layer.resultLabel.visible = finished;
      place(layer.result, result);
      layer.result.scale.setScalar(dotRadius * (dir === 's' ? 1.6 : 1.15));
      place(layer.resultLabel, result, dotRadius * (dir === 's' ? 7 : -6));
    }
    if (current.kind === 'net') {
      words.push(
        state.order === 't-first'
          ? 'The control mesh. Its four columns (dashed) are the control polygons of four cubics in t.'
          : 'The control mesh. Its four rows (solid) are the control polygons of four cubics in s.',
      );
    }
    const bothFinished = stages.slice(0, frame + 1).filter((st) => st.kind === 'point').length === 2;
    if (bothFinished) words.push('Both orders land on the same point.');
    caption.textContent = `Step ${frame + 1} of ${stages.length}: ${words.join(' ')}`;

    evaluatePatch(patch, state.s, state.t, point);
    evaluatePatchTThenS(patch, state.s, state.t, other);
    setRowsFirst(fmtPoint(point));
    setColumnsFirst(fmtPoint(other));
    const distance = Math.hypot(point[0]! - other[0]!, point[1]! - other[1]!, point[2]! - other[2]!);
    setDistance(distance === 0 ? '0 (bit for bit the same)' : `${distance.toExponential(1)} (rounding only)`);
    for (const layer of layers)
      setLabelText(layer.resultLabel, layer.dir === 's' ? 'x (rows first)' : 'x (columns first)');

    orderSelect.value = state.order;
    sRange.input.value = String(state.s);
    sRange.output.textContent = state.s.toFixed(2);
    tRange.input.value = String(state.t);
    tRange.output.textContent = state.t.toFixed(2);
    player.setIndex(frame);
    ctx.requestRender();
  }

  let view = { x: 0, y: 0, width: 1, height: 1 };
  function resize(width: number, height: number): void {
    view = { x: 0, y: 0, width, height };
    stage.setAspect(width, height);
  }
  const size = ctx.size();
  resize(size.width, size.height);
  rebuildSurface();
  stage.frame(patch.points, 0.9);
  draw();

  return {
    exportMesh: () => exportedPatchGrid(shownGrid, 'evaluation', 32),
    update(params) {
      const next = valuesOf(SCHEMA, params);
      const newPatch = next.preset !== state.preset || next.points.join() !== state.points.join();
      // Same construction further along: play the steps in between (reduced motion: jump).
      const sameConstruction = !newPatch && next.order === state.order && next.s === state.s && next.t === state.t;
      const from = state.frame;
      state = next;
      if (sameConstruction && !ctx.reducedMotion && next.frame > from && glide.start(from, next.frame)) {
        state = { ...state, frame: from };
        ctx.animate();
      } else {
        glide.stop();
      }
      stages = stagesFor(state.order);
      player.setCount(stages.length);
      if (newPatch) {
        patch = patchFromParams(state.preset, state.points);
        rebuildSurface();
        stage.frame(patch.points, 0.9);
      }
      draw();
    },
    tick(dt) {
      const gliding = glide.tick(dt, (frame) => {
        state = { ...state, frame };
        draw();
      });
      return player.tick(dt) || gliding;
    },
    resize,
    render() {
      stage.render(view, ctx.size().height);
    },
    mainBounds: () => [stage.bounds('surface', surface)],
    dispose() {
      player.pause();
      stage.dispose();
    },
  };
}

function fmtPoint(p: ArrayLike<number>): string {
  return `(${p[0]!.toFixed(3)}, ${p[1]!.toFixed(3)}, ${p[2]!.toFixed(3)})`;
}
