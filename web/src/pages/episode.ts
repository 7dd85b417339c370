// The episode page (#/episode/<id>): a running episode drawn step by step as the server sends
// it, a finished one replayed with the step slider; every panel shows the slider's step.
import './episode.css';
import { api, type EpisodeView, type StepSnapshot } from '../api';
import { el } from '../dom';
import type { Route, Unmount } from '../main';
import { showError } from '../notify';
import { recordStepDrawn } from '../probes';
import type { SceneGeometry } from '../scene_geometry';
import { Episode3D } from '../views/episode_3d';
import { EpisodeFeed } from '../views/episode_feed';
import { EpisodeHeader } from '../views/episode_header';
import { EpisodeTopView } from '../views/episode_topview';
import { decisionText, isActive } from '../views/episode_words';
import { MetricsPanel } from '../views/metrics_panel';
import { RendersPanel } from '../views/renders_panel';
import { StepSlider } from '../views/step_slider';
import { TimingBar } from '../views/timing_bar';

export function mount(root: HTMLElement, route: Route): Unmount {
  const id = route.id;
  if (!id) {
    root.append(el('p', { class: 'muted' }, 'No episode given: open one from ', el('a', { href: '#/episodes' }, 'Episodes'), '.'));
    return () => {};
  }
  // ?view3d=off opens without the 3D view (a machine without a GPU draws it in software).
  const page = new EpisodePage(id, route.query.get('view3d') !== 'off');
  root.append(page.element);
  page.start();
  return () => page.dispose();
}

class EpisodePage {
  readonly element: HTMLElement;
  private readonly header: EpisodeHeader;
  private readonly topview = new EpisodeTopView();
  private readonly view3d: Episode3D;
  private readonly renders: RendersPanel;
  private readonly timing = new TimingBar();
  private readonly metrics = new MetricsPanel();
  private readonly slider: StepSlider;
  private readonly decision = el('div', { class: 'ep-decision', 'data-testid': 'step-decision' }, 'no step yet');
  private readonly feed: EpisodeFeed;
  private sceneId: string | null = null;
  private index = -1;
  private disposed = false;

  constructor(id: string, with3d: boolean) {
    this.header = new EpisodeHeader(id, (view) => this.feed.applyView(view), () => this.feed.fetchSteps());
    this.view3d = new Episode3D(id, with3d);
    this.renders = new RendersPanel(id);
    this.slider = new StepSlider((i) => this.showStep(i));
    this.feed = new EpisodeFeed(id, {
      onView: (view) => this.viewChanged(view),
      onSteps: (steps, appended) => this.stepsChanged(steps, appended),
    });
    this.element = this.layout();
  }

  start(): void {
    this.feed.start();
  }

  dispose(): void {
    this.disposed = true;
    this.feed.dispose();
    this.slider.dispose();
    this.renders.dispose();
    this.view3d.dispose();
  }

  private layout(): HTMLElement {
    const panel = (cls: string, title: string | null, ...children: HTMLElement[]) =>
      el('section', { class: `panel ${cls}` }, title ? el('h3', {}, title) : null, ...children);
    const decision = el('div', { class: 'ep-decision-row' }, el('span', { class: 'muted' }, 'decision '), this.decision);
    return el('div', { class: 'ep-page' },
      this.header.element,
      el('div', { class: 'ep-main' },
        panel('ep-left', null, this.slider.element, decision, this.topview.element, this.timing.element),
        el('div', { class: 'ep-right' },
          panel('ep-3d', '3D view', this.view3d.element),
          panel('ep-metrics', 'metrics', this.metrics.element))),
      panel('ep-renders', null, this.renders.element));
  }

  private viewChanged(view: EpisodeView): void {
    this.header.show(view, this.feed.steps.length);
    this.metrics.show(view);
    const sceneId = view.labels?.scene_id;
    if (sceneId && sceneId !== this.sceneId) void this.loadScene(sceneId);
    // The end (or a stop) turns live frames into fetched renders of the step shown.
    if (this.index >= 0) this.renders.show(this.index, this.liveFollowing());
  }

  private stepsChanged(steps: StepSnapshot[], appended: { sentUnixMs?: number } | null): void {
    // The slider still knows the old count: at its end means the person did not move it back.
    const follow = this.slider.atEnd();
    const index = follow ? steps.length - 1 : Math.min(this.index, steps.length - 1);
    if (appended && !follow) {
      this.slider.set(steps.length, index);  // the slider grows; the step shown stays
      this.header.show(this.feed.view, steps.length);
      return;
    }
    this.slider.set(steps.length, index);
    this.showStep(index);
    if (appended) recordStepDrawn(appended.sentUnixMs);
  }

  // Every panel to step `index` (the 3D surface and the renders follow when they arrive).
  private showStep(index: number): void {
    const steps = this.feed.steps;
    this.index = index;
    const s: StepSnapshot | undefined = steps[index];
    this.topview.show(steps, index);
    this.timing.show(s);
    this.decision.textContent = decisionText(s);
    this.decision.dataset.kind = s?.decision.kind ?? '';
    this.header.show(this.feed.view, steps.length);
    if (!s) return;
    this.view3d.show(index, s);
    this.renders.show(index, this.liveFollowing());
  }

  // The episode runs and its newest step is on screen: renders come as live frames.
  private liveFollowing(): boolean {
    return isActive(this.feed.view?.status) && this.index === this.feed.steps.length - 1;
  }

  private async loadScene(sceneId: string): Promise<void> {
    this.sceneId = sceneId;
    try {
      const geometry = (await api.sceneGeometry(sceneId)) as unknown as SceneGeometry;
      if (this.disposed) return;
      this.topview.setGeometry(geometry);
      this.view3d.setScene(geometry);
    } catch (err) {
      if (!this.disposed) showError(err, `geometry of scene ${sceneId}`);
    }
  }
}
