/**
 * The lesson shell: table of contents, step text, the figure panel, navigation by buttons, keys
 * and links. Lessons arrive compiled (virtual:lessons): the contents at once, each lesson's HTML
 * when the lesson is shown; figures load lazily by name.
 */
import type { LessonSummary, StepSummary } from '../build/lesson-types.ts';
import { formatParams, parseParams, type ParamValues } from '../figures/params.ts';
import { formatCamera, formatRoute, parseCamera, parseRoute, type Route } from './route.ts';
import { navigationForKey, type NavigationAction } from './keys.ts';
import type { Stage } from './stage.ts';
import { FIGURE_CATALOG } from '../figures/catalog.ts';
import { FIGURE_LOADERS } from '../figures/registry.ts';
import type { FigureBounds, FigureContext, FigureInstance, SharedView } from '../figures/figure.ts';
import type { FigureReport } from '../figures/check-types.ts';
import { practiceParams, renderStepChecks, type StepChecks } from './checks-panel.ts';
import { browserStorage, createProgressStore } from './progress.ts';
import { createLearningShell, pageOfHash, PAGE_ROUTES } from './learning.ts';
import { installClassroom, type Classroom } from './classroom.ts';

interface MountedFigure {
  name: string;
  lessonIndex: number;
  instance: FigureInstance;
  controller: AbortController;
  /** Live state the figure shares with the other window (ctx.shareView), by key. */
  views: Map<string, SharedView>;
}

/** What the browser tests read; a stable, small surface instead of poking at internals. */
export interface TessLabDebug {
  webgl: boolean;
  ready: boolean;
  /** 'start' on the course start page (lessonIndex and stepIndex are then -1). */
  page: 'start' | 'step';
  figure: string | null;
  lessonIndex: number;
  stepIndex: number;
  /** Where the figure's main object lies on screen, per view (CSS pixels, canvas origin); null if it does not say. */
  mainBounds(): FigureBounds[] | null;
  memory(): { geometries: number; textures: number } | null;
  loseContext(): boolean;
  restoreContext(): boolean;
}

declare global {
  interface Window {
    __tessLab?: TessLabDebug;
  }
}

function byId<T extends HTMLElement>(id: string): T {
  const element = document.getElementById(id);
  if (!element) throw new Error(`index.html is missing #${id}`);
  return element as T;
}

/** How the shell gets a lesson's text and speaker notes: each lesson is a module of its own, loaded on demand. */
export interface LessonLoaders {
  html(lessonIndex: number): Promise<readonly string[]>;
  notes(lessonIndex: number): Promise<readonly (string | null)[]>;
}

