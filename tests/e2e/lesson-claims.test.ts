/**
 * Lessons 1–8 in Chromium: what a step's text says is on screen is on screen. The numbers behind
 * the claims are checked in tests/unit/lessons/claims-lessons-01-08.test.ts; here the figure's
 * displayed numbers, colours and controls are read back from the page.
 */
import { useBrowserSession } from './browser-session.ts';
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { PNG } from 'pngjs';
import { stageShot, waitForFigure } from './support.ts';
import { pixelOutcome } from '../../src/figures/curves/pixel-curve.ts';
import { PALETTE } from '../../src/view/palette.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');

/** Pixels within a small distance of this palette colour. */
function pixelsOfColour(png: Buffer, hex: number): number {
  const image = PNG.sync.read(png);
  const [r, g, b] = [(hex >> 16) & 255, (hex >> 8) & 255, hex & 255];
  let count = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    const d = Math.abs(image.data[i]! - r) + Math.abs(image.data[i + 1]! - g) + Math.abs(image.data[i + 2]! - b);
    if (d < 40) count++;
  }
  return count;
}

describe.skipIf(!chromiumPath)('lessons 1–8: the figure shows what the text says', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);
  const stat = async (page: Page, name: string): Promise<string> =>
    (await page.locator(`[data-stat="${name}"]`).textContent()) ?? '';

  it('2.1: a drag that starts on the black dot moves it; "the point only" draws no lines and no triangle count', async () => {
    const { page, errors } = await openPage('#/parametric-surfaces/1');
    expect(await page.locator('[data-stat="triangles"]').isVisible()).toBe(false);
    expect(pixelsOfColour(await stageShot(page), PALETTE.orange)).toBeLessThan(20);
    const dot = (await page.locator('.point-handle').boundingBox())!;
    const before = await stat(page, 'point');
    await page.mouse.move(dot.x + dot.width / 2, dot.y + dot.height / 2);
    await page.mouse.down();
    await page.mouse.move(dot.x + dot.width / 2 + 40, dot.y + dot.height / 2 - 30, { steps: 5 });
    await page.mouse.up();
    await waitForFigure(page);
    expect(await stat(page, 'point')).not.toBe(before);
    // Clicking the square focused the handle, so the arrow keys work at once.
    expect(await page.evaluate(() => document.activeElement?.className)).toBe('point-handle');
    const moved = await stat(page, 'point');
    await page.keyboard.press('ArrowRight');
    await waitForFigure(page);
    expect(await stat(page, 'point')).not.toBe(moved);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('2.2 draws the dashed orange lines its legend names; 2.5 shows the triangle count', async () => {
    const { page } = await openPage('#/parametric-surfaces/2');
    expect(pixelsOfColour(await stageShot(page), PALETTE.orange)).toBeGreaterThan(200);
    expect(await page.locator('.figure-controls .legend').textContent()).toContain('Dashed orange: t held constant');
    await page.goto(`${baseUrl}#/parametric-surfaces/5`);
    await waitForFigure(page);
    expect(await stat(page, 'triangles')).toMatch(/^32 \(4 × 4 cells/);
    await page.context().close();
  });

  it('3.4: the pseudocode and the source highlight the same moment; the whole function opens without a scroll bar', async () => {
    const { page, errors } = await openPage('#/recursive-curve-tessellation/4');
    const pseudo = page.locator('.curve-pseudocode .pseudo-line.current');
    const real = page.locator('.curve-source .source-line.current');
    expect(await stat(page, 'event')).toMatch(/, visit$/);
    expect(await pseudo.first().textContent()).toContain('tessellate(t0, t1, p0, p1):');
    expect(await real.textContent()).toContain("kind: 'visit'");
    await page.getByRole('button', { name: 'Step forward' }).click();
    await waitForFigure(page);
    expect(await pseudo.first().textContent()).toContain('if distance(c, h) > tolerance');
    // The step's call of the rules is marked (in view), and the helper's line that emits the test.
    expect(await real.first().textContent()).toContain('rulesThatFire(');
    expect(await real.last().textContent()).toContain("kind: 'test'");
    expect(await real.first().isVisible()).toBe(true);
    // Long lines wrap instead of running off the panel.
    const clipped = await page
      .locator('.curve-source .source-line')
      .evaluateAll(
        (lines) => lines.filter((l) => !(l as HTMLElement).hidden && l.scrollWidth > l.clientWidth + 1).length,
      );
    expect(clipped).toBe(0);
    await page.getByRole('button', { name: 'Show the whole function' }).click();
    const pre = page.locator('.curve-source pre');
    const { scrollHeight, clientHeight } = await pre.evaluate((el) => ({
      scrollHeight: el.scrollHeight,
      clientHeight: el.clientHeight,
    }));
    expect(scrollHeight).toBeLessThanOrEqual(clientHeight + 1);
    expect(await page.locator('.curve-source .source-line:not([hidden])').first().textContent()).toContain(
      'export function tessellateCurve(',
    );
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('4.4 has rules A and C on and labels both; the certified line waits for rule B (4.6)', async () => {
    const { page } = await openPage('#/subdivision-rules/4');
    expect(await page.locator('input[data-rule="angle"]').isChecked()).toBe(true);
    expect(await page.locator('input[data-rule="curvature"]').isChecked()).toBe(true);
    const labels = new Set(await page.locator('.curve-split-label').allTextContents());
    expect(labels).toEqual(new Set(['A', 'AC']));
    expect(await page.locator('[data-stat="certified"]').isVisible()).toBe(false);
    await page.goto(`${baseUrl}#/subdivision-rules/6`);
    await waitForFigure(page);
    await page.waitForFunction(() => !document.querySelector('[aria-busy="true"]'));
    expect(await stat(page, 'certified')).toMatch(
      /^\d+ segments with B alone, every one within the tolerance by proof; M alone: 1, /,
    );
    await page.context().close();
  });

  it("lesson 5 shows the core's counts: more when closer, the near half cut finer, fewer far away", async () => {
    const { page, errors } = await openPage('#/pixel-based-error/3', { reducedMotion: 'reduce' });
    const close = pixelOutcome(6, 1); // the step's distance
    expect(Number(await stat(page, 'segments'))).toBe(close.result.segments);
    expect(await stat(page, 'halves')).toBe(
      `${close.near.segments} / ${close.far.segments} segments, ${close.near.meanLength.toFixed(2)} / ${close.far.meanLength.toFixed(2)} long on average`,
    );
    expect(close.near.segments).toBeGreaterThan(close.far.segments);
    await page.goto(`${baseUrl}#/pixel-based-error/2`);
    await waitForFigure(page);
    const middle = Number(await stat(page, 'segments'));
    await page.goto(`${baseUrl}#/pixel-based-error/4`);
    await waitForFigure(page);
    const far = Number(await stat(page, 'segments'));
    expect(close.result.segments).toBeGreaterThan(middle);
    expect(far).toBeLessThan(middle);
    expect(errors).toEqual([]);
    await page.context().close();
  });

  it('lesson 6 labels all sixteen points p₀₀…p₃₃; the pulled point has a gap, the corner none', async () => {
    const { page, errors } = await openPage('#/bezier-control-mesh/2');
    const names = await page.locator('.control-point-label').allTextContents();
    expect(names).toHaveLength(16);
    expect(names).toContain('p₀₀');
    expect(names).toContain('p₃₃');
    expect(await stat(page, 'point')).toMatch(/^p₁₁ = \(-0\.33, -0\.33, 2\.40\)$/);
    expect(await stat(page, 'point-gap')).toMatch(/^\d\.\d\d from p₁₁ to the nearest surface point$/);
    await page.goto(`${baseUrl}#/bezier-control-mesh/3`);
    await waitForFigure(page);
    expect(await stat(page, 'point-gap')).toMatch(/^p₀₀ lies on it/);
    expect(errors).toEqual([]);
    await page.context().close();
  });
});
