/**
 * The whole course's layout, on every step at three window sizes (a laptop, a projector, a
 * phone): the figure gets the room, its text is legible and never overlaps, its main object is
 * in view, the page never scrolls sideways, Previous/Next are always on screen, and every step
 * settles (aria-busy cleared) within SETTLE_BOUND_MS under SwiftShader.
 *
 * Each size walks all the steps in one page (as a student clicking through would) and collects
 * every problem, so one run reports them all.
 */
import { describe, expect, inject, it } from 'vitest';
import type { Page } from 'playwright-core';
import { compileLessons } from '../../src/build/lesson-markdown.ts';
import { readLessonFiles } from '../../src/build/vite-plugin-lessons.ts';
import { useBrowserSession } from './browser-session.ts';
import { countChangedPixels } from './support.ts';

const chromiumPath = inject('chromiumPath');
const baseUrl = inject('baseUrl');
const lessons = compileLessons(readLessonFiles('lessons'));

/** The longest a step may take to settle under the software renderer (ray tracing and the displacement worker included; about 8 s on an idle machine, up to 29 s on a shared one). */
export const SETTLE_BOUND_MS = 45_000;
/** Smallest text inside a figure at 1280×800. */
const MIN_FIGURE_TEXT_PX = 14;

const SIZES = [
  { name: 'laptop', width: 1280, height: 800, touch: false },
  { name: 'projector', width: 1920, height: 1080, touch: false },
  { name: 'phone', width: 390, height: 844, touch: true },
] as const;

