/**
 * Lesson "Adaptive tessellation: recursive surface splitting", animated from the core's own trace.
 *
 * tessellateAdaptive runs once per patch / tolerance with onEvent collecting its events (visit, the
 * five tests, decision); the figure's frame is an index into that list and everything drawn is a
 * pure function of it, so stepping forward then back gives the same picture. Left: the (s, t)
 * square, where every decision leaves its cut and every accepted rectangle is shaded (the tree).
 * Right: the surface, the current rectangle's two triangles, and its five test points, each a ring
 * (pass) or a cross (fail) with its distance. Below: the tests in words, the decision in words, and
 * the real source of adaptive-tessellate.ts with the line that emitted the event highlighted.
 */
import { BufferAttribute, BufferGeometry, DoubleSide, Mesh, MeshBasicMaterial, OrthographicCamera, Scene } from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf } from '../params.ts';
import { SURFACE_FIGURE_CATALOG } from './surface-catalog.ts';
import { tessellateAdaptive, type AdaptiveResult } from '../../tess/surfaces/adaptive-tessellate.ts';
import { triangleCount } from '../../tess/core/mesh.ts';
import type {
  AdaptiveEvent,
  DecisionEvent,
  SplitDecision,
  TestEvent,
  TestPointName,
  VisitEvent,
} from '../../tess/surfaces/adaptive-events.ts';
import { evaluatePatch, type BezierPatch } from '../../tess/patches/bezier-patch.ts';
import { tessellateUniform } from '../../tess/surfaces/uniform-tessellate.ts';
// Vite turns `?raw` into a module whose default export is the file's text; the linter cannot see it.
// oxlint-disable-next-line import/default
import adaptiveSource from '../../tess/surfaces/adaptive-tessellate.ts?raw';
import { createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { patchFromParams, PRESET_POINTS, PRESET_TITLES } from './patch-editor.ts';
import { createTracePlayer } from '../shared/trace-player.ts';
import { createSourceView, lineContaining } from '../shared/source-view.ts';
import { addCheckbox, addChoice, addRange } from '../shared/controls.ts';
import { createThickSegments, MeshWire, setThickSegments } from '../../view/thick-lines.ts';
import { createCrossMarker, createRingMarker, faceCamera } from '../../view/surface-markers.ts';
import { createLabel, createLabelLayer, setLabelText } from '../../view/labels.ts';
import { frameSquare, renderView, splitSideBySide, type ViewRect } from '../../view/viewports.ts';
import { objectBounds } from '../../view/framing.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';

const SOURCE_PATH = 'src/tess/adaptive-tessellate.ts';
/** Marker radius per unit of distance from the camera (about 9 px in this view). */
const MARKER_SCREEN_SIZE = 0.013;
const SOURCE_LINES = adaptiveSource.split('\n');

const TEST_WORDS: Record<TestPointName, string> = {
  's-edge-bottom': 'bottom edge (along s)',
  's-edge-top': 'top edge (along s)',
  't-edge-left': 'left edge (along t)',
  't-edge-right': 'right edge (along t)',
  centre: 'centre (diagonal)',
  whole: 'whole rectangle (bound)',
};
const DECISION_WORDS: Record<SplitDecision, string> = {
  'split-s': 'split in s',
  'split-t': 'split in t',
  'split-both': 'split both ways',
  accept: 'accept',
};

/** The lines of the core that emitted this event (found by text, so they follow the core's edits). */
function sourceLinesOf(event: AdaptiveEvent): number[] {
  const emitting = lineContaining(SOURCE_LINES, `kind: '${event.kind}'`);
  if (event.kind === 'test') {
    const call = [
      `midpointTest('${event.which}'`,
      `chordTest('${event.which}', '${event.rule}'`,
      `${event.rule}Test('${event.which}'`,
    ]
      .map((needle) => lineContaining(SOURCE_LINES, needle))
      .find((i) => i >= 0);
    return call === undefined ? [emitting] : [call, emitting];
  }
  if (event.kind === 'decision') {
    const rule = lineContaining(SOURCE_LINES, 'let wanted');
    return rule >= 0 ? [rule, emitting] : [emitting];
  }
  return [emitting];
}

interface Trace {
  events: AdaptiveEvent[];
  decisions: SplitDecision[];
  leaves: number;
  /** The finished mesh the trace builds: what "Export mesh" saves. */
  mesh: AdaptiveResult['mesh'];
}

function traceOf(patch: BezierPatch, tolerance: number): Trace {
  const events: AdaptiveEvent[] = [];
  const result = tessellateAdaptive([patch], { tolerance, onEvent: (e) => events.push(e) });
  const decisions = events.flatMap((e) => (e.kind === 'decision' ? [e.decision] : []));
  return { events, decisions, leaves: result.report.leaves, mesh: result.mesh };
}

/** What the trace says at one frame: pure, so any frame can be drawn from scratch. */
interface FrameState {
  event: AdaptiveEvent;
  visits: Map<number, VisitEvent>;
  decided: Map<number, DecisionEvent>;
  current: VisitEvent;
  tests: TestEvent[];
  decision: DecisionEvent | null;
}

function frameState(events: readonly AdaptiveEvent[], frame: number): FrameState {
  const visits = new Map<number, VisitEvent>();
  const decided = new Map<number, DecisionEvent>();
  let current: VisitEvent | null = null;
  let tests: TestEvent[] = [];
  let decision: DecisionEvent | null = null;
  for (let i = 0; i <= frame; i++) {
    const e = events[i]!;
    if (e.kind === 'visit') {
      visits.set(e.id, e);
      current = e;
      tests = [];
      decision = null;
    } else if (e.kind === 'test') tests.push(e);
    else if (e.kind === 'decision') {
      decided.set(e.id, e);
      decision = e;
    }
  }
  return { event: events[frame]!, visits, decided, current: current!, tests, decision };
}

const SCHEMA = SURFACE_FIGURE_CATALOG['surface-adaptive'].params;

function rectPairs(s0: number, s1: number, t0: number, t1: number, z: number): number[] {
  return [s0, t0, z, s1, t0, z, s1, t0, z, s1, t1, z, s1, t1, z, s0, t1, z, s0, t1, z, s0, t0, z];
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = valuesOf(SCHEMA, initial);
  let patch = patchFromParams(state.preset, state.points);
  let trace = traceOf(patch, state.tolerance);

  // ---- the (s, t) square: the tree ---------------------------------------------------------
  const squareScene = new Scene();
  const squareCamera = new OrthographicCamera(-0.2, 1.1, 1.15, -0.15, -10, 10);
  squareCamera.position.z = 5;
  const acceptedFill = new Mesh(new BufferGeometry(), new MeshBasicMaterial({ color: 0xcfe9dc, side: DoubleSide }));
  const squareOutline = createThickSegments(rectPairs(0, 1, 0, 1, 0.01), { color: PALETTE.black, width: 2 });
  const squareCuts = new MeshWire({ color: ROLE.wire, width: 2 });
  const squareCurrent = createThickSegments([], { color: ROLE.highlight, width: 5 });
  const squareCut = createThickSegments([], { color: PALETTE.vermillion, width: 3.5, dashed: true });
  squareScene.add(acceptedFill, squareOutline, squareCuts, squareCut, squareCurrent);
  for (const [text, x, y] of [
    ['s →', 0.5, -0.07],
    ['t ↑', -0.09, 0.5],
  ] as const) {
    const label = createLabel(text);
    label.position.set(x, y, 0);
    squareScene.add(label);
  }
  const squareLabels = createLabelLayer(ctx.overlay);

  // ---- the surface ---------------------------------------------------------------------------
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh({ opacity: 0.55 });
  const acceptedWire = new MeshWire({ color: ROLE.wire, width: 1.5 });
  const currentWire = createThickSegments([], { color: ROLE.highlight, width: 4 });
  const gaps = createThickSegments([], { color: PALETTE.black, width: 2.5 });
  stage.scene.add(surface, acceptedWire, currentWire, gaps);
  const markers = Array.from({ length: 5 }, () => {
    const pass = createRingMarker(ROLE.pass);
    const fail = createCrossMarker(ROLE.fail);
    const label = createLabel('', 'label surface-test-label');
    stage.scene.add(pass, fail, label);
    const inSquarePass = createRingMarker(ROLE.pass);
    const inSquareFail = createCrossMarker(ROLE.fail);
    squareScene.add(inSquarePass, inSquareFail);
    return { pass, fail, label, inSquarePass, inSquareFail };
  });

  // ---- controls --------------------------------------------------------------------------------
  const root = document.createElement('div');
  root.className = 'surface-adaptive';
  const decisionLine = document.createElement('p');
  decisionLine.className = 'surface-caption surface-decision';
  decisionLine.dataset.stat = 'decision';
  decisionLine.setAttribute('aria-live', 'polite');
  const testTable = document.createElement('table');
  testTable.className = 'surface-tests';
  const tableCaption = testTable.createCaption();
  tableCaption.textContent = 'Tests of the current rectangle';
  const head = testTable.createTHead().insertRow();
  // The tolerance is the same for all five rows, so the caption names it once: a narrower table leaves
  // the source beside it room to read.
  for (const text of ['Midpoint of', 'Distance', 'Verdict']) {
    const th = document.createElement('th');
    th.scope = 'col';
    th.textContent = text;
    head.append(th);
  }
  const tableBody = testTable.createTBody();
  const finishedLine = document.createElement('p');
  finishedLine.className = 'surface-caption surface-finished';
  finishedLine.dataset.stat = 'triangles';
  root.append(decisionLine, testTable, finishedLine);

  const player = createTracePlayer(ctx, {
    count: trace.events.length,
    index: Math.min(state.event, trace.events.length - 1),
    speed: state.speed,
    speedRange: rangeOf(SCHEMA.speed, 0.5),
    onIndex(index) {
      state = { ...state, event: index };
      ctx.setParams({ event: index });
      draw();
    },
    onSpeed(speed) {
      state = { ...state, speed };
      ctx.setParams({ speed });
    },
  });
  const presetSelect = addChoice(
    ctx.controls,
    'Patch',
    SCHEMA.preset,
    (name) => PRESET_TITLES[name],
    state.preset,
    (value) => {
      state = { ...state, preset: value, points: PRESET_POINTS };
      ctx.setParams({ preset: value, points: PRESET_POINTS });
      retrace(true);
    },
    ctx.signal,
  );
  const toleranceRange = addRange(
    ctx.controls,
    'Tolerance',
    rangeOf(SCHEMA.tolerance, 0.005),
    state.tolerance,
    (value) => {
      state = { ...state, tolerance: value };
      ctx.setParams({ tolerance: value });
      retrace(false);
    },
    ctx.signal,
  );
  const followBox = addCheckbox(
    ctx.controls,
    'Follow the current rectangle',
    state.follow,
    (on) => {
      state = { ...state, follow: on };
      ctx.setParams({ follow: on });
      framedVisit = -1;
      if (!on) stage.frame(patch.points, 0.85);
      draw();
    },
    ctx.signal,
  );
  // The settings first, then the words and the source: on a wide figure the table and the source sit
  // side by side (styles.css), so the highlighted line stays in view without scrolling the controls.
  ctx.controls.append(root);
  const source = createSourceView(root, SOURCE_PATH, adaptiveSource);
  /** The rectangle the camera was last framed on (follow mode re-frames once per rectangle). */
  let framedVisit = -1;
  /** What the camera follows (the current rectangle and its test points), for mainBounds. */
  let followed: number[] | null = null;

  // ---- drawing ---------------------------------------------------------------------------------
  const p00 = new Float64Array(3),
    p10 = new Float64Array(3),
    p01 = new Float64Array(3),
    p11 = new Float64Array(3);

  function twoTriangles(v: VisitEvent, out: number[]): void {
    evaluatePatch(patch, v.s0, v.t0, p00);
    evaluatePatch(patch, v.s1, v.t0, p10);
    evaluatePatch(patch, v.s0, v.t1, p01);
    evaluatePatch(patch, v.s1, v.t1, p11);
    for (const [a, b] of [
      [p00, p10],
      [p10, p11],
      [p11, p01],
      [p01, p00],
      [p00, p11],
    ] as const)
      out.push(a[0]!, a[1]!, a[2]!, b[0]!, b[1]!, b[2]!);
  }

  function retrace(reframe: boolean): void {
    patch = patchFromParams(state.preset, state.points);
    trace = traceOf(patch, state.tolerance);
    root.dataset.decisions = trace.decisions.join(',');
    root.dataset.events = String(trace.events.length);
    player.setCount(trace.events.length);
    finishedLine.textContent = `${triangleCount(trace.mesh).toLocaleString('en-US')} triangles in the finished mesh, from ${trace.leaves} accepted rectangles (Export mesh saves it).`;
    setSurfaceGeometry(surface, tessellateUniform([patch], 32));
    if (reframe) stage.frame(patch.points, 0.85);
    framedVisit = -1;
    presetSelect.value = state.preset;
    followBox.checked = state.follow;
    toleranceRange.input.value = String(state.tolerance);
    toleranceRange.output.textContent = state.tolerance.toFixed(3);
    draw();
  }

  function draw(): void {
    const frame = Math.max(0, Math.min(state.event, trace.events.length - 1));
    const f = frameState(trace.events, frame);
    root.dataset.frame = String(frame);

    // Square: accepted rectangles shaded, every decided split drawn as its cut(s).
    const fill: number[] = [];
    const cuts: number[] = [];
    const leafWire: number[] = [];
    for (const [id, d] of f.decided) {
      const v = f.visits.get(id)!;
      const sm = (v.s0 + v.s1) / 2,
        tm = (v.t0 + v.t1) / 2;
      if (d.decision === 'accept') {
        fill.push(v.s0, v.t0, 0, v.s1, v.t0, 0, v.s1, v.t1, 0, v.s0, v.t0, 0, v.s1, v.t1, 0, v.s0, v.t1, 0);
        cuts.push(v.s0, v.t0, 0.01, v.s1, v.t1, 0.01); // its diagonal: the two triangles
        twoTriangles(v, leafWire);
      }
      if (d.decision === 'split-s' || d.decision === 'split-both') cuts.push(sm, v.t0, 0.01, sm, v.t1, 0.01);
      if (d.decision === 'split-t' || d.decision === 'split-both') cuts.push(v.s0, tm, 0.01, v.s1, tm, 0.01);
    }
    acceptedFill.geometry.dispose();
    acceptedFill.geometry = new BufferGeometry();
    acceptedFill.geometry.setAttribute('position', new BufferAttribute(new Float32Array(fill), 3));
    squareCuts.setSegments(cuts);
    const c = f.current;
    // The current rectangle and the diagonal its two triangles share (the centre test's chord).
    setThickSegments(squareCurrent, [...rectPairs(c.s0, c.s1, c.t0, c.t1, 0.02), c.s0, c.t0, 0.02, c.s1, c.t1, 0.02]);
    const cutNow: number[] = [];
    if (f.decision && f.decision.decision !== 'accept') {
      const sm = (c.s0 + c.s1) / 2,
        tm = (c.t0 + c.t1) / 2;
      if (f.decision.decision !== 'split-t') cutNow.push(sm, c.t0, 0.03, sm, c.t1, 0.03);
      if (f.decision.decision !== 'split-s') cutNow.push(c.s0, tm, 0.03, c.s1, tm, 0.03);
    }
    setThickSegments(squareCut, cutNow);

    // Surface: accepted triangles, the current rectangle's two triangles, the test points.
    acceptedWire.setSegments(leafWire);
    const current: number[] = [];
    twoTriangles(c, current);
    setThickSegments(currentWire, current);
    if (state.follow && framedVisit !== c.id) {
      // Keep the viewing direction, move in on this rectangle (its corners and test points).
      const around = [...current];
      for (const test of f.tests) around.push(...test.surface);
      stage.frame(around, 1.5);
      framedVisit = c.id;
      followed = around;
    }
    const gapPairs: number[] = [];
    const midpointTests = f.tests.filter((t) => t.rule === 'midpoint');
    // At the last event the tree is finished: show the whole mesh, not the last rectangle's markers.
    const finished = frame === trace.events.length - 1;
    currentWire.visible = squareCurrent.visible = !finished;
    markers.forEach((m, k) => {
      const test = finished ? undefined : midpointTests[k];
      const shown = test !== undefined;
      m.pass.visible = m.inSquarePass.visible = shown && test.pass;
      m.fail.visible = m.inSquareFail.visible = shown && !test.pass;
      m.label.visible = shown;
      if (!test) return;
      const [x, y, z] = test.surface;
      for (const marker of [m.pass, m.fail]) marker.position.set(x, y, z);
      for (const marker of [m.inSquarePass, m.inSquareFail]) {
        marker.position.set(test.s, test.t, 0.05);
        marker.scale.setScalar(0.022);
      }
      m.label.position.set(x, y, z);
      setLabelText(m.label, `${test.pass ? '✓' : '✗'} ${test.distance.toFixed(3)}`);
      gapPairs.push(x, y, z, ...test.approximation);
    });
    setThickSegments(gaps, gapPairs);

    // Words: the tests, then the decision.
    tableBody.replaceChildren();
    for (const test of midpointTests) {
      const row = tableBody.insertRow();
      row.dataset.pass = String(test.pass);
      const cells = [TEST_WORDS[test.which], test.distance.toFixed(4), test.pass ? '○ pass' : '✗ fail'];
      for (const text of cells) row.insertCell().textContent = text;
    }
    tableCaption.textContent = `Tests of rectangle ${c.id + 1} (s ${fmt(c.s0)}–${fmt(c.s1)}, t ${fmt(c.t0)}–${fmt(c.t1)}, depth ${c.depth}) against the tolerance ${(midpointTests[0]?.tolerance ?? state.tolerance).toFixed(3)}`;
    decisionLine.textContent = describe(f, trace);
    source.highlight(sourceLinesOf(f.event), `emits the "${f.event.kind}" event`);
    player.setIndex(frame);
    ctx.requestRender();
  }

  function describe(f: FrameState, t: Trace): string {
    const where = `Event ${trace.events.indexOf(f.event) + 1} of ${t.events.length}.`;
    if (f.event.kind === 'visit') {
      return `${where} Visit rectangle ${f.current.id + 1} (depth ${f.current.depth}): replace it by two triangles and test five points.`;
    }
    if (f.event.kind === 'test') {
      const e = f.event;
      return `${where} Test the ${TEST_WORDS[e.which]}: distance ${e.distance.toFixed(4)} ${e.pass ? '≤' : '>'} tolerance ${e.tolerance.toFixed(3)}, so it ${e.pass ? 'passes' : 'fails'}.`;
    }
    if (f.event.kind === 'decision') {
      const d = f.event;
      const why =
        d.decision === 'accept'
          ? 'all five tests pass, so these two triangles are kept'
          : d.decision === 'split-s'
            ? 'an edge running along s failed, so the rectangle is cut across s into a left and a right half'
            : d.decision === 'split-t'
              ? 'an edge running along t failed, so the rectangle is cut across t into a lower and an upper half'
              : d.sFailed && d.tFailed
                ? 'edges along s and along t failed, so it is cut into four quarters'
                : 'only the centre failed, so it is cut into four quarters';
      const cap =
        d.reason === 'depth-cap'
          ? ' (the depth cap stopped a further split)'
          : d.reason === 'size-cap'
            ? ' (the size cap stopped a split)'
            : '';
      return `${where} Decision: ${DECISION_WORDS[d.decision]}: ${why}${cap}.`;
    }
    return `${where} ${f.event.kind === 'depth-cap' ? 'The depth cap is reached.' : 'The size cap is reached.'}`;
  }

  let views: [ViewRect, ViewRect] = splitSideBySide(1, 1, 0.4, 8);
  function resize(width: number, height: number): void {
    views = splitSideBySide(width, height, 0.4, 8);
    const [square, space] = views;
    frameSquare(squareCamera, square, 0.46, 0.5, 1.3);
    stage.setAspect(space.width, space.height);
  }
  const size = ctx.size();
  resize(size.width, size.height);
  retrace(true);

  return {
    exportMesh: () => ({
      mesh: trace.mesh,
      patchCount: 1,
      name: `${state.preset}-adaptive-${state.tolerance}`,
    }),
    update(params) {
      const next = valuesOf(SCHEMA, params);
      const again =
        next.preset !== state.preset ||
        next.points.join() !== state.points.join() ||
        next.tolerance !== state.tolerance;
      const reframe = next.preset !== state.preset || next.points.join() !== state.points.join();
      const followChanged = next.follow !== state.follow;
      state = next;
      player.setSpeed(state.speed);
      followBox.checked = state.follow;
      // A step opens on the event it names; only Play replays the trace.
      if (again) {
        retrace(reframe);
        return;
      }
      if (followChanged) {
        framedVisit = -1;
        if (!state.follow) stage.frame(patch.points, 0.85);
      }
      draw();
    },
    tick(dt) {
      return player.tick(dt);
    },
    resize,
    render() {
      const height = ctx.size().height;
      // Markers keep one size on screen however close the camera follows.
      for (const m of markers) {
        for (const marker of [m.pass, m.fail]) {
          faceCamera(marker, stage.camera);
          marker.scale.setScalar(stage.camera.position.distanceTo(marker.position) * MARKER_SCREEN_SIZE);
        }
      }
      renderView(ctx.renderer, squareScene, squareCamera, views[0], height);
      squareLabels.render(squareScene, squareCamera, views[0]);
      stage.render(views[1], height);
    },
    mainBounds: () => [
      objectBounds('square', squareScene, squareCamera, views[0]),
      stage.bounds(state.follow ? 'current rectangle' : 'surface', state.follow && followed ? followed : surface),
    ],
    dispose() {
      player.pause();
      source.dispose();
      squareLabels.dispose();
      disposeObject(squareScene);
      stage.dispose();
    },
  };
}

function fmt(value: number): string {
  return String(Number(value.toFixed(4)));
}
