/**
 * Builds the production site once and serves it from a sub-path for every browser test file.
 * No browser on the machine: one line says how to get one and the browser tests skip; under
 * CI=true a missing browser is a failure, so CI can never pass without running them.
 */
import { rmSync } from 'node:fs';
import { build } from 'vite';
import type { TestProject } from 'vitest/node';
import { findChromium, INSTALL_HINT, startStaticServer } from './support.ts';

declare module 'vitest' {
  export interface ProvidedContext {
    chromiumPath: string;
    baseUrl: string;
  }
}

export default async function setup(project: TestProject): Promise<(() => Promise<void>) | undefined> {
  const chromiumPath = findChromium();
  if (!chromiumPath) {
    if (process.env.CI === 'true')
      throw new Error(`CI=true but ${INSTALL_HINT.replace('Browser tests skipped: ', '')}`);
    console.log(INSTALL_HINT);
    project.provide('chromiumPath', '');
    project.provide('baseUrl', '');
    return undefined;
  }
  // A folder per run: two runs at once (or a screenshot run) must not rebuild under each other.
  const outDir = `test-output/e2e-dist-${process.pid}`;
  await build({ configFile: 'vite.config.ts', logLevel: 'warn', build: { outDir, emptyOutDir: true } });
  const server = await startStaticServer(outDir);
  project.provide('chromiumPath', chromiumPath);
  project.provide('baseUrl', server.url);
  return async () => {
    await server.close();
    rmSync(outDir, { recursive: true, force: true });
  };
}
