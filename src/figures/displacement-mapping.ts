/**
 * Lesson "Displacement mapping": a patch pushed along its normal by a height map, tessellated by
 * the real tessellateAdaptive with its displacement option, under the three subdivision rules.
 *
 * Views (param view):
 *   mesh     left the min/max mipmap (level 0 is the map and the (s, t) square, with the accepted
 *            rectangles), right the displaced mesh; where the mesh misses the surface most, a
 *            vertical bar from the mesh up to the true surface says by how much;
 *   trace    the same panes, replaying the core's trace one visited rectangle per frame: the
 *            rectangle under test on level 0, the mipmap texels its height range came from on their
 *            level, the bound against the tolerance in words;
 *   normals  the same mesh twice, lit with the base patch's normals carried over (left) and with the
 *            normals recomputed from the displaced surface (right), under one camera.
 * The map: a procedural one rasterised at 256² (the PNGs in public/heightmaps are made the same
 * way), or an image the student picks (displacement-image.ts); a failed load changes nothing.
 * Sub-pixel dicing judges pixels through a fixed 80-pixel-high camera straight above the patch, so
 * the triangle count is the same on every screen (and stays small enough for the main thread).
 */
import { BufferGeometry, Mesh, MeshBasicMaterial, Scene, AmbientLight, DirectionalLight } from 'three';
import type { FigureContext, FigureInstance } from './figure.ts';
import type { ParamValues } from '../app/params.ts';
import type { AdaptiveEvent, DecisionEvent, MipmapQueryEvent, VisitEvent } from '../tess/adaptive-events.ts';
import { type AdaptiveResult, tessellateAdaptive } from '../tess/adaptive-tessellate.ts';
import { type BezierPatch, evaluatePatch, patchNormal } from '../tess/bezier-patch.ts';
import { makeCamera } from '../tess/camera.ts';
import { displacedPatches } from '../tess/displaced-patch.ts';
import type { SurfaceDisplacement } from '../tess/displaced-tessellation.ts';
import { type DisplacedSurface, type DisplacementRule, measureDisplacedError } from '../tess/displacement.ts';
import type { HeightMap } from '../tess/height-map.ts';
import type { Mesh as CoreMesh } from '../tess/mesh.ts';
import { heightFieldFromMap } from '../tess/minmax-mipmap.ts';
import { PROCEDURAL_HEIGHT_DESCRIPTIONS, type ProceduralHeightName, SPIKE_CENTER_S, SPIKE_CENTER_T, proceduralHeightMap } from '../tess/procedural-maps.ts';
import { createPatchStage, createSurfaceMesh, setSurfaceGeometry } from './patch-stage.ts';
import { patchFromParams } from './patch-editor.ts';
import { createTracePlayer } from './curve-trace-player.ts';
import { addCheckbox, addRange, addSelect, addStat } from './controls.ts';
import { createPyramidView } from './displacement-pyramid.ts';
import { HeightImageError, heightMapFromImageFile } from './displacement-image.ts';
import { createThickSegments, setThickSegments } from '../view/thick-lines.ts';
import { createLabel, setLabelText } from '../view/labels.ts';
import { meshToGeometry } from '../view/mesh-geometry.ts';
import { renderView, splitSideBySide, type ViewRect } from '../view/viewports.ts';
import { disposeObject } from '../view/dispose.ts';
import { PALETTE, ROLE } from '../view/palette.ts';

const MAP_NAMES = ['spike', 'spikes', 'bumps', 'ridges', 'noise', 'text', 'waves'] as const satisfies readonly ProceduralHeightName[];
const MAP_SIZE = 256;
/** The camera sub-pixel dicing measures pixels through: 80 px high, straight down on the 2 × 2 patch. */
const DICE_CAMERA = makeCamera({ eye: [0, 0, 4], target: [0, 0, 0], fovYDeg: 30, heightPx: 80 });
const RULE_WORDS: Record<DisplacementRule, string> = {
  midpoint: 'midpoint rule on displaced points',
  subpixel: 'sub-pixel dicing (80-pixel camera)',
  mipmap: 'min/max mipmap bound',
};
const MAX_WIRED_TRIANGLES = 12_000;
/** Above this many accepted rectangles the map is shown without their outlines (a solid mesh of lines). */
const MAX_OUTLINED_LEAVES = 2_500;
/** Half a texel: samples this close cannot step over a one-texel peak. */
const ERROR_SPACING = 0.5 / MAP_SIZE;

