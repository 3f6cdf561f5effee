/**
 * `npm run bench`: every benchmark module prints its own side-by-side table. Figures are printed
 * as ratios against a reference measured in the same run; nothing here is asserted.
 */
import { existsSync } from 'node:fs';

const modules = ['./curves.ts', './surfaces.ts', './displacement.ts', './bvh.ts', './ray-tracing.ts'];
for (const path of modules) {
  if (!existsSync(new URL(path, import.meta.url))) continue;
  const module = (await import(path)) as { default: () => Promise<void> };
  await module.default();
}
