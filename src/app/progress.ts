/**
 * The student's progress, kept in this browser only (localStorage; nothing is ever sent): steps
 * visited, checks answered (and whether the first answer was right), challenges met with the link
 * to the state that met them, and the last step seen, for "continue where you left off".
 *
 * Storage may be missing, blocked (private modes throw on access) or full: every access is
 * guarded, the state lives in memory first, and a failed write only means nothing is kept.
 */

export interface CheckRecord {
  /** The first answer was right. */
  firstTry: boolean;
  /** The check was answered right at some point. */
  solved: boolean;
}

export interface ChallengeRecord {
  /** The link (hash) of the state that met it. */
  link: string;
  measured: string;
}

export interface ProgressState {
  /** "slug/stepIndex" of every step seen. */
  visited: string[];
  checks: Record<string, CheckRecord>;
  challenges: Record<string, ChallengeRecord>;
  /** The hash of the last step shown. */
  last: string | null;
}

export const PROGRESS_KEY = 'tessellation-lab.progress.v1';
const MAX_ENTRIES = 2000;

export function emptyProgress(): ProgressState {
  return { visited: [], checks: {}, challenges: {}, last: null };
}

/** Only what we wrote ourselves survives: anything else in the key is ignored, never trusted. */
export function parseProgress(text: string | null): ProgressState {
  const state = emptyProgress();
  if (text === null || text.length > 500_000) return state;
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch {
    return state;
  }
  if (typeof raw !== 'object' || raw === null) return state;
  const r = raw as Record<string, unknown>;
  if (Array.isArray(r.visited))
    state.visited = r.visited.filter((v): v is string => typeof v === 'string').slice(0, MAX_ENTRIES);
  if (typeof r.checks === 'object' && r.checks !== null) {
    for (const [id, value] of Object.entries(r.checks as Record<string, unknown>).slice(0, MAX_ENTRIES)) {
      const v = value as Partial<CheckRecord> | null;
      if (v && typeof v.firstTry === 'boolean' && typeof v.solved === 'boolean')
        state.checks[id] = { firstTry: v.firstTry, solved: v.solved };
    }
  }
  if (typeof r.challenges === 'object' && r.challenges !== null) {
    for (const [id, value] of Object.entries(r.challenges as Record<string, unknown>).slice(0, MAX_ENTRIES)) {
      const v = value as Partial<ChallengeRecord> | null;
      if (v && typeof v.link === 'string' && v.link.startsWith('#/') && typeof v.measured === 'string')
        state.challenges[id] = { link: v.link, measured: v.measured };
    }
  }
  if (typeof r.last === 'string' && r.last.startsWith('#/')) state.last = r.last;
  return state;
}

export interface ProgressStore {
  readonly state: Readonly<ProgressState>;
  /** False when storage is blocked or a write failed: progress lasts only this page's life. */
  readonly persistent: boolean;
  visit(stepKey: string, hash: string): void;
  /** Records an answer; only the first answer of a check sets firstTry. */
  answer(checkId: string, correct: boolean): void;
  meet(challengeId: string, link: string, measured: string): void;
  reset(): void;
  onChange(listener: () => void): void;
}

/** Reads window.localStorage, or null if touching it throws (blocked cookies, sandboxed frames). */
export function browserStorage(): Storage | null {
  try {
    const storage = window.localStorage;
    return storage ?? null;
  } catch {
    return null;
  }
}

export function createProgressStore(storage: Storage | null): ProgressStore {
  let persistent = storage !== null;
  let state = emptyProgress();
  if (storage) {
    try {
      state = parseProgress(storage.getItem(PROGRESS_KEY));
    } catch {
      persistent = false;
    }
  }
  const listeners: (() => void)[] = [];

  function save(): void {
    if (storage && persistent) {
      try {
        storage.setItem(PROGRESS_KEY, JSON.stringify(state));
      } catch {
        persistent = false; // full or blocked: keep going in memory
      }
    }
    for (const listener of listeners) listener();
  }

  return {
    get state() {
      return state;
    },
    get persistent() {
      return persistent;
    },
    visit(stepKey, hash) {
      const seen = state.visited.includes(stepKey);
      if (seen && state.last === hash) return;
      if (!seen && state.visited.length < MAX_ENTRIES) state.visited.push(stepKey);
      state.last = hash;
      save();
    },
    answer(checkId, correct) {
      const before = state.checks[checkId];
      state.checks[checkId] = before
        ? { firstTry: before.firstTry, solved: before.solved || correct }
        : { firstTry: correct, solved: correct };
      save();
    },
    meet(challengeId, link, measured) {
      if (state.challenges[challengeId]) return;
      state.challenges[challengeId] = { link, measured };
      save();
    },
    reset() {
      state = emptyProgress();
      if (storage) {
        try {
          storage.removeItem(PROGRESS_KEY);
        } catch {
          // blocked: there was nothing kept anyway
        }
      }
      for (const listener of listeners) listener();
    },
    onChange(listener) {
      listeners.push(listener);
    },
  };
}
