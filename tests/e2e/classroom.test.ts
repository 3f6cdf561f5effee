/**
 * Classroom mode in real Chromium: the presenter window and the audience window in step, the
 * room keys, the projector theme, exports and the offline copy.
 */
import { useBrowserSession } from './browser-session.ts';
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { readFile } from 'node:fs/promises';
import { PNG } from 'pngjs';
import AxeBuilder from '@axe-core/playwright';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { collectErrors, countChangedPixels, countInkPixels, stageShot, waitForFigure } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const lessons = compileLessons(readLessonFiles('lessons'));
const surfaces = lessons.findIndex((l) => l.slug === 'parametric-surfaces');

async function stepOf(page: Page): Promise<{ lesson: number; step: number }> {
  return page.evaluate(() => ({ lesson: window.__tessLab!.lessonIndex, step: window.__tessLab!.stepIndex }));
}

async function untilStep(page: Page, lesson: number, step: number): Promise<void> {
  await page.waitForFunction(
    ([l, s]) => window.__tessLab?.lessonIndex === l && window.__tessLab.stepIndex === s && window.__tessLab.ready,
    [lesson, step] as const,
    { timeout: 60_000 },
  );
  await waitForFigure(page);
}

describe.skipIf(!chromiumPath)('classroom mode in Chromium', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  it('the audience window follows the presenter: steps, a slider, and survives the presenter closing', async () => {
    const { page: audience, errors } = await openPage(`#/${lessons[surfaces]!.slug}/4`);
    const presenter = await audience.context().newPage();
    const presenterErrors = collectErrors(presenter);
    await presenter.goto(`${baseUrl}?view=presenter#/${lessons[surfaces]!.slug}/4`);
    await waitForFigure(presenter);
    await expect(presenter.locator('.presenter-notes').textContent()).resolves.toContain('NURBS');
    await expect(presenter.locator('.presenter-panel h2', { hasText: 'Next:' }).textContent()).resolves.toContain(
      lessons[surfaces]!.steps[4]!.title,
    );
    await expect(presenter.locator('.presenter-elapsed').textContent()).resolves.toMatch(/Elapsed \d\d:\d\d/);
    await expect(presenter.locator('.presenter-clock').textContent()).resolves.toMatch(/Clock \d\d:\d\d/);

    await presenter.keyboard.press('PageDown');
    await untilStep(audience, surfaces, 4);
    expect(await stepOf(presenter)).toEqual({ lesson: surfaces, step: 4 });

    const before = await audience.locator('[data-stat="triangles"]').textContent();
    const slider = presenter.getByLabel('Grid n');
    await slider.focus();
    await presenter.keyboard.press('ArrowRight');
    await audience.waitForFunction(() => location.hash.includes('resolution=5'), undefined, { timeout: 30_000 });
    await expect(audience.locator('[data-stat="triangles"]').textContent()).resolves.not.toBe(before);
    expect(await audience.locator('[data-stat="triangles"]').textContent()).toBe(
      await presenter.locator('[data-stat="triangles"]').textContent(),
    );
    expect(await audience.getByLabel('Grid n').inputValue()).toBe('5');

    // The audience can drive too.
    await audience.keyboard.press('PageUp');
    await untilStep(presenter, surfaces, 3);

    await presenter.close();
    await audience.keyboard.press('PageDown');
    await untilStep(audience, surfaces, 4);
    expect(errors).toEqual([]);
    expect(presenterErrors).toEqual([]);
    await audience.context().close();
  }, 180_000);

  it('reports how long a presenter slider change takes to show in the audience (a figure, not asserted)', async () => {
    const { page: audience, errors } = await openPage(`#/${lessons[surfaces]!.slug}/5`);
    const presenter = await audience.context().newPage();
    await presenter.goto(`${baseUrl}?view=presenter#/${lessons[surfaces]!.slug}/5`);
    await waitForFigure(presenter);
    // Wall-clock stamps on both sides: the presenter's key press, the audience's count changing.
    await audience.evaluate(() => {
      const stamps: number[] = [];
      (window as unknown as { shownAt: number[] }).shownAt = stamps;
      const stat = document.querySelector('[data-stat="triangles"]')!;
      new MutationObserver(() => stamps.push(performance.timeOrigin + performance.now())).observe(stat, {
        childList: true,
        characterData: true,
        subtree: true,
      });
    });
    const slider = presenter.getByLabel('Grid n');
    const delays: number[] = [];
    for (let k = 0; k < 12; k++) {
      const seen = await audience.evaluate(() => (window as unknown as { shownAt: number[] }).shownAt.length);
      await slider.focus();
      const pressedAt = await presenter.evaluate(() => performance.timeOrigin + performance.now());
      await presenter.keyboard.press(k % 2 === 0 ? 'ArrowRight' : 'ArrowLeft');
      await audience.waitForFunction((n) => (window as unknown as { shownAt: number[] }).shownAt.length > n, seen, {
        timeout: 10_000,
      });
      const shownAt = await audience.evaluate((n) => (window as unknown as { shownAt: number[] }).shownAt[n]!, seen);
      delays.push(shownAt - pressedAt);
      await audience.waitForTimeout(200);
    }
    delays.sort((a, b) => a - b);
    const median = delays[Math.floor(delays.length / 2)]!;
    console.log(
      `presenter → audience, slider to the count shown: median ${median.toFixed(0)} ms, ` +
        `min ${delays[0]!.toFixed(0)} ms, max ${delays.at(-1)!.toFixed(0)} ms over ${delays.length} changes`,
    );
    expect(delays.every((d) => d > 0)).toBe(true);
    expect(errors).toEqual([]);
    await audience.context().close();
  }, 180_000);

  it('the audience turns with the presenter while an orbit drag goes on, and B in the presenter blanks the audience', async () => {
    const { page: audience, errors } = await openPage(`#/${lessons[surfaces]!.slug}/5`);
    const presenter = await audience.context().newPage();
    await presenter.goto(`${baseUrl}?view=presenter#/${lessons[surfaces]!.slug}/5`);
    await waitForFigure(presenter);
    // The presenter's live figure has room beside its panel (it once collapsed to zero height).
    const canvas = (await presenter.locator('#figure-canvas').boundingBox())!;
    expect(canvas.height).toBeGreaterThan(200);
    expect(await presenter.locator('.presenter-panel').isVisible()).toBe(true);
    // Turning the surface in the presenter turns it in the audience while the drag goes on.
    const beforeTurn = await stageShot(audience);
    // Drag inside the surface's own view (beside the square on a wide figure, under it on a tall one).
    const views = (await presenter.evaluate(() => window.__tessLab!.mainBounds()))!;
    const view = views.find((v) => v.name === 'surface')!.view;
    const at = (fx: number, fy: number): [number, number] => [
      canvas.x + view.x + view.width * fx,
      canvas.y + view.y + view.height * fy,
    ];
    await presenter.mouse.move(...at(0.5, 0.5));
    await presenter.mouse.down();
    await presenter.mouse.move(...at(0.8, 0.4), { steps: 8 });
    await expect
      .poll(async () => countChangedPixels(beforeTurn, await stageShot(audience)), { timeout: 5000 })
      .toBeGreaterThan(3000);
    await presenter.mouse.up();

    // B in the presenter blanks the audience's screen; the presenter keeps its notes and says so.
    await presenter.locator('#step-text').focus();
    await presenter.keyboard.press('b');
    await audience.locator('.blank-screen').waitFor({ state: 'visible', timeout: 5000 });
    expect(await presenter.locator('.blank-screen').isVisible()).toBe(false);
    expect(await presenter.locator('.blank-reminder').textContent()).toMatch(/audience screen is blank/);
    await presenter.keyboard.press('b');
    await audience.locator('.blank-screen').waitFor({ state: 'hidden', timeout: 5000 });
    expect(await presenter.locator('.blank-reminder').isVisible()).toBe(false);
    // And B in the audience (a clicker on the projector's machine) shows in the presenter too.
    await audience.locator('#step-text').focus();
    await audience.keyboard.press('b');
    await presenter.locator('.blank-reminder').waitFor({ state: 'visible', timeout: 5000 });
    await audience.keyboard.press('Escape');
    await presenter.locator('.blank-reminder').waitFor({ state: 'hidden', timeout: 5000 });
    expect(errors).toEqual([]);
    await audience.context().close();
  }, 180_000);

  it('a turned camera goes into the link, and the link opens on the same view', async () => {
    const { page, errors } = await openPage(`#/${lessons[surfaces]!.slug}/5`);
    const untouched = await stageShot(page);
    expect(page.url()).not.toContain('cam=');
    const canvas = (await page.locator('#figure-canvas').boundingBox())!;
    const view = (await page.evaluate(() => window.__tessLab!.mainBounds()))!.find((v) => v.name === 'surface')!.view;
    const at = (fx: number, fy: number): [number, number] => [
      canvas.x + view.x + view.width * fx,
      canvas.y + view.y + view.height * fy,
    ];
    await page.mouse.move(...at(0.5, 0.5));
    await page.mouse.down();
    await page.mouse.move(...at(0.75, 0.35), { steps: 6 });
    await page.mouse.up();
    await expect.poll(() => page.url(), { timeout: 5000 }).toMatch(/[?&]cam=(-?[\d.e-]+,){6}-?[\d.e-]+/);
    await waitForFigure(page);
    const turned = await stageShot(page);
    expect(countChangedPixels(untouched, turned)).toBeGreaterThan(3000);

    const { page: opened, errors: openedErrors } = await openPage(page.url().slice(baseUrl.length));
    const reopened = await stageShot(opened);
    const total = PNG.sync.read(reopened).width * PNG.sync.read(reopened).height;
    expect(countChangedPixels(turned, reopened)).toBeLessThan(total * 0.005);
    expect(await opened.locator('#notice').isVisible()).toBe(false);

    // A broken camera is named and ignored: the figure opens on its own framing.
    const { page: broken } = await openPage(`#/${lessons[surfaces]!.slug}/5?cam=1,2,3`);
    expect(await broken.locator('#notice').textContent()).toMatch(
      /The camera in the link was ignored: cam= takes 7 numbers/,
    );
    expect(countChangedPixels(untouched, await stageShot(broken))).toBeLessThan(total * 0.005);
    await broken.context().close();
    expect(errors).toEqual([]);
    expect(openedErrors).toEqual([]);
    await page.context().close();
    await opened.context().close();
  }, 120_000);

  it('the audience follows the presenter’s replay: playing state and events', async () => {
    const curves = lessons.findIndex((l) => l.slug === 'recursive-curve-tessellation');
    const hash = `#/${lessons[curves]!.slug}/3`;
    const { page: audience, errors } = await openPage(hash);
    const presenter = await audience.context().newPage();
    await presenter.goto(`${baseUrl}?view=presenter${hash}`);
    await waitForFigure(presenter);
    await presenter.getByRole('button', { name: 'Play' }).click();
    await audience.getByRole('button', { name: 'Pause' }).waitFor({ timeout: 30_000 });
    await audience.waitForFunction(() => /event=[1-9]/.test(location.hash), undefined, { timeout: 30_000 });
    // Pausing in the audience stops the presenter's replay.
    await audience.getByRole('button', { name: 'Pause' }).click();
    await presenter.getByRole('button', { name: 'Play' }).waitFor({ timeout: 30_000 });
    // The link follows the figure after a short settle (150 ms): read it once that has passed.
    await presenter.waitForTimeout(500);
    const stopped = await presenter.evaluate(() => location.hash);
    await presenter.waitForTimeout(1200);
    expect(await presenter.evaluate(() => location.hash)).toBe(stopped);
    expect(errors).toEqual([]);
    await audience.context().close();
  }, 180_000);

  it('a second presenter window replaces the first', async () => {
    const { page: audience } = await openPage(`#/${lessons[0]!.slug}/1`);
    const first = await audience.context().newPage();
    await first.goto(`${baseUrl}?view=presenter#/${lessons[0]!.slug}/1`);
    await waitForFigure(first);
    const second = await audience.context().newPage();
    await second.goto(`${baseUrl}?view=presenter#/${lessons[0]!.slug}/1`);
    await waitForFigure(second);
    await first.waitForSelector('.presenter-replaced', { timeout: 30_000 }).catch(() => undefined);
    expect(first.isClosed() || (await first.locator('.presenter-replaced').count()) === 1).toBe(true);
    await second.keyboard.press('PageDown');
    await untilStep(audience, 0, 1);
    await audience.context().close();
  }, 180_000);

  it('F, B, O, G, T and ? do what the key map says, and keys typed into a control do not', async () => {
    const { page, errors } = await openPage(`#/${lessons[surfaces]!.slug}/1`);
    // F: the figure fills the screen under the step title; Esc leaves.
    await page.keyboard.press('f');
    await expect(page.locator('body').getAttribute('class')).resolves.toContain('stage-mode');
    await expect(page.locator('#step-text').isVisible()).resolves.toBe(false);
    await expect(page.locator('.stage-title').textContent()).resolves.toBe(lessons[surfaces]!.steps[0]!.title);
    const box = (await page.locator('#figure-stage').boundingBox())!;
    expect(box.width).toBeGreaterThan(1270);
    expect(box.height).toBeGreaterThan(700);
    await page.keyboard.press('Escape');
    await page.waitForFunction(() => !document.body.classList.contains('stage-mode'));
    await expect(page.locator('#step-text').isVisible()).resolves.toBe(true);

    // B and .: black, and back.
    for (const key of ['b', '.']) {
      await page.keyboard.press(key);
      const shot = PNG.sync.read(await page.screenshot());
      let lit = 0;
      for (let i = 0; i < shot.data.length; i += 4)
        if (shot.data[i]! + shot.data[i + 1]! + shot.data[i + 2]! > 0) lit++;
      expect(lit, `${key} blanks to black`).toBe(0);
      await page.keyboard.press(key);
      expect(countInkPixels(await page.screenshot())).toBeGreaterThan(10_000);
    }

    // O: an overview of the lesson's steps, titled; clicking one goes there.
    await page.keyboard.press('o');
    const overview = page.locator('dialog.overview');
    await expect(page.getByRole('dialog', { name: /Steps of/ }).count()).resolves.toBe(1);
    await expect(overview.isVisible()).resolves.toBe(true);
    const titles = await overview.locator('.overview-steps a').allTextContents();
    expect(titles).toEqual(lessons[surfaces]!.steps.map((s) => s.title));
    await overview.getByRole('button', { name: 'Whole course' }).click();
    expect(await overview.locator('.overview-steps a').count()).toBe(lessons.reduce((n, l) => n + l.steps.length, 0));
    await overview.getByRole('button', { name: 'Only this lesson' }).click();
    await overview.locator('.overview-steps a').nth(2).click();
    await untilStep(page, surfaces, 2);
    await expect(overview.isVisible()).resolves.toBe(false);

    // G 5 Enter: step 5 of the lesson.
    await page.keyboard.press('g');
    await page.keyboard.press('5');
    await expect(page.locator('.goto-readout').textContent()).resolves.toContain('Go to step: 5');
    await page.keyboard.press('Enter');
    await untilStep(page, surfaces, 4);

    // ?: the key map.
    await page.keyboard.press('?');
    const keyMap = page.getByRole('dialog', { name: 'Keys' });
    await expect(keyMap.textContent()).resolves.toContain('stage mode');
    await page.keyboard.press('Escape');
    await expect(keyMap.isVisible()).resolves.toBe(false);

    // T: the projector theme, remembered after a reload.
    const plain = await page.evaluate(() => getComputedStyle(document.documentElement).fontSize);
    await page.keyboard.press('t');
    await waitForFigure(page);
    await expect(page.locator('html').getAttribute('data-theme')).resolves.toBe('projector');
    expect(await page.evaluate(() => getComputedStyle(document.documentElement).fontSize)).not.toBe(plain);
    await page.reload();
    await waitForFigure(page);
    await expect(page.locator('html').getAttribute('data-theme')).resolves.toBe('projector');
    await page.keyboard.press('t');
    await expect(page.locator('html').getAttribute('data-theme')).resolves.toBeNull();

    // Typed into a control, the same letters do nothing.
    await page.getByLabel('Grid n').focus();
    await page.keyboard.press('f');
    await page.keyboard.press('b');
    expect(await page.locator('body').getAttribute('class')).not.toContain('stage-mode');
    await expect(page.locator('.blank-screen').isVisible()).resolves.toBe(false);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 180_000);

  async function exported(page: Page, item: string): Promise<{ name: string; data: Buffer }> {
    await page.locator('.export-menu summary').click();
    const [file] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: item }).click()]);
    return { name: file.suggestedFilename(), data: await readFile((await file.path())!) };
  }

  function trianglesShown(text: string | null): number {
    return Number(/^[\d,]+/.exec(text ?? '')![0].replaceAll(',', ''));
  }

  it('exports the figure as a PNG at twice its size, and its mesh as OBJ and glTF with the count it shows', async () => {
    const slug = lessons[surfaces]!.slug;
    const { page, errors } = await openPage(`#/${slug}/5?resolution=6`);
    const size = await page.evaluate(() => {
      const canvas = document.querySelector<HTMLCanvasElement>('#figure-canvas')!;
      return { width: canvas.clientWidth, height: canvas.clientHeight };
    });
    const png = await exported(page, 'Save image (PNG)');
    expect(png.name).toBe('from-grid-to-triangles.png');
    const image = PNG.sync.read(png.data);
    expect(image.width).toBe(size.width * 2);
    expect(image.height).toBeGreaterThan(size.height * 2); // the caption strip below
    expect(countInkPixels(png.data)).toBeGreaterThan(20_000);

    const triangles = trianglesShown(await page.locator('[data-stat="triangles"]').textContent());
    expect(triangles).toBe(72);
    const obj = (await exported(page, 'Export mesh (OBJ)')).data.toString('utf8');
    const lines = obj.split('\n');
    const count = (prefix: string): number => lines.filter((l) => l.startsWith(prefix)).length;
    expect(count('f ')).toBe(triangles);
    expect(count('g patch-')).toBe(1);
    expect(count('vt ')).toBe(count('v '));
    expect(count('vn ')).toBe(count('v '));
    const gltf = JSON.parse((await exported(page, 'Export mesh (glTF)')).data.toString('utf8')) as {
      asset: { version: string };
      meshes: { primitives: { indices: number; attributes: Record<string, number> }[] }[];
      accessors: { count: number }[];
    };
    expect(gltf.asset.version).toBe('2.0');
    const primitive = gltf.meshes[0]!.primitives[0]!;
    expect(gltf.accessors[primitive.indices]!.count / 3).toBe(triangles);
    expect(Object.keys(primitive.attributes).toSorted()).toEqual(['NORMAL', 'POSITION', 'TEXCOORD_0']);

    // A figure without a mesh (the tilings) does not offer one.
    await page.goto(`${baseUrl}#/${lessons[0]!.slug}/1`);
    await untilStep(page, 0, 0); // the tiling figure mounted, not the surface one still settled
    await page.locator('.export-menu summary').click();
    await expect(page.getByRole('button', { name: 'Print handout' }).isVisible()).resolves.toBe(true);
    await expect
      .poll(() => page.getByRole('button', { name: 'Export mesh (OBJ)' }).isVisible(), { timeout: 5000 })
      .toBe(false);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 180_000);

  it('the workbench mesh exports with the triangle count it shows', async () => {
    const workbench = lessons.findIndex((l) => l.steps.some((s) => s.figure === 'surface-workbench'));
    const step = lessons[workbench]!.steps.findIndex((s) => s.figure === 'surface-workbench');
    const { page } = await openPage(`#/${lessons[workbench]!.slug}/${step + 1}?mode=uniform&segments=4`);
    await page.waitForFunction(() => !document.querySelector('section.figure[aria-busy]'), undefined, {
      timeout: 60_000,
    });
    const triangles = trianglesShown(await page.locator('[data-stat="triangles"]').textContent());
    const obj = (await exported(page, 'Export mesh (OBJ)')).data.toString('utf8');
    expect(obj.split('\n').filter((l) => l.startsWith('f ')).length).toBe(triangles);
    expect(obj.split('\n').filter((l) => l.startsWith('g patch-')).length).toBe(32); // the teapot's patches
    await page.context().close();
  }, 180_000);

  for (const figure of ['surface-adaptive', 'displacement-mapping']) {
    it(`the ${figure} figure exports the mesh whose triangle count it shows`, async () => {
      const lesson = lessons.findIndex((l) => l.steps.some((s) => s.figure === figure));
      const step = lessons[lesson]!.steps.findIndex((s) => s.figure === figure);
      const { page, errors } = await openPage(`#/${lessons[lesson]!.slug}/${step + 1}`);
      await page.waitForFunction(
        () =>
          !document.querySelector('section.figure[aria-busy]') &&
          document.querySelector('[data-stat="triangles"]')?.textContent,
        undefined,
        { timeout: 60_000 },
      );
      const triangles = trianglesShown(await page.locator('[data-stat="triangles"]').first().textContent());
      expect(triangles).toBeGreaterThan(2);
      const obj = (await exported(page, 'Export mesh (OBJ)')).data.toString('utf8');
      expect(obj.split('\n').filter((l) => l.startsWith('f ')).length).toBe(triangles);
      expect(
        obj
          .split('\n')
          .filter((l) => l.startsWith('v '))
          .every((l) => !/NaN|Infinity/.test(l)),
      ).toBe(true);
      expect(errors).toEqual([]);
      await page.context().close();
    }, 180_000);
  }

  it('Ctrl+P opens the handout of the whole lesson instead of printing one step', async () => {
    const { page, errors } = await openPage(`#/${lessons[surfaces]!.slug}/3`);
    await page.locator('#step-text').focus();
    const [handout] = await Promise.all([page.context().waitForEvent('page'), page.keyboard.press('Control+P')]);
    await handout.waitForLoadState();
    expect(handout.url()).toContain('view=handout');
    expect(handout.url()).toContain(`#/${lessons[surfaces]!.slug}/1`);
    await handout.waitForSelector('body.handout-ready', { timeout: 180_000 });
    expect(await handout.locator('.handout-step').count()).toBe(lessons[surfaces]!.steps.length);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 240_000);

  it('the patch figures export the grid they draw, named by its size', async () => {
    for (const figure of ['surface-control-mesh', 'surface-evaluation', 'surface-normals', 'surface-hull']) {
      const lesson = lessons.findIndex((l) => l.steps.some((s) => s.figure === figure));
      const step = lessons[lesson]!.steps.findIndex((s) => s.figure === figure);
      const { page, errors } = await openPage(`#/${lessons[lesson]!.slug}/${step + 1}`);
      const file = await exported(page, 'Export mesh (OBJ)');
      const n = Number(/-patch-(\d+)x\1\.obj$/.exec(file.name)?.[1]);
      expect(n, `${figure}: ${file.name}`).toBeGreaterThan(2);
      const lines = file.data.toString('utf8').split('\n');
      expect(lines.filter((l) => l.startsWith('f ')).length, figure).toBe(2 * n * n);
      expect(
        lines.filter((l) => l.startsWith('v ')).every((l) => !/NaN|Infinity/.test(l)),
        figure,
      ).toBe(true);
      expect(errors).toEqual([]);
      await page.context().close();
    }
  }, 240_000);

  it('the handout has one section per step with its KaTeX text and a still of its figure', async () => {
    const lesson = lessons[surfaces]!;
    const { page, errors } = await openPage(`?view=handout#/${lesson.slug}/1`);
    await page.waitForSelector('body.handout-ready', { timeout: 180_000 });
    const sections = page.locator('.handout-step');
    expect(await sections.count()).toBe(lesson.steps.length);
    expect(await page.locator('.handout-step h2').allTextContents()).toEqual(
      lesson.steps.map((s, i) => `${i + 1}. ${s.title}`),
    );
    expect(await page.locator('.handout .katex').count()).toBeGreaterThan(3);
    const inkPerStill = await page.evaluate(() =>
      [...document.querySelectorAll<HTMLImageElement>('.handout-figure')].map((image) => {
        const canvas = document.createElement('canvas');
        canvas.width = image.naturalWidth;
        canvas.height = image.naturalHeight;
        const g = canvas.getContext('2d')!;
        g.drawImage(image, 0, 0);
        const data = g.getImageData(0, 0, canvas.width, canvas.height).data;
        let ink = 0;
        for (let i = 0; i < data.length; i += 4) if (data[i]! + data[i + 1]! + data[i + 2]! < 3 * 230) ink++;
        return ink;
      }),
    );
    expect(inkPerStill.length).toBe(lesson.steps.length);
    for (const ink of inkPerStill) expect(ink).toBeGreaterThan(2000);
    await page.emulateMedia({ media: 'print' });
    await expect(page.locator('.handout-print').isVisible()).resolves.toBe(false);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 240_000);

  it('after one visit, every lesson opens and draws with the network off', async () => {
    const { page, errors } = await openPage(`#/${lessons[0]!.slug}/1`);
    // The service worker has precached the build once it is active.
    await page.evaluate(async () => {
      await navigator.serviceWorker.ready;
    });
    await page.context().setOffline(true);
    await page.reload();
    await waitForFigure(page);
    expect(await page.evaluate(() => navigator.serviceWorker.controller !== null)).toBe(true);
    for (const [li, lesson] of lessons.entries()) {
      for (const [si, step] of lesson.steps.entries()) {
        // Every figure of every lesson: each is its own chunk, some start a worker or load a height map.
        if (si > 0 && lesson.steps.slice(0, si).some((s) => s.figure === step.figure)) continue;
        await page.evaluate((hash) => (location.hash = hash), `#/${lesson.slug}/${si + 1}`);
        await untilStep(page, li, si);
        await page.waitForFunction(() => !document.querySelector('section.figure[aria-busy]'), undefined, {
          timeout: 90_000,
        });
        await expect(page.locator('#figure-message').isVisible(), `${lesson.slug}/${si + 1}`).resolves.toBe(false);
        expect(countInkPixels(await stageShot(page)), `${lesson.slug}/${si + 1} draws`).toBeGreaterThan(2000);
      }
    }
    // KaTeX's fonts came from the cache too.
    expect(await page.evaluate(() => document.fonts.check('16px KaTeX_Main'))).toBe(true);
    expect(errors.filter((e) => !e.includes('ERR_INTERNET_DISCONNECTED'))).toEqual([]);
    await page.context().close();
  }, 600_000);

  // The default theme is checked on every step by shell.test.ts; this walks the projector theme.
  it('every step has speaker notes, and passes axe in the projector theme', async () => {
    const missing = lessons.flatMap((l) => l.steps.filter((s) => !s.notesHtml).map((s) => `${l.slug}: ${s.title}`));
    const { page } = await openPage();
    await page.keyboard.press('t');
    await expect(page.locator('html').getAttribute('data-theme')).resolves.toBe('projector');
    for (const lesson of lessons) {
      for (let si = 0; si < lesson.steps.length; si++) {
        await page.evaluate((hash) => (location.hash = hash), `#/${lesson.slug}/${si + 1}`);
        await page.waitForFunction(
          () => window.__tessLab?.ready && !document.querySelector('section.figure[aria-busy]'),
          undefined,
          {
            timeout: 90_000,
          },
        );
        const results = await new AxeBuilder({ page }).analyze();
        const bad = results.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
        expect(
          bad.map(
            (v) => `projector ${lesson.slug}/${si + 1}: ${v.id}: ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`,
          ),
        ).toEqual([]);
      }
    }
    await page.context().close();
    expect(missing, 'steps without a ```notes block').toEqual([]);
  }, 1_800_000);
});
