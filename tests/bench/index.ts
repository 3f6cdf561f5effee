/**
 * `npm run bench [-- name…]`: every benchmark module (or only those named, e.g. `bvh ray-tracing`)
 * prints its own side-by-side table. Figures are printed as ratios against a reference measured in
 * the same run; nothing here is asserted.
 */
import { existsSync } from 'node:fs';

const modules = ['./curves.ts', './surfaces.ts', './displacement.ts', './bvh.ts', './ray-tracing.ts'];
const names = process.argv.slice(2);
const unknown = names.filter((name) => !modules.includes(`./${name}.ts`));
if (unknown.length > 0) {
  console.error(`unknown bench ${unknown.join(', ')}; known: ${modules.map((m) => m.slice(2, -3)).join(', ')}`);
  process.exit(2);
}
for (const path of modules) {
  if (names.length > 0 && !names.includes(path.slice(2, -3))) continue;
  if (!existsSync(new URL(path, import.meta.url))) continue;
  const module = (await import(path)) as { default: () => Promise<void> };
  await module.default();
}
