/**
 * `npm run screenshots [-- lesson-slug]`: builds the site, serves it from a sub-path and saves a
 * screenshot of every step (or one lesson's steps) to test-output/screenshots/, for looking at
 * the product as a student on a projector would. SCREENSHOT_HEIGHT=1400 takes taller pictures,
 * to see the controls and numbers under a figure too.
 */
import { mkdirSync } from 'node:fs';
import { build } from 'vite';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { findChromium, INSTALL_HINT, launchChromium, startStaticServer, waitForFigure } from './support.ts';

const only = process.argv[2];
const chromiumPath = findChromium();
if (!chromiumPath) {
  console.error(INSTALL_HINT);
  process.exit(2);
}
const outDir = 'test-output/screenshots';
mkdirSync(outDir, { recursive: true });
await build({ configFile: 'vite.config.ts', logLevel: 'warn', build: { outDir: 'test-output/screenshots-dist', emptyOutDir: true } });
const server = await startStaticServer('test-output/screenshots-dist');
const browser = await launchChromium(chromiumPath);
const height = Number(process.env.SCREENSHOT_HEIGHT ?? 800);
const context = await browser.newContext({ viewport: { width: 1280, height: Number.isFinite(height) && height >= 400 ? height : 800 } });
const page = await context.newPage();
page.on('console', (m) => {
  if (m.type() === 'error' || m.type() === 'warning') console.log(`[${m.type()}] ${m.text()}`);
});
page.on('pageerror', (e) => console.log(`[pageerror] ${e.message}`));
for (const lesson of compileLessons(readLessonFiles('lessons'))) {
  if (only && lesson.slug !== only) continue;
  for (let i = 0; i < lesson.steps.length; i++) {
    await page.goto(`${server.url}#/${lesson.slug}/${i + 1}`);
    await waitForFigure(page);
    // A figure that computes in a worker marks its controls aria-busy until the result is drawn.
    await page.waitForFunction(() => !document.querySelector('[aria-busy="true"]'), undefined, { timeout: 60_000 });
    await page.waitForTimeout(400);
    const file = `${outDir}/${lesson.slug}-${i + 1}.png`;
    await page.screenshot({ path: file });
    console.log(file);
  }
}
await browser.close();
await server.close();
