// The page's one WebSocket to /ws: topics subscribed by the panels, re-subscribed after every
// reconnect (the server may have restarted), with backoff. Text messages go to the handlers of
// the topic they belong to; binary render frames (4-byte LE header length, JSON header, PNG) to
// the render topic's handlers. The server's token, when the page has one, goes as ?access_token=
// (a browser's WebSocket cannot set a header); until the page has it (a REST call's 401 asks for
// it) the upgrade is refused and retried with the backoff.
import { accessToken } from './token_dialog';

export type ConnectionState = 'connecting' | 'open' | 'closed';
export type MessageHandler = (message: any) => void;
export type FrameHandler = (header: any, payload: Blob) => void;

interface Subscription { onMessage?: MessageHandler; onFrame?: FrameHandler }

const BACKOFF_MS = [250, 500, 1000, 2000, 4000];

export class LiveSocket {
  private socket: WebSocket | null = null;
  private readonly topics = new Map<string, Set<Subscription>>();
  private readonly stateListeners = new Set<(s: ConnectionState, reconnected: boolean) => void>();
  private attempts = 0;
  private everOpened = false;
  state: ConnectionState = 'closed';

  constructor(private readonly url: string) {}

  start(): void {
    if (this.socket) return;
    this.setState('connecting', false);
    const token = accessToken();
    const socket = new WebSocket(token ? `${this.url}?access_token=${encodeURIComponent(token)}` : this.url);
    socket.binaryType = 'blob';
    this.socket = socket;
    socket.onopen = () => {
      this.attempts = 0;
      const reconnected = this.everOpened;
      this.everOpened = true;
      for (const topic of this.topics.keys()) if (isServerTopic(topic)) this.send({ op: 'subscribe', topic });
      this.setState('open', reconnected);
    };
    socket.onmessage = (event) => this.dispatch(event.data);
    socket.onclose = () => {
      this.socket = null;
      this.setState('closed', false);
      const delay = BACKOFF_MS[Math.min(this.attempts++, BACKOFF_MS.length - 1)];
      setTimeout(() => this.start(), delay);
    };
  }

  // Listen to a topic; the returned function stops listening (and unsubscribes when no one is left).
  subscribe(topic: string, subscription: Subscription): () => void {
    let set = this.topics.get(topic);
    if (!set) {
      set = new Set();
      this.topics.set(topic, set);
      if (isServerTopic(topic)) this.send({ op: 'subscribe', topic });
    }
    set.add(subscription);
    return () => {
      const current = this.topics.get(topic);
      if (!current) return;
      current.delete(subscription);
      if (current.size === 0) {
        this.topics.delete(topic);
        if (isServerTopic(topic)) this.send({ op: 'unsubscribe', topic });
      }
    };
  }

  // reconnected: true when the socket opened again after a loss (state may have moved on).
  onState(listener: (state: ConnectionState, reconnected: boolean) => void): () => void {
    this.stateListeners.add(listener);
    return () => this.stateListeners.delete(listener);
  }

  private send(message: unknown): void {
    if (this.socket?.readyState === WebSocket.OPEN) this.socket.send(JSON.stringify(message));
  }

  private setState(state: ConnectionState, reconnected: boolean): void {
    this.state = state;
    for (const l of this.stateListeners) l(state, reconnected);
  }

  private dispatch(data: unknown): void {
    if (data instanceof Blob) {
      void this.dispatchFrame(data);
      return;
    }
    let message: any;
    try {
      message = JSON.parse(String(data));
    } catch {
      return;
    }
    for (const topic of topicsOf(message)) for (const s of this.topics.get(topic) ?? []) s.onMessage?.(message);
  }

  private async dispatchFrame(blob: Blob): Promise<void> {
    const head = new DataView(await blob.slice(0, 4).arrayBuffer());
    const length = head.getUint32(0, true);
    const header = JSON.parse(await blob.slice(4, 4 + length).text());
    const payload = blob.slice(4 + length, blob.size, header.mime ?? 'image/png');
    const base = `render:${header.episode}:${header.view}`;
    for (const topic of [base, `${base}:${header.w}x${header.h}`])
      for (const s of this.topics.get(topic) ?? []) s.onFrame?.(header, payload);
  }
}

// "*" is the page's own topic for messages of no topic (dropped, error, pong).
const isServerTopic = (topic: string): boolean => topic !== '*';

// The topics a server message belongs to (the server sends each once per session).
function topicsOf(message: any): string[] {
  switch (message.type) {
    case 'step':
      return [`episode:${message.episode}`, 'episodes'];
    case 'episode':
      return [`episode:${message.episode}`, 'episodes'];
    case 'sweep':
      return [`sweep:${message.view?.id}`];
    case 'subscribed':
    case 'unsubscribed':
      return [message.topic];
    default:
      return ['*'];  // dropped, error, pong: to whoever listens to everything
  }
}

const wsUrl = new URL('ws', location.href);
wsUrl.protocol = location.protocol === 'https:' ? 'wss:' : 'ws:';
export const live = new LiveSocket(wsUrl.toString());
