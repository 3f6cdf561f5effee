/**
 * The lesson shell in real Chromium, against the production build served from a sub-path.
 */
import { useBrowserSession } from './browser-session.ts';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, Page } from 'playwright-core';
import AxeBuilder from '@axe-core/playwright';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import {
  collectErrors,
  countChangedPixels,
  countInkPixels,
  launchChromium,
  stageShot,
  waitForFigure,
} from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const lessons = compileLessons(readLessonFiles('lessons'));
const totalSteps = lessons.reduce((n, l) => n + l.steps.length, 0);

async function stepOf(page: Page): Promise<{ lesson: number; step: number }> {
  return page.evaluate(() => ({ lesson: window.__tessLab!.lessonIndex, step: window.__tessLab!.stepIndex }));
}

describe.skipIf(!chromiumPath)('lesson shell in Chromium', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  it('walks every step of every lesson with the keyboard, drawing each figure without errors', async () => {
    const { page, errors } = await openPage(`#/${lessons[0]!.slug}/1`);
    const keys = ['ArrowRight', 'PageDown', ' '];
    for (let i = 0; i < totalSteps; i++) {
      const where = await stepOf(page);
      const lesson = lessons[where.lesson]!;
      expect(page.url()).toContain(`#/${lesson.slug}/${where.step + 1}`);
      await expect(page.locator('#step-title').textContent()).resolves.toBe(lesson.steps[where.step]!.title);
      const ink = countInkPixels(await stageShot(page));
      expect(ink, `figure of ${lesson.slug} step ${where.step + 1} is blank`).toBeGreaterThan(2000);
      expect(await page.locator('[aria-current="step"]').textContent()).toBe(lesson.steps[where.step]!.title);
      if (i < totalSteps - 1) {
        await page.keyboard.press(keys[i % keys.length]!);
        await waitForFigure(page);
      }
    }
    // PageUp and ArrowLeft go back; Home and End stay within the lesson.
    await page.keyboard.press('PageUp');
    await waitForFigure(page);
    await page.keyboard.press('ArrowLeft');
    await waitForFigure(page);
    const back = await stepOf(page);
    expect(back.lesson * 100 + back.step).toBe((lessons.length - 1) * 100 + lessons.at(-1)!.steps.length - 3);
    await page.keyboard.press('Home');
    await waitForFigure(page);
    expect((await stepOf(page)).step).toBe(0);
    await page.keyboard.press('End');
    await waitForFigure(page);
    expect((await stepOf(page)).step).toBe(lessons.at(-1)!.steps.length - 1);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 600_000);

  it('lands on the same step after a deep link and a reload, and back/forward walk the steps', async () => {
    const slug = lessons[1]!.slug;
    const { page, errors } = await openPage(`#/${slug}/3`);
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 2 });
    await page.reload();
    await waitForFigure(page);
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 2 });
    await page.getByRole('button', { name: 'Next step' }).click();
    await waitForFigure(page);
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 3 });
    await page.goBack();
    await waitForFigure(page);
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 2 });
    await page.goForward();
    await waitForFigure(page);
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 3 });
    await page.getByRole('button', { name: 'Previous step' }).click();
    await waitForFigure(page);
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 2 });
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('applies figure parameters from the link, and keeps the link in step with the figure', async () => {
    const slug = lessons[1]!.slug;
    const { page, errors } = await openPage(`#/${slug}/5?resolution=9`);
    await expect(page.locator('[data-stat="triangles"]').textContent()).resolves.toMatch(/^162 /);
    await page.getByLabel('Grid n').fill('3');
    await expect.poll(() => page.locator('[data-stat="triangles"]').textContent()).toMatch(/^18 /);
    await expect.poll(() => page.url()).toContain('resolution=3');
    await page.reload();
    await waitForFigure(page);
    await expect(page.locator('[data-stat="triangles"]').textContent()).resolves.toMatch(/^18 /);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  for (const hash of [
    '#/no-such-lesson/2',
    '#/parametric-surfaces/99',
    '#/%E0%A4%A/1',
    '#garbage?x=%ZZ',
    `#/${'a'.repeat(3000)}`,
    '#/parametric-surfaces/2?resolution=1e9&__proto__=1',
  ]) {
    it(`shows a notice and a real step for the malformed hash ${hash.slice(0, 40)}`, async () => {
      const { page, errors } = await openPage(hash);
      expect(await page.locator('#notice').isVisible()).toBe(true);
      expect((await page.locator('#notice').textContent())?.length).toBeGreaterThan(10);
      expect(await page.locator('#step-title').textContent()).toBeTruthy();
      expect(countInkPixels(await stageShot(page))).toBeGreaterThan(2000);
      expect(errors).toEqual([]);
      await page.context().close();
    });
  }

  it('opens on a start page that lists every lesson with the contents open; a step closes them', async () => {
    const { page, errors } = await openPage();
    expect(await page.evaluate(() => window.__tessLab!.page)).toBe('start');
    expect(await page.locator('.course-lesson').count()).toBe(lessons.length);
    expect(await page.locator('#toc').isVisible()).toBe(true);
    await expect(page.locator('.toc-toggle').getAttribute('aria-expanded')).resolves.toBe('true');
    await page.locator('.course-lesson a').nth(2).click();
    await waitForFigure(page);
    expect(await stepOf(page)).toEqual({ lesson: 2, step: 0 });
    await expect.poll(() => page.locator('#toc').isVisible()).toBe(false);
    await page.locator('.toc-toggle').click();
    await expect.poll(() => page.locator('#toc').isVisible()).toBe(true);
    await page.keyboard.press('Escape');
    await expect.poll(() => page.locator('#toc').isVisible()).toBe(false);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('rewrites a link whose figure settings were clamped or unknown to what is on screen', async () => {
    const slug = lessons[1]!.slug;
    const { page, errors } = await openPage(`#/${slug}/5?resolution=999&nonsense=1`);
    expect(await page.locator('#notice').isVisible()).toBe(true);
    const url = new URL(page.url());
    expect(url.hash).toMatch(new RegExp(`^#/${slug}/5\\?resolution=\\d+$`));
    const max = Number(/resolution=(\d+)/.exec(url.hash)![1]);
    expect(max).toBeLessThan(999);
    expect(await page.getByLabel('Grid n').inputValue()).toBe(String(max));
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('keys typed into a form control do not change the step', async () => {
    const { page } = await openPage(`#/${lessons[1]!.slug}/5`);
    const slider = page.getByLabel('Grid n');
    await slider.focus();
    const before = await page.locator('[data-stat="triangles"]').textContent();
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('PageDown');
    await page.keyboard.press(' ');
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 4 });
    expect(await page.locator('[data-stat="triangles"]').textContent()).not.toBe(before);
    await page.getByRole('combobox', { name: /^Show/ }).focus();
    await page.keyboard.press('ArrowLeft');
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 4 });
    await page.context().close();
  });

  it('has no serious or critical accessibility violations on any step', async () => {
    const { page } = await openPage();
    for (const [li, lesson] of lessons.entries()) {
      for (let si = 0; si < lesson.steps.length; si++) {
        await page.goto(`${baseUrl}#/${lesson.slug}/${si + 1}`);
        await waitForFigure(page);
        const results = await new AxeBuilder({ page }).analyze();
        const bad = results.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
        expect(
          bad.map((v) => `${lesson.slug}/${si + 1}: ${v.id}: ${v.help}`),
          `lesson ${li}`,
        ).toEqual([]);
      }
    }
    await page.context().close();
  }, 900_000); // axe takes seconds a page under SwiftShader, and there are dozens of steps

  it('returns renderer memory and the JS heap to their baseline after 1,000 step changes through every lesson', async () => {
    // The walk goes back and forth over every step of every lesson, so each figure is mounted and
    // disposed many times, often before its worker answers (the displacement lesson used to leak a
    // geometry exactly then). Slack: renderer counts exact; heap within HEAP_SLACK_BYTES after a GC.
    // Fast navigation: the steps change inside the page (one round trip per 100), each shown for one
    // frame, in a small viewport (the software renderer's cost grows with the pixels).
    // Measured: about +0.66 MB per 300 step changes on a loaded 2-core machine, slowing as it goes
    // (+1.1 MB over the first 200 after the warm-up walk, +0.36 MB over the next 200). Heap snapshot
    // diffs put it in V8's compiled code (InstructionStream, +235 KB over those 200: more functions
    // get optimised) and Chromium's long-animation-frame entries (buffered up to 200); the page's
    // objects, arrays, strings and closures stay flat (+7 KB), and so do its DOM nodes and event
    // listeners (checked exactly below). 4 MB over 1,000 steps still catches a leak like the old
    // displacement one (+6.5 MB over 300 steps).
    const HEAP_SLACK_BYTES = 4_000_000;
    const STEP_CHANGES = 1000;
    const { page, errors } = await openPage('', { viewport: { width: 640, height: 480 } });
    const cdp = await page.context().newCDPSession(page);
    const measure = async (): Promise<{
      geometries: number;
      textures: number;
      heap: number;
      nodes: number;
      listeners: number;
    }> => {
      // Twice: objects freed by the first collection's finalizers go in the second.
      await cdp.send('HeapProfiler.collectGarbage');
      await cdp.send('HeapProfiler.collectGarbage');
      const { usedSize } = await cdp.send('Runtime.getHeapUsage');
      const { nodes, jsEventListeners } = await cdp.send('Memory.getDOMCounters');
      const memory = await page.evaluate(() => window.__tessLab!.memory()!);
      return { ...memory, heap: usedSize, nodes, listeners: jsEventListeners };
    };
    const allSteps = lessons.flatMap((lesson) => lesson.steps.map((_, k) => `#/${lesson.slug}/${k + 1}`));
    // Forth and back over every step, as often as it takes.
    const pingPong = [...allSteps.slice(1), ...allSteps.slice(0, -1).toReversed()];
    const walk = async (hashes: string[]): Promise<void> => {
      for (let start = 0; start < hashes.length; start += 100) {
        await page.evaluate(
          async (batch) => {
            const later = (ms: number): Promise<void> => new Promise((done) => setTimeout(done, ms));
            for (const hash of batch) {
              location.hash = hash;
              await later(0);
              while (!window.__tessLab!.ready) await later(5);
              await new Promise((done) => requestAnimationFrame(() => done(null)));
            }
          },
          hashes.slice(start, start + 100),
        );
      }
    };
    const home = allSteps[0]!;
    // One walk first, so every figure's code is loaded and the heap counts it in the baseline too.
    await walk([...allSteps.slice(1), home]);
    await waitForFigure(page);
    const baseline = await measure();
    const hashes = Array.from({ length: STEP_CHANGES - 1 }, (_, k) => pingPong[k % pingPong.length]!);
    expect(new Set(hashes.map((h) => h.split('/')[1])).size, 'the walk visits every lesson').toBe(lessons.length);
    await walk([...hashes, home]);
    await waitForFigure(page);
    expect(await stepOf(page)).toEqual({ lesson: 0, step: 0 });
    const after = await measure();
    expect({
      geometries: after.geometries,
      textures: after.textures,
      nodes: after.nodes,
      listeners: after.listeners,
    }).toEqual({
      geometries: baseline.geometries,
      textures: baseline.textures,
      nodes: baseline.nodes,
      listeners: baseline.listeners,
    });
    expect(after.heap, `heap ${baseline.heap} -> ${after.heap} bytes`).toBeLessThan(baseline.heap + HEAP_SLACK_BYTES);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 1_800_000); // 1.6 s a step was measured on a 2-core machine under a load of 25; far less when idle

  it('shows a message on WebGL context loss and draws again once it is restored', async () => {
    const { page } = await openPage(`#/${lessons[1]!.slug}/2`);
    expect(await page.evaluate(() => window.__tessLab!.loseContext())).toBe(true);
    await page.waitForFunction(() => !document.getElementById('figure-message')!.hidden);
    expect(await page.locator('#figure-message').textContent()).toContain('graphics context was lost');
    await page.evaluate(() => window.__tessLab!.restoreContext());
    await page.waitForFunction(() => document.getElementById('figure-message')!.hidden);
    await waitForFigure(page);
    expect(countInkPixels(await stageShot(page))).toBeGreaterThan(2000);
    await page.context().close();
  });

  it('the parametric-surface point moves with the arrow keys and the pixels change', async () => {
    const { page, errors } = await openPage(`#/${lessons[1]!.slug}/1`);
    const before = await page.locator('[data-stat="point"]').textContent();
    const shotBefore = await stageShot(page);
    await page.locator('.point-handle').focus();
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowUp');
    await waitForFigure(page);
    const after = await page.locator('[data-stat="point"]').textContent();
    expect(after).not.toBe(before);
    expect(after).toContain('(s, t) = (0.33, 0.63)');
    expect(await stepOf(page)).toEqual({ lesson: 1, step: 0 });
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeGreaterThan(50);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the parametric-surface point follows a drag in the square', async () => {
    const { page } = await openPage(`#/${lessons[1]!.slug}/1`);
    const box = (await page.locator('#figure-canvas').boundingBox())!;
    const before = await page.locator('[data-stat="point"]').textContent();
    await page.mouse.move(box.x + box.width * 0.2, box.y + box.height * 0.5);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.25, box.y + box.height * 0.4, { steps: 4 });
    await page.mouse.up();
    expect(await page.locator('[data-stat="point"]').textContent()).not.toBe(before);
    await page.context().close();
  });
});