export function startApp(lessons: readonly LessonSummary[], loaders: LessonLoaders): void {
  const loadLessonHtml = loaders.html;
  const loadLessonNotes = loaders.notes;
  if (lessons.length === 0) throw new Error('no lessons were compiled');
  const elements = {
    toc: byId<HTMLElement>('toc'),
    tocToggle: document.querySelector<HTMLButtonElement>('.toc-toggle') as HTMLButtonElement,
    start: byId<HTMLElement>('course-start'),
    startLessons: byId<HTMLElement>('course-lessons'),
    startBegin: byId<HTMLAnchorElement>('course-begin'),
    lesson: byId<HTMLElement>('lesson'),
    lessonTitle: byId<HTMLElement>('lesson-title'),
    stepTitle: byId<HTMLElement>('step-title'),
    counter: byId<HTMLElement>('step-counter'),
    notice: byId<HTMLElement>('notice'),
    text: byId<HTMLElement>('step-text'),
    canvas: byId<HTMLCanvasElement>('figure-canvas'),
    overlay: byId<HTMLElement>('figure-overlay'),
    message: byId<HTMLElement>('figure-message'),
    controls: byId<HTMLElement>('figure-controls'),
    figure: document.querySelector<HTMLElement>('section.figure') as HTMLElement,
    prev: byId<HTMLButtonElement>('prev-step'),
    next: byId<HTMLButtonElement>('next-step'),
    classroomTools: byId<HTMLElement>('classroom-tools'),
  };
  const reducedMotion = window.matchMedia('(prefers-reduced-motion: reduce)').matches;
  // three.js and the renderer load beside the lesson text, not before it: the text needs neither.
  let stage: Stage | null = null;
  const stageReady: Promise<Stage | null> = import('./stage.ts').then(({ createStage }) => {
    stage = createStage(elements.canvas);
    debug.webgl = stage !== null;
    stage?.onAnimatingChange((animating) => markBusy({ animating }));
    stage?.onContextChange(onContextChange);
    return stage;
  });
  const lessonIndex = lessons.map((l) => ({ slug: l.slug, stepCount: l.steps.length }));

  let current: Route = { lessonIndex: 0, stepIndex: 0, query: [] };
  let currentParams: ParamValues = {};
  let mounted: MountedFigure | null = null;
  /** Bumps on every navigation so a figure that finishes loading late is not mounted over a newer step. */
  let showToken = 0;
  let contextLost = false;
  // ---- learning: checks, practice seed, figure reports, progress (checks-panel.ts, learning.ts)
  const progress = createProgressStore(browserStorage());
  let stepChecks: StepChecks | null = null;
  let practiceSeed: number | null = null;
  let lastReport: FigureReport | null = null;
  /**
   * A changed state makes the last report stale: a challenge judged on the new state with the old
   * measurements could be "met" by numbers the figure never showed for it. The report comes back
   * if the figure settles without measuring again (the change did not touch what it measures).
   */
  let reportBeforeChange: FigureReport | null = null;
  function reportIsStale(): void {
    if (lastReport) reportBeforeChange = lastReport;
    lastReport = null;
    requestAnimationFrame(reinstateReportIfSettled);
  }
  function reinstateReportIfSettled(): void {
    if (lastReport || !reportBeforeChange || busy.computing) return;
    lastReport = reportBeforeChange;
    reportBeforeChange = null;
    stepChecks?.reported();
  }

  // aria-busy on the figure's region: loading, computing (setBusy) or animating.
  const busy = { loading: true, computing: false, animating: false };
  function markBusy(change: Partial<typeof busy>): void {
    Object.assign(busy, change);
    if (change.computing === false) requestAnimationFrame(reinstateReportIfSettled);
    const value = busy.loading || busy.computing || busy.animating;
    if (value) elements.figure.setAttribute('aria-busy', 'true');
    else elements.figure.removeAttribute('aria-busy');
  }
  markBusy({});

  const debug: TessLabDebug = {
    webgl: false,
    ready: false,
    page: 'step',
    figure: null,
    lessonIndex: 0,
    stepIndex: 0,
    memory: () => (stage ? { ...stage.renderer.info.memory } : null),
    mainBounds: () => mounted?.instance.mainBounds?.() ?? null,
    // three.js keeps the WEBGL_lose_context extension it got before the loss; a fresh lookup after it returns null.
    loseContext: () => {
      stage?.renderer.forceContextLoss();
      return stage !== null;
    },
    restoreContext: () => {
      stage?.renderer.forceContextRestore();
      return stage !== null;
    },
  };
  // Ready means the figure is up and the step's text is in (it loads with its lesson).
  let figureReady = false;
  let textReady = false;
  Object.defineProperty(debug, 'ready', {
    get: () => figureReady && textReady,
    set: (value: boolean) => {
      figureReady = value;
    },
  });
  window.__tessLab = debug;

  // ---- table of contents -------------------------------------------------------------------
  const stepLinks: HTMLAnchorElement[][] = [];
  const tocList = document.createElement('ol');
  lessons.forEach((lesson, li) => {
    const item = document.createElement('li');
    const heading = document.createElement('a');
    heading.className = 'toc-lesson';
    heading.href = formatRoute(lesson.slug, 0);
    heading.textContent = `${li + 1}. ${lesson.title}`;
    const steps = document.createElement('ol');
    steps.className = 'toc-steps';
    stepLinks[li] = lesson.steps.map((step, si) => {
      const stepItem = document.createElement('li');
      const link = document.createElement('a');
      link.href = formatRoute(lesson.slug, si);
      link.textContent = step.title;
      stepItem.append(link);
      steps.append(stepItem);
      return link;
    });
    item.append(heading, steps);
    tocList.append(item);
  });
  elements.toc.append(tocList);

  // The contents are a drawer: open on the start page, closed on a step (the figure gets the room).
  function setDrawer(open: boolean): void {
    document.body.classList.toggle('toc-open', open);
    elements.tocToggle.setAttribute('aria-expanded', String(open));
  }
  elements.tocToggle.addEventListener('click', () => {
    const open = !document.body.classList.contains('toc-open');
    setDrawer(open);
    if (open) elements.toc.querySelector<HTMLElement>('[aria-current="step"]')?.scrollIntoView({ block: 'nearest' });
  });
  window.addEventListener('keydown', (event) => {
    if (event.key !== 'Escape' || !document.body.classList.contains('toc-open') || debug.page === 'start') return;
    setDrawer(false);
    elements.tocToggle.focus();
  });

  // ---- course start page: one entry per lesson (a plain list others can extend, e.g. with progress)
  elements.startBegin.href = formatRoute(lessons[0]!.slug, 0);
  lessons.forEach((lesson, li) => {
    const item = document.createElement('li');
    item.className = 'course-lesson';
    item.dataset.lesson = lesson.slug;
    const link = document.createElement('a');
    link.href = formatRoute(lesson.slug, 0);
    link.textContent = lesson.title;
    const steps = document.createElement('span');
    steps.className = 'course-lesson-steps';
    steps.textContent = `${lesson.steps.length} steps`;
    item.append(link, ' ', steps);
    item.value = li + 1;
    elements.startLessons.append(item);
  });

  // ---- figure life cycle -------------------------------------------------------------------
  function showMessage(text: string | null): void {
    elements.message.hidden = text === null;
    elements.message.textContent = text ?? '';
  }

  function disposeFigure(): void {
    if (!mounted) return;
    mounted.controller.abort();
    try {
      mounted.instance.dispose();
    } catch (error) {
      console.error('figure dispose failed', error);
    }
    mounted = null;
    lastReport = null;
    reportBeforeChange = null;
    markBusy({ computing: false });
    stage?.setClient(null);
    elements.overlay.replaceChildren();
    elements.controls.replaceChildren();
    debug.figure = null;
  }

  let pendingUrl: ReturnType<typeof setTimeout> | undefined;
  function replaceParams(values: Readonly<Record<string, ParamValues[string]>>): void {
    currentParams = { ...currentParams, ...values };
    reportIsStale();
    stepChecks?.paramsChanged();
    // Dragging fires many changes a second; browsers throttle replaceState, so write the link once it settles.
    scheduleUrlWrite();
  }
  /**
   * The camera the student turned or zoomed to (the figure's shared 'camera' view), kept in the link
   * as `cam=` so a copied link, a met challenge or a reload shows the same view. Null until the
   * camera is moved, so untouched steps keep short links.
   */
  let cameraInLink: readonly number[] | null = null;
  function scheduleUrlWrite(): void {
    clearTimeout(pendingUrl);
    pendingUrl = setTimeout(writeParamsToUrl, 150);
  }
  function writeParamsToUrl(): void {
    // Once turned, the link follows the camera on screen, also when the figure reframed itself since.
    if (cameraInLink) cameraInLink = mounted?.views.get('camera')?.read() ?? cameraInLink;
    history.replaceState(history.state, '', currentLink());
  }
  /** The link to the state on screen: the step, the figure's changed parameters, the practice seed. */
  function currentLink(): string {
    const step = stepAt(current);
    const schema = FIGURE_CATALOG[step.figure]?.params ?? {};
    const query = formatParams(schema, currentParams, step.params);
    if (practiceSeed !== null) query.push(['seed', String(practiceSeed)]);
    if (cameraInLink) query.push(['cam', formatCamera(cameraInLink)]);
    return formatRoute(lessons[current.lessonIndex]!.slug, current.stepIndex, query);
  }

  /** The link's figure parameters: all but the practice seed and the camera, which the shell reads itself. */
  function figureQueryOf(route: Route): [string, string][] {
    return route.query.filter(([key]) => key !== 'seed' && key !== 'cam');
  }
  function cameraOfRoute(route: Route): ReturnType<typeof parseCamera> | null {
    const text = route.query.find(([key]) => key === 'cam')?.[1];
    return text === undefined ? null : parseCamera(text);
  }

  /** Set while the other window's parameters are applied, so the figure's own echo is not sent back. */
  let applyingRemoteParams = false;
  function applyLink(link: string): void {
    const route = parseRoute(link, lessonIndex);
    if (route.notice) return;
    if (route.lessonIndex !== current.lessonIndex || route.stepIndex !== current.stepIndex) {
      location.hash = link;
      return;
    }
    const step = stepAt(route);
    // A practice seed stands for drawn parameters: a link that changes it shows the step afresh.
    const seedText = route.query.find(([key]) => key === 'seed')?.[1];
    if ((seedText ?? null) !== (practiceSeed === null ? null : String(practiceSeed))) {
      location.hash = link;
      return;
    }
    const figureQuery = figureQueryOf(route);
    const parsed = parseParams(FIGURE_CATALOG[step.figure]?.params ?? {}, figureQuery, step.params);
    if (parsed.problems.length > 0 || link === currentLink()) return;
    currentParams = parsed.values;
    reportIsStale();
    const camera = cameraOfRoute(route);
    if (camera && 'values' in camera) cameraInLink = camera.values;
    if (mounted) {
      applyingRemoteParams = true;
      try {
        mounted.instance.update(currentParams);
        if (cameraInLink) mounted.views.get('camera')?.apply(cameraInLink);
      } finally {
        applyingRemoteParams = false;
      }
      stage?.requestRender();
    }
    clearTimeout(pendingUrl);
    writeParamsToUrl();
  }

  /** The step's figure mounted and not busy (loading, computing, animating), or false after the timeout. */
  function settled(lessonIndex: number, stepIndex: number, timeoutMs: number): Promise<boolean> {
    const deadline = performance.now() + timeoutMs;
    return new Promise((resolve) => {
      const check = (): void => {
        const here = current.lessonIndex === lessonIndex && current.stepIndex === stepIndex;
        if (here && debug.ready && !busy.loading && !busy.computing && !busy.animating) resolve(true);
        else if (performance.now() > deadline) resolve(false);
        else requestAnimationFrame(check);
      };
      check();
    });
  }

  /** The other window turned the same step's camera, or played or paused its replay. */
  function applyView(lessonIndex: number, stepIndex: number, key: string, values: readonly number[]): void {
    if (current.lessonIndex !== lessonIndex || current.stepIndex !== stepIndex) return;
    mounted?.views.get(key)?.apply(values);
    if (key === 'camera' && mounted?.views.has(key)) {
      cameraInLink = values;
      scheduleUrlWrite();
    }
  }

  function remountFigure(): void {
    disposeFigure();
    showMessage(null);
    void showFigure(stepAt(current), currentParams, ++showToken);
  }

  async function showFigure(step: StepSummary, params: ParamValues, token: number): Promise<void> {
    const stage = await stageReady;
    if (token !== showToken) return;
    const entry = FIGURE_CATALOG[step.figure];
    const title = entry?.title ?? step.figure;
    if (!stage) {
      disposeFigure();
      showMessage(
        `"${title}" cannot draw here: this browser has WebGL turned off or does not support it. ` +
          'The lesson text still reads. To see the figure, enable hardware acceleration or WebGL in ' +
          'the browser settings, or try another browser.',
      );
      debug.ready = true;
      markBusy({ loading: false });
      return;
    }
    if (mounted && mounted.name === step.figure && mounted.lessonIndex === current.lessonIndex) {
      mounted.instance.update(params);
      if (cameraInLink) mounted.views.get('camera')?.apply(cameraInLink);
      stage.requestRender();
      debug.ready = true;
      markBusy({ loading: false });
      return;
    }
    disposeFigure();
    debug.ready = false;
    const loader = FIGURE_LOADERS[step.figure];
    if (!loader) {
      showMessage(`This step names a figure, "${step.figure}", that this build does not have.`);
      markBusy({ loading: false });
      return;
    }
    const module = await loader();
    if (token !== showToken) return; // the student moved on while the figure loaded
    const controller = new AbortController();
    const ctx: FigureContext = {
      renderer: stage.renderer,
      canvas: stage.canvas,
      overlay: elements.overlay,
      controls: elements.controls,
      signal: controller.signal,
      reducedMotion,
      size: () => stage.size(),
      requestRender: () => stage.requestRender(),
      animate: () => stage.animate(),
      setParams: (values) => {
        if (controller.signal.aborted) return;
        replaceParams(values);
        if (!applyingRemoteParams) classroom.stateChanged();
      },
      setBusy: (computing) => {
        if (!controller.signal.aborted) markBusy({ computing });
      },
      report: (measurements) => {
        if (controller.signal.aborted) return;
        lastReport = { ...measurements };
        reportBeforeChange = null;
        stepChecks?.reported();
      },
      shareView: (key, view) => {
        views.set(key, view);
        return {
          changed: () => {
            if (controller.signal.aborted) return;
            const values = view.read();
            classroom.viewChanged(key, values);
            if (key === 'camera') {
              cameraInLink = values;
              scheduleUrlWrite();
            }
          },
        };
      },
    };
    const views = new Map<string, SharedView>();
    const mountedInstance = module.mount(ctx, params);
    const fit = mountedInstance.resize;
    // Figures refit their camera to a new size; a camera the student turned (or the link named) stays.
    const instance: FigureInstance = fit
      ? {
          ...mountedInstance,
          resize(width, height) {
            fit(width, height);
            if (cameraInLink) views.get('camera')?.apply(cameraInLink);
          },
        }
      : mountedInstance;
    mounted = { name: step.figure, lessonIndex: current.lessonIndex, instance, controller, views };
    if (cameraInLink) views.get('camera')?.apply(cameraInLink);
    stage.setClient(instance);
    showMessage(contextLost ? contextLostText : null);
    debug.figure = step.figure;
    debug.ready = true;
    markBusy({ loading: false });
  }

  const contextLostText =
    'The graphics context was lost (the GPU was reset or is busy). The figure comes back as soon as the browser restores it.';
  function onContextChange(lost: boolean): void {
    contextLost = lost;
    if (lost) {
      showMessage(contextLostText);
      return;
    }
    // Every GPU resource died with the context: the simplest correct recovery is a fresh mount.
    remountFigure();
  }

  // ---- steps -------------------------------------------------------------------------------
  function stepAt(route: Route): StepSummary {
    return lessons[route.lessonIndex]!.steps[route.stepIndex]!;
  }

  function showNotice(lines: string[]): void {
    elements.notice.hidden = lines.length === 0;
    elements.notice.textContent = lines.join(' ');
  }

  function show(route: Route): void {
    clearTimeout(pendingUrl);
    learning.leavePage();
    const previous = current;
    current = route;
    const lesson = lessons[route.lessonIndex]!;
    const step = stepAt(route);
    const schema = FIGURE_CATALOG[step.figure]?.params ?? {};
    // A practice seed (checks-panel.ts) stands for drawn figure parameters; the rest of the link goes over them.
    const seedText = route.query.find(([key]) => key === 'seed')?.[1];
    const seed = seedText !== undefined && /^\d{1,9}$/.test(seedText) ? Number(seedText) : null;
    practiceSeed = null;
    const camera = cameraOfRoute(route);
    cameraInLink = camera && 'values' in camera ? camera.values : null;
    const figureQuery = figureQueryOf(route);
    const parsed = parseParams(schema, figureQuery, step.params);
    currentParams = parsed.values;
    reportIsStale();
    const notices: string[] = [];
    if (route.notice) notices.push(route.notice);
    if (camera && 'problem' in camera) notices.push(camera.problem);
    if (parsed.problems.length > 0) {
      notices.push(`Some figure settings in the link were changed: ${parsed.problems.join('; ')}.`);
      // The address bar holds what is on screen: the clamped values, without the unknown keys.
      const query = formatParams(schema, parsed.values, step.params);
      history.replaceState(history.state, '', formatRoute(lesson.slug, route.stepIndex, query));
    }
    showNotice(notices);
    showPage('step');

    elements.lessonTitle.textContent = lesson.title;
    elements.counter.textContent = `Step ${route.stepIndex + 1} of ${lesson.steps.length}`;
    document.title = `${step.title} · ${lesson.title} · Tessellation Lab`;
    stepChecks?.dispose();
    stepChecks = null;
    // The checks and the glossary links go into the text, so they wait for the lesson's HTML.
    showStepText(route, step, (stepHtml) => {
      stepChecks = renderStepChecks(
        learning.checksContainer(route, stepHtml),
        step,
        { slug: lesson.slug, stepIndex: route.stepIndex },
        learningHost,
        progress,
      );
    });
    learning.stepShown(route);

    stepLinks[previous.lessonIndex]?.[previous.stepIndex]?.removeAttribute('aria-current');
    const link = stepLinks[route.lessonIndex]?.[route.stepIndex];
    link?.setAttribute('aria-current', 'step');
    link?.scrollIntoView({ block: 'nearest' });

    const flat = flatIndex(route);
    elements.prev.disabled = flat === 0;
    elements.next.disabled = false; // the last step's Next leads to the course wrap-up
    debug.lessonIndex = route.lessonIndex;
    debug.stepIndex = route.stepIndex;
    debug.ready = false;
    markBusy({ loading: true });
    const token = ++showToken;
    const start = async (): Promise<void> => {
      if (seed !== null) {
        // The seed's draw needs the check computations, loaded on demand: the figure waits for them.
        const practice = await practiceParams(step, seed);
        if (token !== showToken) return;
        if (practice) {
          practiceSeed = seed;
          currentParams = parseParams(schema, figureQuery, { ...step.params, ...practice }).values;
        }
      }
      await showFigure(step, currentParams, token);
    };
    void start().catch((error: unknown) => {
      console.error(error);
      showMessage(`This figure failed to start: ${error instanceof Error ? error.message : String(error)}`);
      debug.ready = true;
      markBusy({ loading: false });
    });
    classroom.stepShown(route);
  }

  // Each lesson's HTML is its own module: fetched when the lesson is first shown, then kept.
  const lessonHtml: (readonly string[] | undefined)[] = [];
  async function htmlOfLesson(index: number): Promise<readonly string[]> {
    return (lessonHtml[index] ??= await loadLessonHtml(index));
  }
  function showStepText(route: Route, step: StepSummary, onFilled: (stepHtml: readonly string[]) => void): void {
    // The title sits above the figure, out of the text, so it shows at once.
    elements.stepTitle.textContent = step.title;
    const fill = (stepHtml: readonly string[]): void => {
      // Trusted: built from our own markdown with raw HTML turned off.
      elements.text.innerHTML = stepHtml[route.stepIndex] ?? '';
      elements.text.scrollTop = 0;
      onFilled(stepHtml);
      textReady = true;
    };
    const loaded = lessonHtml[route.lessonIndex];
    if (loaded) return fill(loaded);
    textReady = false;
    elements.text.replaceChildren();
    loadLessonHtml(route.lessonIndex).then(
      (html) => {
        lessonHtml[route.lessonIndex] = html;
        if (current === route) fill(html);
      },
      (error: unknown) => {
        if (current !== route) return;
        elements.text.append(
          `This lesson's text failed to load (${error instanceof Error ? error.message : String(error)}). Reload the page to try again.`,
        );
        textReady = true;
      },
    );
  }

  const totalSteps = lessons.reduce((n, l) => n + l.steps.length, 0);
  function flatIndex(route: Route): number {
    let n = 0;
    for (let i = 0; i < route.lessonIndex; i++) n += lessons[i]!.steps.length;
    return n + route.stepIndex;
  }
  function routeAtFlat(index: number): Route {
    let rest = Math.max(0, Math.min(totalSteps - 1, index));
    for (let li = 0; li < lessons.length; li++) {
      const count = lessons[li]!.steps.length;
      if (rest < count) return { lessonIndex: li, stepIndex: rest, query: [] };
      rest -= count;
    }
    return { lessonIndex: 0, stepIndex: 0, query: [] };
  }

  function go(route: Route): void {
    const hash = formatRoute(lessons[route.lessonIndex]!.slug, route.stepIndex, route.query);
    if (location.hash === hash) return;
    location.hash = hash; // a history entry per step: back/forward walk the steps
  }

  function showPage(page: 'start' | 'step'): void {
    debug.page = page;
    document.body.classList.toggle('view-start', page === 'start');
    document.body.classList.toggle('view-step', page === 'step');
    elements.start.hidden = page !== 'start';
    elements.lesson.hidden = page !== 'step';
    setDrawer(page === 'start');
  }

  function showStart(): void {
    clearTimeout(pendingUrl);
    showToken++;
    disposeFigure();
    learning.leavePage();
    showPage('start');
    stepLinks[current.lessonIndex]?.[current.stepIndex]?.removeAttribute('aria-current');
    elements.lessonTitle.textContent = '';
    elements.counter.textContent = '';
    document.title = 'Tessellation Lab';
    debug.lessonIndex = -1;
    debug.stepIndex = -1;
    textReady = true; // the start page's text is its own, nothing to wait for
    debug.ready = true;
    markBusy({ loading: false });
  }

  function navigate(action: NavigationAction): void {
    if (debug.page === 'start') {
      if (action === 'next') go({ lessonIndex: 0, stepIndex: 0, query: [] });
      return;
    }
    const flat = flatIndex(current);
    const lesson = lessons[current.lessonIndex]!;
    switch (action) {
      case 'next':
        if (learning.page !== null) break;
        if (flat < totalSteps - 1) go(routeAtFlat(flat + 1));
        else location.hash = PAGE_ROUTES['wrap-up'];
        break;
      case 'previous':
        if (learning.page === 'wrap-up') go(routeAtFlat(totalSteps - 1));
        else if (learning.page === null && flat > 0) go(routeAtFlat(flat - 1));
        break;
      case 'first':
        go({ lessonIndex: current.lessonIndex, stepIndex: 0, query: [] });
        break;
      case 'last':
        go({ lessonIndex: current.lessonIndex, stepIndex: lesson.steps.length - 1, query: [] });
        break;
    }
  }

  elements.prev.addEventListener('click', () => navigate('previous'));
  elements.next.addEventListener('click', () => navigate('next'));
  window.addEventListener('keydown', (event) => {
    if (classroom.role === 'preview') return;
    const action = navigationForKey(event, event.target instanceof HTMLElement ? event.target : null);
    if (!action) return;
    event.preventDefault();
    navigate(action);
  });

  const classroom: Classroom = installClassroom({
    lessons,
    lessonHtml: htmlOfLesson,
    lessonNotes: loadLessonNotes,
    layout: document.querySelector<HTMLElement>('.layout') ?? document.body,
    figure: elements.figure,
    toolbar: elements.classroomTools,
    text: elements.text,
    current: () => current,
    link: currentLink,
    go,
    applyLink,
    applyView,
    remountFigure,
    showNotice,
    settled,
    capture: (scale) => (stage && mounted ? stage.capture(scale) : null),
    overlay: () => ({ element: elements.overlay, origin: elements.canvas.getBoundingClientRect() }),
    exportMesh: () => mounted?.instance.exportMesh?.() ?? null,
  });

  function onHashChange(): void {
    const page = pageOfHash(location.hash);
    if (page) {
      clearTimeout(pendingUrl);
      ++showToken;
      stepChecks?.dispose();
      stepChecks = null;
      disposeFigure();
      showNotice([]);
      // The glossary and the wrap-up read in the step layout's text column, without a figure.
      showPage('step');
      elements.stepTitle.textContent = page === 'glossary' ? 'Glossary' : 'What you have done';
      learning.showPage(page);
      stepLinks[current.lessonIndex]?.[current.stepIndex]?.removeAttribute('aria-current');
      elements.prev.disabled = page !== 'wrap-up';
      elements.next.disabled = true;
      textReady = true; // the glossary and the wrap-up are built here, nothing to load
      debug.ready = true;
      markBusy({ loading: false });
      return;
    }
    const route = parseRoute(location.hash, lessonIndex);
    if (route.start) {
      showStart();
      return;
    }
    if (route.notice) {
      // Keep the notice, but put a real address in the bar so reload and sharing work.
      history.replaceState(history.state, '', formatRoute(lessons[route.lessonIndex]!.slug, route.stepIndex));
    }
    show(route);
  }
  const learningHost = {
    params: () => currentParams,
    apply: (changes: Readonly<Record<string, ParamValues[string]>>) => {
      currentParams = { ...currentParams, ...changes };
      mounted?.instance.update(currentParams);
      stage?.requestRender();
      replaceParams(changes);
    },
    link: () => currentLink(),
    setSeed: (seed: number | null) => {
      practiceSeed = seed;
    },
    report: () => lastReport,
  };
  const learning = createLearningShell({
    lessons,
    progress,
    toc: elements.toc,
    text: elements.text,
    figure: elements.figure,
    lessonTitle: elements.lessonTitle,
    counter: elements.counter,
    start: elements.start,
  });
  window.addEventListener('hashchange', onHashChange);
  onHashChange();
}
