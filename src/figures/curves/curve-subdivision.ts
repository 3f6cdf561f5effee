/**
 * Lesson "Recursive tessellation of a curve": the lecture's Curve::Tessellate, watched one decision
 * at a time. tessellateCurve runs once per curve with a listener that records its trace; the
 * player then moves through those recorded events, so what is shown is what the real code did.
 *
 * Each event draws: the span being looked at (a halo on the curve), its chord (dashed), the curve
 * midpoint (filled disc), the chord midpoint (hollow square), the tolerance circle around the
 * chord midpoint, and the verdict in words. Below, the recursion tree marks the current span;
 * under the figure, the source of curve-tessellate.ts marks the line that emitted the event (and,
 * with `pseudocode`, ten lines of pseudocode beside it mark the same moment).
 *
 * Everything drawn is a function of (curve, tolerance, event index) alone, so a link with
 * `event=12` reproduces the picture, and a step forward then back returns to the same pixels.
 */
import { Mesh, MeshBasicMaterial } from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf } from '../params.ts';
import { CURVE_FIGURE_CATALOG } from './curve-catalog.ts';
import {
  tessellateCurve,
  type CurveTessellation,
  type CurveTraceEvent,
  type CurveTestEvent,
  type TracePoint,
} from '../../tess/curves/curve-tessellate.ts';
import { createThickSegments, polylineToPairs, setThickSegments } from '../../view/thick-lines.ts';
import { circlePairs, discsGeometry, squarePairs } from '../../view/curve-markers.ts';
import { createLabel, createLabelLayer } from '../../view/labels.ts';
import { renderView, type ViewRect } from '../../view/viewports.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';
import { addCheckbox, addRange, addStat } from '../shared/controls.ts';
import { addCurveRow } from './curve-row.ts';
import { createCurveEditor, sampleCurve2D } from './curve-editor.ts';
import { createTracePlayer } from '../shared/trace-player.ts';
import { createRecursionTree, type TreeSpan } from './curve-recursion-tree.ts';
import { createSourcePanel } from './curve-source-panel.ts';

/** The recursion tree's share of the canvas height; the verdict band and the curve take the rest. */
const TREE_SHARE = 0.27;
/** CSS pixels kept above the curve for the verdict sentence (two lines at most). */
const VERDICT_BAND = 54;

interface Span extends TreeSpan {
  p0: TracePoint;
  p1: TracePoint;
}

/** What the recursion had done by event `index`: the replay the figure draws. */
interface TraceState {
  event: CurveTraceEvent;
  spans: Span[];
  current: Span | null;
  /** The newest test of the current span (its points and verdict stay on screen until the next span). */
  test: CurveTestEvent | null;
  /** Segments accepted so far, as pairs of points. */
  emitted: [TracePoint, TracePoint][];
}

function spanIdOf(event: CurveTraceEvent): number {
  return event.kind === 'visit' ? event.id : event.spanId;
}

export function traceStateAt(events: readonly CurveTraceEvent[], index: number): TraceState {
  const spans = new Map<number, Span>();
  const emitted: [TracePoint, TracePoint][] = [];
  let test: CurveTestEvent | null = null;
  for (let i = 0; i <= index; i++) {
    const e = events[i]!;
    switch (e.kind) {
      case 'visit':
        spans.set(e.id, {
          id: e.id,
          parentId: e.parentId,
          depth: e.depth,
          t0: e.t0,
          t1: e.t1,
          p0: e.p0,
          p1: e.p1,
          status: 'open',
        });
        test = null;
        break;
      case 'test':
        test = e;
        break;
      case 'split':
        spans.get(e.spanId)!.status = 'split';
        break;
      case 'emit':
        spans.get(e.spanId)!.status = 'accepted';
        emitted.push([e.p0, e.p1]);
        break;
      case 'max-depth':
      case 'max-segments':
        break;
    }
  }
  const event = events[index]!;
  return { event, spans: [...spans.values()], current: spans.get(spanIdOf(event)) ?? null, test, emitted };
}

/** Parameters as short exact decimals: 0.375, not 0.37500000. */
function formatT(t: number): string {
  return String(Number(t.toFixed(4)));
}
function formatDistance(d: number): string {
  return d.toFixed(3);
}

