/**
 * The surface lessons (10–17) in real Chromium: every step draws, the animations move and step
 * back to exactly the same picture, control points move with the keyboard, the adaptive figure
 * replays exactly the core's decisions, and the cracks figure's uploaded mesh has open crack
 * edges only while stitching is off.
 */
import { useBrowserSession } from './browser-session.ts';
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import AxeBuilder from '@axe-core/playwright';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { tessellateAdaptive } from '../../src/tess/surfaces/adaptive-tessellate.ts';
import { FOUR_OUTCOMES_TOLERANCE, getModel } from '../../src/tess/patches/models/index.ts';
import type { AdaptiveEvent } from '../../src/tess/surfaces/adaptive-events.ts';
import { countChangedPixels, countInkPixels, stageShot, waitForFigure } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const lessons = compileLessons(readLessonFiles('lessons'));
const surfaceLessons = lessons.filter((l) =>
  l.steps.some((s) => s.figure.startsWith('surface-') && s.figure !== 'surface-workbench'),
);

function slugOf(figure: string): string {
  const lesson = lessons.find((l) => l.steps.some((s) => s.figure === figure));
  if (!lesson) throw new Error(`no lesson shows ${figure}`);
  return lesson.slug;
}

async function stat(page: Page, name: string): Promise<string> {
  return (await page.locator(`[data-stat="${name}"]`).first().textContent()) ?? '';
}

/** The adaptive lesson's prose names the decision each step shows; keep it true to the core's trace. */
describe('the adaptive lesson matches the core', () => {
  const lesson = lessons.find((l) => l.steps.some((s) => s.figure === 'surface-adaptive'))!;
  const eventAt = (stepIndex: number): AdaptiveEvent => {
    const { params } = lesson.steps[stepIndex]!;
    const events: AdaptiveEvent[] = [];
    tessellateAdaptive(getModel(params.preset as 'four-outcomes').patches, {
      tolerance: Number(params.tolerance),
      onEvent: (e) => events.push(e),
    });
    return events[Math.min(Number(params.event), events.length - 1)]!;
  };
  it('step 2 shows a split in t, step 3 a split both ways where only the centre failed', () => {
    expect(eventAt(1)).toMatchObject({ kind: 'decision', decision: 'split-t', sFailed: false, tFailed: true });
    expect(eventAt(2)).toMatchObject({
      kind: 'decision',
      decision: 'split-both',
      sFailed: false,
      tFailed: false,
      centreFailed: true,
    });
  });
  it('step 4 shows the first split in s, step 5 an accept, step 7 the fooled wave accepted at once', () => {
    const step4 = eventAt(3);
    expect(step4).toMatchObject({ kind: 'decision', decision: 'split-s' });
    expect(eventAt(4)).toMatchObject({ kind: 'decision', decision: 'accept' });
    expect(eventAt(6)).toMatchObject({ kind: 'decision', decision: 'accept', id: 0 });
  });
});

