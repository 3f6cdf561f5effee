import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { defaultParams, formatParams, parseParams, type ParamSchema } from '../../../src/figures/params.ts';
import { formatCamera, formatRoute, parseCamera, parseRoute, MAX_HASH_LENGTH } from '../../../src/app/route.ts';
import { navigationForKey } from '../../../src/app/keys.ts';

const schema: ParamSchema = {
  n: { type: 'int', default: 4, min: 1, max: 48, label: 'n' },
  x: { type: 'number', default: 0.5, min: 0, max: 1, label: 'x' },
  on: { type: 'bool', default: false, label: 'on' },
  mode: { type: 'enum', default: 'a', values: ['a', 'b', 'c'], label: 'mode' },
  pts: { type: 'numbers', default: [0, 0, 1, 1], minLength: 4, maxLength: 8, min: -5, max: 5, label: 'pts' },
};
const lessons = [
  { slug: 'intro', stepCount: 3 },
  { slug: 'parametric-surfaces', stepCount: 5 },
];

describe('figure parameters', () => {
  it('parse and format round-trip for any valid values', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 1, max: 48 }),
        fc.double({ min: 0, max: 1, noNaN: true }).map((v) => Number(v.toPrecision(6))),
        fc.boolean(),
        fc.constantFrom('a', 'b', 'c'),
        fc.array(
          fc.integer({ min: -500, max: 500 }).map((v) => v / 100),
          { minLength: 4, maxLength: 8 },
        ),
        (n, x, on, mode, pts) => {
          const values = { n, x, on, mode, pts };
          const pairs = formatParams(schema, values);
          const parsed = parseParams(schema, pairs);
          expect(parsed.problems).toEqual([]);
          expect(parsed.values).toEqual(values);
        },
      ),
      { seed: 20261213, numRuns: 300 },
    );
  });

  it('clamps, rounds and rejects with a message that says the rule', () => {
    const { values, problems } = parseParams(schema, [
      ['n', '1e9'],
      ['x', 'NaN'],
      ['on', 'maybe'],
      ['mode', 'z'],
      ['pts', '1,2,3'],
      ['__proto__', '{"polluted":1}'],
      ['constructor', 'x'],
    ]);
    expect(values).toEqual(defaultParams({ ...schema, n: { ...schema.n!, default: 48 } as never }));
    expect(problems).toEqual([
      'n: must be from 1 to 48, clamped to 48',
      'x: "NaN" is not a number, using 0.5',
      'on: "maybe" is not on/off, using off',
      'mode: "z" is not one of a, b, c; using a',
      'pts: needs 4 to 8 numbers, got 3; using the default',
      'unknown parameter "__proto__"',
      'unknown parameter "constructor"',
    ]);
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    expect(parseParams(schema, [['n', '2.5']]).problems).toEqual(['n: must be a whole number, rounded to 3']);
    expect(parseParams(schema, [['x', 'Infinity']]).problems[0]).toMatch(/not a number/);
    expect(parseParams(schema, [['x', '0x10']]).problems[0]).toMatch(/not a number/);
  });

  it('regression: an empty numbers list round-trips (it used to read back as one bad number)', () => {
    const listSchema: ParamSchema = {
      points: { type: 'numbers', default: [1, 2], minLength: 0, maxLength: 4, min: -9, max: 9, label: 'points' },
    };
    const pairs = formatParams(listSchema, { points: [] });
    expect(pairs).toEqual([['points', '']]);
    expect(parseParams(listSchema, pairs)).toEqual({ values: { points: [] }, problems: [] });
  });

  it('formats only what differs from the base', () => {
    expect(formatParams(schema, { ...defaultParams(schema), n: 9 })).toEqual([['n', '9']]);
    expect(formatParams(schema, defaultParams(schema))).toEqual([]);
  });
});

