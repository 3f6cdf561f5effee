import { describe, expect, it } from 'vitest';
import { createProgressStore, parseProgress, PROGRESS_KEY } from '../../../src/app/progress.ts';

/** A Storage in memory; `failWrites` makes setItem throw as a full or blocked storage does. */
function memoryStorage(failWrites = false): Storage & { data: Map<string, string> } {
  const data = new Map<string, string>();
  return {
    data,
    get length() {
      return data.size;
    },
    clear: () => data.clear(),
    getItem: (key) => data.get(key) ?? null,
    key: (i) => [...data.keys()][i] ?? null,
    removeItem: (key) => void data.delete(key),
    setItem: (key, value) => {
      if (failWrites) throw new DOMException('quota', 'QuotaExceededError');
      data.set(key, value);
    },
  };
}

describe('progress', () => {
  it('keeps visits, first answers and met challenges across stores on the same storage', () => {
    const storage = memoryStorage();
    const a = createProgressStore(storage);
    a.visit('curves/0', '#/curves/1');
    a.answer('curves/0/0', false);
    a.answer('curves/0/0', true);
    a.meet('curves/4/0', '#/curves/5?tolerance=0.2', '3 segments');
    const b = createProgressStore(storage);
    expect(b.persistent).toBe(true);
    expect(b.state.visited).toEqual(['curves/0']);
    expect(b.state.checks['curves/0/0']).toEqual({ firstTry: false, solved: true });
    expect(b.state.challenges['curves/4/0']).toEqual({ link: '#/curves/5?tolerance=0.2', measured: '3 segments' });
    expect(b.state.last).toBe('#/curves/1');
    b.reset();
    expect(storage.getItem(PROGRESS_KEY)).toBeNull();
    expect(createProgressStore(storage).state.visited).toEqual([]);
  });
  it('a full or blocked storage never throws; progress lasts in memory', () => {
    const full = createProgressStore(memoryStorage(true));
    expect(() => full.visit('a/0', '#/a/1')).not.toThrow();
    expect(full.persistent).toBe(false);
    expect(full.state.visited).toEqual(['a/0']);
    const blocked = {
      getItem: () => {
        throw new DOMException('denied', 'SecurityError');
      },
    } as unknown as Storage;
    const store = createProgressStore(blocked);
    expect(store.persistent).toBe(false);
    expect(() => store.answer('a/0/0', true)).not.toThrow();
    const none = createProgressStore(null);
    expect(() => none.reset()).not.toThrow();
  });
  it('ignores anything it did not write: bad JSON, wrong types, foreign links', () => {
    expect(parseProgress('{')).toEqual({ visited: [], checks: {}, challenges: {}, last: null });
    const parsed = parseProgress(
      JSON.stringify({
        visited: ['a/0', 3],
        checks: { x: { firstTry: 'yes' }, y: { firstTry: true, solved: true } },
        challenges: { c: { link: 'https://evil', measured: '' } },
        last: 'javascript:1',
      }),
    );
    expect(parsed).toEqual({
      visited: ['a/0'],
      checks: { y: { firstTry: true, solved: true } },
      challenges: {},
      last: null,
    });
  });
});
