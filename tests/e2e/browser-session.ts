/**
 * One Chromium per test file and a fresh context per page: the set-up every browser test file
 * shares. Call inside a describe; it registers its own beforeAll/afterAll.
 */
import { afterAll, beforeAll } from 'vitest';
import type { Browser, BrowserContextOptions, Page } from 'playwright-core';
import { collectErrors, launchChromium, waitForFigure } from './support.ts';

export interface BrowserSession {
  /** Opens `hash` of the served build at 1280×800 and waits for its figure; close with page.context().close(). */
  openPage(hash?: string, options?: BrowserContextOptions): Promise<{ page: Page; errors: string[] }>;
  browser(): Browser;
}

export function useBrowserSession(chromiumPath: string, baseUrl: string): BrowserSession {
  let browser: Browser | undefined;
  beforeAll(async () => {
    browser = await launchChromium(chromiumPath);
  });
  afterAll(async () => {
    await browser?.close();
  });
  return {
    async openPage(hash = '', options = {}) {
      const context = await browser!.newContext({ viewport: { width: 1280, height: 800 }, ...options });
      const page = await context.newPage();
      const errors = collectErrors(page);
      await page.goto(`${baseUrl}${hash}`);
      await waitForFigure(page);
      return { page, errors };
    },
    browser: () => browser!,
  };
}
