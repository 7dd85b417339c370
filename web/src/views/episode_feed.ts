// One episode's data kept current: the view and every step over REST, then each new step as the
// server pushes it. A gap in the step indices, a "dropped" notice (the server shed messages for
// a slow page) or a reconnect (the server may have restarted) refetch what is shown.
import { api, type EpisodeView, type StepSnapshot } from '../api';
import type { Step as StepMessage, WsMessages } from '../generated/ws_messages';
import { showError, showMessage } from '../notify';
import { live } from '../ws';
import { isActive } from './episode_words';

export interface FeedHandlers {
  onView(view: EpisodeView): void;
  // appended: the step came live (its server send time, for the latency probe); null = all replaced.
  onSteps(steps: StepSnapshot[], appended: { sentUnixMs?: number } | null): void;
}

const VIEW_REFRESH_MS = 1000;  // while running, the view (status, growing result) at most this often
const END_POLL_MS = 250;        // after a stop: the view is refetched this often until it has ended
const END_POLL_MAX_MS = 30000;  // ... for at most this long (a stuck worker: the page stops asking)

export class EpisodeFeed {
  steps: StepSnapshot[] = [];
  view: EpisodeView | null = null;
  private loaded = false;
  private queued: StepMessage[] = [];
  private readonly undo: (() => void)[] = [];
  private refreshTimer: number | null = null;
  private stepsFetch: Promise<void> | null = null;
  private fetching = false;  // steps are being refetched: live ones wait for the answer
  private viewSeq = 0;       // views apply in the order asked for, never an older over a newer
  private viewShownSeq = 0;
  private disposed = false;

  constructor(private readonly id: string, private readonly handlers: FeedHandlers) {}

  start(): void {
    this.undo.push(live.subscribe(`episode:${this.id}`, { onMessage: (m) => this.message(m) }));
    this.undo.push(live.subscribe('*', { onMessage: (m: WsMessages) => { if (m.type === 'dropped') void this.fetchSteps(); } }));
    this.undo.push(live.onState((_, reconnected) => { if (reconnected) void this.fetchAll(); }));
    void this.fetchAll();
  }

  dispose(): void {
    this.disposed = true;
    for (const u of this.undo) u();
    if (this.refreshTimer !== null) clearTimeout(this.refreshTimer);
  }

  async fetchAll(): Promise<void> {
    await Promise.all([this.fetchView(), this.fetchSteps()]);
  }

  async fetchView(): Promise<void> {
    const seq = ++this.viewSeq;
    try {
      const view = await api.episode(this.id);
      if (!this.disposed && seq > this.viewShownSeq) this.setView(view, seq);
    } catch (err) {
      if (!this.disposed) showError(err, `episode ${this.id}`);
    }
  }

  // One refetch at a time; a second asker waits for the one under way.
  fetchSteps(): Promise<void> {
    this.stepsFetch ??= this.loadSteps().finally(() => (this.stepsFetch = null));
    return this.stepsFetch;
  }

  // The steps after the end: a refetch that was under way may have been answered before it.
  private fetchFinalSteps(): Promise<void> {
    return this.stepsFetch ? this.stepsFetch.then(() => this.fetchSteps()) : this.fetchSteps();
  }

  private async loadSteps(): Promise<void> {
    this.fetching = true;
    try {
      const steps = await api.steps(this.id);
      if (this.disposed) return;
      this.steps = steps;
      this.loaded = true;
      this.handlers.onSteps(this.steps, null);
    } catch (err) {
      if (!this.disposed) showError(err, `steps of episode ${this.id}`);
    } finally {
      this.fetching = false;
    }
    const waiting = this.queued;
    this.queued = [];
    if (this.loaded) for (const m of waiting) this.step(m);
  }

  // A view the page got otherwise (the answer to stop or step).
  applyView(view: EpisodeView): void {
    if (!this.disposed) this.setView(view, ++this.viewSeq);
  }

  // An ended episode never becomes active again: a view saying queued, running or paused that
  // arrives after one saying finished, stopped or error was sent before the end (the answer to a
  // stop, a refresh under way) and is dropped. The first ended view makes the steps final.
  private setView(view: EpisodeView, seq: number): void {
    const wasEnded = this.view !== null && !isActive(this.view.status);
    if (wasEnded && isActive(view.status)) return;
    this.viewShownSeq = seq;
    this.view = view;
    this.handlers.onView(view);
    if (!wasEnded && !isActive(view.status)) void this.fetchFinalSteps();
  }

  // After a stop the server's answer may still say running: refetch the view until it has ended
  // (the 'ended' message usually comes first; then this asks once).
  async awaitEnd(): Promise<void> {
    const deadline = Date.now() + END_POLL_MAX_MS;
    while (!this.disposed && isActive(this.view?.status) && Date.now() < deadline) {
      await this.fetchView();
      if (!isActive(this.view?.status)) return;
      await new Promise((resolve) => setTimeout(resolve, END_POLL_MS));
    }
  }

  private message(m: WsMessages): void {
    if (this.disposed) return;
    if (m.type === 'step') this.step(m);
    else if (m.type === 'episode' && m.event === 'removed') showMessage(`episode ${this.id} was deleted`, 'info');
    else if (m.type === 'episode' && m.view) {
      this.setView(m.view, ++this.viewSeq);
      // The end's view has the final result (a refresh under way may still bring an older one).
      if (m.event === 'ended') void this.fetchView();
    }
  }

  private step(m: StepMessage): void {
    if (!this.loaded || this.fetching) {
      this.queued.push(m);
      return;
    }
    if (m.index < this.steps.length) return;  // already fetched
    if (m.index > this.steps.length) {
      void this.fetchSteps();  // a step went missing
      return;
    }
    this.steps.push(m.snapshot);
    this.handlers.onSteps(this.steps, { sentUnixMs: m.sent_unix_ms });
    this.scheduleViewRefresh();
  }

  private scheduleViewRefresh(): void {
    if (this.refreshTimer !== null) return;
    this.refreshTimer = window.setTimeout(() => {
      this.refreshTimer = null;
      if (!this.disposed && isActive(this.view?.status ?? 'running')) void this.fetchView();
    }, VIEW_REFRESH_MS);
  }
}