describe('routes', () => {
  it('format and parse round-trip for every step and any query', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 0, max: 1 }),
        fc.integer({ min: 0, max: 4 }),
        fc.array(fc.tuple(fc.string({ minLength: 1, maxLength: 8 }), fc.string({ maxLength: 12 })), { maxLength: 5 }),
        (li, si, query) => {
          const stepIndex = Math.min(si, lessons[li]!.stepCount - 1);
          const route = parseRoute(formatRoute(lessons[li]!.slug, stepIndex, query), lessons);
          expect(route).toEqual({ lessonIndex: li, stepIndex, query });
        },
      ),
      { seed: 7, numRuns: 300 },
    );
  });

  it('an empty hash is the course start page, with no notice', () => {
    for (const hash of ['', '#', '#/'])
      expect(parseRoute(hash, lessons)).toEqual({ lessonIndex: 0, stepIndex: 0, query: [], start: true });
    expect(parseRoute('#/parametric-surfaces', lessons)).toEqual({ lessonIndex: 1, stepIndex: 0, query: [] });
    expect(parseRoute('#/parametric-surfaces/', lessons)).toEqual({ lessonIndex: 1, stepIndex: 0, query: [] });
  });

  const hostile: [string, RegExp][] = [
    ['#/nope/1', /no lesson called "nope"/],
    ['#/parametric-surfaces/6', /steps 1 to 5, not 6/],
    ['#/parametric-surfaces/0', /steps 1 to 5, not 0/],
    ['#/parametric-surfaces/two', /not a step number/],
    ['#/parametric-surfaces/1e3', /not a step number/],
    ['#/%E0%A4%A/1', /no lesson called/],
    ['#/<script>/1', /no lesson called "<script>"/],
    ['#//////', /not a step address/],
    ['#nohash', /not a step address/],
    [`#/${'a'.repeat(MAX_HASH_LENGTH)}`, /too long/],
    [`#/intro/1?${'a=1&'.repeat(40)}`, /too many parameters/],
  ];
  for (const [hash, message] of hostile) {
    it(`rejects ${hash.slice(0, 32)} safely with a notice`, () => {
      const route = parseRoute(hash, lessons);
      expect(route.notice).toMatch(message);
      expect(route.lessonIndex).toBeGreaterThanOrEqual(0);
      expect(route.stepIndex).toBe(0);
    });
  }

  it('keeps a valid step when only its query is malformed', () => {
    expect(parseRoute('#/parametric-surfaces/2?x=%ZZ', lessons)).toEqual({
      lessonIndex: 1,
      stepIndex: 1,
      query: [],
      notice: 'Figure settings ignored: the link has a malformed %-escape.',
    });
  });

  it('never throws on arbitrary input', () => {
    fc.assert(
      fc.property(fc.string({ maxLength: 3000 }), (text) => {
        const route = parseRoute(`#${text}`, lessons);
        expect(route.lessonIndex).toBeLessThan(lessons.length);
        expect(route.stepIndex).toBeLessThan(lessons[route.lessonIndex]!.stepCount);
      }),
      { seed: 11, numRuns: 500 },
    );
  });
});

describe('navigation keys', () => {
  const key = (k: string, extra: Partial<{ shiftKey: boolean; ctrlKey: boolean; defaultPrevented: boolean }> = {}) => ({
    key: k,
    shiftKey: false,
    ctrlKey: false,
    altKey: false,
    metaKey: false,
    defaultPrevented: false,
    ...extra,
  });
  const body = { tagName: 'BODY', closest: () => null };
  it('clicker and keyboard keys navigate', () => {
    expect(navigationForKey(key('PageDown'), body)).toBe('next');
    expect(navigationForKey(key('PageUp'), body)).toBe('previous');
    expect(navigationForKey(key('ArrowRight'), body)).toBe('next');
    expect(navigationForKey(key('ArrowLeft'), body)).toBe('previous');
    expect(navigationForKey(key(' '), body)).toBe('next');
    expect(navigationForKey(key(' ', { shiftKey: true }), body)).toBe('previous');
    expect(navigationForKey(key('Home'), body)).toBe('first');
    expect(navigationForKey(key('End'), body)).toBe('last');
    expect(navigationForKey(key('a'), body)).toBeNull();
  });
  it('form controls, figure widgets, handled keys and shortcuts never navigate', () => {
    for (const tagName of ['INPUT', 'TEXTAREA', 'SELECT'])
      expect(navigationForKey(key('ArrowRight'), { tagName })).toBeNull();
    expect(navigationForKey(key(' '), { tagName: 'BUTTON' })).toBeNull();
    expect(navigationForKey(key('ArrowRight'), { tagName: 'BUTTON', closest: () => ({}) })).toBeNull();
    expect(navigationForKey(key('ArrowRight'), { tagName: 'DIV', isContentEditable: true })).toBeNull();
    expect(navigationForKey(key('ArrowRight', { defaultPrevented: true }), body)).toBeNull();
    expect(navigationForKey(key('ArrowRight', { ctrlKey: true }), body)).toBeNull();
  });
});

describe('the camera in a link (cam=)', () => {
  it('round-trips through the link form to within 6 significant digits', () => {
    const values = [0.411744139545, 1.69379784286, -3.51643893699, 0, -0.0133210718, 0.25, 1.5];
    const parsed = parseCamera(formatCamera(values));
    expect('values' in parsed).toBe(true);
    if (!('values' in parsed)) return;
    parsed.values.forEach((v, i) => expect(v).toBeCloseTo(values[i]!, 5));
  });

  it.each([
    ['1,2,3', /takes 7 numbers/],
    ['1,2,3,4,5,6,7,8', /takes 7 numbers/],
    ['1,2,3,0,0,0,NaN', /plain number/],
    ['1,2,3,0,0,0,Infinity', /plain number/],
    ['1e9,2,3,0,0,0,1', /within ±1e\+6/],
    ['0x10,2,3,0,0,0,1', /plain number/],
    ['1,2,3,0,0,0,0', /zoom must be from 0.01 to 100/],
    ['1,2,3,1,2,3,1', /must not sit on the point/],
    [`${'9'.repeat(300)},1,1,1,1,1,1`, /takes 7 numbers/],
  ])('refuses %s with a message naming the rule', (text, message) => {
    const parsed = parseCamera(text);
    expect('problem' in parsed && parsed.problem).toMatch(message);
    expect('problem' in parsed && parsed.problem).toMatch(/^The camera in the link was ignored: /);
  });
});