interface State {
  map: string;
  patch: string;
  amplitude: number;
  displace: boolean;
  rule: DisplacementRule;
  tolerance: number;
  view: 'mesh' | 'trace' | 'normals';
  event: number;
  speed: number;
}

function stateFrom(params: ParamValues): State {
  return {
    map: String(params.map),
    patch: String(params.patch),
    amplitude: Number(params.amplitude),
    displace: Boolean(params.displace),
    rule: String(params.rule) as DisplacementRule,
    tolerance: Number(params.tolerance),
    view: String(params.view) as State['view'],
    event: Number(params.event),
    speed: Number(params.speed),
  };
}

/** One visited rectangle of the trace, with what the mipmap said and what was decided. */
interface Visit {
  visit: VisitEvent;
  query: MipmapQueryEvent | null;
  decision: DecisionEvent | null;
}

interface Run {
  result: AdaptiveResult;
  mesh: CoreMesh;
  triangles: number;
  surfaces: DisplacedSurface[];
  /** Largest distance from the mesh to the displaced surface, and where. */
  error: number;
  worst: { s: number; t: number; patch: number };
  visits: Visit[];
  /** Leaves as (s0, s1, t0, t1) quadruples. */
  leafRects: Float64Array;
}

function visitsOf(events: readonly AdaptiveEvent[]): Visit[] {
  const visits: Visit[] = [];
  for (const e of events) {
    if (e.kind === 'visit') visits.push({ visit: e, query: null, decision: null });
    else if (e.kind === 'mipmap-query') visits[visits.length - 1]!.query = e;
    else if (e.kind === 'decision') visits[visits.length - 1]!.decision = e;
  }
  return visits;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state = stateFrom(initial);
  /** Rasterised maps by name (a few per session), plus the student's image under its own key. */
  const maps = new Map<string, { field: ReturnType<typeof heightFieldFromMap>; title: string }>();
  let custom: { field: ReturnType<typeof heightFieldFromMap>; title: string } | null = null;
  function mapOf(name: string): { field: ReturnType<typeof heightFieldFromMap>; title: string } {
    if (name === 'custom' && custom) return custom;
    const key = (MAP_NAMES as readonly string[]).includes(name) ? name : 'spike';
    let entry = maps.get(key);
    if (!entry) {
      entry = { field: heightFieldFromMap(proceduralHeightMap(key, MAP_SIZE), key), title: `${key}: ${PROCEDURAL_HEIGHT_DESCRIPTIONS[key as ProceduralHeightName]}` };
      maps.set(key, entry);
    }
    return entry;
  }

  // ---- panes -----------------------------------------------------------------------------------
  const pyramid = createPyramidView(ctx.renderer, ctx.overlay);
  const stage = createPatchStage(ctx);
  const surface = createSurfaceMesh();
  const wire = new Mesh(new BufferGeometry(), new MeshBasicMaterial({ color: ROLE.wire, wireframe: true, transparent: true, opacity: 0.4 }));
  const missBar = createThickSegments([], { color: PALETTE.vermillion, width: 4 });
  const missLabel = createLabel('', 'label');
  const currentOnSurface = createThickSegments([], { color: ROLE.highlight, width: 4 });
  stage.scene.add(surface, wire, missBar, missLabel, currentOnSurface);
  // Captions of the two normals views: plain overlay text at the top of each view.
  const normalCaptions = ['Base normals, carried over', 'Recomputed normals'].map((text) => {
    const div = document.createElement('div');
    div.className = 'label';
    div.style.position = 'absolute';
    div.textContent = text;
    ctx.overlay.append(div);
    return div;
  });
  // The left twin of the normals view: same mesh positions, the base patch's normals.
  const oldScene = new Scene();
  oldScene.add(new AmbientLight(0xffffff, 1.15));
  const oldSun = new DirectionalLight(0xffffff, 2.1);
  oldSun.position.set(2, -3, 5);
  oldScene.add(oldSun);
  const oldSurface = createSurfaceMesh();
  oldScene.add(oldSurface);

  // ---- controls --------------------------------------------------------------------------------
  const caption = document.createElement('p');
  caption.className = 'surface-caption';
  caption.dataset.stat = 'caption';
  caption.setAttribute('aria-live', 'polite');
  ctx.controls.append(caption);
  const setTriangles = addStat(ctx.controls, 'Triangles', 'triangles');
  const setError = addStat(ctx.controls, 'Largest distance to the displaced surface', 'error');
  const mapSelect = addSelect(ctx.controls, 'Height map', MAP_NAMES.map((name) => ({ value: name, text: name })), state.map, (value) => {
    state = { ...state, map: value };
    if (value !== 'custom') ctx.setParams({ map: value });
    recompute(true);
  }, ctx.signal);
  const displaceBox = addCheckbox(ctx.controls, 'Displacement on', state.displace, (on) => {
    state = { ...state, displace: on };
    ctx.setParams({ displace: on });
    recompute(false);
  }, ctx.signal);
  const ruleSelect = addSelect(ctx.controls, 'Rule', (['midpoint', 'subpixel', 'mipmap'] as const).map((rule) => ({ value: rule, text: RULE_WORDS[rule] })), state.rule, (value) => {
    state = { ...state, rule: value as DisplacementRule };
    ctx.setParams({ rule: value });
    recompute(false);
  }, ctx.signal);
  const amplitudeRange = addRange(ctx.controls, 'Amplitude', { min: 0, max: 0.5, step: 0.01 }, state.amplitude, (value) => {
    state = { ...state, amplitude: value };
    ctx.setParams({ amplitude: value });
    recompute(false);
  }, ctx.signal);
  const fileLabel = document.createElement('label');
  fileLabel.append('Load an image ');
  const fileInput = document.createElement('input');
  fileInput.type = 'file';
  fileInput.accept = 'image/*';
  fileInput.dataset.role = 'height-image';
  fileLabel.append(fileInput);
  const imageStatus = document.createElement('p');
  imageStatus.className = 'surface-caption';
  imageStatus.dataset.stat = 'image-status';
  imageStatus.setAttribute('role', 'status');
  ctx.controls.append(fileLabel, imageStatus);
  fileInput.addEventListener('change', () => {
    const file = fileInput.files?.[0];
    if (!file) return;
    loadImage(file);
  }, { signal: ctx.signal });

  const traceBox = document.createElement('div');
  const before = ctx.controls.childElementCount;
  const player = createTracePlayer(ctx, {
    count: 1,
    index: state.event,
    speed: state.speed,
    onIndex(index) {
      state = { ...state, event: index };
      ctx.setParams({ event: index });
      drawTrace();
    },
    onSpeed(speed) {
      state = { ...state, speed };
      ctx.setParams({ speed });
    },
  });
  // The player appends its rows to the controls; keep them in one box shown only in the trace view.
  while (ctx.controls.childElementCount > before) traceBox.append(ctx.controls.children[before]!);
  ctx.controls.append(traceBox);

  let run: Run | null = null;
  let disposed = false;

  async function loadImage(file: File): Promise<void> {
    imageStatus.textContent = `Reading ${file.name} …`;
    let map: HeightMap;
    try {
      map = await heightMapFromImageFile(file);
    } catch (error) {
      if (disposed) return;
      imageStatus.dataset.error = 'true';
      imageStatus.textContent = error instanceof HeightImageError || error instanceof Error ? `${error.message} The map was not changed.` : 'That file could not be read. The map was not changed.';
      return;
    }
    if (disposed) return;
    custom = { field: heightFieldFromMap(map, file.name), title: `your image ${file.name} (${map.width} × ${map.height})` };
    let option = [...mapSelect.options].find((o) => o.value === 'custom');
    if (!option) {
      option = new Option('', 'custom');
      mapSelect.add(option);
    }
    option.text = `your image: ${file.name}`;
    delete imageStatus.dataset.error;
    imageStatus.textContent = `Loaded ${file.name}: ${map.width} × ${map.height} pixels, brightness as height.`;
    state = { ...state, map: 'custom' };
    mapSelect.value = 'custom';
    recompute(true);
  }

  function patchOf(): BezierPatch {
    return patchFromParams(state.patch, [0]);
  }

  function tessellate(): Run {
    const patch = patchOf();
    const { field } = mapOf(state.map);
    const events: AdaptiveEvent[] = [];
    const onEvent = state.view === 'trace' ? (e: AdaptiveEvent) => events.push(e) : undefined;
    const displacement: SurfaceDisplacement = { field, amplitude: state.amplitude, rule: state.rule, camera: DICE_CAMERA };
    const result = tessellateAdaptive([patch], {
      tolerance: state.tolerance,
      ...(state.displace ? { displacement } : {}),
      ...(onEvent ? { onEvent } : {}),
    });
    const surfaces = displacedPatches([patch], field, { amplitude: state.displace ? state.amplitude : 0 });
    const measured = measureDisplacedError(surfaces, result.mesh, { maxParamSpacing: ERROR_SPACING, samplesPerEdge: 2 });
    const rects = new Float64Array(result.leaves.count * 4);
    for (let k = 0; k < result.leaves.count; k++) {
      const o = k * 5;
      rects[k * 4] = result.leaves.data[o + 1]!;
      rects[k * 4 + 1] = result.leaves.data[o + 2]!;
      rects[k * 4 + 2] = result.leaves.data[o + 3]!;
      rects[k * 4 + 3] = result.leaves.data[o + 4]!;
    }
    return {
      result,
      mesh: result.mesh,
      triangles: result.mesh.indices.length / 3,
      surfaces,
      error: measured.maxError,
      worst: { s: measured.worstS, t: measured.worstT, patch: measured.worstPatch },
      visits: visitsOf(events),
      leafRects: rects,
    };
  }

  /** The base patch's normals at the mesh's (s, t): what a renderer would have without recomputing. */
  function carriedOverNormals(mesh: CoreMesh, patch: BezierPatch): Float32Array {
    const out = new Float32Array(mesh.normals.length);
    const n = new Float64Array(3);
    for (let v = 0; v < mesh.params.length / 2; v++) {
      patchNormal(patch, mesh.params[v * 2]!, mesh.params[v * 2 + 1]!, n);
      out[v * 3] = n[0]!;
      out[v * 3 + 1] = n[1]!;
      out[v * 3 + 2] = n[2]!;
    }
    return out;
  }

  function recompute(reframe: boolean): void {
    run = tessellate();
    const { mesh } = run;
    setSurfaceGeometry(surface, mesh);
    wire.geometry.dispose();
    wire.geometry = surface.geometry;
    oldSurface.geometry.dispose();
    const old = meshToGeometry({ ...mesh, normals: carriedOverNormals(mesh, patchOf()) });
    oldSurface.geometry = old;
    pyramid.setMipmap(mapOf(state.map).field.mipmap);
    if (reframe) frameView();
    player.setCount(Math.max(1, run.visits.length));
    syncControls();
    draw();
  }

  /**
   * The whole patch, except on the one-spike map outside the trace: a needle 1/128 of the patch
   * wide is invisible from afar, so the camera moves in on it, lower, to see it from the side.
   */
  function frameView(): void {
    const patch = patchOf();
    if (state.map !== 'spike' || state.view === 'trace') {
      stage.frame(patch.points, 0.95);
      return;
    }
    const around: number[] = [];
    const p = new Float64Array(3);
    for (const [ds, dt] of [[-1, -1], [1, -1], [-1, 1], [1, 1]] as const) {
      evaluatePatch(patch, SPIKE_CENTER_S + ds * 0.15, SPIKE_CENTER_T + dt * 0.15, p);
      around.push(p[0]!, p[1]!, p[2]!);
    }
    evaluatePatch(patch, SPIKE_CENTER_S, SPIKE_CENTER_T, p);
    around.push(p[0]!, p[1]!, p[2]! + state.amplitude);
    stage.frame(around, 0.9, [0.9, -1.5, 0.7]);
  }

  function syncControls(): void {
    mapSelect.value = state.map;
    displaceBox.checked = state.displace;
    ruleSelect.value = state.rule;
    ruleSelect.disabled = !state.displace;
    amplitudeRange.input.value = String(state.amplitude);
    amplitudeRange.output.textContent = state.amplitude.toFixed(2);
    traceBox.hidden = state.view !== 'trace';
  }

  const worstPoint = new Float64Array(3);
  function draw(): void {
    if (!run) return;
    const r = run;
    setTriangles(r.triangles.toLocaleString('en'));
    setError(`${r.error.toFixed(4)} (tolerance ${state.tolerance})`);
    ctx.controls.dataset.triangles = String(r.triangles);
    // Wires on tens of thousands of triangles turn the surface dark (and cost a software rasteriser
    // seconds); sub-pixel dicing keeps them, since its density is the point.
    wire.visible = state.view !== 'normals' && (r.triangles <= MAX_WIRED_TRIANGLES || (state.displace && state.rule === 'subpixel'));
    // The worst miss: a bar from the mesh's point to the surface's, when it breaks the tolerance.
    const missPairs: number[] = [];
    missLabel.visible = false;
    if (state.view !== 'normals' && r.error > state.tolerance && state.displace) {
      r.surfaces[r.worst.patch]!.pointAt(r.worst.s, r.worst.t, worstPoint);
      const [x, y, z] = worstPoint;
      const flatZ = z! - r.error; // the mesh lies below the peak it missed (heights push outwards)
      missPairs.push(x!, y!, flatZ, x!, y!, z!);
      missLabel.position.set(x!, y!, z!);
      setLabelText(missLabel, `missed by ${r.error.toFixed(3)}`);
      missLabel.visible = true;
    }
    setThickSegments(missBar, missPairs);
    if (state.view === 'trace') {
      drawTrace();
      return;
    }
    pyramid.setLeaves(r.leafRects.length / 4 <= MAX_OUTLINED_LEAVES ? r.leafRects : []);
    pyramid.setCurrent(null);
    pyramid.setQuery(null);
    setThickSegments(currentOnSurface, []);
    const title = mapOf(state.map).title;
    caption.textContent =
      state.view === 'normals'
        ? `The same ${r.triangles.toLocaleString('en')} triangles, lit twice. Left: the flat patch's normals, carried over: the light cannot see the ${state.map === 'custom' ? 'image' : state.map}. Right: normals of the displaced surface.`
        : state.displace
          ? `Map ${title}. Subdivision: ${RULE_WORDS[state.rule]}.${r.error > state.tolerance ? ' The red bar is the largest miss.' : ' Within the tolerance everywhere.'}`
          : 'Displacement off: the patch alone, split by the midpoint rule.';
    ctx.requestRender();
  }

  const edgePoint = new Float64Array(3);
  function drawTrace(): void {
    if (!run) return;
    const visits = run.visits;
    const frame = Math.max(0, Math.min(state.event, visits.length - 1));
    player.setIndex(frame);
    const v = visits[frame];
    if (!v) {
      caption.textContent = 'Displacement is off: there is no displaced surface to test.';
      ctx.requestRender();
      return;
    }
    // Accepted so far on level 0; the rectangle under test; the texels its height range came from.
    const accepted: number[] = [];
    for (let k = 0; k <= frame; k++) {
      const w = visits[k]!;
      if (w.decision?.decision === 'accept') accepted.push(w.visit.s0, w.visit.s1, w.visit.t0, w.visit.t1);
    }
    pyramid.setLeaves(accepted.length / 4 <= MAX_OUTLINED_LEAVES ? accepted : []);
    const { s0, s1, t0, t1 } = v.visit;
    pyramid.setCurrent([s0, s1, t0, t1]);
    pyramid.setQuery(v.query && v.query.level >= 0 ? v.query : null);
    // The rectangle's border on the displaced surface (16 samples per edge).
    const surfaceNow = run.surfaces[v.visit.patchIndex]!;
    const pairs: number[] = [];
    const edge = (sa: number, ta: number, sb: number, tb: number): void => {
      for (let k = 0; k < 16; k++) {
        surfaceNow.pointAt(sa + ((sb - sa) * k) / 16, ta + ((tb - ta) * k) / 16, edgePoint);
        pairs.push(edgePoint[0]!, edgePoint[1]!, edgePoint[2]! + 0.004);
        surfaceNow.pointAt(sa + ((sb - sa) * (k + 1)) / 16, ta + ((tb - ta) * (k + 1)) / 16, edgePoint);
        pairs.push(edgePoint[0]!, edgePoint[1]!, edgePoint[2]! + 0.004);
      }
    };
    edge(s0, t0, s1, t0);
    edge(s1, t0, s1, t1);
    edge(s1, t1, s0, t1);
    edge(s0, t1, s0, t0);
    setThickSegments(currentOnSurface, pairs);
    caption.textContent = describeVisit(v, frame, visits.length);
    ctx.requestRender();
  }

  function describeVisit(v: Visit, frame: number, count: number): string {
    const { s0, s1, t0, t1, depth } = v.visit;
    const where = `Rectangle ${frame + 1} of ${count} (depth ${depth}), s ${fmt(s0)}–${fmt(s1)}, t ${fmt(t0)}–${fmt(t1)}.`;
    const decision = v.decision ? (v.decision.decision === 'accept' ? 'accept it' : v.decision.decision.replace('split-', 'split in ').replace('in both', 'both ways')) : '';
    const q = v.query;
    if (!q) {
      return `${where} The ${RULE_WORDS[state.rule]} does not read the mipmap; decision: ${decision}.`;
    }
    const source = q.level < 0 ? 'the formula' : q.exact ? `level 0 (exact, texels ${q.i0}–${q.i1} × ${q.j0}–${q.j1})` : `level ${q.level}, texels ${q.i0}–${q.i1} × ${q.j0}–${q.j1}`;
    const verdict = q.bound <= q.tolerance ? '≤' : '>';
    return `${where} Heights ${q.minHeight.toFixed(2)}–${q.maxHeight.toFixed(2)} from ${source}: the surface can leave its triangles by up to ${q.bound.toFixed(4)} ${verdict} tolerance ${q.tolerance}, so ${decision}.`;
  }

  // ---- layout and drawing ----------------------------------------------------------------------
  let views: [ViewRect, ViewRect] = splitSideBySide(1, 1, 0.4, 8);
  function resize(width: number, height: number): void {
    views = splitSideBySide(width, height, state.view === 'normals' ? 0.5 : 0.4, 8);
    pyramid.resize(views[0]);
    stage.setAspect(views[1].width, views[1].height);
    normalCaptions.forEach((div, k) => {
      div.style.left = `${views[k]!.x + 12}px`;
      div.style.top = '10px';
    });
  }
  const size = ctx.size();
  resize(size.width, size.height);
  recompute(true);

  return {
    update(params) {
      const next = stateFrom(params);
      const mapChanged = next.map !== state.map && !(state.map === 'custom' && custom === null);
      const again =
        mapChanged || next.patch !== state.patch || next.amplitude !== state.amplitude || next.displace !== state.displace ||
        next.rule !== state.rule || next.tolerance !== state.tolerance || (next.view === 'trace') !== (state.view === 'trace');
      const reframe = next.patch !== state.patch || next.view !== state.view || next.map !== state.map;
      const viewChanged = next.view !== state.view;
      state = next;
      player.setSpeed(state.speed);
      if (viewChanged) {
        const s = ctx.size();
        resize(s.width, s.height);
      }
      if (again) recompute(reframe);
      else {
        syncControls();
        draw();
      }
    },
    tick(dt) {
      return player.tick(dt);
    },
    resize,
    render() {
      const height = ctx.size().height;
      const normals = state.view === 'normals';
      for (const div of normalCaptions) div.hidden = !normals;
      if (normals) {
        pyramid.hide(views[0]);
        renderView(ctx.renderer, oldScene, stage.camera, views[0], height);
        stage.render(views[1], height);
        return;
      }
      pyramid.render(views[0], height);
      stage.render(views[1], height);
    },
    dispose() {
      disposed = true;
      player.pause();
      // wire shares the surface's geometry: drop it from the scene first so it is disposed once.
      stage.scene.remove(wire);
      (wire.material as MeshBasicMaterial).dispose();
      pyramid.dispose();
      for (const div of normalCaptions) div.remove();
      disposeObject(oldScene);
      stage.dispose();
    },
  };
}

function fmt(value: number): string {
  return String(Number(value.toFixed(4)));
}
