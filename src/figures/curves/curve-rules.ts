/**
 * Lesson "Subdivision rules": the same recursion with any OR-combination of the six rules of
 * src/tess/subdivision-rules.ts. Every split is labelled with the letters of the rules that fired
 * there (read from the trace, where every enabled rule is asked about every span). Under the
 * figure: the segment count, the measured maximum error (measurePolylineError, by dense
 * sampling) as a multiple of the tolerance, which rules caused the splits, and what the certified
 * `bound` rule costs for its guarantee.
 */
import { Mesh, MeshBasicMaterial } from 'three';
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { CURVE_FIGURE_CATALOG } from './curve-catalog.ts';
import { type BezierCurve, curveDerivativeAt, evaluateCurve } from '../../tess/curves/bezier-curve.ts';
import { tessellateCurve, type CurveSplitEvent } from '../../tess/curves/curve-tessellate.ts';
import { measurePolylineError } from '../../tess/curves/curve-error.ts';
import { LESSON_CUBICS } from '../../tess/curves/curve-presets.ts';
import { RULE_DESCRIPTIONS, SUBDIVISION_RULES, type SubdivisionRule } from '../../tess/core/subdivision-rules.ts';
import { createThickSegments, polylineToPairs, setThickSegments } from '../../view/thick-lines.ts';
import { circlePairs, discsGeometry, squarePairs } from '../../view/curve-markers.ts';
import { createLabel, createLabelLayer } from '../../view/labels.ts';
import { renderView, type ViewRect } from '../../view/viewports.ts';
import { disposeObject } from '../../view/dispose.ts';
import { PALETTE, ROLE } from '../../view/palette.ts';
import { addCheckbox, addChoice, addRange, addStat } from '../shared/controls.ts';
import { createCurveEditor } from './curve-editor.ts';
import { glideToward } from '../shared/glide.ts';
import { addCurveRow } from './curve-row.ts';
import type { CSS2DObject } from 'three/addons/renderers/CSS2DRenderer.js';

/** The letter each rule writes on the splits it caused. */
export const RULE_LETTERS: Readonly<Record<SubdivisionRule, string>> = {
  midpoint: 'M',
  quarter: 'Q',
  angle: 'A',
  curvature: 'C',
  ratio: 'R',
  bound: 'B',
};
const RULE_NAMES: Readonly<Record<SubdivisionRule, string>> = {
  midpoint: 'midpoint',
  quarter: '¼ and ¾ points',
  angle: 'tangent angle',
  curvature: 'curvature',
  ratio: 'distance / length',
  bound: 'certified bound',
};
const SCHEMA = CURVE_FIGURE_CATALOG['curve-rules'].params;
type CurvePreset = ValuesOf<typeof SCHEMA>['preset'];
export const CUSTOM_PRESET = 'custom' satisfies CurvePreset;
const PRESET_TEXT: Readonly<Record<CurvePreset, string>> = {
  arch: 'arch',
  's-curve': 'S-curve (fools M)',
  loop: 'loop',
  cusp: 'cusp',
  gentle: 'gentle bend',
  [CUSTOM_PRESET]: 'your own (drag the points)',
};

interface Outcome {
  params: ArrayLike<number>;
  points: ArrayLike<number>;
  segments: number;
  splits: CurveSplitEvent[];
}

/** Tessellates with `rules`; with no rule on, nothing ever asks for a split, so the curve stays one chord. */
function tessellateWith(curve: BezierCurve, rules: readonly SubdivisionRule[], tolerance: number): Outcome {
  if (rules.length === 0) {
    const p0 = evaluateCurve(curve, 0, new Float64Array(2));
    const p1 = evaluateCurve(curve, 1, new Float64Array(2));
    return { params: [0, 1], points: [p0[0]!, p0[1]!, p1[0]!, p1[1]!], segments: 1, splits: [] };
  }
  const splits: CurveSplitEvent[] = [];
  const result = tessellateCurve(curve, { tolerance, rules }, (e) => {
    if (e.kind === 'split') splits.push(e);
  });
  return { params: result.params, points: result.points, segments: result.segments, splits };
}

