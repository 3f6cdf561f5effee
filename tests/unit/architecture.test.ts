/** The layers point one way: src/tess (and the CLI on it) never reach for three.js or the DOM. */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

function sourceFiles(dir: string): string[] {
  return readdirSync(dir).flatMap((name) => {
    const path = join(dir, name);
    if (statSync(path).isDirectory()) return sourceFiles(path);
    return name.endsWith('.ts') ? [path] : [];
  });
}

const IMPORT = /(?:import|export)[^'"]*?from\s*['"]([^'"]+)['"]|import\(\s*['"]([^'"]+)['"]\s*\)/g;
const DOM = /\b(document|window|HTMLElement|requestAnimationFrame|navigator)\b\s*[.(]/;

function importsOf(file: string): string[] {
  const text = readFileSync(file, 'utf8');
  return [...text.matchAll(IMPORT)].map((m) => m[1] ?? m[2] ?? '');
}

describe('layering', () => {
  for (const layer of ['src/tess', 'src/cli']) {
    it(`${layer} imports neither three.js, nor the view/figure/app layers, nor the DOM`, () => {
      const offenders: string[] = [];
      for (const file of sourceFiles(layer)) {
        for (const spec of importsOf(file)) {
          if (spec === 'three' || spec.startsWith('three/') || /\/(view|figures|app)\//.test(spec)) offenders.push(`${file} imports ${spec}`);
        }
        const code = readFileSync(file, 'utf8').replace(/\/\*[\s\S]*?\*\/|\/\/.*$/gm, '');
        if (DOM.test(code)) offenders.push(`${file} touches the DOM`);
      }
      expect(offenders).toEqual([]);
    });
  }
  it('src/tess does not import the CLI', () => {
    const offenders = sourceFiles('src/tess').flatMap((f) => importsOf(f).filter((s) => s.includes('/cli/')).map((s) => `${f}: ${s}`));
    expect(offenders).toEqual([]);
  });
  it('the check itself catches an offender', () => {
    expect(DOM.test('const w = window.innerWidth;')).toBe(true);
    expect([...`import { Mesh } from 'three';`.matchAll(IMPORT)][0]?.[1]).toBe('three');
  });
});
