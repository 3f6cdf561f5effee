/**
 * The layers point one way: src/tess (and the CLI on it) never reach for three.js or the DOM; the
 * core's topic folders import only the folders below them; view never imports figures or the
 * shell, and figures never import the shell.
 */
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, normalize, relative } from 'node:path';
import { describe, expect, it } from 'vitest';

function sourceFiles(dir: string): string[] {
  return readdirSync(dir).flatMap((name) => {
    const path = join(dir, name);
    if (statSync(path).isDirectory()) return sourceFiles(path);
    return name.endsWith('.ts') ? [path] : [];
  });
}

const IMPORT =
  /(?:import|export)[^'"]*?from\s*['"]([^'"]+)['"]|import\(\s*['"]([^'"]+)['"]\s*\)|^\s*import\s*['"]([^'"]+)['"]/gm;
const DOM = /\b(document|window|HTMLElement|requestAnimationFrame|navigator)\b\s*[.(]/;

function importsOf(file: string): string[] {
  const text = readFileSync(file, 'utf8');
  return [...text.matchAll(IMPORT)].map((m) => m[1] ?? m[2] ?? m[3] ?? '');
}

/** What each topic folder of src/tess may import besides itself: core <- curves; core <- patches <- displacement <- surfaces <- raytrace. */
const TESS_FOLDER_DEPENDENCIES: Readonly<Record<string, readonly string[]>> = {
  core: [],
  curves: ['core'],
  patches: ['core'],
  displacement: ['core', 'patches'],
  surfaces: ['core', 'patches', 'displacement'],
  raytrace: ['core', 'patches', 'displacement', 'surfaces'],
};

/** Repository-relative paths of the files a file imports by relative path. */
function resolvedImports(file: string): string[] {
  return importsOf(file)
    .filter((spec) => spec.startsWith('.'))
    .map((spec) => relative('.', normalize(join(dirname(file), spec.replace(/\?raw$/, '')))));
}

function tessFolder(path: string): string | undefined {
  return /^src\/tess\/([^/]+)\//.exec(path)?.[1];
}

function folderRuleBreak(file: string, target: string): boolean {
  const from = tessFolder(file);
  const to = tessFolder(target);
  if (!from || !to || from === to) return false;
  return !(TESS_FOLDER_DEPENDENCIES[from] ?? []).includes(to);
}

function folderOrderOffenders(files: string[]): string[] {
  const offenders: string[] = [];
  for (const file of files) {
    const folder = tessFolder(file);
    if (!folder || !(folder in TESS_FOLDER_DEPENDENCIES)) {
      offenders.push(`${file} is not in a topic folder (${Object.keys(TESS_FOLDER_DEPENDENCIES).join(', ')})`);
      continue;
    }
    for (const target of resolvedImports(file))
      if (folderRuleBreak(file, target)) offenders.push(`${file} imports ${target}`);
  }
  return offenders;
}

describe('layering', () => {
  for (const layer of ['src/tess', 'src/cli']) {
    it(`${layer} imports neither three.js, nor the view/figure/app layers, nor the DOM`, () => {
      const offenders: string[] = [];
      for (const file of sourceFiles(layer)) {
        for (const spec of importsOf(file)) {
          if (spec === 'three' || spec.startsWith('three/') || /\/(view|figures|app)\//.test(spec))
            offenders.push(`${file} imports ${spec}`);
        }
        const code = readFileSync(file, 'utf8').replace(/\/\*[\s\S]*?\*\/|\/\/.*$/gm, '');
        if (DOM.test(code)) offenders.push(`${file} touches the DOM`);
      }
      expect(offenders).toEqual([]);
    });
  }
  it('src/tess does not import the CLI', () => {
    const offenders = sourceFiles('src/tess').flatMap((f) =>
      importsOf(f)
        .filter((s) => s.includes('/cli/'))
        .map((s) => `${f}: ${s}`),
    );
    expect(offenders).toEqual([]);
  });
  it('the topic folders of src/tess import only the folders below them', () => {
    expect(folderOrderOffenders(sourceFiles('src/tess'))).toEqual([]);
  });
  it('src/view imports neither figures nor the shell, and figures never import the shell', () => {
    const offenders: string[] = [];
    for (const [layer, banned] of [
      ['src/view', ['src/figures', 'src/app']],
      ['src/figures', ['src/app']],
    ] as const) {
      for (const file of sourceFiles(layer)) {
        for (const target of resolvedImports(file)) {
          if (banned.some((b) => target.startsWith(`${b}/`))) offenders.push(`${file} imports ${target}`);
        }
      }
    }
    expect(offenders).toEqual([]);
  });
  it('the folder-order check catches an import that runs back up', () => {
    expect(folderRuleBreak('src/tess/patches/x.ts', 'src/tess/surfaces/y.ts')).toBe(true);
    expect(folderRuleBreak('src/tess/curves/x.ts', 'src/tess/patches/y.ts')).toBe(true);
    expect(folderRuleBreak('src/tess/raytrace/x.ts', 'src/tess/surfaces/y.ts')).toBe(false);
    expect(folderRuleBreak('src/tess/core/x.ts', 'src/tess/core/y.ts')).toBe(false);
  });
  it('the check itself catches an offender', () => {
    expect(DOM.test('const w = window.innerWidth;')).toBe(true);
    expect([...`import { Mesh } from 'three';`.matchAll(IMPORT)][0]?.[1]).toBe('three');
  });
});