function presetPoints(name: string): number[] | null {
  const curve = LESSON_CUBICS[name];
  return curve ? Array.from(curve.points) : null;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  const start = valuesOf(SCHEMA, initial);
  let preset: CurvePreset = start.preset;
  let tolerance = start.tolerance;
  const enabled = new Set<SubdivisionRule>(SUBDIVISION_RULES.filter((r) => start[r]));

  const editor = createCurveEditor(ctx, presetPoints(preset) ?? start.points, {
    onChange(points) {
      targetPoints = points;
      shownPoints = [...points];
      preset = CUSTOM_PRESET;
      presetSelect.value = preset;
      redraw();
      ctx.setParams({ preset, points });
    },
  });
  const scene = editor.scene;
  /**
   * The control points a lesson step asked for, and the ones shown while gliding there (kept
   * here unrounded: the editor rounds to 3 decimals, which would stall a slow approach).
   */
  let targetPoints = editor.points();
  let shownPoints = editor.points();
  editor.setCurveStyle({ width: 2.5, opacity: 1 });

  const polyline = createThickSegments([], { color: ROLE.approximation, width: 4 });
  polyline.renderOrder = 2;
  const worstGap = createThickSegments([], { color: PALETTE.black, width: 2.5 });
  const worstRing = createThickSegments([], { color: PALETTE.black, width: 2.5 });
  const vertexDots = new Mesh(discsGeometry([], 0.055), new MeshBasicMaterial({ color: PALETTE.black }));
  vertexDots.position.z = 0.3;
  vertexDots.renderOrder = 4;
  const worstLabel = createLabel('', 'label curve-worst');
  // What the midpoint test saw on the worst span: the curve midpoint (disc) and chord midpoint (square).
  const midpointDot = new Mesh(discsGeometry([], 0.07), new MeshBasicMaterial({ color: ROLE.curve }));
  midpointDot.position.z = 0.45;
  midpointDot.renderOrder = 5;
  const chordMidSquare = createThickSegments([], { color: PALETTE.black, width: 2.5 });
  chordMidSquare.renderOrder = 5;
  const midpointLabel = createLabel('', 'label curve-label-small');
  scene.add(polyline, worstGap, worstRing, vertexDots, worstLabel, midpointDot, chordMidSquare, midpointLabel);
  let splitLabels: CSS2DObject[] = [];
  const labels = createLabelLayer(ctx.overlay);

  // ---- controls ------------------------------------------------------------------------------------
  const settings = addCurveRow(ctx.controls);
  const presetSelect = addChoice(
    settings,
    'Curve',
    SCHEMA.preset,
    (name) => PRESET_TEXT[name],
    preset,
    (value) => {
      preset = value;
      const points = presetPoints(value);
      if (points) {
        targetPoints = points;
        shownPoints = [...points];
        editor.setPoints(points);
      }
      redraw();
      ctx.setParams(points ? { preset } : { preset, points: editor.points() });
    },
    ctx.signal,
  );
  const toleranceRange = addRange(
    settings,
    'Tolerance',
    rangeOf(SCHEMA.tolerance, 0.01),
    tolerance,
    (value) => {
      tolerance = value;
      redraw();
      ctx.setParams({ tolerance });
    },
    ctx.signal,
  );

  const toggles = document.createElement('fieldset');
  toggles.className = 'curve-rule-toggles';
  const legend = document.createElement('legend');
  legend.textContent = 'Split when any of these rules says so';
  toggles.append(legend);
  ctx.controls.append(toggles);
  const checkboxes = new Map<SubdivisionRule, HTMLInputElement>();
  for (const rule of SUBDIVISION_RULES) {
    const box = addCheckbox(
      toggles,
      `${RULE_LETTERS[rule]} ${RULE_NAMES[rule]}`,
      enabled.has(rule),
      (on) => {
        if (on) enabled.add(rule);
        else enabled.delete(rule);
        redraw();
        ctx.setParams({ [rule]: on });
      },
      ctx.signal,
    );
    box.dataset.rule = rule;
    box.parentElement!.title = RULE_DESCRIPTIONS[rule];
    checkboxes.set(rule, box);
  }

  const stats = addCurveRow(ctx.controls);
  const setSegments = addStat(stats, 'Segments', 'segments');
  const setSplits = addStat(stats, 'Splits', 'splits');
  const setError = addStat(stats, 'Max error (measured)', 'error');
  const setCertified = addStat(stats, 'Certified B', 'certified');
  // The certified comparison is about rule B: shown only while B is on.
  const certifiedStat = stats.querySelector('[data-stat="certified"]')!.parentElement!;

  // ---- state -> scene --------------------------------------------------------------------------------
  function redraw(): void {
    const curve = editor.curve();
    const rules = SUBDIVISION_RULES.filter((r) => enabled.has(r));
    const outcome = tessellateWith(curve, rules, tolerance);
    setThickSegments(polyline, polylineToPairs(Array.from(outcome.points), 2));
    vertexDots.geometry.dispose();
    vertexDots.geometry = discsGeometry(outcome.points, 0.055);

    // One label per split, at the new vertex, naming every rule that fired there.
    for (const label of splitLabels) {
      scene.remove(label);
      label.element.remove();
    }
    // Each label sits a little way off the curve along its left-hand normal, so labels fan out
    // around a bend instead of piling onto the polyline; many splits get a smaller style.
    const worldPerPixel = (editor.camera.top - editor.camera.bottom) / Math.max(1, view.height);
    const offset = (outcome.splits.length > 12 ? 13 : 17) * worldPerPixel;
    const dense = outcome.splits.length > 12 ? ' dense' : '';
    const tangent = new Float64Array(2);
    splitLabels = outcome.splits.map((split) => {
      const text = split.forcedByMinDepth ? 'min' : split.rules.map((r) => RULE_LETTERS[r]).join('');
      const label = createLabel(text, `label curve-split-label${dense}`);
      curveDerivativeAt(curve, split.tMid, tangent);
      const length = Math.hypot(tangent[0]!, tangent[1]!) || 1;
      label.position.set(
        split.pMid[0]! - (tangent[1]! / length) * offset,
        split.pMid[1]! + (tangent[0]! / length) * offset,
        0.5,
      );
      scene.add(label);
      return label;
    });

    // The measured error, and where it happens.
    const error = measurePolylineError(curve, outcome.params, outcome.points, { samplesPerSegment: 256 });
    const ratio = error.maxError / tolerance;
    const within = error.maxError <= tolerance;
    const worst = evaluateCurve(curve, error.worstT, new Float64Array(2));
    const nearest = nearestOnSegment(worst, outcome.points, error.worstSegment);
    const showWorst = error.maxError > 1e-9;
    setThickSegments(worstGap, showWorst ? [worst[0]!, worst[1]!, 0.4, nearest[0], nearest[1], 0.4] : []);
    setThickSegments(worstRing, showWorst ? circlePairs(worst[0]!, worst[1]!, 0.09, 32, 0.4) : []);
    // Named on the figure only when it breaks the tolerance; the numbers below always give it.
    worstLabel.visible = showWorst && !within;
    worstLabel.position.set(worst[0]!, worst[1]!, 0.5);
    // Put the label on the far side of the curve from the polyline, off both lines.
    worstLabel.center.set(0.5, worst[1]! >= nearest[1] ? 1.4 : -0.4);
    worstLabel.element.textContent = `worst: ${ratio.toFixed(2)} × tolerance ${within ? '✓' : '✗'}`;

    // On the worst span, show where the midpoint test looked and how far apart it found the two points.
    const t0 = outcome.params[error.worstSegment]!;
    const t1 = outcome.params[error.worstSegment + 1]!;
    const curveMid = evaluateCurve(curve, (t0 + t1) / 2, new Float64Array(2));
    const chordMid: [number, number] = [
      (outcome.points[error.worstSegment * 2]! + outcome.points[error.worstSegment * 2 + 2]!) / 2,
      (outcome.points[error.worstSegment * 2 + 1]! + outcome.points[error.worstSegment * 2 + 3]!) / 2,
    ];
    const midGap = Math.hypot(curveMid[0]! - chordMid[0], curveMid[1]! - chordMid[1]);
    midpointDot.geometry.dispose();
    midpointDot.geometry = discsGeometry(!within ? curveMid : [], 0.07);
    setThickSegments(chordMidSquare, !within ? squarePairs(chordMid[0], chordMid[1], 0.1, 0.45) : []);
    midpointLabel.visible = !within;
    midpointLabel.position.set(chordMid[0], chordMid[1], 0.5);
    midpointLabel.center.set(0.5, -0.7);
    midpointLabel.element.textContent = `midpoints of this span: ${midGap.toFixed(3)} apart`;

    setSegments(String(outcome.segments));
    setError(`${error.maxError.toFixed(3)} = ${ratio.toFixed(2)} × tolerance (${within ? '✓ within' : '✗ over'})`);
    const counts = rules
      .map((r) => [r, outcome.splits.filter((s) => s.rules.includes(r)).length] as const)
      .map(([r, n]) => `${RULE_LETTERS[r]} ${n}`);
    setSplits(rules.length === 0 ? 'none: no rule is on' : `${outcome.splits.length} (${counts.join(', ')})`);
    certifiedStat.hidden = !enabled.has('bound');
    if (enabled.has('bound')) {
      const certified = tessellateWith(curve, ['bound'], tolerance);
      const midpointOnly = tessellateWith(curve, ['midpoint'], tolerance);
      const midpointError = measurePolylineError(curve, midpointOnly.params, midpointOnly.points, {
        samplesPerSegment: 256,
      }).maxError;
      setCertified(
        `${certified.segments} segments with B alone, every one within the tolerance by proof; ` +
          `M alone: ${midpointOnly.segments}, measured error ${(midpointError / tolerance).toFixed(2)} × tolerance`,
      );
    }
    ctx.requestRender();
  }

  function syncControls(): void {
    presetSelect.value = preset;
    toleranceRange.input.value = String(tolerance);
    toleranceRange.output.textContent = String(tolerance);
    for (const [rule, box] of checkboxes) box.checked = enabled.has(rule);
  }

  let view: ViewRect = { x: 0, y: 0, width: 1, height: 1 };
  function layout(width: number, height: number): void {
    view = { x: 0, y: 0, width, height };
    editor.setView(view);
  }
  const size = ctx.size();
  layout(size.width, size.height);
  redraw();

  return {
    update(params) {
      const next = valuesOf(SCHEMA, params);
      preset = next.preset;
      tolerance = next.tolerance;
      enabled.clear();
      for (const rule of SUBDIVISION_RULES) if (next[rule]) enabled.add(rule);
      targetPoints = presetPoints(preset) ?? [...next.points];
      syncControls();
      if (ctx.reducedMotion) {
        shownPoints = [...targetPoints];
        editor.setPoints(targetPoints);
        redraw();
      } else {
        redraw();
        ctx.animate();
      }
    },
    tick(dt) {
      // A new step changed the curve: morph the control points there, re-tessellating each frame.
      const moving = glideToward(shownPoints, targetPoints, dt);
      editor.setPoints(shownPoints);
      redraw();
      return moving;
    },
    resize(width, height) {
      layout(width, height);
    },
    render() {
      const { height } = ctx.size();
      renderView(ctx.renderer, scene, editor.camera, view, height);
      labels.render(scene, editor.camera, view);
    },
    mainBounds: () => [editor.bounds('curve')],
    dispose() {
      labels.dispose();
      editor.dispose();
      disposeObject(scene);
    },
  };
}

/** The point of segment i of the polyline (flat 2D points) nearest to p. */
function nearestOnSegment(p: Float64Array, points: ArrayLike<number>, i: number): [number, number] {
  const ax = points[i * 2]!;
  const ay = points[i * 2 + 1]!;
  const bx = points[i * 2 + 2]!;
  const by = points[i * 2 + 3]!;
  const dx = bx - ax;
  const dy = by - ay;
  const length2 = dx * dx + dy * dy;
  const u = length2 > 0 ? Math.min(1, Math.max(0, ((p[0]! - ax) * dx + (p[1]! - ay) * dy) / length2)) : 0;
  return [ax + u * dx, ay + u * dy];
}