interface StepReport {
  overlaps: string[];
  clipped: string[];
  smallestText: { px: number; text: string } | null;
  sideways: number;
  navOutOfView: string[];
  figureArea: number;
  bounds: { name: string; view: Rect; bounds: Rect }[] | null;
  playing: boolean;
  charsPerLine: number | null;
}
interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** Runs in the page: measures everything the checks need, in CSS pixels. */
function measure(): StepReport {
  const figure = document.querySelector('section.figure')!;
  const stage = document.getElementById('figure-stage')!.getBoundingClientRect();
  type Box = { r: DOMRect; text: string; node: number };
  const boxes: Box[] = [];
  let smallest: { px: number; text: string } | null = null;
  const visibleIn = (element: Element, r: DOMRect): DOMRect | null => {
    // Clip by every scrolling or clipping ancestor: text scrolled out of a panel is not on screen.
    let x0 = r.left,
      y0 = r.top,
      x1 = r.right,
      y1 = r.bottom;
    for (let e: Element | null = element; e && e !== document.body; e = e.parentElement) {
      const style = getComputedStyle(e);
      if (style.opacity === '0' || style.visibility !== 'visible') return null;
      if (style.overflow !== 'visible') {
        const c = e.getBoundingClientRect();
        x0 = Math.max(x0, c.left);
        y0 = Math.max(y0, c.top);
        x1 = Math.min(x1, c.right);
        y1 = Math.min(y1, c.bottom);
      }
    }
    // A line scrolled half out of its panel is not read: only boxes mostly in view count.
    return x1 - x0 > 1 && y1 - y0 > r.height * 0.5 ? new DOMRect(x0, y0, x1 - x0, y1 - y0) : null;
  };
  const walker = document.createTreeWalker(figure, NodeFilter.SHOW_TEXT);
  const range = document.createRange();
  let nodeIndex = 0;
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    nodeIndex++;
    const text = node.textContent?.trim() ?? '';
    const parent = node.parentElement;
    if (!text || !parent || parent.closest('option, select, script, style')) continue;
    range.selectNodeContents(node);
    let shown = false;
    for (const r of range.getClientRects()) {
      if (r.width < 1 || r.height < 1) continue;
      const visible = visibleIn(parent, r);
      if (!visible) continue;
      shown = true;
      boxes.push({ r: visible, text: text.slice(0, 40), node: nodeIndex });
    }
    if (!shown) continue;
    let px = parseFloat(getComputedStyle(parent).fontSize);
    const svgText = parent instanceof SVGGraphicsElement ? parent : null;
    const ctm = svgText?.getScreenCTM();
    if (ctm) px *= Math.hypot(ctm.a, ctm.b);
    if (!smallest || px < smallest.px) smallest = { px, text: text.slice(0, 40) };
  }
  const overlaps: string[] = [];
  for (let i = 0; i < boxes.length; i++) {
    for (let j = i + 1; j < boxes.length; j++) {
      if (boxes[i]!.node === boxes[j]!.node) continue; // the lines of one text never collide
      const a = boxes[i]!.r,
        b = boxes[j]!.r;
      const w = Math.min(a.right, b.right) - Math.max(a.left, b.left);
      const h = Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top);
      // Glyph boxes include line spacing: a couple of pixels of shared leading is not a collision.
      if (w > 2 && h > Math.min(a.height, b.height) * 0.25) overlaps.push(`"${boxes[i]!.text}" × "${boxes[j]!.text}"`);
    }
  }
  const clipped: string[] = [];
  for (const element of document.querySelectorAll('#figure-stage *')) {
    const own = [...element.childNodes].some((n) => n.nodeType === Node.TEXT_NODE && n.textContent?.trim());
    if (!own || element.closest('[hidden]')) continue;
    const r = element.getBoundingClientRect();
    const style = getComputedStyle(element);
    if (r.width < 1 || style.visibility !== 'visible' || style.display === 'none') continue;
    if (r.left < stage.left - 1 || r.right > stage.right + 1 || r.top < stage.top - 1 || r.bottom > stage.bottom + 1) {
      clipped.push(`"${(element.textContent ?? '').trim().slice(0, 40)}"`);
    }
  }
  const navOutOfView: string[] = [];
  for (const id of ['prev-step', 'next-step']) {
    const button = document.getElementById(id)!;
    const r = button.getBoundingClientRect();
    const inside = r.top >= 0 && r.left >= 0 && r.bottom <= innerHeight && r.right <= innerWidth && r.width > 0;
    const onTop = inside && button.contains(document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2));
    if (!onTop) navOutOfView.push(id);
  }
  const fr = figure.getBoundingClientRect();
  // Characters a line of prose: the paragraphs' width over their text's mean character width.
  let charsPerLine: number | null = null;
  const paragraph = [...document.querySelectorAll<HTMLElement>('#step-text > p')].find(
    (p) => (p.textContent?.length ?? 0) > 120,
  );
  if (paragraph) {
    const style = getComputedStyle(paragraph);
    const context = document.createElement('canvas').getContext('2d')!;
    context.font = `${style.fontWeight} ${style.fontSize} ${style.fontFamily}`;
    const text = paragraph.textContent ?? '';
    const lineWidth = paragraph.clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight);
    charsPerLine = lineWidth / (context.measureText(text).width / text.length);
  }
  return {
    overlaps,
    clipped,
    smallestText: smallest,
    sideways: document.documentElement.scrollWidth - innerWidth,
    navOutOfView,
    figureArea: (fr.width * fr.height) / (innerWidth * innerHeight),
    bounds: window.__tessLab!.mainBounds(),
    playing: document.querySelector('#figure-controls button[aria-label="Pause"]') !== null,
    charsPerLine,
  };
}

async function settle(page: Page, hash: string): Promise<number> {
  const started = Date.now();
  await page.evaluate((h) => (location.hash = h), hash);
  await page.waitForFunction(
    (h) =>
      location.hash.startsWith(h.split('?')[0]!) &&
      window.__tessLab?.ready === true &&
      !document.querySelector('[aria-busy="true"]'),
    hash,
    { timeout: SETTLE_BOUND_MS, polling: 50 },
  );
  const elapsed = Date.now() - started;
  // Two frames so the last state is drawn and the labels are laid out.
  await page.evaluate(
    () => new Promise<void>((done) => requestAnimationFrame(() => requestAnimationFrame(() => done()))),
  );
  return elapsed;
}

