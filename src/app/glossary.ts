/**
 * The course's terms, each defined once (our own words), and the linking of a term's first use in
 * each lesson to its definition: a link to the glossary page with the definition as its
 * description (aria-describedby), shown on hover and on keyboard focus.
 */

export interface GlossaryTerm {
  id: string;
  term: string;
  /** Matches the term in prose (whole words, any case, simple plurals). */
  pattern: RegExp;
  definition: string;
}

function term(id: string, name: string, words: string, definition: string): GlossaryTerm {
  return { id, term: name, pattern: new RegExp(`\\b(${words})\\b`, 'i'), definition };
}

export const GLOSSARY: readonly GlossaryTerm[] = [
  term(
    'tessellation',
    'tessellation',
    'tessellations?',
    'Covering a shape with simple pieces, here triangles or line segments, that leave no gaps and do not overlap.',
  ),
  term(
    'parametric-surface',
    'parametric surface',
    'parametric surfaces?',
    'A surface given as a function x = f(s, t) of two numbers: every (s, t) in the unit square names one point.',
  ),
  term(
    'chord',
    'chord',
    'chords?',
    'The straight segment between the two end points of a piece of curve; it stands in for that piece.',
  ),
  term(
    'tolerance',
    'tolerance',
    'tolerances?',
    'The largest distance allowed between the true curve or surface and the straight pieces that replace it, in world units or pixels.',
  ),
  term(
    'span',
    'span',
    'spans?',
    'A piece [t0, t1] of a curve’s parameter range that the recursion looks at, keeps or splits.',
  ),
  term(
    'subdivision-rule',
    'subdivision rule',
    'subdivision rules?',
    'A test that decides whether a span or rectangle is flat enough to keep or must be split.',
  ),
  term(
    'patch',
    'patch',
    'patch|patches',
    'One piece of a surface over its own (s, t) square; a bicubic Bézier patch is shaped by 16 control points.',
  ),
  term(
    'control-net',
    'control net',
    'control (?:net|mesh|meshes|nets)',
    'The grid of a patch’s control points joined row by row and column by column; the surface follows it without passing through its inner points.',
  ),
  term(
    'convex-hull',
    'convex hull',
    'convex hulls?',
    'The smallest convex shape holding a set of points; a Bézier curve or patch never leaves the hull of its control points.',
  ),
  term(
    'normal',
    'normal',
    'normals?',
    'The unit vector square to the surface at a point, the cross product of its two tangents, used for shading.',
  ),
  term(
    'pole',
    'pole',
    'poles?',
    'A point where one edge of a patch collapses, so a tangent vanishes there and the normal needs another rule.',
  ),
  term(
    'uniform',
    'uniform tessellation',
    'uniform tessellation',
    'Cutting every patch into the same n × n grid of cells, two triangles each, however curved it is.',
  ),
  term(
    'adaptive',
    'adaptive tessellation',
    'adaptive tessellation',
    'Splitting each rectangle of the (s, t) square only where a test says the surface strays too far from its triangles.',
  ),
  term(
    'subpatch',
    'subpatch',
    'subpatch|subpatches',
    'A rectangle of a patch’s (s, t) square cut out to about a given size on screen, then diced.',
  ),
  term(
    'dice-rate',
    'dice rate',
    'dice rates?',
    'K: how many cells a subpatch is cut into along each side, K × K cells of two triangles.',
  ),
  term(
    'crack',
    'crack',
    'cracks?',
    'A hole in a mesh where two neighbouring pieces cut their shared edge at different points.',
  ),
  term(
    't-junction',
    'T-junction',
    'T-junctions?',
    'A vertex of one piece lying on an edge of its neighbour that does not use it; the usual source of cracks.',
  ),
  term(
    'displacement',
    'displacement mapping',
    'displacement mapping',
    'Moving each surface point along its normal by a height read from an image, to add detail the patch does not have.',
  ),
  term(
    'mipmap',
    'min/max mipmap',
    'min/max mipmaps?|mipmaps?',
    'A pyramid of a height map where each texel holds the lowest and highest height below it, so a rectangle’s height range is read in a few lookups.',
  ),
  term(
    'bvh',
    'BVH',
    'BVH|bounding volume hierarchy',
    'A bounding volume hierarchy: a tree of boxes around groups of triangles or patches, so a ray tests a few boxes instead of everything.',
  ),
];

function prose(html: string): string {
  return html.replace(/<span class="katex[\s\S]*?<\/span>\s*<\/span>/g, ' ').replace(/<[^>]+>/g, ' ');
}

/**
 * For one lesson (the HTML of its steps, in order), the step where each term is first used:
 * terms[step] = term ids whose first use in the lesson is in that step.
 */
export function firstUsesInLesson(stepHtml: readonly string[]): string[][] {
  const seen = new Set<string>();
  return stepHtml.map((html) => {
    const text = prose(html);
    const here: string[] = [];
    for (const entry of GLOSSARY) {
      if (!seen.has(entry.id) && entry.pattern.test(text)) {
        seen.add(entry.id);
        here.push(entry.id);
      }
    }
    return here;
  });
}

let tipCounter = 0;

/** Wraps the first prose occurrence of each term in `ids` (outside math, code, links and headings). */
export function linkTerms(root: HTMLElement, ids: readonly string[]): void {
  for (const id of ids) {
    const entry = GLOSSARY.find((g) => g.id === id);
    if (!entry) continue;
    const walker = document.createTreeWalker(root, NodeFilter.SHOW_TEXT, {
      acceptNode: (node) =>
        node.parentElement?.closest('.katex, code, a, h1, h2, h3, .term-wrap, .check, .challenge')
          ? NodeFilter.FILTER_REJECT
          : NodeFilter.FILTER_ACCEPT,
    });
    for (let node = walker.nextNode() as Text | null; node; node = walker.nextNode() as Text | null) {
      const match = entry.pattern.exec(node.data);
      if (!match) continue;
      const after = node.splitText(match.index);
      after.splitText(match[0].length);
      const wrap = document.createElement('span');
      wrap.className = 'term-wrap';
      const link = document.createElement('a');
      link.className = 'term';
      link.href = `#/glossary?term=${entry.id}`;
      link.textContent = after.data;
      const tip = document.createElement('span');
      tip.className = 'term-tip';
      tip.setAttribute('role', 'tooltip');
      tip.id = `term-tip-${++tipCounter}`;
      tip.textContent = entry.definition;
      link.setAttribute('aria-describedby', tip.id);
      wrap.append(link, tip);
      after.replaceWith(wrap);
      break;
    }
  }
}

/** The glossary page: every term once, in course order. */
export function renderGlossary(container: HTMLElement): void {
  const heading = document.createElement('h2');
  heading.textContent = 'Glossary';
  const list = document.createElement('dl');
  list.className = 'glossary';
  for (const entry of GLOSSARY) {
    const dt = document.createElement('dt');
    dt.id = `term-${entry.id}`;
    dt.tabIndex = -1;
    dt.textContent = entry.term;
    const dd = document.createElement('dd');
    dd.textContent = entry.definition;
    list.append(dt, dd);
  }
  container.replaceChildren(heading, list);
}
