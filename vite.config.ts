import { defineConfig } from 'vitest/config';
import { VitePWA } from 'vite-plugin-pwa';
import { lessonsPlugin } from './src/build/vite-plugin-lessons.ts';

export default defineConfig({
  // Relative asset paths, so dist/ works from any sub-path a course website hosts it under.
  base: './',
  plugins: [
    lessonsPlugin({ dir: 'lessons' }),
    // Offline after one visit (a lecture hall's Wi-Fi fails): Workbox precaches the whole build.
    // 'prompt': a newer deployment waits until the user chooses to reload, never mid-lesson.
    VitePWA({
      registerType: 'prompt',
      injectRegister: false,
      manifest: false,
      workbox: {
        // Every lesson, figure chunk, worker, style, height map and KaTeX font (woff2: every
        // browser with service workers reads it, so the older formats would only cost space).
        globPatterns: ['**/*.{html,js,css,woff2,png,json}'],
        globIgnores: ['readme/**'],
        maximumFileSizeToCacheInBytes: 4 * 1024 * 1024,
        navigateFallback: 'index.html',
        cleanupOutdatedCaches: true,
      },
    }),
  ],
  build: {
    target: 'es2022',
    chunkSizeWarningLimit: 900,
  },
  worker: { format: 'es' },
  test: {
    // `slow`: heavy teapot cases; `npm run test:unit` leaves them out, `npm test` runs them.
    tags: [{ name: 'slow', description: 'Heavy whole-teapot cases (seconds each).', timeout: 120_000 }],
    projects: [
      {
        extends: true,
        test: {
          name: 'unit',
          include: ['tests/unit/**/*.test.ts'],
          environment: 'node',
          // A few tests spawn the CLI (node + tsx); on a loaded 2-core machine that takes seconds.
          testTimeout: 30_000,
        },
      },
      {
        extends: true,
        test: {
          name: 'e2e',
          include: ['tests/e2e/**/*.test.ts'],
          environment: 'node',
          globalSetup: ['tests/e2e/global-setup.ts'],
          // One Chromium at a time: this machine has two cores.
          fileParallelism: false,
          testTimeout: 60_000,
          hookTimeout: 180_000,
        },
      },
    ],
  },
});
