/**
 * Time to a first answer, in Chromium through the software renderer (the floor: a laptop GPU is
 * faster). Asserted: every figure, opened at its most expensive legal parameters (the catalog's
 * limits), draws within DRAW_BOUND_MS; the first load's JS stays within its budget. Reported,
 * never asserted (console.log): main-thread tasks over LONG_TASK_MS while a figure computes
 * (PerformanceObserver 'longtask'; the workbench, displacement and ray tracing figures still
 * run some, an open item), the time each step takes to settle, the workbench's time to its
 * counts and its chart, and a displaced measurement's time.
 */
import { gzipSync } from 'node:zlib';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { FIGURE_CATALOG } from '../../src/figures/catalog.ts';
import type { ParamSchema } from '../../src/figures/params.ts';
import { countInkPixels, launchChromium, stageShot, waitForFigure } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const lessons = compileLessons(readLessonFiles('lessons'));

/**
 * The target is 2 s on a laptop; the bound asserted here is for the software renderer on a
 * shared 2-core machine, where even the tiling figure took 3 s, and 15 s at a load average of 40.
 * It still catches a page frozen for tens of seconds, as mixed mode at dice 16 was.
 */
const DRAW_BOUND_MS = 60_000;
const LONG_TASK_MS = 200;
/** The first load: JS the page runs before it asks for a figure (the shell and its contents). */
const FIRST_LOAD_BUDGET_BYTES = 120 * 1024;
const SETTLE_TIMEOUT_MS = 120_000;

/** Long tasks are a target not yet met everywhere: say which, with their lengths. */
function reportLongTasks(what: string, tasks: readonly number[]): void {
  const long = tasks.filter((d) => d > LONG_TASK_MS).map(Math.round);
  if (long.length > 0)
    console.log(
      `${what}: ${long.length} main-thread tasks over ${LONG_TASK_MS} ms while computing (${long.join(', ')} ms)`,
    );
}

type Extreme = 'min' | 'max' | string | number | boolean;
/**
 * The most expensive legal state of each figure, as catalog limits ('min' / 'max') or values.
 * Figures not named here are opened at their first step's parameters.
 */
const EXPENSIVE: Readonly<Record<string, Readonly<Record<string, Extreme>>>> = {
  'parametric-surface': { resolution: 'max' },
  'curve-subdivision': { tolerance: 'min', event: 'max' },
  'curve-rules': { tolerance: 'min', quarter: true, angle: true, curvature: true, ratio: true, bound: true },
  'curve-pixels': { distance: 'min', pixels: 'min' },
  'surface-uniform': { n: 'max', tolerance: 'min' },
  'surface-adaptive': { tolerance: 'min', event: 'max' },
  'surface-cracks': { model: 'teapot', tolerance: 'min', zoom: 'max' },
  'surface-mixed': { model: 'teapot', pixels: 'min', dice: 'max' },
  'surface-normals': { model: 'teapot' },
  'surface-workbench': { mode: 'mixed', subpatch: 'min', dice: 'max', zoom: 'max' },
  'displacement-mapping': { map: 'noise', patch: 'wave', amplitude: 'max', rule: 'subpixel', tolerance: 'min' },
  'ray-tracing': { strategy: 'direct', width: 'max', tolerance: 'min' },
};

/** The issue's two heavy workbench links, checked the same way. */
const HEAVY_WORKBENCH_QUERIES = [
  'mode=mixed&subpatch=2&dice=16',
  'mode=adaptive&displace=noise&displaceRule=subpixel&pixels=1&pixelTolerance=0.1&tolerance=0.0001&amplitude=1&segments=64&subpatch=2&dice=16&zoom=4',
];

function queryFor(schema: ParamSchema, extremes: Readonly<Record<string, Extreme>>): string {
  const parts: string[] = [];
  for (const [name, extreme] of Object.entries(extremes)) {
    const spec = schema[name];
    if (!spec) throw new Error(`the catalog has no parameter ${name}`);
    let value: string | number | boolean = extreme;
    if (extreme === 'min' || extreme === 'max') {
      if (!('min' in spec) || !('max' in spec)) throw new Error(`${name} has no limits`);
      value = extreme === 'min' ? spec.min : spec.max;
    }
    parts.push(`${name}=${typeof value === 'boolean' ? (value ? 1 : 0) : value}`);
  }
  return parts.join('&');
}