describe.skipIf(!chromiumPath)('rendering details', () => {
  let browser: Browser;
  beforeAll(async () => {
    browser = await launchChromium(chromiumPath);
  });
  afterAll(async () => {
    await browser?.close();
  });

  it('follows a resize, with the drawing buffer at the capped device pixel ratio', async () => {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 3 });
    const page = await context.newPage();
    await page.goto(`${baseUrl}#/${lessons[1]!.slug}/2`);
    await waitForFigure(page);
    const buffer = () =>
      page.evaluate(() => {
        const canvas = document.getElementById('figure-canvas') as HTMLCanvasElement;
        return { width: canvas.width, css: canvas.clientWidth };
      });
    const wide = await buffer();
    expect(wide.width).toBe(wide.css * 2); // dpr 3 capped at 2
    await page.setViewportSize({ width: 900, height: 800 });
    await page.waitForFunction(
      (before) => (document.getElementById('figure-canvas') as HTMLCanvasElement).width !== before,
      wide.width,
    );
    await waitForFigure(page);
    const narrow = await buffer();
    expect(narrow.width).toBe(narrow.css * 2);
    expect(narrow.css).not.toBe(wide.css);
    expect(countInkPixels(await stageShot(page))).toBeGreaterThan(2000);
    await page.context().close();
  });

  it('with reduced motion, a new step shows its end state at once', async () => {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, reducedMotion: 'reduce' });
    const page = await context.newPage();
    await page.goto(`${baseUrl}#/${lessons[1]!.slug}/1`);
    await waitForFigure(page);
    await page.keyboard.press('ArrowRight'); // step 2 moves the point to (0.50, 0.25)
    await page.waitForFunction(() => window.__tessLab?.ready === true);
    expect(await page.locator('[data-stat="point"]').textContent()).toContain('(s, t) = (0.50, 0.25)');
    await page.context().close();
  });
});

describe.skipIf(!chromiumPath)('without WebGL', () => {
  it('still reads the lesson text and says why the figure cannot draw', async () => {
    const browser = await launchChromium(chromiumPath, ['--disable-webgl', '--disable-webgl2']);
    const context = await browser.newContext();
    const page = await context.newPage();
    const errors = collectErrors(page);
    await page.goto(`${baseUrl}#/${lessons[1]!.slug}/2`);
    await waitForFigure(page);
    expect(await page.evaluate(() => window.__tessLab!.webgl)).toBe(false);
    const message = await page.locator('#figure-message').textContent();
    expect(message).toContain('cannot draw here');
    expect(message).toContain('WebGL');
    expect(await page.locator('#step-text').textContent()).toContain('constant');
    await page.keyboard.press('ArrowRight');
    await waitForFigure(page);
    expect(await page.locator('#figure-message').isVisible()).toBe(true);
    expect(errors).toEqual([]);
    await browser.close();
  });
});
