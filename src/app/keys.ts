/**
 * Which keys turn the page. Presentation clickers send PageDown/PageUp (some send arrows), so all
 * of these navigate; keys typed into a form control, or already handled by a figure, never do.
 */
export type NavigationAction = 'next' | 'previous' | 'first' | 'last';

export interface KeyLike {
  key: string;
  shiftKey: boolean;
  ctrlKey: boolean;
  altKey: boolean;
  metaKey: boolean;
  defaultPrevented: boolean;
}

/** Tags whose keystrokes belong to the control, not to navigation. */
const TYPING_TAGS = new Set(['INPUT', 'TEXTAREA', 'SELECT', 'OPTION']);
/** Space and Enter press these; arrows do not. */
const PRESSABLE_TAGS = new Set(['BUTTON', 'A', 'SUMMARY']);

export interface TargetLike {
  tagName: string;
  isContentEditable?: boolean;
  closest?(selector: string): unknown;
}

/** True when the key belongs to what has focus (a form control, a figure's widget), not to the shell. */
export function keyBelongsToTarget(event: KeyLike, target: TargetLike | null): boolean {
  if (event.defaultPrevented || event.ctrlKey || event.altKey || event.metaKey) return true;
  if (!target) return false;
  if (TYPING_TAGS.has(target.tagName) || target.isContentEditable) return true;
  // A figure's own keyboard widget (a draggable point, a scrubber) keeps its keys.
  if (target.closest?.('[data-owns-keys]')) return true;
  return (event.key === ' ' || event.key === 'Enter') && PRESSABLE_TAGS.has(target.tagName);
}

export function navigationForKey(event: KeyLike, target: TargetLike | null): NavigationAction | null {
  if (keyBelongsToTarget(event, target)) return null;
  switch (event.key) {
    case 'ArrowRight':
    case 'PageDown':
      return 'next';
    case 'ArrowLeft':
    case 'PageUp':
      return 'previous';
    case ' ':
      return event.shiftKey ? 'previous' : 'next';
    case 'Home':
      return 'first';
    case 'End':
      return 'last';
    default:
      return null;
  }
}