/** The first step that shows each figure. */
function firstStepOf(figure: string): { slug: string; step: number } | null {
  for (const lesson of lessons) {
    const k = lesson.steps.findIndex((s) => s.figure === figure);
    if (k >= 0) return { slug: lesson.slug, step: k + 1 };
  }
  return null;
}

async function settled(page: Page): Promise<void> {
  await page.waitForFunction(
    () => window.__tessLab?.ready === true && !document.querySelector('[aria-busy="true"]'),
    undefined,
    {
      timeout: SETTLE_TIMEOUT_MS,
      polling: 50,
    },
  );
}

async function longTasksSince(page: Page, since: number): Promise<number[]> {
  return page.evaluate(
    (t) =>
      (window as unknown as { __longTasks: [number, number][] }).__longTasks
        .filter(([start]) => start >= t)
        .map(([, d]) => d),
    since,
  );
}

describe.skipIf(!chromiumPath)('time to a first answer (software renderer)', { timeout: 600_000 }, () => {
  let browser: Browser;

  beforeAll(async () => {
    browser = await launchChromium(chromiumPath);
  });
  afterAll(async () => {
    await browser?.close();
  });

  async function newPage(): Promise<Page> {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    await page.addInitScript(() => {
      const tasks: [number, number][] = [];
      (window as unknown as { __longTasks: [number, number][] }).__longTasks = tasks;
      new PerformanceObserver((list) => {
        for (const entry of list.getEntries()) tasks.push([entry.startTime, entry.duration]);
      }).observe({ type: 'longtask', buffered: true });
    });
    return page;
  }

  /** Opens a link; returns the time to a drawn figure and the long tasks after it until settled. */
  async function measureLink(
    hash: string,
  ): Promise<{ drawMs: number; settleMs: number; longTasks: number[]; startupLongTasks: number[] }> {
    const page = await newPage();
    const start = Date.now();
    await page.goto(`${baseUrl}${hash}`);
    await waitForFigure(page);
    expect(countInkPixels(await stageShot(page)), `${hash} draws nothing`).toBeGreaterThan(500);
    const drawMs = Date.now() - start;
    const drawnAt = await page.evaluate(() => performance.now());
    await settled(page);
    const settleMs = Date.now() - start;
    const longTasks = await longTasksSince(page, drawnAt);
    const startupLongTasks = (await longTasksSince(page, 0)).slice(0, -longTasks.length || undefined);
    await page.context().close();
    return { drawMs, settleMs, longTasks, startupLongTasks };
  }

  it('loads at most 120 KB gzip of JS before it asks for the first figure', async () => {
    const page = await newPage();
    const scripts = new Map<string, number>();
    const order: string[] = [];
    const bodies: Promise<void>[] = [];
    page.on('response', (response) => {
      const url = response.url();
      if (!url.endsWith('.js')) return;
      order.push(url);
      // A chunk still loading when the page closes has no body to read; it is past the first figure anyway.
      bodies.push(
        response.body().then(
          (body) => void scripts.set(url, gzipSync(body).length),
          () => undefined,
        ),
      );
    });
    await page.goto(`${baseUrl}#/surface-workbench/1`);
    await waitForFigure(page);
    await Promise.all(bodies);
    const name = (url: string): string => url.split('/').pop()!;
    // The shell: the entry chunk and what it imports statically, before the stage and figure chunks.
    const shell = order.filter((url) => /\/index-[^/]+\.js$/.test(url) || /\/lesson-\d+-[^/]+\.js$/.test(url));
    const shellBytes = shell.reduce((n, url) => n + (scripts.get(url) ?? 0), 0);
    const allBytes = [...scripts.values()].reduce((n, b) => n + b, 0);
    console.log(
      `first load: shell and lesson text ${(shellBytes / 1024).toFixed(1)} KB gzip (${shell.map(name).join(', ')}); ` +
        `with three.js and the first figure ${(allBytes / 1024).toFixed(1)} KB gzip in ${scripts.size} files`,
    );
    expect(shell.length).toBeGreaterThanOrEqual(2);
    expect(shellBytes).toBeLessThanOrEqual(FIRST_LOAD_BUDGET_BYTES);
    await page.context().close();
  });

  const figures = Object.keys(FIGURE_CATALOG).filter((figure) => firstStepOf(figure));
  it.each(figures)('%s at its most expensive legal parameters draws in time (long tasks reported)', async (figure) => {
    const { slug, step } = firstStepOf(figure)!;
    const query = queryFor(FIGURE_CATALOG[figure]!.params, EXPENSIVE[figure] ?? {});
    const hash = `#/${slug}/${step}${query ? `?${query}` : ''}`;
    const result = await measureLink(hash);
    console.log(
      `${figure} (${query || 'step defaults'}): drawn in ${result.drawMs} ms, settled in ${result.settleMs} ms; ` +
        `longest task while computing ${Math.round(Math.max(0, ...result.longTasks))} ms, at start-up ${Math.round(Math.max(0, ...result.startupLongTasks))} ms`,
    );
    expect(result.drawMs).toBeLessThanOrEqual(DRAW_BOUND_MS);
    reportLongTasks(figure, result.longTasks);
  });

  it.each(HEAVY_WORKBENCH_QUERIES)('the workbench at %s draws in time (long tasks reported)', async (query) => {
    const result = await measureLink(`#/surface-workbench/1?${query}`);
    console.log(
      `workbench ${query}: drawn in ${result.drawMs} ms, settled in ${result.settleMs} ms; longest task while computing ${Math.round(Math.max(0, ...result.longTasks))} ms`,
    );
    expect(result.drawMs).toBeLessThanOrEqual(DRAW_BOUND_MS);
    reportLongTasks(`workbench ${query}`, result.longTasks);
  });

  it('reports the workbench: time to its counts, its chart, and a displaced measurement', async () => {
    /** Milliseconds from opening the link until `selector`'s text matches `pattern`. */
    const timeTo = async (page: Page, selector: string, pattern: RegExp): Promise<number> => {
      await page.waitForFunction(
        ({ s, p }) => new RegExp(p).test(document.querySelector(s)?.textContent ?? ''),
        { s: selector, p: pattern.source },
        { timeout: SETTLE_TIMEOUT_MS, polling: 20 },
      );
      return Math.round(await page.evaluate(() => performance.now()));
    };
    const page = await newPage();
    await page.goto(`${baseUrl}#/surface-workbench/1`);
    await waitForFigure(page);
    const figureMs = Math.round(await page.evaluate(() => performance.now()));
    const countsMs = await timeTo(page, '[data-stat="triangles"]', /\d/);
    await page.waitForSelector('[data-chart-state="done"]', { timeout: SETTLE_TIMEOUT_MS });
    const chartMs = Math.round(await page.evaluate(() => performance.now()));
    await page.context().close();
    const displaced = await newPage();
    await displaced.goto(`${baseUrl}#/surface-workbench/1?displace=spike`);
    const meshMs = await timeTo(displaced, '[data-stat="max-error"]', /measuring/);
    // The sampled max and its certified bound: "7.81e-3 ≤ 0.0121 (certified)".
    const measuredMs = await timeTo(displaced, '[data-stat="max-error"]', /^[\d.e+-]+ ≤ [\d.e+-]+ \(certified\)$/);
    const shown = await displaced.locator('[data-stat="max-error"]').textContent();
    console.log(
      `workbench (ms from opening the page): figure mounted ${figureMs}, counts ${countsMs} (${countsMs - figureMs} after mounting), ` +
        `chart ${chartMs} (${chartMs - figureMs} after mounting); displaced (spike) measurement ${measuredMs - meshMs} after its mesh (${shown}; mesh shown ${meshMs}, measured ${measuredMs} from opening)`,
    );
    expect(countsMs).toBeGreaterThan(0);
    await displaced.context().close();
  });

  it('reports the time each step takes to settle', async () => {
    const page = await newPage();
    await page.goto(`${baseUrl}#/${lessons[0]!.slug}/1`);
    await settled(page);
    const times: string[] = [];
    const total = lessons.reduce((n, l) => n + l.steps.length, 0);
    const stepNow = (): string => `${window.__tessLab!.lessonIndex + 1}.${window.__tessLab!.stepIndex + 1}`;
    for (let k = 1; k < total; k++) {
      const before = await page.evaluate(stepNow);
      const start = Date.now();
      await page.keyboard.press('PageDown');
      // The hash changes at once but the shell hears it a task later: until then the old step reads as settled.
      await page.waitForFunction(
        (old) => `${window.__tessLab!.lessonIndex + 1}.${window.__tessLab!.stepIndex + 1}` !== old,
        before,
      );
      await settled(page);
      times.push(`${await page.evaluate(stepNow)} ${Date.now() - start} ms`);
    }
    console.log(`time to settled per step: ${times.join(', ')}`);
    expect(times).toHaveLength(total - 1);
    await page.context().close();
  });
});
