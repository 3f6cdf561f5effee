/**
 * Browser-test plumbing: find the system Chromium, serve the production build from a sub-path
 * (as a course website would), launch with the flags that give WebGL2 through SwiftShader, and
 * count the pixels of a screenshot that differ from the background.
 */
import { existsSync, readFileSync, statSync } from 'node:fs';
import { createServer, type Server } from 'node:http';
import { extname, join, normalize, resolve } from 'node:path';
import { chromium, type Browser, type Page } from 'playwright-core';
import { PNG } from 'pngjs';

export const SUB_PATH = '/course/tessellation/';

export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--use-gl=angle',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
];

export const INSTALL_HINT =
  'Browser tests skipped: no Chromium found. Install one with `apt-get install -y chromium`, or set CHROMIUM_PATH.';

export function findChromium(): string | null {
  const candidates = [
    process.env.CHROMIUM_PATH,
    '/usr/bin/chromium',
    '/usr/bin/chromium-browser',
    '/usr/bin/google-chrome',
  ];
  for (const candidate of candidates) if (candidate && existsSync(candidate)) return candidate;
  return null;
}

export async function launchChromium(executablePath: string, extraArgs: string[] = []): Promise<Browser> {
  return chromium.launch({ executablePath, args: [...CHROMIUM_ARGS, ...extraArgs], headless: true });
}

const CONTENT_TYPES: Record<string, string> = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.png': 'image/png',
  '.svg': 'image/svg+xml',
  '.woff': 'font/woff',
  '.woff2': 'font/woff2',
  '.ttf': 'font/ttf',
  '.txt': 'text/plain; charset=utf-8',
};

/** Serves `root` under `prefix` on 127.0.0.1 and a free port; anything outside the prefix is 404. */
export async function startStaticServer(
  root: string,
  prefix = SUB_PATH,
): Promise<{ url: string; close(): Promise<void> }> {
  const base = resolve(root);
  const server: Server = createServer((request, response) => {
    const path = decodeURIComponent((request.url ?? '/').split('?')[0] ?? '/');
    if (!path.startsWith(prefix)) {
      response.writeHead(404).end('not under the sub-path');
      return;
    }
    let file = normalize(join(base, path.slice(prefix.length)));
    if (!file.startsWith(base)) {
      response.writeHead(403).end();
      return;
    }
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!existsSync(file)) {
      response.writeHead(404).end('not found');
      return;
    }
    response.writeHead(200, { 'content-type': CONTENT_TYPES[extname(file)] ?? 'application/octet-stream' });
    response.end(readFileSync(file));
  });
  await new Promise<void>((done) => server.listen(0, '127.0.0.1', done));
  const address = server.address();
  const port = typeof address === 'object' && address ? address.port : 0;
  return {
    url: `http://127.0.0.1:${port}${prefix}`,
    close: () => new Promise<void>((done) => server.close(() => done())),
  };
}

/** Pixels that differ from `background` by more than a small tolerance. */
export function countInkPixels(png: Buffer, background: [number, number, number] = [255, 255, 255]): number {
  const image = PNG.sync.read(png);
  let ink = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    const d =
      Math.abs(image.data[i]! - background[0]) +
      Math.abs(image.data[i + 1]! - background[1]) +
      Math.abs(image.data[i + 2]! - background[2]);
    if (d > 24) ink++;
  }
  return ink;
}

/** Pixels that differ between two same-sized screenshots. */
export function countChangedPixels(a: Buffer, b: Buffer): number {
  const first = PNG.sync.read(a);
  const second = PNG.sync.read(b);
  if (first.width !== second.width || first.height !== second.height) return first.width * first.height;
  let changed = 0;
  for (let i = 0; i < first.data.length; i += 4) {
    const d =
      Math.abs(first.data[i]! - second.data[i]!) +
      Math.abs(first.data[i + 1]! - second.data[i + 1]!) +
      Math.abs(first.data[i + 2]! - second.data[i + 2]!);
    if (d > 24) changed++;
  }
  return changed;
}

/** Waits until the app says the current step's figure is mounted, then for two frames to be drawn. */
export async function waitForFigure(page: Page): Promise<void> {
  await page.waitForFunction(() => window.__tessLab?.ready === true, undefined, { timeout: 20_000 });
  await page.evaluate(
    () => new Promise<void>((done) => requestAnimationFrame(() => requestAnimationFrame(() => setTimeout(done, 30)))),
  );
}

export async function stageShot(page: Page): Promise<Buffer> {
  return page.locator('#figure-stage').screenshot();
}

/** Collects console errors and page errors, for asserting that a walk was clean. */
export function collectErrors(page: Page): string[] {
  const errors: string[] = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(`console: ${message.text()}`);
  });
  page.on('pageerror', (error) => errors.push(`page: ${error.message}`));
  return errors;
}
