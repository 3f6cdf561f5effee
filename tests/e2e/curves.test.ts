/**
 * The curve lessons (3–5) in real Chromium: the recursion animation replays real trace events,
 * stepping is exactly reversible, the keyboard moves control points, every rule toggle changes the
 * drawing, the fooled preset fails and is fixed by the quarter rule, and distance changes the
 * pixel-based segment count.
 */
import { useBrowserSession } from './browser-session.ts';
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import AxeBuilder from '@axe-core/playwright';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { countChangedPixels, countInkPixels, stageShot, waitForFigure } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');

const RECURSION = 'recursive-curve-tessellation';
const RULES = 'subdivision-rules';
const PIXELS = 'pixel-based-error';
const CURVE_LESSONS = compileLessons(readLessonFiles('lessons')).filter((l) =>
  [RECURSION, RULES, PIXELS].includes(l.slug),
);
if (CURVE_LESSONS.length !== 3)
  throw new Error(`expected the three curve lessons, found ${CURVE_LESSONS.map((l) => l.slug).join(', ')}`);
const RULE_NAMES = ['midpoint', 'quarter', 'angle', 'curvature', 'ratio', 'bound'] as const;

/** "0.693 = 6.93 × tolerance (✗ over)" -> [0.693, 6.93]. */
function parseError(text: string): [number, number] {
  const match = /^([\d.]+) = ([\d.]+) × tolerance/.exec(text);
  if (!match) throw new Error(`unexpected error text "${text}"`);
  return [Number(match[1]), Number(match[2])];
}

