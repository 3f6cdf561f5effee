/**
 * Keeps the audience window and the presenter window on the same state over a BroadcastChannel.
 * The state is the step's link with its figure parameters (what ctx.setParams mirrors), so the
 * message is small, already validated on arrival by the same parser as a typed link, and either
 * window can drive. A state applied from the other window is never sent back: echoes arriving late
 * would otherwise pull a window back to a step it has already left.
 */
const CHANNEL = 'tessellation-lab.windows';

export type WindowMessage =
  | { kind: 'state'; from: string; link: string }
  | { kind: 'view'; from: string; step: StepAddress; key: string; values: number[] }
  | { kind: 'blank'; from: string; on: boolean }
  | { kind: 'presenter-opened'; from: string };

export interface StepAddress {
  lessonIndex: number;
  stepIndex: number;
}

export interface WindowSync {
  readonly id: string;
  /** Tell the other window what this one now shows, unless it is what that window just told us. */
  send(link: string): void;
  /** A camera's numbers, sent as often as it moves; not part of the link. */
  sendView(step: StepAddress, key: string, values: number[]): void;
  presenterOpened(): void;
  /** The audience screen was blanked (B) or shown again, from either window. */
  sendBlank(on: boolean): void;
  close(): void;
}

export interface WindowSyncHandlers {
  applyLink(link: string): void;
  applyView(step: StepAddress, key: string, values: readonly number[]): void;
  applyBlank(on: boolean): void;
  /** Another presenter window opened; only presenters care. */
  presenterReplaced?(): void;
}

export function connectWindows(handlers: WindowSyncHandlers): WindowSync | null {
  if (typeof BroadcastChannel === 'undefined') return null;
  const id = crypto.randomUUID();
  const channel = new BroadcastChannel(CHANNEL);
  /** The link last applied from the other window: the show() it causes is not sent back. */
  let pendingEcho: string | null = null;
  let lastSent = '';
  function post(message: WindowMessage): void {
    // A BroadcastChannel only reaches this origin's pages: it has no targetOrigin to give.
    // oxlint-disable-next-line unicorn/require-post-message-target-origin
    channel.postMessage(message);
  }

  channel.addEventListener('message', (event: MessageEvent<WindowMessage>) => {
    const message = event.data;
    if (typeof message !== 'object' || message === null || message.from === id) return;
    if (message.kind === 'state' && typeof message.link === 'string') {
      pendingEcho = message.link;
      lastSent = message.link;
      handlers.applyLink(message.link);
    } else if (message.kind === 'view' && Array.isArray(message.values) && typeof message.step === 'object') {
      handlers.applyView(message.step, String(message.key), message.values);
    } else if (message.kind === 'blank' && typeof message.on === 'boolean') {
      handlers.applyBlank(message.on);
    } else if (message.kind === 'presenter-opened') {
      handlers.presenterReplaced?.();
    }
  });

  return {
    id,
    send(link) {
      const echo = link === pendingEcho;
      pendingEcho = null;
      if (echo || link === lastSent) return;
      lastSent = link;
      post({ kind: 'state', from: id, link });
    },
    sendView(step, key, values) {
      post({ kind: 'view', from: id, step, key, values });
    },
    presenterOpened() {
      post({ kind: 'presenter-opened', from: id });
    },
    sendBlank(on) {
      post({ kind: 'blank', from: id, on });
    },
    close: () => channel.close(),
  };
}