describe.skipIf(!chromiumPath)('surface lessons in Chromium', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  it('has the surface lessons', () => {
    expect(surfaceLessons.length).toBeGreaterThanOrEqual(6);
  });

  it('draws every step of every surface lesson, without errors, and frees what it drew', async () => {
    const first = surfaceLessons[0]!;
    const { page, errors } = await openPage(`#/${first.slug}/1`);
    const baseline = await page.evaluate(() => window.__tessLab!.memory());
    for (const lesson of surfaceLessons) {
      for (let i = 0; i < lesson.steps.length; i++) {
        await page.goto(`${baseUrl}#/${lesson.slug}/${i + 1}`);
        await waitForFigure(page);
        const ink = countInkPixels(await stageShot(page));
        expect(ink, `${lesson.slug} step ${i + 1} is blank`).toBeGreaterThan(2000);
      }
    }
    await page.goto(`${baseUrl}#/${first.slug}/1`);
    await waitForFigure(page);
    expect(await page.evaluate(() => window.__tessLab!.memory())).toEqual(baseline);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 300_000); // ~30 steps at 1–3 s each on a shared two-core machine

  it('moves a control point with the keyboard: the surface, the numbers and the link change, the step does not', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-control-mesh')}/1`);
    const where = await page.evaluate(() => ({
      lesson: window.__tessLab!.lessonIndex,
      step: window.__tessLab!.stepIndex,
    }));
    const pointBefore = await stat(page, 'point');
    const centreBefore = await stat(page, 'centre');
    const shotBefore = await stageShot(page);
    const handle = page.locator('.patch-handle[data-point="5"]');
    await handle.focus();
    for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowUp');
    await page.keyboard.press('ArrowRight');
    await waitForFigure(page);
    expect(await stat(page, 'point')).not.toBe(pointBefore);
    expect(await stat(page, 'point')).toContain('p₁₁ = (-0.23, -0.33, 1.70)');
    expect(await stat(page, 'centre')).not.toBe(centreBefore);
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeGreaterThan(200);
    expect(
      await page.evaluate(() => ({ lesson: window.__tessLab!.lessonIndex, step: window.__tessLab!.stepIndex })),
    ).toEqual(where);
    await expect.poll(() => page.url()).toContain('points=');
    expect(await handle.getAttribute('aria-label')).toContain('z 1.70');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('drags a control point with the pointer', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-control-mesh')}/2`);
    const before = await stat(page, 'point');
    const shot = await stageShot(page);
    const box = (await page.locator('.patch-handle[data-point="5"]').boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 10, box.y + box.height / 2 - 40, { steps: 5 });
    await page.mouse.up();
    await waitForFigure(page);
    expect(await stat(page, 'point')).not.toBe(before);
    expect(await stat(page, 'point')).toMatch(/^p₁₁ = /);
    expect(countChangedPixels(shot, await stageShot(page))).toBeGreaterThan(200);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('keeps the surface inside the hull while a point is pushed far out', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-hull')}/1`);
    const handle = page.locator('.patch-handle[data-point="6"]');
    await handle.focus();
    const before = await stat(page, 'inside');
    for (let i = 0; i < 24; i++) await page.keyboard.press('ArrowDown');
    await waitForFigure(page);
    const after = await stat(page, 'inside');
    expect(after).toMatch(/^(\d+) of \1$/);
    expect(before).toMatch(/^(\d+) of \1$/);
    expect(await stat(page, 'point')).toContain('-0.33, -1.20)');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the evaluation animation steps forward and back to exactly the same picture, and plays', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-evaluation')}/1`);
    const captionBefore = await stat(page, 'stage');
    const shotBefore = await stageShot(page);
    await page.getByRole('button', { name: 'Step forward' }).click();
    await waitForFigure(page);
    expect(await stat(page, 'stage')).not.toBe(captionBefore);
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeGreaterThan(100);
    await page.getByRole('button', { name: 'Step back' }).click();
    await waitForFigure(page);
    expect(await stat(page, 'stage')).toBe(captionBefore);
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBe(0);
    await page.getByRole('button', { name: 'Play' }).click();
    await expect.poll(() => stat(page, 'stage'), { timeout: 10_000 }).toMatch(/^Step [3-7] of 7/);
    // Both orders give the same point, shown live.
    expect(await stat(page, 'x-rows-first')).toBe(await stat(page, 'x-columns-first'));
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the adaptive animation replays exactly the decisions of the core, all four of them', async () => {
    const events: string[] = [];
    tessellateAdaptive(getModel('four-outcomes').patches, {
      tolerance: FOUR_OUTCOMES_TOLERANCE,
      onEvent: (e) => {
        if (e.kind === 'decision') events.push(e.decision);
      },
    });
    expect(new Set(events)).toEqual(new Set(['split-s', 'split-t', 'split-both', 'accept']));
    const { page, errors } = await openPage(
      `#/${slugOf('surface-adaptive')}/1?preset=four-outcomes&tolerance=${FOUR_OUTCOMES_TOLERANCE}`,
    );
    const root = page.locator('.surface-adaptive');
    expect((await root.getAttribute('data-decisions'))!.split(',')).toEqual(events);

    // Step forward then back: the same frame, the same words, the same pixels.
    const frame = await root.getAttribute('data-frame');
    const words = await stat(page, 'decision');
    const shot = await stageShot(page);
    await page.getByRole('button', { name: 'Step forward' }).click();
    await waitForFigure(page);
    expect(await stat(page, 'decision')).not.toBe(words);
    expect(countChangedPixels(shot, await stageShot(page))).toBeGreaterThan(20);
    await page.getByRole('button', { name: 'Step back' }).click();
    await waitForFigure(page);
    expect(await root.getAttribute('data-frame')).toBe(frame);
    expect(await stat(page, 'decision')).toBe(words);
    expect(countChangedPixels(shot, await stageShot(page))).toBe(0);

    // The decision shown at each decision event is the core's, in words.
    const wordsFor: Record<string, string> = {
      'split-s': 'split in s',
      'split-t': 'split in t',
      'split-both': 'split both ways',
      accept: 'accept',
    };
    const seen = new Set<string>();
    // The first event of each decision in the core's own trace (the figure glides there).
    const firstOf = new Map<string, number>();
    const all: string[] = [];
    tessellateAdaptive(getModel('four-outcomes').patches, {
      tolerance: FOUR_OUTCOMES_TOLERANCE,
      onEvent: (e) => {
        if (e.kind === 'decision' && !firstOf.has(e.decision)) firstOf.set(e.decision, all.length);
        all.push(e.kind);
      },
    });
    for (const index of firstOf.values()) {
      await page.goto(`${baseUrl}#/${slugOf('surface-adaptive')}/1?event=${index}`);
      await waitForFigure(page);
      await expect.poll(() => root.getAttribute('data-frame'), { timeout: 10_000 }).toBe(String(index));
      const text = await stat(page, 'decision');
      const decision = Object.entries(wordsFor).find(([, w]) => text.includes(`Decision: ${w}:`))?.[0];
      expect(decision, text).toBeDefined();
      seen.add(decision!);
    }
    expect(seen).toEqual(new Set(['split-s', 'split-t', 'split-both', 'accept']));

    // The source panel highlights the line that emitted the event.
    expect(await page.locator('.surface-source .source-line.current').first().textContent()).toMatch(
      /let wanted|kind: 'decision'/,
    );

    // Play moves the frame on.
    await page.getByRole('button', { name: 'Play' }).click();
    await expect
      .poll(async () => Number(await root.getAttribute('data-frame')), { timeout: 10_000 })
      .toBeGreaterThan(174);
    await page.getByRole('button', { name: 'Pause' }).click();
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the adaptive steps open on the state they name: Next from 11.4 shows the accept at once, every test passing', async () => {
    const slug = slugOf('surface-adaptive');
    const accept = lessons.find((l) => l.slug === slug)!.steps[4]!;
    const { page, errors } = await openPage(`#/${slug}/4`);
    const root = page.locator('.surface-adaptive');
    await page.getByRole('button', { name: /Next/ }).click();
    await waitForFigure(page);
    // No replay towards it: the frame is the step's event the moment it is drawn, and nothing animates.
    expect(await root.getAttribute('data-frame')).toBe(String(accept.params.event));
    expect(await page.locator('section.figure[aria-busy="true"]').count()).toBe(0);
    expect(await stat(page, 'decision')).toContain('Decision: accept');
    const verdicts = await page
      .locator('.surface-tests tbody tr')
      .evaluateAll((rows) => rows.map((r) => (r as HTMLElement).dataset.pass));
    expect(verdicts).toEqual(['true', 'true', 'true', 'true', 'true']);
    // The finished tree: the last event, framed on the whole patch.
    await page.getByRole('button', { name: /Next/ }).click();
    await waitForFigure(page);
    expect(Number(await root.getAttribute('data-frame'))).toBe(Number(await root.getAttribute('data-events')) - 1);
    expect(await page.getByLabel('Follow the current rectangle').isChecked()).toBe(false);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it("mixed 12.3 shows near against far: the near spout gets well over the far handle's subpatches", async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-mixed')}/3`);
    const root = page.locator('.surface-mixed');
    const spout = Number(await root.getAttribute('data-spout'));
    const handle = Number(await root.getAttribute('data-handle'));
    // The lesson says "about twice as many": with the framed camera 39 / 22 = 1.8 at 1280 × 800,
    // 73 / 33 = 2.2 at 1920 × 1080, 17 / 8 = 2.1 on a phone.
    expect(spout).toBeGreaterThan(1.6 * handle);
    expect(spout).toBeLessThan(2.6 * handle);
    expect(await stat(page, 'near-far')).toBe(`spout ${spout} subpatches, handle ${handle} (four patches each)`);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the normal figure moves its point with the keys, and at the teapot lid pole the normal is still a unit vector', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-normals')}/1`);
    const before = await stat(page, 'normal');
    await page.locator('.surface-point-handle').focus();
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    expect(await stat(page, 'normal')).not.toBe(before);
    await page.goto(`${baseUrl}#/${slugOf('surface-normals')}/4`);
    await waitForFigure(page);
    expect(await page.locator('[data-stat="normal-rule"]').getAttribute('data-pole')).toBe('true');
    expect(await stat(page, 'cross')).toContain('zero up to rounding');
    expect(await stat(page, 'normal')).toMatch(/length 1\.000$/);
    expect(await stat(page, 'normal')).not.toContain('NaN');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the normal figure point follows a drag over the surface', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-normals')}/1`);
    const before = await stat(page, 'normal');
    const box = (await page.locator('.surface-point-handle').boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 50, box.y + box.height / 2 + 30, { steps: 5 });
    await page.mouse.up();
    await waitForFigure(page);
    expect(await stat(page, 'normal')).not.toBe(before);
    await expect.poll(() => page.url()).toMatch(/[?&]s=/);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the uniform grid follows its slider: triangle count, error verdicts and pixels', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-uniform')}/2`);
    expect(await stat(page, 'triangles')).toMatch(/^72 /);
    expect(Number((await stat(page, 'too-coarse')).split(' ')[0])).toBeGreaterThan(0);
    const shot = await stageShot(page);
    // The lesson's claims: n = 6 fails on the curled side, n = 7 passes with 28 of 98 finer than needed.
    await page.getByLabel('Grid n').fill('7');
    await waitForFigure(page);
    expect(await stat(page, 'triangles')).toMatch(/^98 /);
    expect(await stat(page, 'too-coarse')).toBe('0 of 98');
    expect(await stat(page, 'wasted')).toBe('28 of 98');
    expect(countChangedPixels(shot, await stageShot(page))).toBeGreaterThan(500);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the cracks figure uploads a mesh with open crack edges while stitching is off, and none once it is on', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-cracks')}/1`);
    const root = page.locator('.surface-cracks');
    expect(await root.getAttribute('data-stitch')).toBe('false');
    const cracksOff = Number(await root.getAttribute('data-crack-edges'));
    expect(cracksOff).toBeGreaterThan(0);
    const openOff = Number(await root.getAttribute('data-open-edges'));
    const shot = await stageShot(page);
    await page.getByLabel('Stitch T-junctions').check();
    await waitForFigure(page);
    expect(await root.getAttribute('data-stitch')).toBe('true');
    expect(Number(await root.getAttribute('data-crack-edges'))).toBe(0);
    // Only the patch's own border is left open: the edges that were cracks are gone.
    expect(Number(await root.getAttribute('data-open-edges'))).toBe(openOff - cracksOff);
    expect(countChangedPixels(shot, await stageShot(page))).toBeGreaterThan(50);
    // The teapot: cracks across patch borders too, and none after stitching.
    await page.getByLabel('Model').selectOption('teapot');
    await page.getByLabel('Stitch T-junctions').uncheck();
    await waitForFigure(page);
    expect(Number(await root.getAttribute('data-crack-edges'))).toBeGreaterThan(0);
    await page.getByLabel('Stitch T-junctions').check();
    await waitForFigure(page);
    expect(Number(await root.getAttribute('data-crack-edges'))).toBe(0);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the mixed figure splits to a size on screen: the dice rate and zooming change the counts', async () => {
    const { page, errors } = await openPage(`#/${slugOf('surface-mixed')}/3`);
    const root = page.locator('.surface-mixed');
    const subpatches = Number(await root.getAttribute('data-subpatches'));
    const triangles = Number(await root.getAttribute('data-triangles'));
    expect(subpatches).toBeGreaterThan(1);
    await page.getByLabel('Dice rate K').fill('8');
    await waitForFigure(page);
    expect(Number(await root.getAttribute('data-subpatches'))).toBe(subpatches);
    expect(Number(await root.getAttribute('data-triangles'))).toBeGreaterThan(triangles * 3);
    // Zoom in with the wheel: once the camera rests, the bigger on-screen teapot needs more subpatches.
    const box = (await page.locator('#figure-canvas').boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    for (let i = 0; i < 5; i++) await page.mouse.wheel(0, -200);
    await expect
      .poll(async () => Number(await root.getAttribute('data-subpatches')), { timeout: 5000 })
      .toBeGreaterThan(subpatches);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  // axe takes 5–10 s a page here; each lesson keeps one figure and one set of controls across its
  // steps, so its first and last steps cover it (the shell test runs axe on every step).
  it('has no serious or critical accessibility violations on the surface lessons', async () => {
    const { page } = await openPage(`#/${surfaceLessons[0]!.slug}/1`);
    const bad: string[] = [];
    for (const lesson of surfaceLessons) {
      for (const i of new Set([0, lesson.steps.length - 1])) {
        await page.goto(`${baseUrl}#/${lesson.slug}/${i + 1}`);
        await waitForFigure(page);
        const results = await new AxeBuilder({ page }).analyze();
        for (const v of results.violations)
          if (v.impact === 'serious' || v.impact === 'critical')
            bad.push(`${lesson.slug}/${i + 1}: ${v.id}: ${v.help}`);
      }
    }
    expect(bad).toEqual([]);
    await page.context().close();
  }, 300_000);
});
