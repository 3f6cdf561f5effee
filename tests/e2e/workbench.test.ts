/**
 * The surface workbench in real Chromium, against the production build served from a sub-path
 * (so the tessellation worker must load from there too). The figure marks its state on the
 * controls: data-workbench-state is busy while the worker runs and done once the mesh and its
 * measured error are shown; the chart has data-chart-state the same way.
 */
import { mkdtempSync, truncateSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import type { Browser, BrowserContext, Page } from 'playwright-core';
import AxeBuilder from '@axe-core/playwright';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { MAX_PATCH_FILE_BYTES } from '../../src/tess/patches/models/patch-formats.ts';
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
const workbenchSlug = lessons.find((lesson) => lesson.steps.some((step) => step.figure === 'surface-workbench'))?.slug;

const WORKBENCH = '.workbench';
/** Each test waits for the worker, some over several steps: SwiftShader on a busy machine needs time. */
const SLOW_TEST_MS = 150_000;
const TRIANGLES = '[data-stat="triangles"]';

/** Waits until the worker's answers (mesh, measured error, chart) are on screen, then for a drawn frame. */
async function waitForResult(page: Page): Promise<void> {
  await page.waitForSelector(`${WORKBENCH}[data-workbench-state="done"]`, { timeout: 30_000 });
  // The chart is computed after the mesh; the figure region is aria-busy until both are drawn.
  await page.waitForFunction(() => !document.querySelector('section.figure[aria-busy="true"]'), undefined, {
    timeout: 60_000,
  });
  await page.evaluate(
    () => new Promise<void>((done) => requestAnimationFrame(() => requestAnimationFrame(() => done()))),
  );
}

/** The 3D view alone: the stage (the numbers and the chart are beside the settings, outside it). */
async function viewShot(page: Page): Promise<Buffer> {
  return stageShot(page);
}

async function trianglesShown(page: Page): Promise<number> {
  const text = (await page.locator(TRIANGLES).textContent()) ?? '';
  return Number(text.replaceAll(',', ''));
}

describe.skipIf(!chromiumPath || !workbenchSlug)('surface workbench in Chromium', { timeout: SLOW_TEST_MS }, () => {
  let browser: Browser;
  let context: BrowserContext;

  beforeAll(async () => {
    browser = await launchChromium(chromiumPath);
  });
  afterAll(async () => {
    await browser?.close();
  });

  async function openWorkbench(query = ''): Promise<{ page: Page; errors: string[] }> {
    context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    const errors = collectErrors(page);
    await page.goto(`${baseUrl}#/${workbenchSlug}/1${query}`);
    await waitForFigure(page);
    await waitForResult(page);
    return { page, errors };
  }

  it('walks its lesson as the shell test does: drawn at once, clean for axe, no console errors', async () => {
    context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    const errors = collectErrors(page);
    const lesson = lessons.find((l) => l.slug === workbenchSlug)!;
    await page.goto(`${baseUrl}#/${workbenchSlug}/1`);
    for (let step = 0; step < lesson.steps.length; step++) {
      await waitForFigure(page);
      // Before the worker answers, the coarse preview is already on screen.
      expect(countInkPixels(await stageShot(page)), `step ${step + 1} is blank`).toBeGreaterThan(2000);
      await waitForResult(page);
      const results = await new AxeBuilder({ page }).analyze();
      const bad = results.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
      expect(bad.map((v) => `step ${step + 1}: ${v.id}: ${v.help}`)).toEqual([]);
      if (step < lesson.steps.length - 1) await page.keyboard.press('PageDown');
    }
    expect(errors).toEqual([]);
    await context.close();
  });

  it('gives the 3D view at least half the figure at 1280 × 800, the chart and the settings beside it', async () => {
    const { page, errors } = await openWorkbench();
    const layout = await page.evaluate(() => {
      const area = (r: { width: number; height: number }): number => r.width * r.height;
      const [model] = window.__tessLab!.mainBounds()!;
      const canvas = document.getElementById('figure-canvas')!.getBoundingClientRect();
      const inStage = (selector: string): boolean =>
        document.querySelector(selector)!.closest('#figure-stage') !== null;
      return {
        viewShare: area(model!.view) / area(document.querySelector('section.figure')!.getBoundingClientRect()),
        // The legend is a strip above the view, never over the model.
        modelTop: canvas.top + model!.bounds.y,
        legendBottom: document.querySelector('.workbench-legend')!.getBoundingClientRect().bottom,
        chartInStage: inStage('.error-chart'),
        statsInStage: inStage('.workbench-stats'),
        chartShown: document.querySelector('.error-chart-plot')!.getBoundingClientRect().height,
      };
    });
    expect(layout.viewShare).toBeGreaterThanOrEqual(0.5);
    expect(layout.modelTop).toBeGreaterThan(layout.legendBottom);
    expect(layout).toMatchObject({ chartInStage: false, statsInStage: false });
    expect(layout.chartShown).toBeGreaterThan(80);
    // The settings fold: a closed group hides its controls, a press on its name opens it again.
    const viewGroup = page.locator('details.workbench-group', { hasText: 'View buttons' });
    expect(await page.getByRole('button', { name: 'Turn left' }).isVisible()).toBe(false);
    await viewGroup.locator('summary').click();
    await page.getByRole('button', { name: 'Turn left' }).click();
    await expect.poll(() => page.url()).toContain('azimuth=');
    expect(errors).toEqual([]);
    await context.close();
  });

  it('the mode switch changes the triangle count shown and the pixels', async () => {
    const { page, errors } = await openWorkbench('?mode=uniform&segments=4&colour=plain');
    expect(await trianglesShown(page)).toBe(32 * 4 * 4 * 2);
    const uniformShot = await stageShot(page);
    expect(countInkPixels(uniformShot)).toBeGreaterThan(5000);

    await page.getByRole('combobox', { name: /^Mode\b/ }).selectOption('adaptive');
    await waitForResult(page);
    const adaptive = await trianglesShown(page);
    expect(adaptive).not.toBe(32 * 4 * 4 * 2);
    expect(adaptive).toBeGreaterThan(0);
    expect(countChangedPixels(uniformShot, await stageShot(page))).toBeGreaterThan(500);
    // The link follows (adaptive is this step's default, so the uniform override leaves it).
    await expect.poll(() => page.url()).not.toContain('mode=uniform');
    // The centre-only variant splits once where the lecture splits four ways: fewer triangles.
    await page.getByRole('combobox', { name: /^Only the centre fails\b/ }).selectOption('larger-edge');
    await waitForResult(page);
    expect(await trianglesShown(page)).toBeLessThan(adaptive);
    await page.getByRole('combobox', { name: /^Only the centre fails\b/ }).selectOption('both');
    await waitForResult(page);
    expect(await trianglesShown(page)).toBe(adaptive);

    await page.getByRole('combobox', { name: /^Mode\b/ }).selectOption('mixed');
    await waitForResult(page);
    expect(await trianglesShown(page)).not.toBe(adaptive);
    expect(await page.locator('[data-stat="max-error"]').textContent()).toMatch(/^\d/);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('a newer request supersedes an older one: the last setting wins', async () => {
    const { page, errors } = await openWorkbench('?mode=uniform&segments=4&wireframe=0');
    const slider = page.getByLabel('Segments N');
    for (const value of ['60', '48', '2', '3']) await slider.fill(value);
    await waitForResult(page);
    expect(await trianglesShown(page)).toBe(32 * 3 * 3 * 2);
    expect(await page.locator('[data-stat="status"]').textContent()).toContain('Done');
    expect(errors).toEqual([]);
    await context.close();
  });

  it('leaving the workbench frees its GPU memory', async () => {
    context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    const errors = collectErrors(page);
    await page.goto(`${baseUrl}#/${lessons[0]!.slug}/1`);
    await waitForFigure(page);
    const baseline = await page.evaluate(() => window.__tessLab!.memory());
    for (let step = 1; step <= 3; step++) {
      await page.goto(`${baseUrl}#/${workbenchSlug}/${step}`);
      await waitForFigure(page);
      await waitForResult(page);
    }
    await page.getByRole('combobox', { name: /^Mode\b/ }).selectOption('mixed');
    await waitForResult(page);
    await page.goto(`${baseUrl}#/${lessons[0]!.slug}/1`);
    await waitForFigure(page);
    expect(await page.evaluate(() => window.__tessLab!.memory())).toEqual(baseline);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('the chart plots error against triangles for all three modes', async () => {
    const { page, errors } = await openWorkbench();
    await page.waitForSelector('[data-chart-state="done"]', { timeout: 60_000 });
    for (const mode of ['uniform', 'adaptive', 'mixed']) {
      const markers = page.locator(`.error-chart-plot g[data-series="${mode}"] > :is(circle, rect, polygon)`);
      expect(await markers.count(), `${mode} points`).toBeGreaterThanOrEqual(3);
    }
    // The ring marks the mesh in the 3D view.
    expect(await page.locator('.error-chart-plot [data-current="adaptive"]').count()).toBe(1);
    expect(await page.getByRole('img', { name: /^Chart of max error/ }).getAttribute('aria-label')).toMatch(
      /Uniform: 6 points.*Adaptive: \d points.*Mixed: \d points/,
    );
    // Readable on a projector at 1280 × 800: every text of the chart at 14 px or more, as drawn
    // (an SVG's viewBox would scale its text with the element).
    const sizes = await page.locator('.error-chart').evaluate((chart) => {
      const svg = chart.querySelector<SVGSVGElement>('svg.error-chart-plot')!;
      const scale = svg.getBoundingClientRect().width / svg.viewBox.baseVal.width;
      const inSvg = [...svg.querySelectorAll('text')].map(
        (t) => Number.parseFloat(getComputedStyle(t).fontSize) * scale,
      );
      const inCaption = [...chart.querySelectorAll('figcaption, figcaption *')].map((e) =>
        Number.parseFloat(getComputedStyle(e).fontSize),
      );
      return { inSvg, inCaption };
    });
    expect(sizes.inSvg.length).toBeGreaterThan(4);
    expect(Math.min(...sizes.inSvg, ...sizes.inCaption)).toBeGreaterThanOrEqual(14);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('orbiting and zooming in pixel mode re-tessellates: the triangle count follows the view', async () => {
    const { page, errors } = await openWorkbench('?pixels=1&pixelTolerance=1');
    const before = await trianglesShown(page);
    const box = (await page.locator('#figure-canvas').boundingBox())!;
    const x = box.x + box.width / 2;
    const y = box.y + box.height * 0.3;
    await page.mouse.move(x, y);
    await page.mouse.down();
    await page.mouse.move(x + 120, y + 40, { steps: 6 });
    await page.mouse.up();
    // Come closer too: nearer surface covers more pixels, so it needs more triangles.
    await page.mouse.wheel(0, -400);
    // The figure waits for the camera to rest (a short debounce), then asks the worker again.
    await page.waitForTimeout(600);
    await waitForResult(page);
    expect(await trianglesShown(page)).toBeGreaterThan(before);
    await expect.poll(() => page.url()).toContain('azimuth=');
    expect(errors).toEqual([]);
    await context.close();
  });

  it('a bad patch file shows the parser message with its line number and changes nothing else', async () => {
    const { page, errors } = await openWorkbench();
    const statsBefore = await page.locator('.workbench-stats').textContent();
    const shotBefore = await stageShot(page);
    await page.getByLabel('Load a patch file').setInputFiles({
      name: 'broken.bpt',
      mimeType: 'text/plain',
      buffer: Buffer.from('1\n3 3\n0 0 0\n1 2\n'),
    });
    await page.waitForSelector(`${WORKBENCH}[data-file-state="error"]`, { timeout: 20_000 });
    const message = await page.locator('.workbench-message').textContent();
    expect(message).toContain('broken.bpt');
    expect(message).toMatch(/line 4/);
    expect(await page.locator('.workbench-stats').textContent()).toBe(statsBefore);
    expect(await page.getByRole('combobox', { name: /^Model\b/ }).inputValue()).toBe('teapot');
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeLessThan(50);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('a patch file larger than the largest legal model is refused unread, naming the limit, and changes nothing else', async () => {
    const { page, errors } = await openWorkbench();
    const statsBefore = await page.locator('.workbench-stats').textContent();
    const shotBefore = await stageShot(page);
    // Count reads: the size is checked before the file is read.
    await page.evaluate(() => {
      const text = Blob.prototype.text;
      const w = window as unknown as { __fileReads: number };
      w.__fileReads = 0;
      Blob.prototype.text = function (this: Blob) {
        w.__fileReads++;
        return text.call(this);
      };
    });
    // Over Playwright's 50 MB buffer limit, so from a (sparse) file on disk.
    const big = join(mkdtempSync(join(tmpdir(), 'workbench-')), 'big.bpt');
    writeFileSync(big, '1\n');
    truncateSync(big, MAX_PATCH_FILE_BYTES + 1);
    await page.getByLabel('Load a patch file').setInputFiles(big);
    await page.waitForSelector(`${WORKBENCH}[data-file-state="error"]`, { timeout: 20_000 });
    expect(await page.locator('.workbench-message').textContent()).toBe(
      `Could not load big.bpt: it is ${MAX_PATCH_FILE_BYTES + 1} bytes, more than the ${MAX_PATCH_FILE_BYTES} (64 MiB) the largest legal model needs`,
    );
    expect(await page.evaluate(() => (window as unknown as { __fileReads: number }).__fileReads)).toBe(0);
    expect(await page.locator('.workbench-stats').textContent()).toBe(statsBefore);
    expect(await page.getByRole('combobox', { name: /^Model\b/ }).inputValue()).toBe('teapot');
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeLessThan(50);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('a job the worker refuses shows its message and leaves the previous mesh', async () => {
    const { page, errors } = await openWorkbench('?mode=uniform&segments=8&wireframe=0');
    // 600 small flat quads: fine at 8 × 8, too many vertices at 64 × 64.
    const quads = Array.from({ length: 600 }, (_, k) => `1 1\n${k} 0 0\n${k + 1} 0 0\n${k} 1 0\n${k + 1} 1 0`).join(
      '\n',
    );
    await page
      .getByLabel('Load a patch file')
      .setInputFiles({ name: 'many.bpt', mimeType: 'text/plain', buffer: Buffer.from(`600\n${quads}\n`) });
    await page.waitForSelector(`${WORKBENCH}[data-file-state="loaded"]`, { timeout: 20_000 });
    await waitForResult(page);
    expect(await trianglesShown(page)).toBe(600 * 8 * 8 * 2);
    const shotBefore = await viewShot(page);
    await page.getByLabel('Segments N').fill('64');
    await page.waitForSelector(`${WORKBENCH}[data-workbench-state="error"]`, { timeout: 20_000 });
    expect(await page.locator('.workbench-message').textContent()).toMatch(
      /^Could not tessellate: 64 × 64 segments on 600 patches .*use fewer segments/,
    );
    expect(await trianglesShown(page)).toBe(600 * 8 * 8 * 2);
    expect(countChangedPixels(shotBefore, await viewShot(page))).toBeLessThan(50);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('a good .bpt file becomes the model', async () => {
    const { page, errors } = await openWorkbench('?mode=uniform&segments=3');
    // One bilinear patch (degrees 1 1): a twisted quad.
    await page.getByLabel('Load a patch file').setInputFiles({
      name: 'quad.bpt',
      mimeType: 'text/plain',
      buffer: Buffer.from('1\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n'),
    });
    await page.waitForSelector(`${WORKBENCH}[data-file-state="loaded"]`, { timeout: 20_000 });
    await waitForResult(page);
    expect(await trianglesShown(page)).toBe(3 * 3 * 2);
    expect(await page.getByRole('combobox', { name: /^Model\b/ }).inputValue()).toBe('file');
    expect(await page.locator('.workbench-message').isVisible()).toBe(false);
    expect(countInkPixels(await stageShot(page))).toBeGreaterThan(2000);
    // A file does not say which way is up: the student can stand it on another axis.
    const upright = await viewShot(page);
    await page.getByRole('combobox', { name: /up axis/ }).selectOption('y');
    await page.evaluate(
      () => new Promise<void>((done) => requestAnimationFrame(() => requestAnimationFrame(() => done()))),
    );
    expect(countChangedPixels(upright, await viewShot(page))).toBeGreaterThan(500);

    // A second upload, even under the same name, replaces the first: here two quads.
    await page.getByLabel('Load a patch file').setInputFiles({
      name: 'quad.bpt',
      mimeType: 'text/plain',
      buffer: Buffer.from('2\n1 1\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n1 1\n1 0 0\n2 0 0\n1 1 1\n2 1 0\n'),
    });
    await expect.poll(() => trianglesShown(page), { timeout: 20_000 }).toBe(2 * 3 * 3 * 2);
    expect(errors).toEqual([]);
    await context.close();
  });
  it('the seconds-long measurement under displacement shows how far it is', async () => {
    const { page, errors } = await openWorkbench('?model=teapot&mode=uniform&segments=8&amplitude=0.1');
    await page.getByRole('combobox', { name: /^Displacement map\b/ }).selectOption('bumps');
    const maxError = page.locator('[data-stat="max-error"]');
    await expect.poll(() => maxError.textContent(), { timeout: 60_000 }).toMatch(/^measuring… \d+ %$/);
    await expect.poll(() => maxError.textContent(), { timeout: 180_000 }).toMatch(/^\d/);
    expect(errors).toEqual([]);
    await context.close();
  });

  it('displacement changes the pixels in every mode, and the triangle count where the mode adapts to it', async () => {
    const { page, errors } = await openWorkbench(
      '?model=wave&mode=uniform&segments=16&colour=plain&wireframe=0&amplitude=0.3',
    );
    const displaceMap = page.getByRole('combobox', { name: /^Displacement map\b/ });
    const uniformCount = await trianglesShown(page);
    const uniformShot = await viewShot(page);
    await displaceMap.selectOption('bumps');
    await waitForResult(page);
    // A uniform grid is the same grid, moved onto the displaced surface.
    expect(await trianglesShown(page)).toBe(uniformCount);
    expect(countChangedPixels(uniformShot, await viewShot(page))).toBeGreaterThan(500);
    expect(await page.locator('[data-stat="mean-error"]').textContent()).toBe('—');
    expect(await page.locator('[data-stat="max-error"]').textContent()).toMatch(/^\d/);
    await expect.poll(() => page.url()).toContain('displace=bumps');

    await displaceMap.selectOption('none');
    await page.getByRole('combobox', { name: /^Mode\b/ }).selectOption('adaptive');
    await waitForResult(page);
    const adaptiveCount = await trianglesShown(page);
    const adaptiveShot = await viewShot(page);
    await displaceMap.selectOption('bumps');
    await waitForResult(page);
    expect(await trianglesShown(page)).toBeGreaterThan(adaptiveCount);
    expect(countChangedPixels(adaptiveShot, await viewShot(page))).toBeGreaterThan(500);
    // The rule is a control of its own; switching it re-tessellates.
    await page.getByRole('combobox', { name: /^Displacement rule\b/ }).selectOption('midpoint');
    await waitForResult(page);
    expect(await trianglesShown(page)).toBeGreaterThan(0);
    expect(await page.locator('.workbench-message').isVisible()).toBe(false);
    expect(errors).toEqual([]);
    await context.close();
  });
});
