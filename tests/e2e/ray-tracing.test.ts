/**
 * The ray tracing lesson in real Chromium: the traced picture draws, switching strategy changes the
 * counts, lazy evaluation builds more nodes for more rays, Cancel stops a render, a bad value gets
 * a message, and nothing logs an error.
 */
import { useBrowserSession } from './browser-session.ts';
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { countChangedPixels, countInkPixels, stageShot, waitForFigure } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const SLUG = 'ray-tracing-curved-surfaces';

async function stat(page: Page, name: string): Promise<string> {
  return (await page.locator(`[data-stat="${name}"]`).first().textContent()) ?? '';
}

/** Waits for the render to finish (the figure stops being aria-busy). Generous: two shared cores. */
async function rendered(page: Page): Promise<void> {
  await page.waitForFunction(() => !document.querySelector('section.figure[aria-busy="true"]'), undefined, {
    timeout: 90_000,
  });
  await waitForFigure(page);
}

const firstNumber = (text: string): number => Number((/[\d,]+/.exec(text)?.[0] ?? 'NaN').replaceAll(',', ''));

describe.skipIf(!chromiumPath)('ray tracing lesson in Chromium', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  it('draws the traced teapot, and switching strategy changes the counts and the picture', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/3?width=48`);
    await rendered(page);
    const lazyShot = await stageShot(page);
    expect(countInkPixels(lazyShot)).toBeGreaterThan(2000);
    expect(await stat(page, 'status')).toMatch(/^Done: 1,728 rays by lazy evaluation/);
    expect(firstNumber(await stat(page, 'rays'))).toBe(48 * 36);
    const lazyBuilt = await stat(page, 'built');
    expect(lazyBuilt).toMatch(/nodes/);
    expect(await stat(page, 'newton')).toMatch(/none/);

    await page
      .locator('#figure-controls label', { hasText: /^Strategy/ })
      .locator('select')
      .selectOption('direct');
    await rendered(page);
    expect(await stat(page, 'status')).toMatch(/by direct intersection/);
    expect(await stat(page, 'built')).toMatch(/temporary nodes/);
    expect(firstNumber(await stat(page, 'newton'))).toBeGreaterThan(48 * 36 * 0.3);
    expect(await stat(page, 'retained')).toBe('0 nodes, 0 triangles');
    // The side view changed from the box tree to Newton steps per ray.
    expect(countChangedPixels(lazyShot, await stageShot(page))).toBeGreaterThan(2000);
    expect(page.url()).toContain('strategy=direct');
    expect(errors).toEqual([]);
    await page.context().close();
  }, 180_000);

  it('splits the rows over a pool of workers, says how many, and draws what one worker draws', async () => {
    const shots: Buffer[] = [];
    for (const workers of [1, 2]) {
      const { page, errors } = await openPage(`#/${SLUG}/3?width=48&strategy=pretessellate&workers=${workers}`);
      await rendered(page);
      expect(await stat(page, 'ms')).toContain(`tracing on ${workers === 1 ? '1 worker' : '2 workers'},`);
      expect(firstNumber(await stat(page, 'rays'))).toBe(48 * 36);
      shots.push(await stageShot(page));
      expect(errors).toEqual([]);
      await page.context().close();
    }
    expect(countChangedPixels(shots[0]!, shots[1]!)).toBe(0);
    // Without the link parameter, one worker per core (up to 4), and the stats say how many.
    const { page } = await openPage(`#/${SLUG}/3?width=48`);
    await rendered(page);
    const cores = await page.evaluate(() => Math.max(1, Math.min(4, navigator.hardwareConcurrency || 1)));
    expect(await stat(page, 'ms')).toContain(`tracing on ${cores} worker${cores === 1 ? '' : 's'},`);
    await page.context().close();
  }, 180_000);

  it('lazy evaluation builds more nodes for more rays', async () => {
    const built: number[] = [];
    for (const width of [16, 128]) {
      const { page, errors } = await openPage(`#/${SLUG}/3?width=${width}`);
      await rendered(page);
      built.push(firstNumber(await stat(page, 'built')));
      expect(errors).toEqual([]);
      await page.context().close();
    }
    expect(built[0]).toBeGreaterThan(32);
    expect(built[1]).toBeGreaterThan(3 * built[0]!);
  }, 180_000);

  it('the comparison fills its table, Cancel stops a render, and a bad budget gets a message', async () => {
    const { page, errors } = await openPage(`#/${SLUG}/6?width=32`);
    await rendered(page);
    const table = await stat(page, 'compare');
    for (const name of ['pre-tessellation', 'lazy', 'direct']) expect(table).toContain(name);
    // Every header and row name on one line (the headers used to wrap onto four).
    const cells = await page
      .locator('[data-stat="compare"] th')
      .evaluateAll((ths) =>
        ths.map(
          (th) =>
            th.getBoundingClientRect().height /
            Number.parseFloat(
              getComputedStyle(th).lineHeight === 'normal'
                ? getComputedStyle(th).fontSize
                : getComputedStyle(th).lineHeight,
            ),
        ),
      );
    expect(cells.length).toBe(8);
    expect(Math.max(...cells)).toBeLessThan(1.9);
    expect(await stat(page, 'note')).toMatch(/largest gap \d+\.\d+ px/);

    // Cancel while the render runs. The click is made in the page in the same frame that finds the
    // button enabled: on a loaded machine a round trip from the test could arrive after the last row.
    await page.goto(`${baseUrl}#/${SLUG}/5?width=192`);
    await page.waitForFunction(
      () => {
        const cancel = [...document.querySelectorAll('button')].find((b) => b.textContent === 'Cancel');
        if (!cancel || cancel.disabled) return false;
        cancel.click();
        return true;
      },
      undefined,
      { polling: 'raf', timeout: 30_000 },
    );
    await page.waitForFunction(() => !document.querySelector('section.figure[aria-busy="true"]'), undefined, {
      timeout: 10_000,
    });
    expect(await stat(page, 'status')).toMatch(/^Cancelled after \d+ of 144 rows/);

    await page.goto(`${baseUrl}#/${SLUG}/4?width=32`);
    await rendered(page);
    const budget = page.getByLabel('Lazy node budget (0: none)');
    await budget.fill('10');
    await budget.press('Enter');
    await budget.blur();
    const alert = page.getByRole('alert');
    await expect
      .poll(async () => (await alert.textContent()) ?? '')
      .toMatch(/Node budget must be 0 \(no limit\) or a whole number from 64 to 100000, got “10”/);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 180_000);
});