function outside(inner: Rect, outer: Rect, slack = 1): boolean {
  return (
    !Number.isFinite(inner.width) ||
    inner.x < outer.x - slack ||
    inner.y < outer.y - slack ||
    inner.x + inner.width > outer.x + outer.width + slack ||
    inner.y + inner.height > outer.y + outer.height + slack
  );
}

describe.skipIf(!chromiumPath)('layout of every step', () => {
  const { openPage } = useBrowserSession(chromiumPath, baseUrl);

  for (const size of SIZES) {
    it(`${size.name} ${size.width}×${size.height}: legible, in view, no overlaps, settled`, async () => {
      const { page, errors } = await openPage('', {
        viewport: { width: size.width, height: size.height },
        hasTouch: size.touch,
        isMobile: size.touch,
      });
      const problems: string[] = [];
      const start = await page.evaluate(() => ({
        page: window.__tessLab!.page,
        sideways: document.documentElement.scrollWidth - innerWidth,
      }));
      expect(start.page).toBe('start');
      if (start.sideways > 0) problems.push(`start page: scrolls sideways by ${start.sideways} px`);
      let slowest = { ms: 0, where: '' };
      for (const lesson of lessons) {
        for (let si = 0; si < lesson.steps.length; si++) {
          const where = `${lesson.slug}/${si + 1}`;
          let ms: number;
          try {
            ms = await settle(page, `#/${where}`);
          } catch {
            problems.push(`${where}: not settled within ${SETTLE_BOUND_MS} ms`);
            continue;
          }
          if (ms > slowest.ms) slowest = { ms, where };
          const report = await page.evaluate(measure);
          for (const pair of report.overlaps) problems.push(`${where}: text overlaps: ${pair}`);
          for (const text of report.clipped) problems.push(`${where}: text cut off by the figure's edge: ${text}`);
          if (report.sideways > 0) problems.push(`${where}: scrolls sideways by ${report.sideways} px`);
          for (const id of report.navOutOfView) problems.push(`${where}: #${id} is not in view`);
          if (report.playing) problems.push(`${where}: opens playing`);
          if (!report.bounds) problems.push(`${where}: the figure does not report mainBounds`);
          for (const b of report.bounds ?? []) {
            if (outside(b.bounds, b.view))
              problems.push(
                `${where}: ${b.name} reaches outside its view: ${JSON.stringify(b.bounds)} in ${JSON.stringify(b.view)}`,
              );
          }
          if (size.width === 1280 && report.smallestText && report.smallestText.px < MIN_FIGURE_TEXT_PX - 0.01) {
            problems.push(
              `${where}: figure text of ${report.smallestText.px.toFixed(1)} px: "${report.smallestText.text}"`,
            );
          }
          if (!size.touch && report.figureArea < 0.5)
            problems.push(`${where}: the figure has ${(report.figureArea * 100).toFixed(0)} % of the window`);
          if (!size.touch && report.charsPerLine !== null && (report.charsPerLine < 55 || report.charsPerLine > 80)) {
            problems.push(`${where}: ${report.charsPerLine.toFixed(0)} characters a line`);
          }
        }
      }
      console.log(`${size.name}: slowest step to settle ${slowest.where}, ${slowest.ms} ms`);
      expect(problems).toEqual([]);
      expect(errors).toEqual([]);
      await page.context().close();
    }, 900_000);
  }

  // Tiling is changed with its menu and the ray tracer's pictures with its controls: no canvas gesture.
  const NO_CANVAS_GESTURE = new Set(['tiling', 'ray-tracing']);
  const firstStepOf = new Map<string, string>();
  for (const lesson of lessons)
    lesson.steps.forEach(
      (step, k) => firstStepOf.has(step.figure) || firstStepOf.set(step.figure, `#/${lesson.slug}/${k + 1}`),
    );

  it('every figure answers a finger on a phone: a touch drag moves a handle or turns the view', async () => {
    const { page, errors } = await openPage('', {
      viewport: { width: 390, height: 844 },
      hasTouch: true,
      isMobile: true,
    });
    const cdp = await page.context().newCDPSession(page);
    const unmoved: string[] = [];
    for (const [figure, hash] of firstStepOf) {
      if (NO_CANVAS_GESTURE.has(figure)) continue;
      await settle(page, hash);
      await page.locator('#figure-stage').scrollIntoViewIfNeeded();
      const starts = await page.evaluate(() => {
        const stage = document.getElementById('figure-stage')!.getBoundingClientRect();
        const handle = document.querySelector<HTMLElement>(
          '.curve-handle[data-point="1"], .point-handle, .surface-point-handle',
        );
        const points: [number, number][] = [];
        if (handle) {
          const r = handle.getBoundingClientRect();
          points.push([r.left + r.width / 2, r.top + r.height / 2]);
        }
        for (const fy of [0.5, 0.8, 0.3]) points.push([stage.left + stage.width * 0.5, stage.top + stage.height * fy]);
        return points;
      });
      let moved = false;
      for (const [x, y] of starts) {
        const before = await page.locator('#figure-stage').screenshot();
        const url = page.url();
        await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y }] });
        for (let k = 1; k <= 8; k++)
          await cdp.send('Input.dispatchTouchEvent', {
            type: 'touchMove',
            touchPoints: [{ x: x + 7 * k, y: y + 5 * k }],
          });
        await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
        await page.waitForFunction(() => !document.querySelector('[aria-busy="true"]'), undefined, {
          timeout: SETTLE_BOUND_MS,
        });
        await page.waitForTimeout(250); // links are written once a drag settles
        if (countChangedPixels(before, await page.locator('#figure-stage').screenshot()) > 300 || page.url() !== url) {
          moved = true;
          break;
        }
      }
      if (!moved) unmoved.push(`${figure} (${hash})`);
    }
    expect(unmoved).toEqual([]);
    expect(errors).toEqual([]);
    await page.context().close();
  }, 600_000);

  it('figure text grows on a projector', async () => {
    const sizes: number[] = [];
    for (const viewport of [
      { width: 1280, height: 800 },
      { width: 1920, height: 1080 },
    ]) {
      const { page } = await openPage(`#/${lessons[1]!.slug}/2`, { viewport });
      sizes.push(
        await page.evaluate(() => parseFloat(getComputedStyle(document.getElementById('figure-controls')!).fontSize)),
      );
      await page.context().close();
    }
    expect(sizes[0]).toBeGreaterThanOrEqual(MIN_FIGURE_TEXT_PX);
    expect(sizes[1]).toBeGreaterThan(sizes[0]! * 1.2);
  });

  it('the text says where a view is as the figure lays it out: right beside it, lower on a phone', async () => {
    const cracks = lessons.findIndex((l) => l.slug === 'cracks');
    const where: Record<string, string> = {};
    for (const [name, viewport] of [
      ['wide', { width: 1280, height: 800 }],
      ['phone', { width: 390, height: 844 }],
    ] as const) {
      const { page, errors } = await openPage(`#/${lessons[cracks]!.slug}/1`, { viewport });
      const text = (await page.locator('#step-text').innerText()).replace(/\s+/g, ' ');
      where[name] =
        /The (\w+) view magnifies the widest one; the black frame on the (\w+) view/.exec(text)?.slice(1).join(' ') ??
        text;
      // The words follow the stage's shape, the same rule by which the figure stacks its views.
      expect(await page.evaluate(() => document.body.classList.contains('figure-stacked'))).toBe(name === 'phone');
      expect(errors).toEqual([]);
      await page.context().close();
    }
    expect(where).toEqual({ wide: 'right left', phone: 'lower upper' });
  });
});
