// The server's renders of one step (overview, TSDF, IG, paths, depth), the ones the person ticks
// and only while they are on screen (below the fold they cost the server a render and the page a
// PNG decode per step for nothing). While an episode runs and the newest step is shown they come
// as WebSocket frames (the server draws each step once for every watcher), the newest per
// animation frame shown; otherwise each is fetched for the step shown, one request per view at a
// time (the newest wanted step wins, so scrubbing or playing never queues renders).
import './renders_panel.css';
import { ApiError, api } from '../api';
import { el } from '../dom';
import { showError } from '../notify';
import { live } from '../ws';

export const RENDER_VIEWS = ['overview', 'tsdf', 'ig', 'paths', 'depth'] as const;
const VISIBLE_FRACTION = 0.25;  // an image counts as on screen from this much of it shown
const WIDTH_PX = 320;
const HEIGHT_PX = 240;
const TITLES: Record<string, string> = {
  overview: 'overview', tsdf: 'TSDF (target)', ig: 'views by IG', paths: 'candidate paths', depth: 'depth image',
};

class RenderSlot {
  readonly figure: HTMLElement;
  readonly img = el('img', { width: WIDTH_PX, height: HEIGHT_PX, alt: '' });
  private url: string | null = null;
  private loading = false;
  private loadingStep: number | null = null;
  private wanted: number | null = null;
  private lastError = '';
  private unsubscribe: (() => void) | null = null;
  private arrived: { blob: Blob; step: number } | null = null;  // the newest live frame, not shown yet
  private frame = 0;
  enabled = true;
  visible = false;  // on screen (the panel's intersection observer says)
  disposed = false;

  constructor(readonly episodeId: string, readonly view: string) {
    this.img.dataset.testid = `render-${view}`;
    this.figure = el('figure', { class: 'rp-figure' }, this.img, el('figcaption', {}, TITLES[view]));
  }

  // Live frames for as long as `on`; the server first sends the episode's current step.
  live(on: boolean): void {
    if (on && this.worthRendering() && !this.unsubscribe) {
      this.unsubscribe = live.subscribe(`render:${this.episodeId}:${this.view}:${WIDTH_PX}x${HEIGHT_PX}`, {
        onFrame: (header, blob) => {
          if (this.unsubscribe) this.showLater(blob, Number(header.step));
        },
      });
    } else if (!(on && this.worthRendering()) && this.unsubscribe) {
      this.unsubscribe();
      this.unsubscribe = null;
    }
  }

  // Ticked and on screen: worth a render.
  worthRendering(): boolean {
    return this.enabled && this.visible && !this.disposed;
  }

  // Frames can come faster than frames are drawn: the newest wins.
  private showLater(blob: Blob, step: number): void {
    this.arrived = { blob, step };
    this.frame ||= requestAnimationFrame(() => {
      this.frame = 0;
      const a = this.arrived;
      this.arrived = null;
      if (a) this.setImage(a.blob, a.step);
    });
  }

  isLive(): boolean {
    return this.unsubscribe !== null;
  }

  shows(step: number): boolean {
    return this.img.dataset.step === String(step);
  }

  request(step: number): void {
    if (!this.worthRendering() || this.shows(step) || this.wanted === step || this.loadingStep === step) return;
    this.wanted = step;
    if (!this.loading) void this.load();
  }

  private async load(): Promise<void> {
    while (this.wanted !== null && !this.disposed) {
      const step = this.wanted;
      this.wanted = null;
      this.loading = true;
      this.loadingStep = step;
      try {
        this.setImage(await fetchPng(api.renderUrl(this.episodeId, this.view, step, WIDTH_PX, HEIGHT_PX)), step);
        this.lastError = '';
      } catch (err) {
        this.reportOnce(err);
      } finally {
        this.loading = false;
        this.loadingStep = null;
      }
    }
  }

  private setImage(blob: Blob, step: number): void {
    if (this.disposed) return;
    if (this.url) URL.revokeObjectURL(this.url);
    this.url = URL.createObjectURL(blob);
    this.img.src = this.url;
    this.img.alt = `${TITLES[this.view]}, step ${step}`;  // none before: an empty box, not a broken image
    this.img.dataset.step = String(step);
  }

  // A busy renderer while scrubbing says the same thing many times: once is enough.
  private reportOnce(err: unknown): void {
    const text = err instanceof Error ? err.message : String(err);
    if (text !== this.lastError) showError(err, `render ${this.view}`);
    this.lastError = text;
  }

  dispose(): void {
    this.disposed = true;
    if (this.frame) cancelAnimationFrame(this.frame);
    this.live(false);
    if (this.url) URL.revokeObjectURL(this.url);
    this.url = null;
  }
}

async function fetchPng(url: string): Promise<Blob> {
  let r: Response;
  try {
    r = await fetch(url);
  } catch (err) {
    throw new ApiError(0, 'network', `the server did not answer GET ${url} (${(err as Error).message})`);
  }
  if (r.ok) return r.blob();
  const body = await r.text();
  try {
    const e = JSON.parse(body).error;
    throw new ApiError(r.status, e.code ?? 'error', e.message, e.field);
  } catch (err) {
    if (err instanceof ApiError) throw err;
    throw new ApiError(r.status, 'http', `GET ${url} answered ${r.status}`);
  }
}

export class RendersPanel {
  readonly element: HTMLElement;
  private readonly slots: RenderSlot[];
  private readonly observer: IntersectionObserver;
  private step = -1;
  private liveMode = false;

  constructor(episodeId: string) {
    this.slots = RENDER_VIEWS.map((v) => new RenderSlot(episodeId, v));
    const toggles = this.slots.map((s) => {
      const box = el('input', { type: 'checkbox', checked: true, 'data-testid': `render-toggle-${s.view}` });
      box.addEventListener('change', () => this.toggle(s, box.checked));
      return el('label', {}, box, s.view);
    });
    this.element = el('div', { class: 'rp' }, el('div', { class: 'rp-toggles' }, el('b', {}, 'renders'), ...toggles),
      el('div', { class: 'rp-grid' }, ...this.slots.map((s) => s.figure)));
    this.observer = new IntersectionObserver((entries) => {
      for (const e of entries) {
        const slot = this.slots.find((s) => s.figure === e.target);
        if (slot) slot.visible = e.isIntersecting && e.intersectionRatio >= VISIBLE_FRACTION;
      }
      this.update();
    }, { threshold: [0, VISIBLE_FRACTION] });
    for (const s of this.slots) this.observer.observe(s.figure);
  }

  // live: the episode runs and the newest step is shown, so frames arrive by themselves. Called
  // up to once per frame: acts only on a change.
  show(step: number, liveMode: boolean): void {
    if (step === this.step && liveMode === this.liveMode) return;
    this.step = step;
    this.liveMode = liveMode;
    this.update();
  }

  dispose(): void {
    this.observer.disconnect();
    for (const s of this.slots) s.dispose();
  }

  private update(): void {
    for (const s of this.slots) {
      s.live(this.liveMode);
      if (!this.liveMode && this.step >= 0) s.request(this.step);
    }
  }

  private toggle(slot: RenderSlot, on: boolean): void {
    slot.enabled = on;
    slot.figure.hidden = !on;
    this.update();
  }
}
