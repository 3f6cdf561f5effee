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
 * the triangle count is the same on every screen.
 *
 * The tessellation, its measurement and the trace run in a Web Worker (displacement-jobs.ts), latest
 * request wins: while a job runs, the last result stays on screen under a progress badge with a
 * Cancel button (Escape does the same and puts the controls back to what is shown); a failure is
 * said in the figure and leaves the last result. The page builds only the map's mipmap (for the
 * pyramid, milliseconds) and, for the trace, the outline of one rectangle per frame.
 *
 * This module is the orchestration (state, controls, jobs, words); the panes that draw are in
 * displacement-panes.ts.
 */
import type { FigureContext, FigureInstance } from '../figure.ts';
import { type ParamValues, rangeOf, valuesOf, type ValuesOf } from '../params.ts';
import { DISPLACEMENT_FIGURE_CATALOG } from './displacement-catalog.ts';
import { type BezierPatch, evaluatePatch } from '../../tess/patches/bezier-patch.ts';
import { displacedPatches } from '../../tess/displacement/displaced-patch.ts';
import type { DisplacedSurface } from '../../tess/displacement/displaced-surface.ts';
import type { DisplacementRule } from '../../tess/displacement/displaced-tessellation.ts';
import type { HeightMap } from '../../tess/displacement/height-map.ts';
import { heightFieldFromMap } from '../../tess/displacement/minmax-mipmap.ts';
import {
  PROCEDURAL_HEIGHT_DESCRIPTIONS,
  SPIKE_CENTER_S,
  SPIKE_CENTER_T,
} from '../../tess/displacement/procedural-maps.ts';
import { patchFromParams } from '../surfaces/patch-editor.ts';
import { createTracePlayer } from '../shared/trace-player.ts';
import { drawLimitFor } from '../../view/draw-limit.ts';
import { previewNote } from '../../view/display-decimation.ts';
import { addCheckbox, addChoice, addRange, addSelect, addStat, choiceOf } from '../shared/controls.ts';
import { createDisplacementPanes } from './displacement-panes.ts';
import { HeightImageError, heightMapFromImageFile } from './displacement-image.ts';
import {
  type DisplacementJobRequest,
  type DisplacementJobResponse,
  type DisplacementJobResult,
  type HeightSource,
  type TraceVisit,
  traceDecisionAt,
  traceLength,
  traceVisitAt,
} from './displacement-protocol.ts';
import { type MappedHeightField, proceduralHeightField } from '../../tess/displacement/procedural-fields.ts';
import { LatestJobChannel } from '../shared/worker-channel.ts';

/** The text map is looked at from the front, well above it, so the word reads. */
const TEXT_VIEW_FROM = [0.15, -1, 1.6] as const;
const SCHEMA = DISPLACEMENT_FIGURE_CATALOG['displacement-mapping'].params;
/** The map a student's image goes by (it cannot travel in a link). */
const CUSTOM_MAP = 'custom';
type DisplacementValues = ValuesOf<typeof SCHEMA>;
/** The link's values (valuesOf), except that the map may also be the student's image. */
type State = Omit<DisplacementValues, 'map'> & { readonly map: DisplacementValues['map'] | typeof CUSTOM_MAP };
const RULE_WORDS: Readonly<Record<DisplacementRule, string>> = {
  midpoint: 'midpoint rule on displaced points',
  subpixel: 'sub-pixel dicing (80-pixel camera)',
  mipmap: 'min/max mipmap bound',
};
const MAX_WIRED_TRIANGLES = 12_000;
/** Above this many accepted rectangles the map is shown without their outlines (a solid mesh of lines). */
const MAX_OUTLINED_LEAVES = 2_500;
/** Slider drags send one request when the thumb rests this long, not one per input event. */
const SLIDER_SETTLE_MS = 120;

/** What a job depends on: two states with the same key give the same result. */
interface JobState extends Pick<State, 'map' | 'patch' | 'amplitude' | 'displace' | 'rule' | 'tolerance'> {
  /** The trace view replays the splitter: record its events. */
  trace: boolean;
  /** Which of the student's images (0 for a procedural map): a new file is a new state. */
  image: number;
}

