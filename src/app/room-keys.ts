/**
 * Keys for presenting to a room, after the presentation tools instructors know (reveal.js,
 * remark): F stage mode, B or . blank, O overview, G <number> Enter go to a step, T projector
 * theme, S presenter window, ? the key map. Pure, so the rules are unit-tested in Node; the
 * same "keys typed into a control are the control's" rule as page turning applies.
 */
import { keyBelongsToTarget, type KeyLike, type TargetLike } from './keys.ts';

export type RoomCommand = 'stage' | 'blank' | 'overview' | 'theme' | 'presenter' | 'help';

/** The key map, in the order the ? dialog and the README list it. */
export const ROOM_KEYS: readonly { keys: string; does: string }[] = [
  { keys: '→ PageDown Space', does: 'next step' },
  { keys: '← PageUp Shift+Space', does: 'previous step' },
  { keys: 'Home / End', does: 'first / last step of the lesson' },
  { keys: 'F', does: 'stage mode: the figure fills the screen (Esc leaves)' },
  { keys: 'B or .', does: 'blank the screen to black (again to come back)' },
  { keys: 'O', does: 'overview of the steps, to jump to one' },
  { keys: 'G, a number, Enter', does: 'go to that step of the lesson' },
  { keys: 'T', does: 'projector theme on or off' },
  { keys: 'S', does: 'open the presenter window' },
  { keys: '?', does: 'this key map' },
];

const COMMANDS: Readonly<Record<string, RoomCommand>> = {
  f: 'stage',
  b: 'blank',
  '.': 'blank',
  o: 'overview',
  t: 'theme',
  s: 'presenter',
  '?': 'help',
};

export function roomCommandForKey(event: KeyLike, target: TargetLike | null): RoomCommand | null {
  if (keyBelongsToTarget(event, target)) return null;
  return COMMANDS[event.key.length === 1 ? event.key.toLowerCase() : ''] ?? null;
}

/** G, digits, Enter. Anything else cancels; a bounded number of digits, so typing cannot grow it. */
export type GotoState = { reading: false } | { reading: true; digits: string };
export type GotoResult = { state: GotoState; handled: boolean; step?: number };

const MAX_GOTO_DIGITS = 3;

export function readGotoKey(state: GotoState, event: KeyLike, target: TargetLike | null): GotoResult {
  if (!state.reading) {
    if (keyBelongsToTarget(event, target) || event.key.toLowerCase() !== 'g') return { state, handled: false };
    return { state: { reading: true, digits: '' }, handled: true };
  }
  if (/^[0-9]$/.test(event.key)) {
    const digits = (state.digits + event.key).slice(0, MAX_GOTO_DIGITS);
    return { state: { reading: true, digits }, handled: true };
  }
  if (event.key === 'Backspace') return { state: { reading: true, digits: state.digits.slice(0, -1) }, handled: true };
  if (event.key === 'Enter' && state.digits !== '') {
    return { state: { reading: false }, handled: true, step: Number(state.digits) };
  }
  // Esc, Enter with no number, or any other key: give up quietly; Esc is swallowed, the rest pass on.
  return { state: { reading: false }, handled: event.key === 'Escape' || event.key === 'Enter' };
}
