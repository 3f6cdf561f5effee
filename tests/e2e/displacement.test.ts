/**
 * The displacement lesson (19) in real Chromium: the figure draws once its worker answers; a state
 * change shows progress (over the last result, which stays) and then the new result; Escape or the
 * Cancel button stops a job and keeps the last result; the displacement toggle changes the pixels
 * and the triangle count (and toggling back restores both); a file that is not an image, or an
 * image that is too large, gets its message and leaves the figure exactly as it was; a real image
 * loads; the trace view steps through the splitter's rectangles; no console errors, no serious axe
 * findings. The controls carry data-job-state: busy | done | error | cancelled.
 */
import { useBrowserSession } from './browser-session.ts';
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import AxeBuilder from '@axe-core/playwright';
import { PNG } from 'pngjs';
import { countChangedPixels, countInkPixels, stageShot, waitForFigure } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const SLUG = 'displacement-mapping';

async function stat(page: Page, name: string): Promise<string> {
  return (await page.locator(`[data-stat="${name}"]`).first().textContent()) ?? '';
}

function count(text: string): number {
  return Number(text.replace(/,/g, ''));
}

/** Waits for the worker's answer to the current state, then for it to be drawn. */
async function waitForResult(page: Page): Promise<void> {
  await page.waitForSelector('[data-job-state="done"]', { timeout: 60_000 });
  await waitForFigure(page);
}

/**
 * Records every job state the figure goes through from now on, with the triangle count shown at
 * that moment (so a test can see that the last result stayed while the next one was computed).
 */
async function recordJobStates(page: Page): Promise<() => Promise<string[]>> {
  await page.evaluate(() => {
    const controls = document.querySelector('[data-job-state]')!;
    const seen: string[] = [];
    (window as unknown as { jobStates: string[] }).jobStates = seen;
    const triangles = () => document.querySelector('[data-stat="triangles"]')?.textContent ?? '';
    new MutationObserver(() => {
      const progress = document.querySelector('[data-stat="progress"]')?.textContent ?? '';
      const entry = `${controls.getAttribute('data-job-state')}|${triangles()}|${progress}`;
      if (seen.at(-1) !== entry) seen.push(entry);
    }).observe(document.body, { attributes: true, childList: true, subtree: true, characterData: true });
  });
  return () => page.evaluate(() => (window as unknown as { jobStates: string[] }).jobStates);
}

/** A grey PNG of the given size with a bright square in the middle. */
function squarePng(width: number, height: number): Buffer {
  const png = new PNG({ width, height });
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const inside = Math.abs(x - width / 2) < width / 6 && Math.abs(y - height / 2) < height / 6;
      const k = (y * width + x) * 4;
      png.data[k] = png.data[k + 1] = png.data[k + 2] = inside ? 255 : 0;
      png.data[k + 3] = 255;
    }
  }
  return PNG.sync.write(png);
}

