/**
 * Keeps the audience window and the presenter window on the same state over a BroadcastChannel.
 * The state is the step's link with its figure parameters (what ctx.setParams mirrors), so the
 * message is small, already validated on arrival by the same parser as a typed link, and either
 * window can drive. A state applied from the other window is never sent back: echoes arriving late
 * would otherwise pull a window back to a step it has already left.
 */
const CHANNEL = 'tessellation-lab.windows';
/** Links applied from the other window recently; a show() caused by one of them is not re-sent. */
const REMEMBERED_REMOTE_LINKS = 8;

export type WindowMessage =
  | { kind: 'state'; from: string; link: string }
  | { kind: 'presenter-opened'; from: string };

export interface WindowSync {
  readonly id: string;
  /** Tell the other window what this one now shows, unless it is what that window just told us. */
  send(link: string): void;
  presenterOpened(): void;
  close(): void;
}

export interface WindowSyncHandlers {
  applyLink(link: string): void;
  /** Another presenter window opened; only presenters care. */
  presenterReplaced?(): void;
}

export function connectWindows(handlers: WindowSyncHandlers): WindowSync | null {
  if (typeof BroadcastChannel === 'undefined') return null;
  const id = crypto.randomUUID();
  const channel = new BroadcastChannel(CHANNEL);
  const remoteLinks: string[] = [];
  let lastSent = '';

  channel.addEventListener('message', (event: MessageEvent<WindowMessage>) => {
    const message = event.data;
    if (typeof message !== 'object' || message === null || message.from === id) return;
    if (message.kind === 'state' && typeof message.link === 'string') {
      remoteLinks.push(message.link);
      if (remoteLinks.length > REMEMBERED_REMOTE_LINKS) remoteLinks.shift();
      lastSent = message.link;
      handlers.applyLink(message.link);
    } else if (message.kind === 'presenter-opened') {
      handlers.presenterReplaced?.();
    }
  });

  return {
    id,
    send(link) {
      if (link === lastSent) return;
      const echo = remoteLinks.indexOf(link);
      if (echo >= 0) {
        remoteLinks.splice(0, echo + 1);
        lastSent = link;
        return;
      }
      lastSent = link;
      channel.postMessage({ kind: 'state', from: id, link } satisfies WindowMessage);
    },
    presenterOpened() {
      channel.postMessage({ kind: 'presenter-opened', from: id } satisfies WindowMessage);
    },
    close: () => channel.close(),
  };
}