describe.skipIf(!chromiumPath)('curve lessons in Chromium', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  async function stat(page: Page, name: string): Promise<string> {
    return (await page.locator(`[data-stat="${name}"]`).textContent()) ?? '';
  }

  /** Everything the recursion figure shows in words, for comparing two states. */
  async function recursionText(page: Page): Promise<string[]> {
    return [
      await stat(page, 'verdict'),
      await stat(page, 'event'),
      await stat(page, 'segments'),
      (await page.locator('.curve-source figcaption').textContent()) ?? '',
      (await page.locator('.curve-tree').getAttribute('aria-label')) ?? '',
    ];
  }

  async function stepForward(page: Page): Promise<void> {
    await page.getByRole('button', { name: 'Step forward' }).click();
    await waitForFigure(page);
  }

  it('the recursion animation moves: every event changes the pixels, and Play advances the trace', async () => {
    const { page, errors } = await openPage(`#/${RECURSION}/3`);
    expect(await stat(page, 'event')).toMatch(/^1 of \d+, visit$/);
    let previous = await stageShot(page);
    expect(countInkPixels(previous)).toBeGreaterThan(2000);
    const kinds: string[] = [];
    for (let i = 0; i < 6; i++) {
      await stepForward(page);
      const shot = await stageShot(page);
      kinds.push((await stat(page, 'event')).split(', ')[1]!);
      expect(countChangedPixels(previous, shot), `event ${i + 2} looks like event ${i + 1}`).toBeGreaterThan(50);
      previous = shot;
    }
    // The real algorithm's order: visit, test, split, then the left child.
    expect(kinds.slice(0, 3)).toEqual(['test', 'split', 'visit']);
    // The source panel follows: the highlighted line is the one that emits the event.
    expect(await page.locator('.source-line.current').textContent()).toContain(`kind: '${kinds.at(-1)}'`);

    const before = await stat(page, 'event');
    const shotBefore = await stageShot(page);
    await page.getByRole('button', { name: 'Play' }).click();
    await expect.poll(() => stat(page, 'event'), { timeout: 5000 }).not.toBe(before);
    await page.getByRole('button', { name: 'Pause' }).click();
    await waitForFigure(page);
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeGreaterThan(50);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('a step forward then back returns exactly the same pixels and text', async () => {
    const { page, errors } = await openPage(`#/${RECURSION}/4`);
    for (const _ of [1, 2, 3]) {
      const shot = await stageShot(page);
      const text = await recursionText(page);
      await stepForward(page);
      expect(await recursionText(page)).not.toEqual(text);
      await page.getByRole('button', { name: 'Step back' }).click();
      await waitForFigure(page);
      expect(await recursionText(page)).toEqual(text);
      expect(countChangedPixels(shot, await stageShot(page))).toBe(0);
      await stepForward(page);
    }
    // The link names the event, so an instructor can share this exact moment.
    await expect.poll(() => page.url()).toMatch(/event=\d+/);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('with reduced motion, Play jumps to the end state; a link with event=N opens that exact event', async () => {
    const { page, errors } = await openPage(`#/${RECURSION}/3`, { reducedMotion: 'reduce' });
    await page.getByRole('button', { name: 'Play' }).click();
    await waitForFigure(page);
    const [shown, total] = /^(\d+) of (\d+), emit$/
      .exec(await stat(page, 'event'))!
      .slice(1)
      .map(Number);
    expect(shown).toBe(total);
    expect(await stat(page, 'segments')).toMatch(/^(\d+) in the end \(\1 so far\)$/);
    await page.context().close();

    const linked = await openPage(`#/${RECURSION}/3?event=12`);
    expect(await stat(linked.page, 'event')).toMatch(/^13 of \d+, /);
    expect(errors).toEqual([]);
    expect(linked.errors).toEqual([]);
    await page.context().close();
  });

  it('the close-up frames the current span and follows it; unticking it shows the whole curve', async () => {
    const { page, errors } = await openPage(`#/${RECURSION}/2`);
    const zoomed = await stageShot(page);
    expect(await page.locator('.curve-handle[data-point="2"]').isHidden()).toBe(true);
    await stepForward(page);
    expect(countChangedPixels(zoomed, await stageShot(page))).toBeGreaterThan(200);
    await page.getByLabel('Close-up of the span').uncheck();
    await waitForFigure(page);
    for (const i of [0, 1, 2, 3]) expect(await page.locator(`.curve-handle[data-point="${i}"]`).isVisible()).toBe(true);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('moving a control point with the keyboard updates the segment count and keeps the step', async () => {
    const { page, errors } = await openPage(`#/${RECURSION}/1`);
    const before = await stat(page, 'segments');
    const shotBefore = await stageShot(page);
    // Lowering P1 flattens the arch; about ten steps of 0.1 take one split away (8 -> 7 segments).
    const handle = page.locator('.curve-handle[data-point="1"]');
    await handle.focus();
    let after = before;
    for (let i = 0; i < 15 && after.split(' ')[0] === before.split(' ')[0]; i++) {
      await page.keyboard.press('ArrowDown');
      after = await stat(page, 'segments');
    }
    expect(after.split(' ')[0]).not.toBe(before.split(' ')[0]);
    expect(await page.evaluate(() => window.__tessLab!.stepIndex)).toBe(0);
    expect(await handle.getAttribute('aria-label')).toMatch(/^Control point P1 at x -1\.50, y 1\.\d0\./);
    await waitForFigure(page);
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeGreaterThan(50);
    await expect.poll(() => page.url()).toContain('points=');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('dragging a control point with the pointer reshapes the curve and switches the preset to custom', async () => {
    const { page, errors } = await openPage(`#/${RULES}/2`);
    const handle = page.locator('.curve-handle[data-point="1"]');
    const labelBefore = await handle.getAttribute('aria-label');
    const shotBefore = await stageShot(page);
    const box = (await handle.boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 80, { steps: 5 });
    await page.mouse.up();
    await waitForFigure(page);
    expect(await handle.getAttribute('aria-label')).not.toBe(labelBefore);
    expect(await page.getByRole('combobox', { name: /^Curve/ }).inputValue()).toBe('custom');
    // Once P1 + P2 no longer equals P0 + P3, the midpoint rule is no longer fooled: it splits.
    expect(Number(await stat(page, 'segments'))).toBeGreaterThan(1);
    expect(countChangedPixels(shotBefore, await stageShot(page))).toBeGreaterThan(200);
    await expect.poll(() => page.url()).toContain('preset=custom');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the next step glides the curve to its new shape and settles exactly there', async () => {
    const { page, errors } = await openPage(`#/${RULES}/1`);
    await page.getByRole('button', { name: 'Next step' }).click();
    await waitForFigure(page);
    // P1 of the S-curve is (-0.8, 2.4); the arch's is (-1.5, 2). The glide ends on the target exactly.
    await expect
      .poll(() => page.locator('.curve-handle[data-point="1"]').getAttribute('aria-label'), { timeout: 5000 })
      .toMatch(/^Control point P1 at x -0\.80, y 2\.40\./);
    await expect.poll(() => stat(page, 'segments'), { timeout: 5000 }).toBe('1');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('every rule toggle changes what is drawn, and the split labels name the rules that fired', async () => {
    const { page, errors } = await openPage(`#/${RULES}/1`);
    for (const rule of RULE_NAMES) {
      const box = page.locator(`input[data-rule="${rule}"]`);
      const before = await stageShot(page);
      const labelsBefore = await page.locator('.curve-split-label').allTextContents();
      await box.click();
      await waitForFigure(page);
      const after = await stageShot(page);
      const labelsAfter = await page.locator('.curve-split-label').allTextContents();
      expect(
        countChangedPixels(before, after),
        `turning ${rule} ${rule === 'midpoint' ? 'off' : 'on'} changed nothing`,
      ).toBeGreaterThan(50);
      expect(labelsAfter, rule).not.toEqual(labelsBefore);
      await box.click();
      await waitForFigure(page);
      // Back to the same drawing; overlapping labels may stack in another order, so allow a few pixels.
      expect(countChangedPixels(before, await stageShot(page)), `${rule} toggled back`).toBeLessThan(30);
    }
    // With M alone every split label is "M"; the count of splits matches the segments (n - 1).
    const labels = await page.locator('.curve-split-label').allTextContents();
    expect(new Set(labels)).toEqual(new Set(['M']));
    expect(labels.length).toBe(Number(await stat(page, 'segments')) - 1);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the fooled preset: over the tolerance with the midpoint rule alone, within it once the quarter rule is on', async () => {
    const { page, errors } = await openPage(`#/${RULES}/2`);
    expect(await page.getByRole('combobox', { name: /^Curve/ }).inputValue()).toBe('s-curve');
    expect(await stat(page, 'segments')).toBe('1');
    const [fooledError, fooledRatio] = parseError(await stat(page, 'error'));
    expect(fooledRatio).toBeGreaterThan(1);
    expect(fooledError).toBeGreaterThan(0.1);
    expect(await stat(page, 'error')).toContain('over');
    // The figure shows why: on that one span, the two points the midpoint test compares coincide.
    expect(await page.locator('.curve-label-small').textContent()).toBe('midpoints of this span: 0.000 apart');

    await page.locator('input[data-rule="quarter"]').check();
    await waitForFigure(page);
    const [fixedError, fixedRatio] = parseError(await stat(page, 'error'));
    expect(fixedRatio).toBeLessThanOrEqual(1);
    expect(fixedError).toBeLessThanOrEqual(0.1);
    expect(await stat(page, 'error')).toContain('within');
    expect(await page.locator('.curve-split-label').allTextContents()).toContain('Q');
    expect(Number(await stat(page, 'segments'))).toBeGreaterThan(1);
    await expect.poll(() => page.url()).toContain('quarter=1');
    // The certified rule's line shows only while B is on, and states its guarantee beside its cost.
    await expect.poll(() => page.locator('[data-stat="certified"]').isVisible()).toBe(false);
    await page.locator('input[data-rule="bound"]').check();
    await waitForFigure(page);
    expect(await stat(page, 'certified')).toMatch(
      /^\d+ segments with B alone, every one within the tolerance by proof; M alone: 1, measured error [\d.]+ × tolerance$/,
    );
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('the pixel tolerance: moving the curve closer adds segments, moving it away removes them', async () => {
    const { page, errors } = await openPage(`#/${PIXELS}/1`);
    const segmentsAt = async (distance: number): Promise<number> => {
      await page.getByLabel('Distance').fill(String(distance));
      await waitForFigure(page);
      return Number(await stat(page, 'segments'));
    };
    const middle = await segmentsAt(8);
    const shotMiddle = await stageShot(page);
    const near = await segmentsAt(5);
    expect(near).toBeGreaterThan(middle);
    const far = await segmentsAt(28);
    expect(far).toBeLessThan(middle);
    expect(countChangedPixels(shotMiddle, await stageShot(page))).toBeGreaterThan(200);
    // Measured in pixels, the error respects the pixel tolerance at every distance tried here.
    expect(Number((await stat(page, 'pixel-error')).split(' ')[0])).toBeLessThanOrEqual(1);
    // Dragging in the overhead view (the lower strip) moves the curve too: to the left is nearer.
    const box = (await page.locator('#figure-canvas').boundingBox())!;
    await page.mouse.move(box.x + box.width * 0.7, box.y + box.height * 0.8);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width * 0.25, box.y + box.height * 0.8, { steps: 4 });
    await page.mouse.up();
    await waitForFigure(page);
    expect(Number(await page.getByLabel('Distance').inputValue())).toBeLessThan(10);
    expect(Number(await stat(page, 'segments'))).toBeGreaterThan(far);
    // Past the near plane the pixel error is infinite: splits stop only at the depth cap, and say so.
    await page.getByLabel('Distance').fill('1');
    await waitForFigure(page);
    expect(await stat(page, 'segments')).toMatch(/^\d{4,} \(depth cap reached\)$/);
    expect(await stat(page, 'pixel-error')).toContain('behind the camera');
    expect(errors).toEqual([]);
    await page.context().close();
  });

  for (const lesson of CURVE_LESSONS) {
    it(`every step of ${lesson.slug} draws, passes axe, and logs no errors`, async () => {
      const { page, errors } = await openPage(`#/${lesson.slug}/1`);
      for (let si = 0; si < lesson.steps.length; si++) {
        await page.goto(`${baseUrl}#/${lesson.slug}/${si + 1}`);
        await waitForFigure(page);
        expect(countInkPixels(await stageShot(page)), `${lesson.slug}/${si + 1} is blank`).toBeGreaterThan(2000);
        const results = await new AxeBuilder({ page }).analyze();
        const bad = results.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical');
        expect(bad.map((v) => `${lesson.slug}/${si + 1}: ${v.id}: ${v.help}`)).toEqual([]);
      }
      expect(errors).toEqual([]);
      await page.context().close();
    }, 150_000); // axe takes seconds per page on a busy two-core machine
  }

  it('returns renderer memory to its baseline after walking the curve steps back and forth', async () => {
    const { page, errors } = await openPage(`#/${RECURSION}/1`);
    const baseline = await page.evaluate(() => window.__tessLab!.memory());
    const steps = CURVE_LESSONS.reduce((n, l) => n + l.steps.length, 0);
    for (const key of ['ArrowRight', 'ArrowLeft']) {
      for (let i = 0; i < steps - 1; i++) {
        await page.keyboard.press(key);
        await waitForFigure(page);
      }
    }
    expect(
      await page.evaluate(() => ({ lesson: window.__tessLab!.lessonIndex, step: window.__tessLab!.stepIndex })),
    ).toEqual({
      lesson: 2,
      step: 0,
    });
    expect(await page.evaluate(() => window.__tessLab!.memory())).toEqual(baseline);
    expect(errors).toEqual([]);
    await page.context().close();
  });
});
