/**
 * Checks, challenges, progress, glossary and the wrap-up in real Chromium: answer wrong then
 * right, the figure moves to the revealing state, progress survives a reload and the reset
 * clears it, blocked storage logs nothing, keyboard-only answering, axe on the checks.
 */
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import AxeBuilder from '@axe-core/playwright';
import { useBrowserSession } from './browser-session.ts';
import { waitForFigure } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const CURVE = '#/recursive-curve-tessellation/1';

async function feedback(page: Page, index = 0): Promise<string> {
  const locator = page.locator('form.check .check-feedback').nth(index);
  await expect
    .poll(async () => (await locator.textContent()) ?? '', { timeout: 20_000 })
    .not.toMatch(/^$|Working it out/);
  return (await locator.textContent()) ?? '';
}

describe.skipIf(!chromiumPath)('learning by doing in Chromium', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  it('a wrong answer, then the right one; the figure moves to the verdict; progress survives a reload; reset clears it', async () => {
    const { page, errors } = await openPage(CURVE);
    const form = page.locator('form.check').first();
    await expect(form.locator('.check-question').textContent()).resolves.toMatch(/whole curve, be split/);
    // The default arch's midpoint is far from its chord: it splits, so "No" is wrong.
    await form.getByLabel('No').check();
    await form.getByRole('button', { name: 'Check' }).click();
    expect(await feedback(page)).toMatch(
      /^Not this time: the answer is Yes\. The curve's midpoint is [\d.]+ from the chord's midpoint, more than the tolerance 0\.1/,
    );
    await waitForFigure(page);
    // The reveal: the trace jumped to the root's split, in the figure and in the link.
    expect(page.url()).toMatch(/event=2/);
    await expect(page.locator('#figure-controls').textContent()).resolves.toMatch(/3 of \d+, split/);
    await form.getByLabel('Yes').check();
    await form.getByRole('button', { name: 'Check' }).click();
    expect(await feedback(page)).toMatch(/^Right\./);

    await page.reload();
    await waitForFigure(page);
    await expect(page.locator('.toc-progress').nth(2).textContent()).resolves.toMatch(
      /1 of 5 steps, 1 of 2 checks, challenge open/,
    );
    const resume = page.locator('.progress-resume');
    await expect(resume.textContent()).resolves.toMatch(
      /Continue where you left off: Recursive tessellation of a curve/,
    );
    const stored = await page.evaluate(() => JSON.parse(localStorage.getItem('tessellation-lab.progress.v1') ?? '{}'));
    expect(stored.checks['recursive-curve-tessellation/0/0']).toEqual({ firstTry: false, solved: true });

    // The start page offers the same link first, under its title, and the keyboard reaches it.
    await page.goto(`${baseUrl}#/`);
    const startResume = page.locator('#course-start .course-resume a');
    await expect.poll(() => startResume.isVisible(), { timeout: 10_000 }).toBe(true);
    await expect(startResume.textContent()).resolves.toMatch(
      /^Continue where you left off: Recursive tessellation of a curve, “A chord for a curve”$/,
    );
    const firstLink = await page.evaluate(() =>
      document.querySelector('#course-start h1 + .course-resume a')?.getAttribute('href'),
    );
    expect(firstLink).toBe('#/recursive-curve-tessellation/1');
    await startResume.focus();
    await page.keyboard.press('Enter');
    await expect.poll(() => page.url()).toContain('#/recursive-curve-tessellation/1');
    await waitForFigure(page);

    page.once('dialog', (dialog) => void dialog.accept());
    // On a step the contents are a closed drawer: open it to reach the reset.
    await page.locator('.toc-toggle').click();
    await page.getByRole('button', { name: 'Reset progress' }).click();
    expect(await page.evaluate(() => localStorage.getItem('tessellation-lab.progress.v1'))).toBeNull();
    await expect(page.locator('.toc-progress:not([hidden])').count()).resolves.toBe(0);
    // With nothing kept, the start page has nothing to continue.
    await page.goto(`${baseUrl}#/`);
    await expect.poll(() => page.locator('#course-start').isVisible(), { timeout: 10_000 }).toBe(true);
    await expect(page.locator('.course-resume').isHidden()).resolves.toBe(true);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('answers with the keyboard alone, and the number check accepts within its tolerance', async () => {
    const { page, errors } = await openPage('#/parametric-surfaces/5');
    const form = page.locator('form.check').first();
    await form.locator('input[type="text"]').focus();
    await page.keyboard.type('127');
    await page.keyboard.press('Enter'); // within 0: 127 is wrong
    expect(await feedback(page)).toMatch(/^Not this time: the answer is 128\. An 8 × 8 grid has 64/);
    await waitForFigure(page);
    await expect.poll(() => page.url()).toMatch(/resolution=8/); // the link is written once the state settles
    await form.locator('input[type="text"]').fill('');
    await form.locator('input[type="text"]').focus();
    await page.keyboard.type('128');
    await page.keyboard.press('Tab'); // to Check
    await page.keyboard.press('Enter');
    expect(await feedback(page)).toMatch(/^Right\./);
    // A choice with arrows and Space: lesson 4's S-curve question.
    await page.goto(`${baseUrl}#/subdivision-rules/2`);
    await expect.poll(() => page.locator('#step-title').textContent(), { timeout: 20_000 }).toBe('A lucky midpoint');
    await waitForFigure(page);
    const choice = page.locator('form.check').first();
    await choice.locator('input[type="radio"]').first().focus();
    await page.keyboard.press('ArrowDown'); // moves and selects "Only Q"
    await page.keyboard.press('Tab');
    await page.keyboard.press('Enter');
    expect(await feedback(page)).toMatch(
      /^Right\. On the whole curve M measures 0 at the midpoint and Q measures 0\.676/,
    );
    // Arrow keys inside the check did not turn the page.
    expect(page.url()).toContain('#/subdivision-rules/2');
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('with storage blocked everything works and nothing is logged', async () => {
    const { page, errors } = await openPage('#/parametric-surfaces/5');
    // Make localStorage throw, as a browser with site data blocked does.
    await page.context().addInitScript(() => {
      Object.defineProperty(window, 'localStorage', {
        get() {
          throw new DOMException('The operation is insecure.', 'SecurityError');
        },
      });
    });
    await page.reload();
    await waitForFigure(page);
    await expect(page.locator('.progress-kept').textContent()).resolves.toMatch(/does not let the page keep anything/);
    await page.locator('form.check input[type="text"]').first().fill('128');
    await page.locator('form.check').first().getByRole('button', { name: 'Check' }).click();
    expect(await feedback(page)).toMatch(/^Right\./);
    await page.getByRole('button', { name: 'Next step' }).click();
    await waitForFigure(page);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('a seeded practice case opens from its link; Try another draws a new one into the link', async () => {
    const controls = (p: Page): Promise<string> =>
      p.locator('#figure-controls .stat, #figure-controls').first().innerText();
    const { page: plain } = await openPage(CURVE);
    const defaultState = await controls(plain);
    await plain.context().close();
    const { page, errors } = await openPage(`${CURVE}?seed=42`);
    expect(await page.evaluate(() => location.hash)).toMatch(/seed=42/);
    const seeded = await controls(page);
    expect(seeded).not.toBe(defaultState); // another curve and tolerance: other segment and event counts
    await page.reload();
    await waitForFigure(page);
    expect(await controls(page)).toBe(seeded);
    await page.getByRole('button', { name: 'Try another' }).click();
    await waitForFigure(page);
    await expect.poll(() => page.evaluate(() => location.hash), { timeout: 5000 }).not.toMatch(/seed=42/);
    expect(await page.evaluate(() => location.hash)).toMatch(/seed=\d+/);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('a challenge met is kept with its link; glossary terms explain themselves; the last Next leads to the wrap-up', async () => {
    const { page, errors } = await openPage('#/what-is-tessellation/3?resolution=23');
    const challenge = page.locator('section.challenge');
    await expect
      .poll(async () => (await challenge.locator('.challenge-met').textContent()) ?? '', { timeout: 10_000 })
      .toMatch(/Met \(1058 triangles at n = 23, 968 at n = 22\)/);
    await expect(challenge.locator('.challenge-met a').getAttribute('href')).resolves.toMatch(
      /#\/what-is-tessellation\/3\?resolution=23/,
    );

    // A term's definition is its link's description, shown on keyboard focus ("chord", first used here).
    await page.goto(`${baseUrl}${CURVE}`);
    await waitForFigure(page);
    const term = page.locator('#step-text a.term', { hasText: 'chord' });
    await term.focus();
    const tipId = await term.getAttribute('aria-describedby');
    await expect(page.locator(`[id="${tipId}"]`).isVisible()).resolves.toBe(true);

    const results = await new AxeBuilder({ page }).include('#step-text').analyze();
    expect(
      results.violations
        .filter((v) => v.impact === 'serious' || v.impact === 'critical')
        .map((v) => `${v.id}: ${v.help}`),
    ).toEqual([]);

    await page.goto(`${baseUrl}#/ray-tracing-curved-surfaces/6`);
    await waitForFigure(page);
    await page.getByRole('button', { name: 'Next step' }).click();
    await waitForFigure(page);
    expect(page.url()).toContain('#/wrap-up');
    await expect(page.locator('#step-text').textContent()).resolves.toMatch(
      /met 1 of 16 challenges[\s\S]*Further reading/,
    );
    await expect(page.locator('#step-text a[href="https://pbr-book.org/4ed/Shapes"]').count()).resolves.toBe(1);
    const wrapUp = await new AxeBuilder({ page }).include('#step-text').analyze();
    expect(wrapUp.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => v.id)).toEqual(
      [],
    );
    expect(errors).toEqual([]);
    await page.context().close();
  }, 150_000);

  it('a ray tracing check computes off the main thread: frames keep coming, Cancel stops it, then it answers', async () => {
    const { page, errors } = await openPage('#/ray-tracing-curved-surfaces/5');
    const form = page.locator('form.check').first();
    await expect(form.locator('.check-question').textContent()).resolves.toMatch(/fewest box tests per ray/);
    // Frames drawn while "Working it out…" shows: a computation on the main thread would leave none.
    await page.evaluate(() => {
      const w = window as unknown as { __frames: number; __longest: number };
      w.__frames = 0;
      w.__longest = 0;
      const feedback = document.querySelector('form.check .check-feedback')!;
      let last = 0;
      const tick = (now: number): void => {
        if (feedback.textContent?.startsWith('Working it out')) {
          w.__frames++;
          if (last > 0) w.__longest = Math.max(w.__longest, now - last);
          last = now;
        } else last = 0;
        requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    const frames = (): Promise<{ frames: number; longest: number }> =>
      page.evaluate(() => {
        const w = window as unknown as { __frames: number; __longest: number };
        return { frames: w.__frames, longest: w.__longest };
      });

    await form.getByLabel('Pre-tessellation').check();
    await form.getByRole('button', { name: 'Check' }).click();
    // The page still takes a click mid-computation: Cancel stops it, and nothing is revealed. The
    // click is made in the page the frame it shows, so a loaded machine cannot finish first.
    await page.waitForFunction(
      () => {
        const form = document.querySelector('form.check')!;
        const cancel = [...form.querySelectorAll('button')].find((b) => b.textContent === 'Cancel');
        if (!cancel || cancel.hidden || form.getAttribute('aria-busy') !== 'true') return false;
        cancel.click();
        return true;
      },
      undefined,
      { polling: 'raf', timeout: 10_000 },
    );
    await expect(form.locator('.check-feedback').textContent()).resolves.toMatch(/^Stopped before the answer/);
    await expect(form.getAttribute('aria-busy')).resolves.toBeNull();
    await expect(form.getByRole('button', { name: 'Cancel' }).isHidden()).resolves.toBe(true);
    expect(page.url()).not.toMatch(/view=compare/);

    await form.getByRole('button', { name: 'Check' }).click();
    expect(await feedback(page)).toMatch(
      /^Right\. Per ray over the 32-pixel-wide image: pre-tessellation [\d.]+, lazy evaluation [\d.]+, direct intersection [\d.]+ box tests\./,
    );
    await expect.poll(() => page.url(), { timeout: 10_000 }).toMatch(/view=compare/);
    const seen = await frames();
    console.log(`ray tracing check: ${seen.frames} frames while working, longest gap ${seen.longest.toFixed(0)} ms`);
    expect(seen.frames).toBeGreaterThanOrEqual(10);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 150_000);

  it('the displacement check answers from the worker', async () => {
    const { page, errors } = await openPage('#/displacement-mapping/1');
    const form = page.locator('form.check').first();
    await form.getByLabel('Yes').check();
    await form.getByRole('button', { name: 'Check' }).click();
    expect(await feedback(page)).toMatch(
      /^Not this time: the answer is No\. With the midpoint rule the mesh has \d+ triangles and its measured error is [\d.]+, [\d.]+ × over the tolerance 0\.01/,
    );
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('the cracks challenge, whole-teapot work, is measured live off the main thread', async () => {
    const { page, errors } = await openPage('#/cracks/5');
    const now = page.locator('section.challenge .challenge-now');
    await expect
      .poll(async () => (await now.textContent()) ?? '', { timeout: 30_000 })
      .toBe('Now: tolerance 0.02: 1146 crack edges unstitched, 0 stitched; stitching is on.');
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('a camera challenge: zooming out meets it, its link keeps the camera, and a stale count never meets it', async () => {
    // 5 px subpatch triangles on the teapot: too many triangles from the front, few enough once zoomed out.
    const { page, errors } = await openPage('#/mixed-tessellation/3?pixels=20&dice=4&view=front');
    const challenge = page.locator('section.challenge');
    const now = challenge.locator('.challenge-now');
    await expect.poll(async () => (await now.textContent()) ?? '', { timeout: 20_000 }).toMatch(/^Now: teapot: \d+/);
    // The step's own figure counted about 10,000 triangles at 60 px before the link's 20 px: that
    // count must not be judged against the new state (it once "met" the challenge here).
    expect(await challenge.locator('.challenge-met').isVisible()).toBe(false);
    const canvas = (await page.locator('#figure-canvas').boundingBox())!;
    await page.mouse.move(canvas.x + canvas.width / 2, canvas.y + canvas.height / 2);
    for (let turn = 0; turn < 6 && !(await challenge.locator('.challenge-met a').count()); turn++) {
      await page.mouse.wheel(0, 400);
      await page.waitForTimeout(800);
      await waitForFigure(page);
    }
    const href = (await challenge.locator('.challenge-met a').getAttribute('href')) ?? '';
    expect(href).toMatch(/[?&]cam=(-?[\d.e-]+,){6}-?[\d.e-]+/);
    expect(await challenge.locator('.challenge-met').textContent()).toMatch(
      /Met \(teapot: \d+ triangles of about 5 px\)/,
    );

    // The link opens on the state that met it: the same camera, so the same count, met again.
    const { page: again } = await openPage(href.slice(href.indexOf('#')));
    await expect
      .poll(async () => (await again.locator('section.challenge .challenge-now').textContent()) ?? '', {
        timeout: 20_000,
      })
      .toMatch(/^Met now: teapot: \d+ triangles/);
    expect(errors).toEqual([]);
    await page.context().close();
    await again.context().close();
  }, 180_000);

  it('axe passes on answered checks and a challenge', async () => {
    const { page, errors } = await openPage('#/uniform-tessellation/1');
    const form = page.locator('form.check').nth(1);
    await form.getByLabel('Yes').check();
    await form.getByRole('button', { name: 'Check' }).click();
    expect(await feedback(page, 1)).toMatch(/At n = 6 the largest measured error is/);
    await waitForFigure(page);
    const results = await new AxeBuilder({ page }).analyze();
    expect(
      results.violations
        .filter((v) => v.impact === 'serious' || v.impact === 'critical')
        .map((v) => `${v.id}: ${v.help}`),
    ).toEqual([]);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);
});