/** The verdict in words, with the numbers it rests on. Returns [text, tone]. */
export function describeEvent(state: TraceState, segments: number): [string, 'neutral' | 'split' | 'accept'] {
  const e = state.event;
  const span = state.current;
  const where = span ? `[${formatT(span.t0)}, ${formatT(span.t1)}]` : '';
  switch (e.kind) {
    case 'visit':
      return [`Span ${where} at depth ${e.depth}: could its chord stand in for it?`, 'neutral'];
    case 'test': {
      const d = e.distances[0] ?? e.value;
      return e.fired
        ? [
            `Midpoints are ${formatDistance(d)} apart > tolerance ${formatDistance(e.threshold)}: too far, split`,
            'split',
          ]
        : [
            `Midpoints are ${formatDistance(d)} apart ≤ tolerance ${formatDistance(e.threshold)}: close enough, accept`,
            'accept',
          ];
    }
    case 'split':
      return [`✗ Split ${where} at t = ${formatT(e.tMid)}; do the left half first`, 'split'];
    case 'emit':
      return [`✓ Accept: the chord of ${where} becomes segment ${e.segmentIndex + 1} of ${segments}`, 'accept'];
    case 'max-depth':
      return [`Depth cap ${e.depth} reached: ${where} is kept as it is`, 'split'];
    case 'max-segments':
      return [`Segment cap reached: ${where} is kept as it is`, 'split'];
  }
}