function jobStateOf(state: State, image: number): JobState {
  const { map, patch, amplitude, displace, rule, tolerance } = state;
  return {
    map,
    patch,
    amplitude,
    displace,
    rule,
    tolerance,
    trace: state.view === 'trace',
    image: map === CUSTOM_MAP ? image : 0,
  };
}

function jobKey(job: JobState): string {
  return JSON.stringify(job);
}

/** A finished job as the figure draws it, with the state it was computed for. */
interface Run {
  job: JobState;
  map: MapEntry;
  result: DisplacementJobResult;
  triangles: number;
  /** The displaced surface on the page: the trace outlines one rectangle on it per frame. */
  surfaces: DisplacedSurface[];
}

interface MapEntry {
  field: MappedHeightField;
  title: string;
  source: HeightSource;
  /** The student's images are numbered from 1; 0 for a procedural map. */
  image: number;
}

export function mount(ctx: FigureContext, initial: ParamValues): FigureInstance {
  let state: State = valuesOf(SCHEMA, initial);
  /** The student's image, once loaded (the procedural maps are cached by procedural-fields.ts). */
  let custom: MapEntry | null = null;
  function mapOf(name: State['map']): MapEntry {
    if (name === CUSTOM_MAP && custom) return custom;
    const key = name === CUSTOM_MAP ? 'spike' : name;
    return {
      field: proceduralHeightField(key),
      title: `${key}: ${PROCEDURAL_HEIGHT_DESCRIPTIONS[key]}`,
      source: { kind: 'procedural', name: key },
      image: 0,
    };
  }

  // ---- panes (displacement-panes.ts) -----------------------------------------------------------
  const panes = createDisplacementPanes(ctx, () => cancelJob());
  const { pyramid, stage } = panes;

  // ---- controls --------------------------------------------------------------------------------
  ctx.controls.dataset.jobState = 'busy';
  const caption = document.createElement('p');
  caption.className = 'surface-caption';
  caption.dataset.stat = 'caption';
  caption.setAttribute('aria-live', 'polite');
  ctx.controls.append(caption);
  const setTriangles = addStat(ctx.controls, 'Triangles', 'triangles');
  const setError = addStat(ctx.controls, 'Largest distance to the displaced surface', 'error');
  const preview = document.createElement('p');
  preview.className = 'surface-caption';
  preview.dataset.stat = 'decimation';
  preview.hidden = true;
  ctx.controls.append(preview);
  const drawLimit = drawLimitFor(ctx.renderer);
  // Not addChoice: once an image is loaded the menu also offers it, under CUSTOM_MAP.
  const mapSelect = addSelect(
    ctx.controls,
    'Height map',
    SCHEMA.map.values.map((name) => ({ value: name, text: name })),
    state.map,
    (value) => {
      const map = value === CUSTOM_MAP ? CUSTOM_MAP : choiceOf(SCHEMA.map, value);
      state = { ...state, map };
      if (map !== CUSTOM_MAP) ctx.setParams({ map });
      requestRun(true);
    },
    ctx.signal,
  );
  const displaceBox = addCheckbox(
    ctx.controls,
    'Displacement on',
    state.displace,
    (on) => {
      state = { ...state, displace: on };
      ctx.setParams({ displace: on });
      requestRun(false);
    },
    ctx.signal,
  );
  const ruleSelect = addChoice(
    ctx.controls,
    'Rule',
    SCHEMA.rule,
    (rule) => RULE_WORDS[rule],
    state.rule,
    (rule) => {
      state = { ...state, rule };
      ctx.setParams({ rule });
      requestRun(false);
    },
    ctx.signal,
  );
  const amplitudeRange = addRange(
    ctx.controls,
    'Amplitude',
    rangeOf(SCHEMA.amplitude, 0.01),
    state.amplitude,
    (value) => {
      state = { ...state, amplitude: value };
      ctx.setParams({ amplitude: value });
      requestRun(false, SLIDER_SETTLE_MS);
    },
    ctx.signal,
  );
  const fileLabel = document.createElement('label');
  fileLabel.append('Load an image ');
  const fileInput = document.createElement('input');
  fileInput.type = 'file';
  fileInput.accept = 'image/*';
  fileInput.dataset.role = 'height-image';
  fileLabel.append(fileInput);
  const imageStatus = document.createElement('p');
  imageStatus.className = 'surface-caption reserved-status';
  imageStatus.dataset.stat = 'image-status';
  imageStatus.setAttribute('role', 'status');
  // What the worker is doing or did, in words (the badge says it over the figure too).
  const jobStatus = document.createElement('p');
  jobStatus.className = 'displacement-job-status';
  jobStatus.dataset.stat = 'job-status';
  ctx.controls.append(fileLabel, imageStatus, jobStatus);
  fileInput.addEventListener(
    'change',
    () => {
      const file = fileInput.files?.[0];
      if (!file) return;
      loadImage(file);
    },
    { signal: ctx.signal },
  );
  // Escape stops a job from anywhere on the page (it turns no page, so nothing else wants it).
  window.addEventListener(
    'keydown',
    (event) => {
      if (event.key !== 'Escape' || event.defaultPrevented || !channel.isBusy) return;
      event.preventDefault();
      cancelJob();
    },
    { signal: ctx.signal },
  );

  const traceBox = document.createElement('div');
  const before = ctx.controls.childElementCount;
  const player = createTracePlayer(ctx, {
    count: 1,
    index: state.event,
    speed: state.speed,
    speedRange: rangeOf(SCHEMA.speed, 0.5),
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

  /** The result on screen (null until the first job answers). */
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
      imageStatus.textContent =
        error instanceof HeightImageError || error instanceof Error
          ? `${error.message} The map was not changed.`
          : 'That file could not be read. The map was not changed.';
      return;
    }
    if (disposed) return;
    custom = {
      field: heightFieldFromMap(map, file.name),
      title: `your image ${file.name} (${map.width} × ${map.height})`,
      source: { kind: 'image', name: file.name, map },
      image: (custom?.image ?? 0) + 1,
    };
    nameCustomOption(file.name);
    delete imageStatus.dataset.error;
    imageStatus.textContent = `Loaded ${file.name}: ${map.width} × ${map.height} pixels, brightness as height.`;
    state = { ...state, map: CUSTOM_MAP };
    mapSelect.value = CUSTOM_MAP;
    requestRun(true);
  }

  function nameCustomOption(fileName: string): void {
    let option = [...mapSelect.options].find((o) => o.value === CUSTOM_MAP);
    if (!option) {
      option = new Option('', CUSTOM_MAP);
      mapSelect.add(option);
    }
    option.text = `your image: ${fileName}`;
  }

  function patchOf(name: State['patch']): BezierPatch {
    return patchFromParams(name, [0]);
  }

  // ---- jobs ------------------------------------------------------------------------------------
  const channel = new LatestJobChannel<DisplacementJobRequest, DisplacementJobResponse>(
    () => new Worker(new URL('./displacement-worker.ts', import.meta.url), { type: 'module' }),
    (id, message) => ({ kind: 'failed', id, final: true, message: `the displacement worker failed: ${message}` }),
  );
  /** The key of the job in flight (or on screen, when none is): asking for it again sends nothing. */
  let pendingKey = '';
  /** Reframe the view when the next result arrives (a newer request keeps an older one's wish). */
  let reframePending = false;
  let settleTimer: ReturnType<typeof setTimeout> | undefined;

  function setJobState(jobState: 'busy' | 'done' | 'error' | 'cancelled'): void {
    ctx.controls.dataset.jobState = jobState;
    ctx.setBusy(jobState === 'busy');
    panes.setBusy(jobState === 'busy');
  }

  function showProgress(text: string): void {
    panes.setProgressText(text);
    jobStatus.textContent = `${text} The figure shows the last result until the new one is ready.`;
  }

  /** Asks the worker for the current state's result (after `delayMs`, for slider drags). */
  function requestRun(reframe: boolean, delayMs = 0): void {
    reframePending ||= reframe;
    clearTimeout(settleTimer);
    if (delayMs > 0) {
      settleTimer = setTimeout(() => requestRun(false), delayMs);
      return;
    }
    const job = jobStateOf(state, custom?.image ?? 0);
    const key = jobKey(job);
    if (run && jobKey(run.job) === key) {
      // The state on screen (a slider back at its value): a job in flight for another is not wanted.
      if (channel.isBusy) {
        channel.stop();
        jobStatus.textContent = '';
      }
      panes.setFailure(null);
      setJobState('done');
      pendingKey = key;
      if (reframePending) frameView(run.job);
      reframePending = false;
      ctx.requestRender();
      return;
    }
    if (key === pendingKey && channel.isBusy) return;
    pendingKey = key;
    const map = mapOf(job.map);
    setJobState('busy');
    showProgress('Tessellating…');
    channel.send(
      {
        kind: 'displace',
        patch: patchOf(job.patch),
        source: map.source,
        displace: job.displace,
        amplitude: job.amplitude,
        rule: job.rule,
        tolerance: job.tolerance,
        trace: job.trace,
        drawLimit,
      },
      (response) => onResponse(response, job, map),
    );
  }

  function onResponse(response: DisplacementJobResponse, job: JobState, map: MapEntry): void {
    if (disposed) return;
    switch (response.kind) {
      case 'progress':
        showProgress(
          response.stage === 'tessellating'
            ? 'Tessellating…'
            : `Measuring error… ${Math.round(response.fraction * 100)} %`,
        );
        return;
      case 'failed':
        panes.setFailure(
          `Could not compute this state: ${response.message}. ${run ? 'The last result is still shown.' : 'Change a setting to try again.'}`,
        );
        jobStatus.textContent = '';
        pendingKey = run ? jobKey(run.job) : '';
        setJobState('error');
        return;
      case 'result': {
        panes.setFailure(null);
        const { tessellateMs, measureMs } = response;
        jobStatus.textContent = `Computed in the background: tessellation ${seconds(tessellateMs)}, error measurement ${seconds(measureMs)}.`;
        show({
          job,
          map,
          result: response,
          triangles: response.mesh.indices.length / 3,
          surfaces: displacedPatches([patchOf(job.patch)], map.field, { amplitude: job.displace ? job.amplitude : 0 }),
        });
        setJobState('done');
        return;
      }
    }
  }

  /** Stops the job in flight and puts the controls (and the link) back to the result on screen. */
  function cancelJob(): void {
    clearTimeout(settleTimer);
    if (!channel.isBusy) return;
    channel.stop();
    setJobState('cancelled');
    if (!run) {
      pendingKey = '';
      jobStatus.textContent = 'Cancelled before the first result: change a setting to compute again.';
      return;
    }
    const { map, patch, amplitude, displace, rule, tolerance } = run.job;
    state = { ...state, map, patch, amplitude, displace, rule, tolerance };
    if (map === CUSTOM_MAP && custom !== run.map) {
      // A newer image was cancelled: the one on screen is the map again.
      custom = run.map;
      nameCustomOption(run.map.source.name);
      imageStatus.textContent = `Cancelled: the map is ${run.map.source.name} again.`;
    }
    pendingKey = jobKey(run.job);
    reframePending = false;
    ctx.setParams({ ...(map === CUSTOM_MAP ? {} : { map }), amplitude, displace, rule });
    jobStatus.textContent = 'Cancelled: the figure and the controls show the last result.';
    syncControls();
    draw();
  }

  function show(next: Run): void {
    run = next;
    panes.setMesh(next.result.mesh, next.result.carriedOverNormals, next.result.drawnCorners);
    pyramid.setMipmap(next.map.field.mipmap);
    if (reframePending) frameView(next.job);
    reframePending = false;
    player.setCount(Math.max(1, traceLength(next.result.trace)));
    syncControls();
    draw();
  }

  /** The points a close-up frames (the spike and the patch around it), or null for the whole patch. */
  let closeUp: number[] | null = null;

  /**
   * The whole patch, except on the one-spike map outside the trace: a needle 1/128 of the patch
   * wide is invisible from afar, so the camera moves in on it, lower, to see it from the side.
   */
  function frameView(job: JobState): void {
    const patch = patchOf(job.patch);
    closeUp = null;
    if (job.map === 'text' && !job.trace) {
      // Letters read from above, not from the low side the spike is seen from.
      stage.frame(patch.points, 0.95, TEXT_VIEW_FROM);
      return;
    }
    if (job.map !== 'spike' || job.trace) {
      stage.frame(patch.points, 0.95);
      return;
    }
    const around: number[] = [];
    const p = new Float64Array(3);
    for (const [ds, dt] of [
      [-1, -1],
      [1, -1],
      [-1, 1],
      [1, 1],
    ] as const) {
      evaluatePatch(patch, SPIKE_CENTER_S + ds * 0.15, SPIKE_CENTER_T + dt * 0.15, p);
      around.push(p[0]!, p[1]!, p[2]!);
    }
    evaluatePatch(patch, SPIKE_CENTER_S, SPIKE_CENTER_T, p);
    around.push(p[0]!, p[1]!, p[2]! + job.amplitude);
    stage.frame(around, 0.9, [0.9, -1.5, 0.7]);
    closeUp = around;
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

  /** Draws the result on screen; the words describe the state it was computed for (run.job). */
  function draw(): void {
    if (!run) {
      caption.textContent = 'Tessellating in the background…';
      ctx.requestRender();
      return;
    }
    const r = run;
    const job = r.job;
    const { error } = r.result;
    setTriangles(r.triangles.toLocaleString('en'));
    const drawnCorners = r.result.drawnCorners;
    preview.hidden = !drawnCorners;
    preview.textContent = drawnCorners ? previewNote(drawnCorners.length / 3, r.triangles) : '';
    setError(`${error.toFixed(4)} (tolerance ${job.tolerance})`);
    ctx.report?.({ triangles: r.triangles, error, tolerance: job.tolerance });
    ctx.controls.dataset.triangles = String(r.triangles);
    // Wires on tens of thousands of triangles turn the surface dark (and cost a software rasteriser
    // seconds); sub-pixel dicing keeps them, since its density is the point.
    panes.setWireVisible(
      state.view !== 'normals' && (r.triangles <= MAX_WIRED_TRIANGLES || (job.displace && job.rule === 'subpixel')),
    );
    // The worst miss: a bar from the mesh's point to the surface's, when it breaks the tolerance.
    const missed = state.view !== 'normals' && error > job.tolerance && job.displace;
    panes.setMiss(
      missed ? { surface: r.surfaces[r.result.worstPatch]!, s: r.result.worstS, t: r.result.worstT, error } : null,
    );
    if (state.view === 'trace' && job.trace) {
      drawTrace();
      return;
    }
    pyramid.setLeaves(r.result.leafRects.length / 4 <= MAX_OUTLINED_LEAVES ? r.result.leafRects : []);
    pyramid.setCurrent(null);
    pyramid.setQuery(null);
    panes.setRectOnSurface(null);
    const title = r.map.title;
    caption.textContent =
      state.view === 'trace'
        ? 'The trace of this state is not recorded yet: it is computed in the background, or was cancelled (change a setting to compute it).'
        : state.view === 'normals'
          ? `The same ${r.triangles.toLocaleString('en')} triangles, lit twice. Base normals: the flat patch's, carried over: the light cannot see the ${job.map === 'custom' ? 'image' : job.map}. Recomputed: normals of the displaced surface.`
          : job.displace
            ? `Map ${title}. Subdivision: ${RULE_WORDS[job.rule]}.${error > job.tolerance ? ' The red bar is the largest miss.' : ' Within the tolerance everywhere.'}`
            : 'Displacement off: the patch alone, split by the midpoint rule.';
    ctx.requestRender();
  }

  function drawTrace(): void {
    if (!run || !run.job.trace || state.view !== 'trace') return;
    const { trace } = run.result;
    const count = traceLength(trace);
    const frame = Math.max(0, Math.min(state.event, count - 1));
    player.setIndex(frame);
    if (count === 0) {
      caption.textContent = 'Displacement is off: there is no displaced surface to test.';
      ctx.requestRender();
      return;
    }
    const v = traceVisitAt(trace, frame);
    // Accepted so far on level 0; the rectangle under test; the texels its height range came from.
    const accepted: number[] = [];
    for (let k = 0; k <= frame; k++) {
      if (traceDecisionAt(trace, k) !== 'accept') continue;
      const w = traceVisitAt(trace, k);
      accepted.push(w.s0, w.s1, w.t0, w.t1);
    }
    pyramid.setLeaves(accepted.length / 4 <= MAX_OUTLINED_LEAVES ? accepted : []);
    const { s0, s1, t0, t1 } = v;
    pyramid.setCurrent([s0, s1, t0, t1]);
    pyramid.setQuery(v.query && v.query.level >= 0 ? v.query : null);
    // The rectangle's border on the displaced surface.
    panes.setRectOnSurface(run.surfaces[v.patchIndex]!, [s0, s1, t0, t1]);
    caption.textContent = describeVisit(v, frame, count, run.job.rule);
    ctx.requestRender();
  }

  // ---- layout and drawing ----------------------------------------------------------------------
  function resize(width: number, height: number): void {
    panes.resize(width, height, state.view);
  }
  const size = ctx.size();
  resize(size.width, size.height);
  // The map shows at once (its mipmap is cheap); the mesh comes from the worker.
  pyramid.setMipmap(mapOf(state.map).field.mipmap);
  syncControls();
  draw();
  requestRun(true);

  return {
    // The mesh whose triangle count the figure shows, displaced or not (null until the first job answers).
    exportMesh: () =>
      run
        ? {
            mesh: run.result.mesh,
            patchCount: run.result.mesh.patchIds.reduce((most, id) => Math.max(most, id + 1), 0),
            name: `${state.patch}-${state.displace ? `displaced-${state.map}-${state.rule}` : 'undisplaced'}`,
          }
        : null,
    update(params) {
      const next: State = valuesOf(SCHEMA, params);
      const reframe = next.patch !== state.patch || next.view !== state.view || next.map !== state.map;
      const viewChanged = next.view !== state.view;
      state = next;
      player.setSpeed(state.speed);
      if (viewChanged) {
        const s = ctx.size();
        resize(s.width, s.height);
      }
      syncControls();
      draw();
      requestRun(reframe);
    },
    tick(dt) {
      return player.tick(dt);
    },
    resize,
    render() {
      panes.render(state.view);
    },
    mainBounds: () => [stage.bounds('surface', closeUp ?? panes.surface)],
    dispose() {
      disposed = true;
      channel.stop();
      clearTimeout(settleTimer);
      player.pause();
      panes.dispose();
    },
  };
}

function describeVisit(v: TraceVisit, frame: number, count: number, rule: DisplacementRule): string {
  const { s0, s1, t0, t1, depth } = v;
  const where = `Rectangle ${frame + 1} of ${count} (depth ${depth}), s ${fmt(s0)}–${fmt(s1)}, t ${fmt(t0)}–${fmt(t1)}.`;
  const decision = v.decision
    ? v.decision === 'accept'
      ? 'accept it'
      : v.decision.replace('split-', 'split in ').replace('in both', 'both ways')
    : '';
  const q = v.query;
  if (!q) {
    return `${where} The ${RULE_WORDS[rule]} does not read the mipmap; decision: ${decision}.`;
  }
  const source =
    q.level < 0
      ? 'the formula'
      : q.exact
        ? `level 0 (exact, texels ${q.i0}–${q.i1} × ${q.j0}–${q.j1})`
        : `level ${q.level}, texels ${q.i0}–${q.i1} × ${q.j0}–${q.j1}`;
  const verdict = q.bound <= q.tolerance ? '≤' : '>';
  return `${where} Heights ${q.minHeight.toFixed(2)}–${q.maxHeight.toFixed(2)} from ${source}: the surface can leave its triangles by up to ${q.bound.toFixed(4)} ${verdict} tolerance ${q.tolerance}, so ${decision}.`;
}

function seconds(ms: number): string {
  return `${(ms / 1000).toFixed(2)} s`;
}

function fmt(value: number): string {
  return String(Number(value.toFixed(4)));
}
