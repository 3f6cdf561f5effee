/**
 * `npm run screenshots [-- lesson-slug]`: builds the site, serves it from a sub-path and saves a
 * screenshot of every step (or one lesson's steps) to test-output/screenshots/, at a laptop's,
 * a projector's and a phone's size, for looking at the product as a student in the back row
 * would. Only settled states are captured: each shot waits until the figure is no longer
 * aria-busy (loading, computing or animating); a step that does not settle in a minute is
 * reported and not captured. SCREENSHOT_SIZES=1280x1400 (comma-separated) picks other sizes,
 * e.g. a tall one that shows the numbers under a figure.
 */
import { mkdirSync } from 'node:fs';
import { build } from 'vite';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { findChromium, INSTALL_HINT, launchChromium, startStaticServer, waitForFigure } from './support.ts';

const SETTLE_TIMEOUT_MS = 60_000;
const only = process.argv[2];
const chromiumPath = findChromium();
if (!chromiumPath) {
  console.error(INSTALL_HINT);
  process.exit(2);
}
const sizes = (process.env.SCREENSHOT_SIZES ?? '1280x800,1920x1080,390x844').split(',').map((text) => {
  const match = /^(\d{3,4})x(\d{3,4})$/.exec(text.trim());
  if (!match) {
    console.error(`SCREENSHOT_SIZES: "${text}" is not WIDTHxHEIGHT (e.g. 1280x800)`);
    process.exit(2);
  }
  return { width: Number(match[1]), height: Number(match[2]) };
});
const lessons = compileLessons(readLessonFiles('lessons'));
if (only && !lessons.some((l) => l.slug === only)) {
  console.error(`no lesson "${only}"; lessons: ${lessons.map((l) => l.slug).join(', ')}`);
  process.exit(2);
}
const outDir = 'test-output/screenshots';
mkdirSync(outDir, { recursive: true });
await build({
  configFile: 'vite.config.ts',
  logLevel: 'warn',
  build: { outDir: 'test-output/screenshots-dist', emptyOutDir: true },
});
const server = await startStaticServer('test-output/screenshots-dist');
const browser = await launchChromium(chromiumPath);
let unsettled = 0;
for (const { width, height } of sizes) {
  const phone = width < 600;
  const context = await browser.newContext({ viewport: { width, height }, hasTouch: phone, isMobile: phone });
  const page = await context.newPage();
  page.on('console', (m) => {
    if (m.type() === 'error' || m.type() === 'warning') console.log(`[${m.type()}] ${m.text()}`);
  });
  page.on('pageerror', (e) => console.log(`[pageerror] ${e.message}`));
  for (const lesson of lessons) {
    if (only && lesson.slug !== only) continue;
    for (let i = 0; i < lesson.steps.length; i++) {
      await page.goto(`${server.url}#/${lesson.slug}/${i + 1}`);
      await waitForFigure(page);
      const settled = await page
        .waitForFunction(() => !document.querySelector('[aria-busy="true"]'), undefined, { timeout: SETTLE_TIMEOUT_MS })
        .then(
          () => true,
          () => false,
        );
      if (!settled) {
        unsettled++;
        console.log(
          `NOT SETTLED in ${SETTLE_TIMEOUT_MS / 1000} s, not captured: ${lesson.slug} step ${i + 1} at ${width}x${height}`,
        );
        continue;
      }
      // Two frames so the settled state is drawn and its labels laid out.
      await page.evaluate(
        () => new Promise<void>((done) => requestAnimationFrame(() => requestAnimationFrame(() => done()))),
      );
      const file = `${outDir}/${lesson.slug}-${i + 1}-${width}x${height}.png`;
      // A phone scrolls: the whole page, the fixed Previous/Next bar included.
      await page.screenshot({ path: file, fullPage: phone });
      console.log(file);
    }
  }
  await context.close();
}
await browser.close();
await server.close();
if (unsettled > 0) process.exit(1);