const SCHEMA = CURVE_FIGURE_CATALOG['curve-subdivision'].params;

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  const start = valuesOf(SCHEMA, initial);
  let tolerance = start.tolerance;
  let index = start.event;
  let closeUp = start.zoom;
  let events: CurveTraceEvent[] = [];
  let result: CurveTessellation;

  const editor = createCurveEditor(ctx, start.points, {
    onChange(points) {
      retrace();
      ctx.setParams({ points, event: index });
    },
  });
  const scene = editor.scene;

  // ---- layers of the current event ---------------------------------------------------------------
  const spanHalo = createThickSegments([], { color: ROLE.highlight, width: 11, opacity: 0.6 });
  const emittedLines = createThickSegments([], { color: ROLE.approximation, width: 4 });
  const chordLine = createThickSegments([], { color: PALETTE.black, width: 2.5, dashed: true });
  const gapLine = createThickSegments([], { color: PALETTE.black, width: 1.5 });
  const toleranceCircle = createThickSegments([], { color: ROLE.pass, width: 2.5 });
  const chordMidMarker = createThickSegments([], { color: PALETTE.black, width: 2.5 });
  const vertexDots = new Mesh(discsGeometry([], 1), new MeshBasicMaterial({ color: PALETTE.black }));
  const curveMidDot = new Mesh(discsGeometry([], 1), new MeshBasicMaterial({ color: ROLE.curve }));
  spanHalo.renderOrder = 0;
  emittedLines.renderOrder = 2;
  chordLine.renderOrder = 3;
  for (const [object, z] of [
    [vertexDots, 0.2],
    [curveMidDot, 0.3],
  ] as const) {
    object.position.z = z;
    object.renderOrder = 4;
  }
  const curveMidLabel = createLabel('curve midpoint');
  const chordMidLabel = createLabel('chord midpoint');
  scene.add(
    spanHalo,
    emittedLines,
    chordLine,
    gapLine,
    toleranceCircle,
    chordMidMarker,
    vertexDots,
    curveMidDot,
    curveMidLabel,
    chordMidLabel,
  );
  const labels = createLabelLayer(ctx.overlay);

  const verdict = document.createElement('p');
  verdict.className = 'curve-verdict';
  verdict.dataset.stat = 'verdict';
  ctx.overlay.append(verdict);
  const tree = createRecursionTree(ctx.overlay);
  // What each mark means, by shape and by name (colour is a third cue, never the only one).
  const legend = document.createElement('p');
  legend.className = 'curve-legend';
  for (const [symbol, cls, text] of [
    ['●', 'curve', 'curve midpoint'],
    ['□', 'chord', 'chord midpoint'],
    ['◯', 'tolerance', 'tolerance'],
    ['┅', 'chord', 'chord'],
    ['━', 'segment', 'accepted'],
  ] as const) {
    const item = document.createElement('span');
    const mark = document.createElement('span');
    mark.className = `legend-mark legend-${cls}`;
    mark.textContent = symbol;
    mark.setAttribute('aria-hidden', 'true');
    item.append(mark, ` ${text}`);
    legend.append(item);
  }
  ctx.overlay.append(legend);

  // ---- controls ------------------------------------------------------------------------------------
  const player = createTracePlayer(ctx, {
    count: 1,
    index,
    speed: start.speed,
    speedRange: rangeOf(SCHEMA.speed, 0.5),
    onIndex(i) {
      index = i;
      drawState();
      ctx.setParams({ event: i });
    },
    onSpeed(speed) {
      ctx.setParams({ speed });
    },
  });
  const toleranceRange = addRange(
    player.settingsRow,
    'Tolerance',
    rangeOf(SCHEMA.tolerance, 0.01),
    tolerance,
    (value) => {
      tolerance = value;
      retrace();
      ctx.setParams({ tolerance: value, event: index });
    },
    ctx.signal,
  );
  const zoomBox = addCheckbox(
    player.settingsRow,
    'Close-up of the span',
    closeUp,
    (on) => {
      closeUp = on;
      drawState();
      ctx.setParams({ zoom: on });
    },
    ctx.signal,
  );
  const stats = addCurveRow(ctx.controls);
  const setSegments = addStat(stats, 'Segments', 'segments');
  const setEvent = addStat(stats, 'Event', 'event');
  let pseudocode = start.pseudocode;
  let source = createSourcePanel(ctx.controls, { pseudocode });

  // ---- state -> scene --------------------------------------------------------------------------------
  /** Runs the real algorithm once, recording every event it emits. */
  function retrace(): void {
    const wasAtEnd = events.length > 0 && index === events.length - 1;
    const recorded: CurveTraceEvent[] = [];
    result = tessellateCurve(editor.curve(), { tolerance, rules: ['midpoint'] }, (e) => recorded.push(e));
    events = recorded;
    if (wasAtEnd) index = events.length - 1;
    index = Math.min(events.length - 1, Math.max(0, index));
    player.setCount(events.length);
    player.setIndex(index);
    drawState();
  }

  /** In a close-up, the view frames the current test (its two midpoints and tolerance circle), else the current span. */
  function frameSpan(state: TraceState): void {
    const span = state.current;
    framed = null;
    if (!closeUp || span === null) {
      editor.setWindow(null);
      return;
    }
    const xs: number[] = [];
    const ys: number[] = [];
    const h = state.test?.chordPoints[0];
    const c = state.test?.curvePoints[0];
    if (h && c) {
      // A test: the close-up is of what it compares, the two midpoints and the tolerance circle
      // (the span's ends may leave the view; its halo shows where it runs).
      xs.push(h[0]! - tolerance, h[0]! + tolerance, c[0]!);
      ys.push(h[1]! - tolerance, h[1]! + tolerance, c[1]!);
    } else {
      xs.push(span.p0[0]!, span.p1[0]!);
      ys.push(span.p0[1]!, span.p1[1]!);
      const samples = sampleCurve2D(editor.curve(), span.t0, span.t1, 16);
      for (let i = 0; i < samples.length; i += 3) {
        xs.push(samples[i]!);
        ys.push(samples[i + 1]!);
      }
    }
    const aspect = views[0].width / Math.max(1, views[0].height);
    const halfWidth = (Math.max(...xs) - Math.min(...xs)) / 2;
    const halfHeight = (Math.max(...ys) - Math.min(...ys)) / 2;
    editor.setWindow({
      cx: (Math.max(...xs) + Math.min(...xs)) / 2,
      cy: (Math.max(...ys) + Math.min(...ys)) / 2,
      // Room for the legend and labels; the floor only keeps a tiny span from a degenerate window.
      halfHeight: Math.max(0.04, halfHeight, halfWidth / aspect) * 1.7,
    });
    framed = xs.flatMap((x, k) => [x, ys[k]!]);
  }
  /** In a close-up, the points it frames (see frameSpan); null: the whole curve. */
  let framed: number[] | null = null;

  function drawState(): void {
    const state = traceStateAt(events, index);
    frameSpan(state);
    // Marker sizes are set in CSS pixels, so they stay the same size in a close-up.
    const px = editor.worldPerPixel();
    const span = state.current;
    const curve = editor.curve();
    setThickSegments(spanHalo, span ? polylineToPairs(sampleCurve2D(curve, span.t0, span.t1, 64, -0.1)) : []);
    setThickSegments(chordLine, span ? [span.p0[0]!, span.p0[1]!, 0.05, span.p1[0]!, span.p1[1]!, 0.05] : []);
    setThickSegments(
      emittedLines,
      state.emitted.flatMap(([a, b]) => [a[0]!, a[1]!, 0.1, b[0]!, b[1]!, 0.1]),
    );
    const vertices = state.emitted.flatMap(([a, b], i) => (i === 0 ? [a[0]!, a[1]!, b[0]!, b[1]!] : [b[0]!, b[1]!]));
    vertexDots.geometry.dispose();
    vertexDots.geometry = discsGeometry(vertices, 2.5 * px);

    const test = state.test;
    const c = test?.curvePoints[0];
    const h = test?.chordPoints[0];
    curveMidDot.geometry.dispose();
    curveMidDot.geometry = discsGeometry(c ? c : [], 4 * px);
    // Named on the figure while the two points are well apart; close together, the legend names them.
    const apart = c !== undefined && h !== undefined && Math.hypot(c[0]! - h[0]!, c[1]! - h[1]!) > 22 * px;
    curveMidLabel.visible = apart;
    chordMidLabel.visible = apart;
    if (c && h) {
      const r = test!.toleranceRadii[0] ?? tolerance;
      setThickSegments(toleranceCircle, circlePairs(h[0]!, h[1]!, r, 64, 0.15));
      setThickSegments(chordMidMarker, squarePairs(h[0]!, h[1]!, 4 * px, 0.25));
      setThickSegments(gapLine, [h[0]!, h[1]!, 0.15, c[0]!, c[1]!, 0.15]);
      // Labels on the far sides of the two points, so they never sit on top of each other.
      const dy = c[1]! >= h[1]! ? 1 : -1;
      curveMidLabel.position.set(c[0]!, c[1]! + dy * 14 * px, 0.5);
      chordMidLabel.position.set(h[0]!, h[1]! - dy * 14 * px, 0.5);
    } else {
      setThickSegments(toleranceCircle, []);
      setThickSegments(chordMidMarker, []);
      setThickSegments(gapLine, []);
    }

    const [text, tone] = describeEvent(state, result.segments);
    verdict.textContent = text;
    verdict.dataset.tone = tone;
    tree.draw(state.spans, span?.id ?? null, Math.max(1, result.deepestDepth));
    source.show(state.event.kind);
    setSegments(`${result.segments} in the end (${state.emitted.length} so far)`);
    setEvent(`${index + 1} of ${events.length}, ${state.event.kind}`);
    ctx.requestRender();
  }

  let views: [ViewRect, ViewRect];
  function layout(width: number, height: number): void {
    const treeTop = Math.round(height * (1 - TREE_SHARE));
    views = [
      { x: 0, y: VERDICT_BAND, width, height: Math.max(1, treeTop - VERDICT_BAND) },
      { x: 0, y: treeTop, width, height: height - treeTop },
    ];
    editor.setView(views[0]);
    tree.setRect(views[1]);
    // Anchored by its bottom: on a narrow figure the legend wraps and grows upwards, not into the tree.
    legend.style.bottom = `${height - treeTop + 2}px`;
  }

  const size = ctx.size();
  layout(size.width, size.height);
  retrace();

  return {
    update(params) {
      const next = valuesOf(SCHEMA, params);
      editor.setPoints(next.points);
      tolerance = next.tolerance;
      toleranceRange.input.value = String(tolerance);
      toleranceRange.output.textContent = String(tolerance);
      player.setSpeed(next.speed);
      player.pause();
      index = next.event;
      closeUp = next.zoom;
      zoomBox.checked = closeUp;
      if (next.pseudocode !== pseudocode) {
        pseudocode = next.pseudocode;
        source.dispose();
        source = createSourcePanel(ctx.controls, { pseudocode });
      }
      retrace();
    },
    tick(dt) {
      return player.tick(dt);
    },
    resize(width, height) {
      layout(width, height);
      drawState();
    },
    render() {
      const { height } = ctx.size();
      renderView(ctx.renderer, scene, editor.camera, views[0], height);
      labels.render(scene, editor.camera, views[0]);
    },
    mainBounds: () => [editor.bounds(framed ? 'span' : 'curve', framed ?? undefined)],
    dispose() {
      player.pause();
      labels.dispose();
      tree.dispose();
      source.dispose();
      editor.dispose();
      verdict.remove();
      legend.remove();
      disposeObject(scene);
    },
  };
}