describe.skipIf(!chromiumPath)('displacement lesson in Chromium', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  it('draws once the worker answers: the mipmap step within the tolerance with under a thousand triangles', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/4`);
    await waitForResult(page);
    const triangles = count(await stat(page, 'triangles'));
    expect(triangles).toBeGreaterThan(100);
    expect(triangles).toBeLessThan(1000);
    const [error, tolerance] = (await stat(page, 'error')).match(/[\d.]+/g)!.map(Number);
    expect(error!).toBeLessThanOrEqual(tolerance!);
    expect(await stat(page, 'job-status')).toMatch(
      /Computed in the background: tessellation [\d.]+ s, error measurement [\d.]+ s/,
    );
    expect(await page.locator('[data-stat="progress"]').isVisible()).toBe(false);
    expect(countInkPixels(await stageShot(page))).toBeGreaterThan(2000);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 90_000);

  it('a state change shows progress over the last result, then the new result', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/2`);
    await waitForResult(page);
    expect(await stat(page, 'triangles')).toBe('2');
    const before = await stageShot(page);
    const states = await recordJobStates(page);
    await page.getByRole('combobox', { name: /^Rule/ }).selectOption('subpixel');
    await waitForResult(page);
    const seen = await states();
    // Busy first, with the old result's 2 triangles still shown and a stage in the badge; then done.
    const busy = seen.filter((e) => e.startsWith('busy|'));
    expect(busy.length, seen.join('\n')).toBeGreaterThan(0);
    expect(
      busy.every((e) => e.startsWith('busy|2|')),
      seen.join('\n'),
    ).toBe(true);
    expect(
      busy.some((e) => /Tessellating…|Measuring error… \d+ %/.test(e)),
      seen.join('\n'),
    ).toBe(true);
    expect(seen.at(-1)).toMatch(/^done\|/);
    expect(count(await stat(page, 'triangles'))).toBeGreaterThan(20_000);
    expect(countChangedPixels(before, await stageShot(page))).toBeGreaterThan(2000);
    await expect.poll(() => page.url()).toContain('rule=subpixel');
    expect(errors).toEqual([]);
    await page.context().close();
  }, 90_000);

  it('Escape, or the Cancel button, stops a job and keeps the last result and its controls', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/2`);
    await waitForResult(page);
    const before = await stageShot(page);
    const rule = page.getByRole('combobox', { name: /^Rule/ });
    for (const how of ['Escape', 'button'] as const) {
      await rule.selectOption('subpixel');
      await page.waitForSelector('[data-job-state="busy"]', { timeout: 10_000 });
      if (how === 'Escape') await page.keyboard.press('Escape');
      else await page.getByRole('button', { name: 'Cancel (Esc)' }).click();
      await page.waitForSelector('[data-job-state="cancelled"]', { timeout: 10_000 });
      await waitForFigure(page);
      expect(await stat(page, 'triangles')).toBe('2');
      expect(await rule.inputValue()).toBe('midpoint');
      expect(await stat(page, 'job-status')).toMatch(/Cancelled: the figure and the controls show the last result/);
      expect(countChangedPixels(before, await stageShot(page)), how).toBeLessThan(50);
      await expect.poll(() => page.url()).not.toContain('rule=subpixel');
    }
    // Nothing is stuck: the same change, left alone, computes.
    await rule.selectOption('subpixel');
    await waitForResult(page);
    expect(count(await stat(page, 'triangles'))).toBeGreaterThan(20_000);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);

  it('the displacement toggle changes the pixels and the triangle count, and back', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/1`);
    await waitForResult(page);
    const on = await stat(page, 'triangles');
    const shotOn = await stageShot(page);
    expect(countInkPixels(shotOn)).toBeGreaterThan(2000);
    await page.getByLabel('Displacement on').uncheck();
    await waitForResult(page);
    const off = await stat(page, 'triangles');
    expect(count(off)).toBeLessThan(count(on));
    const shotOff = await stageShot(page);
    expect(countChangedPixels(shotOn, shotOff)).toBeGreaterThan(2000);
    await expect.poll(() => page.url()).toContain('displace=0');
    await page.getByLabel('Displacement on').check();
    await waitForResult(page);
    expect(await stat(page, 'triangles')).toBe(on);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 90_000);

  it('a file that is not an image, or an image too large, yields its message and leaves the state as it was', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/7`);
    await waitForResult(page);
    const triangles = await stat(page, 'triangles');
    const map = await page.getByRole('combobox', { name: /^Height map/ }).inputValue();
    const before = await stageShot(page);
    const input = page.locator('input[type="file"]');
    await input.setInputFiles({
      name: 'notes.png',
      mimeType: 'image/png',
      buffer: Buffer.from('these are my notes, not a picture'),
    });
    await expect.poll(() => stat(page, 'image-status')).toMatch(/notes\.png.*is not an image.*not changed/);
    await waitForFigure(page);
    expect(await stat(page, 'triangles')).toBe(triangles);
    expect(await page.getByRole('combobox', { name: /^Height map/ }).inputValue()).toBe(map);
    expect(countChangedPixels(before, await stageShot(page))).toBe(0);

    await input.setInputFiles({ name: 'wide.png', mimeType: 'image/png', buffer: squarePng(4100, 4) });
    await expect.poll(() => stat(page, 'image-status')).toMatch(/wide\.png.*too large.*4100 × 4.*not changed/);
    await waitForFigure(page);
    expect(await stat(page, 'triangles')).toBe(triangles);
    expect(countChangedPixels(before, await stageShot(page))).toBe(0);

    // A real image loads, becomes the map, and changes the mesh.
    await input.setInputFiles({ name: 'square.png', mimeType: 'image/png', buffer: squarePng(64, 64) });
    await expect.poll(() => stat(page, 'image-status')).toMatch(/Loaded square\.png: 64 × 64/);
    await waitForResult(page);
    expect(await page.getByRole('combobox', { name: /^Height map/ }).inputValue()).toBe('custom');
    expect(await stat(page, 'triangles')).not.toBe(triangles);
    expect(countChangedPixels(before, await stageShot(page))).toBeGreaterThan(1000);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 90_000);

  it('the trace view steps through the real splitter: the caption and the highlighted rectangle move', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/5`);
    await waitForResult(page);
    expect(await stat(page, 'caption')).toMatch(/^Rectangle 1 of \d+ \(depth 0\).*level \d+.*split/);
    const first = await stageShot(page);
    for (let k = 0; k < 3; k++) await page.getByRole('button', { name: 'Step forward' }).click();
    await waitForFigure(page);
    expect(await stat(page, 'caption')).toMatch(/^Rectangle 4 of/);
    expect(countChangedPixels(first, await stageShot(page))).toBeGreaterThan(50);
    await expect.poll(() => page.url()).toContain('event=3');
    expect(errors).toEqual([]);
    await page.context().close();
  }, 90_000);

  it('every step draws, and has no serious or critical accessibility violations', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/1`);
    const bad: string[] = [];
    for (let step = 1; step <= 7; step++) {
      await page.goto(`${baseUrl}#/${SLUG}/${step}`);
      await waitForResult(page);
      expect(countInkPixels(await stageShot(page)), `step ${step} is blank`).toBeGreaterThan(2000);
      const results = await new AxeBuilder({ page }).analyze();
      for (const v of results.violations)
        if (v.impact === 'serious' || v.impact === 'critical') bad.push(`${step}: ${v.id}: ${v.help}`);
    }
    expect(bad).toEqual([]);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 180_000);
});
