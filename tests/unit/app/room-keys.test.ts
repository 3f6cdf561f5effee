import { describe, expect, it } from 'vitest';
import { readGotoKey, roomCommandForKey, ROOM_KEYS, type GotoState } from '../../../src/app/room-keys.ts';
import { formatElapsed } from '../../../src/app/presenter.ts';
import { fileStem } from '../../../src/app/figure-export.ts';

function key(
  k: string,
  extra: Partial<{ shiftKey: boolean; ctrlKey: boolean; altKey: boolean; metaKey: boolean }> = {},
) {
  return { key: k, shiftKey: false, ctrlKey: false, altKey: false, metaKey: false, defaultPrevented: false, ...extra };
}
const body = { tagName: 'BODY', closest: () => null };
const input = { tagName: 'INPUT', closest: () => null };
const handle = { tagName: 'BUTTON', closest: (s: string) => (s === '[data-owns-keys]' ? {} : null) };

describe('room keys', () => {
  it('map F, B, ., O, T, S and ? to their commands, either case', () => {
    expect(roomCommandForKey(key('f'), body)).toBe('stage');
    expect(roomCommandForKey(key('F', { shiftKey: true }), body)).toBe('stage');
    expect(roomCommandForKey(key('b'), body)).toBe('blank');
    expect(roomCommandForKey(key('.'), body)).toBe('blank');
    expect(roomCommandForKey(key('o'), body)).toBe('overview');
    expect(roomCommandForKey(key('t'), body)).toBe('theme');
    expect(roomCommandForKey(key('s'), body)).toBe('presenter');
    expect(roomCommandForKey(key('?', { shiftKey: true }), body)).toBe('help');
    expect(roomCommandForKey(key('x'), body)).toBeNull();
    expect(roomCommandForKey(key('PageDown'), body)).toBeNull();
  });

  it('never fire from a form control, a figure widget, or with Ctrl/Alt/Meta', () => {
    expect(roomCommandForKey(key('f'), input)).toBeNull();
    expect(roomCommandForKey(key('b'), handle)).toBeNull();
    expect(roomCommandForKey(key('f', { ctrlKey: true }), body)).toBeNull();
    expect(roomCommandForKey(key('t', { metaKey: true }), body)).toBeNull();
  });

  it('G, digits, Enter goes to the step; Esc or another key cancels; digits are bounded', () => {
    let state: GotoState = { reading: false };
    for (const k of ['g', '1', '2']) state = readGotoKey(state, key(k), body).state;
    expect(state).toEqual({ reading: true, digits: '12' });
    expect(readGotoKey(state, key('Enter'), body)).toEqual({ state: { reading: false }, handled: true, step: 12 });
    expect(readGotoKey(state, key('Escape'), body)).toEqual({ state: { reading: false }, handled: true });
    expect(readGotoKey(state, key('PageDown'), body)).toEqual({ state: { reading: false }, handled: false });
    for (const k of ['3', '4', '5', '6']) state = readGotoKey(state, key(k), body).state;
    expect(state).toEqual({ reading: true, digits: '123' });
    expect(readGotoKey({ reading: true, digits: '' }, key('Enter'), body).step).toBeUndefined();
    expect(readGotoKey({ reading: false }, key('g'), input).handled).toBe(false);
  });

  it('the key map lists every command key', () => {
    const listed = ROOM_KEYS.map((k) => k.keys).join(' ');
    for (const k of ['F', 'B', '.', 'O', 'G', 'T', 'S', '?', 'PageDown']) expect(listed).toContain(k);
  });
});

describe('presenter and export helpers', () => {
  it('formats the elapsed time as mm:ss, then h:mm:ss', () => {
    expect(formatElapsed(0)).toBe('00:00');
    expect(formatElapsed(65_400)).toBe('01:05');
    expect(formatElapsed(3_725_000)).toBe('1:02:05');
    expect(formatElapsed(-5)).toBe('00:00');
  });
  it('names files from titles', () => {
    expect(fileStem('From grid to triangles')).toBe('from-grid-to-triangles');
    expect(fileStem('Bézier surfaces: the control mesh!')).toBe('bezier-surfaces-the-control-mesh');
    expect(fileStem('???')).toBe('figure');
  });
});
