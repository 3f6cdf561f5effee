/**
 * The displacement lesson (19) in real Chromium: the displacement toggle changes the pixels and the
 * triangle count (and toggling back restores both); a file that is not an image, or an image that
 * is too large, gets its message and leaves the figure exactly as it was; a real image loads; the
 * trace view steps through the splitter's rectangles; no console errors, no serious axe findings.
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

  it('the displacement toggle changes the pixels and the triangle count, and back', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/1`);
    const on = await stat(page, 'triangles');
    const shotOn = await stageShot(page);
    expect(countInkPixels(shotOn)).toBeGreaterThan(2000);
    await page.getByLabel('Displacement on').uncheck();
    await expect.poll(() => stat(page, 'triangles')).not.toBe(on);
    await waitForFigure(page);
    const off = await stat(page, 'triangles');
    expect(Number(off.replace(/,/g, ''))).toBeLessThan(Number(on.replace(/,/g, '')));
    const shotOff = await stageShot(page);
    expect(countChangedPixels(shotOn, shotOff)).toBeGreaterThan(2000);
    await expect.poll(() => page.url()).toContain('displace=0');
    await page.getByLabel('Displacement on').check();
    await expect.poll(() => stat(page, 'triangles')).toBe(on);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 60_000);

  it('a file that is not an image, or an image too large, yields its message and leaves the state as it was', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/7`);
    const triangles = await stat(page, 'triangles');
    const map = await page.getByRole('combobox', { name: /^Height map/ }).inputValue();
    const before = await stageShot(page);
    const input = page.locator('input[type="file"]');
    await input.setInputFiles({ name: 'notes.png', mimeType: 'image/png', buffer: Buffer.from('these are my notes, not a picture') });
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
    await waitForFigure(page);
    expect(await page.getByRole('combobox', { name: /^Height map/ }).inputValue()).toBe('custom');
    expect(await stat(page, 'triangles')).not.toBe(triangles);
    expect(countChangedPixels(before, await stageShot(page))).toBeGreaterThan(1000);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 60_000);

  it('the trace view steps through the real splitter: the caption and the highlighted rectangle move', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/5`);
    expect(await stat(page, 'caption')).toMatch(/^Rectangle 1 of \d+ \(depth 0\).*level \d+.*split/);
    const first = await stageShot(page);
    for (let k = 0; k < 3; k++) await page.getByRole('button', { name: 'Step forward' }).click();
    await waitForFigure(page);
    expect(await stat(page, 'caption')).toMatch(/^Rectangle 4 of/);
    expect(countChangedPixels(first, await stageShot(page))).toBeGreaterThan(50);
    await expect.poll(() => page.url()).toContain('event=3');
    expect(errors).toEqual([]);
    await page.context().close();
  }, 60_000);

  it('every step draws, and has no serious or critical accessibility violations', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/1`);
    const bad: string[] = [];
    for (let step = 1; step <= 7; step++) {
      await page.goto(`${baseUrl}#/${SLUG}/${step}`);
      await waitForFigure(page);
      expect(countInkPixels(await stageShot(page)), `step ${step} is blank`).toBeGreaterThan(2000);
      const results = await new AxeBuilder({ page }).analyze();
      for (const v of results.violations) if (v.impact === 'serious' || v.impact === 'critical') bad.push(`${step}: ${v.id}: ${v.help}`);
    }
    expect(bad).toEqual([]);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 120_000);
});
